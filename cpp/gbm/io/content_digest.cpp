#include "gbm/io/content_digest.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

namespace gbm::io {

namespace {
constexpr std::uint64_t kOffset = 14695981039346656037ull;  // FNV-1a 64-bit parameters
constexpr std::uint64_t kPrime = 1099511628211ull;

struct Fnv {
  std::uint64_t h = kOffset;
  void word(std::uint64_t w) {
    h ^= w;
    h *= kPrime;
  }
  // Values: each 8-byte double or int64 as one word, its bit pattern (the same on any byte
  // order), then the count.
  template <class T>
  void values(const std::vector<T>& v) {
    static_assert(sizeof(T) == 8);
    for (const T& x : v) {
      std::uint64_t w;
      std::memcpy(&w, &x, 8);
      word(w);
    }
    word(v.size());
  }
  // Text: 8 characters to a word, packed little-endian whatever the machine, then the length.
  void text(const std::string& s) {
    std::uint64_t w = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      w |= std::uint64_t{static_cast<unsigned char>(s[k])} << (8 * (k % 8));
      if (k % 8 == 7) {
        word(w);
        w = 0;
      }
    }
    word(w);
    word(s.size());
  }
};
}  // namespace

std::string content_digest(const FileContents& contents) {
  Fnv f;
  for (const auto& [name, d] : contents.datasets) {  // std::map: sorted, so the order is fixed
    f.text(name);
    f.word(d.is_int ? 1 : 2);
    f.word(d.shape.size());
    for (std::size_t s : d.shape) f.word(s);
    if (d.is_int)
      f.values(d.i64);
    else
      f.values(d.f64);
    f.word(d.attributes.size());
    for (const auto& [key, value] : d.attributes) {
      f.text(key);
      f.text(value);
    }
  }
  for (const auto& [key, value] : contents.attributes) {
    if (key == kDigestAttribute) continue;
    f.text(key);
    f.text(value);
  }
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(f.h));
  return std::string("fnv1a64:") + hex;
}

}  // namespace gbm::io
