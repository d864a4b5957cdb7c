// A digest of a file's contents (every dataset's name, type, shape, values and attributes, and
// the root attributes), written into the file as the root attribute `content_digest` and checked
// when it is read: a bit that changed anywhere in the data (a damaged disk, a partial copy, an
// edit) is found instead of being read as numbers. HDF5's default file format checksums none of
// its data. FNV-1a over 64-bit words: not cryptographic (it detects damage, not tampering); two
// different contents share a digest with probability about 2^-64. A value is hashed as its 64-bit
// pattern and text as little-endian words, so the digest is the same on any byte order. Not
// covered: damage to the digest attribute's own name, which makes the file read as one written
// before the digest (unchecked).
#pragma once

#include <string>

#include "gbm/io/hdf5_file.hpp"

namespace gbm::io {

/// The root attribute that holds the digest ("fnv1a64:" and 16 hex digits).
inline constexpr const char* kDigestAttribute = "content_digest";

/// The digest of `contents`, its own attribute left out.
std::string content_digest(const FileContents& contents);

}  // namespace gbm::io
