#include "gbm/io/content_digest.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>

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
  void bytes(const void* data, std::size_t n) {  // whole words, then the tail, then the length
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t k = 0;
    for (; k + 8 <= n; k += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + k, 8);
      word(w);
    }
    std::uint64_t tail = 0;
    std::memcpy(&tail, p + k, n - k);
    word(tail);
    word(n);
  }
  void text(const std::string& s) { bytes(s.data(), s.size()); }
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
      f.bytes(d.i64.data(), d.i64.size() * sizeof(std::int64_t));
    else
      f.bytes(d.f64.data(), d.f64.size() * sizeof(double));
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
