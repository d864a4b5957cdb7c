// A digest of a file's contents (every dataset's name, type, shape, values and attributes, and
// the root attributes), written into the file as the root attribute `content_digest` and checked
// when it is read: a bit that changed anywhere in the data (a damaged disk, a partial copy, an
// edit) is found instead of being read as numbers. HDF5's default file format checksums none of
// its data. FNV-1a over 64-bit words: not cryptographic (it detects damage, not tampering); two
// different contents share a digest with probability about 2^-64. Values are hashed as they lie in
// memory, which is the file's little-endian order on the x86-64 and ARM machines gbmpp runs on.
#pragma once

#include <string>

#include "gbm/io/hdf5_file.hpp"

namespace gbm::io {

/// The root attribute that holds the digest ("fnv1a64:" and 16 hex digits).
inline constexpr const char* kDigestAttribute = "content_digest";

/// The digest of `contents`, its own attribute left out.
std::string content_digest(const FileContents& contents);

}  // namespace gbm::io
