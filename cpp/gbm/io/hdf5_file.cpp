#include "gbm/io/hdf5_file.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include "gbm/core/errors.hpp"
#include "gbm/io/content_digest.hpp"

namespace gbm::io {

namespace {
// HDF5 prints its own error stack to stderr by default; gbmpp reports errors itself.
void silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

struct Handle {  // closes an hid_t with the given function at scope exit
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

void check(herr_t status, const std::string& what, const std::string& path) {
  if (status < 0) fail_input("HDF5 file ", path, ": could not ", what);
}

// String attributes of one object (the root or a dataset); other types are skipped.
struct AttributeVisit {
  std::map<std::string, std::string>* out;
  std::string error;
};

struct Visit {
  FileContents* out;
  std::string path;
  std::string error;
};

herr_t read_dataset(hid_t root, const char* name, Visit* v);
herr_t visit_attribute(hid_t loc, const char* name, const H5A_info_t*, void* data);

// The HDF5 C library calls this: no C++ exception may cross it (bad_alloc for a damaged file
// that declares a huge dataset is turned into an error message).
herr_t visit_dataset(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto* v = static_cast<Visit*>(data);
  if (info->type != H5O_TYPE_DATASET) return 0;
  try {
    return read_dataset(root, name, v);
  } catch (const std::exception& e) {
    v->error = std::string("cannot read dataset ") + name + " (" + e.what() + ")";
    return -1;
  }
}

herr_t read_dataset(hid_t root, const char* name, Visit* v) {
  Handle ds{H5Dopen2(root, name, H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) {
    v->error = std::string("cannot open dataset ") + name;
    return -1;
  }
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) {
    v->error = std::string("dataset ") + name + " has rank " + std::to_string(rank);
    return -1;
  }
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  Dataset d;
  std::size_t n = 1;
  constexpr std::size_t kMaxElements = std::size_t{1} << 40;  // 8 TB of doubles: damaged
  for (int k = 0; k < rank; ++k) {
    d.shape.push_back(static_cast<std::size_t>(dims[k]));
    if (dims[k] > 0 && n > kMaxElements / dims[k]) {
      v->error = std::string("dataset ") + name + " declares an impossible size (damaged file)";
      return -1;
    }
    n *= static_cast<std::size_t>(dims[k]);
  }
  Handle type{H5Dget_type(ds.id), H5Tclose};
  const H5T_class_t cls = H5Tget_class(type.id);
  herr_t status;
  if (cls == H5T_INTEGER) {
    d.is_int = true;
    d.i64.resize(n);
    status = n ? H5Dread(ds.id, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.i64.data()) : 0;
  } else if (cls == H5T_FLOAT) {
    d.f64.resize(n);
    status = n ? H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.f64.data()) : 0;
  } else {
    v->error = std::string("dataset ") + name + " is neither integer nor float";
    return -1;
  }
  if (status < 0) {
    v->error = std::string("cannot read dataset ") + name + " (truncated or damaged?)";
    return -1;
  }
  AttributeVisit av{&d.attributes, {}};
  if (H5Aiterate2(ds.id, H5_INDEX_NAME, H5_ITER_INC, nullptr, visit_attribute, &av) < 0) {
    v->error = std::string("dataset ") + name + ": " +
               (av.error.empty() ? std::string("cannot read its attributes") : av.error);
    return -1;
  }
  v->out->datasets[name] = std::move(d);
  return 0;
}

herr_t visit_attribute(hid_t loc, const char* name, const H5A_info_t*, void* data) {
  auto* v = static_cast<AttributeVisit*>(data);
  Handle attr{H5Aopen(loc, name, H5P_DEFAULT), H5Aclose};
  Handle type{H5Aget_type(attr.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) return 0;
  const std::size_t size = H5Tget_size(type.id);
  std::string value(size, '\0');
  Handle mem{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(mem.id, size);
  if (H5Aread(attr.id, mem.id, value.data()) < 0) {
    v->error = std::string("cannot read attribute ") + name;
    return -1;
  }
  while (!value.empty() && value.back() == '\0') value.pop_back();
  (*v->out)[name] = value;
  return 0;
}

void write_attributes(hid_t loc, const std::map<std::string, std::string>& attributes,
                      const std::string& path) {
  for (const auto& [name, value] : attributes) {
    if (value.find('\0') != std::string::npos)  // the reader ends a string at its NULs
      fail_input("HDF5 file ", path, ": attribute ", name, " holds a NUL character");
    Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(type.id, value.size() + 1);
    Handle space{H5Screate(H5S_SCALAR), H5Sclose};
    Handle attr{H5Acreate2(loc, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose};
    check(attr.id < 0 ? -1 : H5Awrite(attr.id, type.id, value.c_str()), "write attribute " + name,
          path);
  }
}
}  // namespace

namespace {
// The file is built in memory (HDF5's core driver, no backing store), then its image is written
// with plain POSIX calls: a write that fails (a full disk, a file size limit) is an ordinary
// errno error, the library is never left holding a half-written file (which crashed the
// process at exit when HDF5 wrote to the disk itself), and the temporary file is removed.
std::vector<char> file_image(const std::string& name, const FileContents& contents,
                             const std::string& digest, const std::string& path) {
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  check(H5Pset_fapl_core(fapl.id, std::size_t{1} << 20, 0), "set up the in-memory file", path);
  Handle file{H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id), H5Fclose};
  if (file.id < 0) fail_input("cannot create HDF5 file ", path, " (in memory)");
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  for (const auto& [dname, d] : contents.datasets) {
    if (d.shape.empty() || d.shape.size() > 2) fail_input("dataset ", dname, ": rank 1 or 2");
    hsize_t dims[2] = {d.shape[0], d.shape.size() > 1 ? d.shape[1] : 1};
    std::size_t n = d.shape[0] * (d.shape.size() > 1 ? d.shape[1] : 1);
    if ((d.is_int ? d.i64.size() : d.f64.size()) != n)
      fail_input("dataset ", dname, ": data size does not match its shape");
    Handle space{H5Screate_simple(static_cast<int>(d.shape.size()), dims, nullptr), H5Sclose};
    const hid_t ftype = d.is_int ? H5T_STD_I64LE : H5T_IEEE_F64LE;
    Handle ds{
        H5Dcreate2(file.id, dname.c_str(), ftype, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose};
    if (ds.id < 0) fail_input("HDF5 file ", path, ": could not create dataset ", dname);
    if (n > 0) {
      const herr_t st =
          d.is_int
              ? H5Dwrite(ds.id, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.i64.data())
              : H5Dwrite(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.f64.data());
      check(st, "write dataset " + dname, path);
    }
    write_attributes(ds.id, d.attributes, path);
  }
  write_attributes(file.id, contents.attributes, path);
  write_attributes(file.id, {{kDigestAttribute, digest}}, path);
  check(H5Fflush(file.id, H5F_SCOPE_GLOBAL), "flush", path);
  const ssize_t size = H5Fget_file_image(file.id, nullptr, 0);
  if (size < 0) fail_input("HDF5 file ", path, ": could not take the file image");
  std::vector<char> image(static_cast<std::size_t>(size));
  if (H5Fget_file_image(file.id, image.data(), image.size()) != size)
    fail_input("HDF5 file ", path, ": could not take the file image");
  return image;
}

// Write `image` to `tmp` (created or truncated) and fsync it; on any failure remove `tmp` and
// throw an InputError with the system's reason (e.g. "No space left on device").
void write_image(const std::string& tmp, const std::vector<char>& image) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_input("cannot create ", tmp, ": ", std::strerror(errno));
  std::size_t done = 0;
  int error = 0;
  while (done < image.size()) {
    const ssize_t w = ::write(fd, image.data() + done, image.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      error = w < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(w);
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(tmp.c_str());
    fail_input("cannot write ", tmp, " (", image.size(), " bytes): ", std::strerror(error),
               "; the previous file, if any, is unchanged");
  }
}
}  // namespace

void write_file(const std::string& path, const FileContents& contents) {
  silence();
  if (contents.attributes.count(kDigestAttribute))
    fail_input("HDF5 file ", path, ": the attribute ", kDigestAttribute, " is the writer's own");
  const std::string tmp = path + ".tmp";
  write_image(tmp, file_image(tmp, contents, content_digest(contents), path));
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    fail_input("cannot move ", tmp, " to ", path, ": ", std::strerror(error));
  }
}

FileContents read_file(const std::string& path) {
  silence();
  {
    std::ifstream probe(path);
    if (!probe) fail_input("HDF5 file ", path, " does not exist or cannot be read");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) fail_input("file ", path, " is not an HDF5 file (damaged?)");
  Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) fail_input("HDF5 file ", path, " cannot be opened (truncated or damaged?)");
  FileContents out;
  Visit v{&out, path, {}};
  if (H5Ovisit(file.id, H5_INDEX_NAME, H5_ITER_INC, visit_dataset, &v) < 0)
    fail_input("HDF5 file ", path, ": ", v.error.empty() ? "cannot list its contents" : v.error);
  AttributeVisit av{&out.attributes, {}};
  if (H5Aiterate2(file.id, H5_INDEX_NAME, H5_ITER_INC, nullptr, visit_attribute, &av) < 0)
    fail_input("HDF5 file ", path, ": ",
               av.error.empty() ? "cannot read its attributes" : av.error);
  const auto stored = out.attributes.find(kDigestAttribute);
  // Files written before the digest have none. So has a file whose digest attribute itself was
  // damaged beyond reading (HDF5's default format checksums no metadata either): it reads as an
  // older file, unchecked. A changed bit elsewhere is found.
  if (stored != out.attributes.end()) {
    if (stored->second != content_digest(out))
      fail_input("HDF5 file ", path, " is damaged: its contents do not match the ",
                 kDigestAttribute, " written with them");
    out.attributes.erase(stored);
  }
  return out;
}

}  // namespace gbm::io
