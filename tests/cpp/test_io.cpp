// HDF5 files: round trip of float and integer datasets and string attributes (root and per
// dataset); clear errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "gbm/core/errors.hpp"
#include "gbm/io/content_digest.hpp"
#include "gbm/io/hdf5_file.hpp"

using namespace gbm;

TEST(Hdf5File, RoundTripIsExact) {
  io::FileContents c;
  io::Dataset a;
  a.shape = {3, 2};
  a.f64 = {1.0, -2.5, 3.25, 1e-300, 4.0, 5.0};
  a.attributes["units"] = "Pa";
  a.attributes["note"] = "";  // an empty string survives too
  io::Dataset b;
  b.is_int = true;
  b.shape = {4};
  b.i64 = {0, -1, 1LL << 40, 7};
  io::Dataset empty;
  empty.shape = {0};
  c.datasets["history/a"] = a;
  c.datasets["cracks/tag"] = b;
  c.datasets["cracks/none"] = empty;
  c.attributes["summary"] = "{\"peak\": 1.5}";
  const std::string path = testing::TempDir() + "gbm_io_test.h5";
  io::write_file(path, c);
  const io::FileContents r = io::read_file(path);
  ASSERT_EQ(r.datasets.size(), 3u);
  EXPECT_EQ(r.datasets.at("history/a").shape, a.shape);
  EXPECT_EQ(r.datasets.at("history/a").f64, a.f64);
  EXPECT_EQ(r.datasets.at("history/a").attributes, a.attributes);
  EXPECT_TRUE(r.datasets.at("cracks/tag").attributes.empty());
  EXPECT_TRUE(r.datasets.at("cracks/tag").is_int);
  EXPECT_EQ(r.datasets.at("cracks/tag").i64, b.i64);
  EXPECT_EQ(r.datasets.at("cracks/none").shape, std::vector<std::size_t>{0});
  EXPECT_EQ(r.attributes.at("summary"), "{\"peak\": 1.5}");
  std::remove(path.c_str());
}

TEST(Hdf5File, MissingOrForeignFilesGiveInputErrors) {
  EXPECT_THROW(io::read_file(testing::TempDir() + "no_such_file.h5"), InputError);
  const std::string text = testing::TempDir() + "not_hdf5.h5";
  std::ofstream(text) << "plain text";
  EXPECT_THROW(io::read_file(text), InputError);
  std::remove(text.c_str());
}

// One changed bit in a value, a dataset's attribute or a root attribute is found on reading by
// the content digest (HDF5's default format checksums no data). Damage to the digest's own
// name is not covered (content_digest.hpp).
TEST(Hdf5File, AChangedBitIsFoundOnReading) {
  io::FileContents c;
  io::Dataset a;
  a.shape = {4};
  a.f64 = {1.0, 2.0, 3.0, 0.123456789012345};
  a.attributes["units"] = "unit-probe-Pa";
  c.datasets["history/a"] = a;
  c.attributes["summary"] = "{\"peak-probe\": 1.5}";
  const std::string path = testing::TempDir() + "gbm_io_digest.h5";
  io::write_file(path, c);
  EXPECT_EQ(io::read_file(path).attributes.count(io::kDigestAttribute), 0u);  // not shown
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const double probe = 0.123456789012345;
  const std::string value(reinterpret_cast<const char*>(&probe), 8);
  const std::pair<std::string, std::string> cases[] = {
      {value, "do not match the content_digest"},
      {"unit-probe-Pa", "do not match the content_digest"},
      {"peak-probe", "do not match the content_digest"}};
  for (const auto& [needle, expected] : cases) {
    const std::size_t at = bytes.find(needle);
    ASSERT_NE(at, std::string::npos) << needle;
    std::string damaged = bytes;
    damaged[at + 1] = static_cast<char>(damaged[at + 1] ^ 0x01);  // one bit
    const std::string copy = testing::TempDir() + "gbm_io_digest_damaged.h5";
    std::ofstream(copy, std::ios::binary) << damaged;
    try {
      io::read_file(copy);
      ADD_FAILURE() << "read with a changed bit in " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
    std::remove(copy.c_str());
  }
  c.attributes[io::kDigestAttribute] = "mine";  // the writer's own attribute is refused
  EXPECT_THROW(io::write_file(path, c), InputError);
  c.attributes.erase(io::kDigestAttribute);
  c.attributes["note"] = std::string("a\0b", 3);  // the reader would end it at the NUL
  EXPECT_THROW(io::write_file(path, c), InputError);
  std::remove(path.c_str());
}

TEST(Hdf5File, TheDigestCoversNamesShapesAndTypes) {
  io::FileContents c;
  io::Dataset a;
  a.shape = {2};
  a.f64 = {1.0, 2.0};
  c.datasets["a"] = a;
  const std::string base = io::content_digest(c);
  EXPECT_EQ(base, io::content_digest(c));  // a function of the contents alone
  EXPECT_EQ(base.rfind("fnv1a64:", 0), 0u);
  io::FileContents renamed;
  renamed.datasets["b"] = a;
  io::FileContents reshaped = c;
  reshaped.datasets["a"].shape = {1, 2};
  io::FileContents retyped = c;
  retyped.datasets["a"].is_int = true;
  retyped.datasets["a"].i64 = {1, 2};
  io::FileContents attributed = c;
  attributed.attributes["x"] = "";
  for (const auto* other : {&renamed, &reshaped, &retyped, &attributed})
    EXPECT_NE(io::content_digest(*other), base);
}
