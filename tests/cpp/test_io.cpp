// HDF5 files: round trip of float and integer datasets and string attributes (root and per
// dataset); clear errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "gbm/core/errors.hpp"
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
