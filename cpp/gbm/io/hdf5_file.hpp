// Plain HDF5 files through the C library: named 1-D or 2-D datasets of float64 or int64 under
// groups ("history/axial_stress"), string attributes on the root and on each dataset (its
// "units", the convention xarray and netCDF readers show). Built in memory, written to a
// temporary file with fsync and renamed, so an interrupted or failed write (kill -9, a full
// disk) never damages an existing file and leaves no temporary one behind.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gbm::io {

/// One dataset in memory: row-major data with its shape (1 or 2 dimensions).
struct Dataset {
  std::vector<std::size_t> shape;
  std::vector<double> f64;        ///< used when !is_int
  std::vector<std::int64_t> i64;  ///< used when is_int
  bool is_int = false;
  std::map<std::string, std::string> attributes;  ///< string attributes of the dataset
};

struct FileContents {
  std::map<std::string, Dataset> datasets;        ///< path → data ("group/name")
  std::map<std::string, std::string> attributes;  ///< root string attributes
};

/// Write `contents` to `path` atomically (path.tmp, fsync, then rename). Throws InputError
/// naming the path and the system's reason (e.g. "No space left on device") on failure.
void write_file(const std::string& path, const FileContents& contents);

/// Read every dataset (with its string attributes) and root string attribute of `path`. Throws
/// InputError naming the path if it is missing, not HDF5, truncated or holds a dataset of another
/// type.
FileContents read_file(const std::string& path);

}  // namespace gbm::io
