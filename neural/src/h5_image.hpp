// HDF5 files as bytes in memory (HDF5's core driver and file-image API). The readers' fuzz targets and
// tests open files without touching the disk; the writers build the whole file in memory and hand the
// bytes to write_file_atomically, so that HDF5 never meets a failing disk (HDF5 1.10 crashes in the
// H5File destructor after a close that failed for want of space).
#pragma once

#include <H5Cpp.h>

#include <span>
#include <string>
#include <vector>

namespace gdcbf::neural {

inline H5::H5File open_file_image(std::span<const char> image, const std::string& name) {
  H5::FileAccPropList access;
  // No backing store: nothing is ever written to `name`; HDF5 copies the image.
  H5Pset_fapl_core(access.getId(), 1 << 16, 0);
  if (H5Pset_file_image(access.getId(), const_cast<char*>(image.data()), image.size()) < 0)
    throw H5::FileIException("open_file_image", "cannot use the file image");
  return H5::H5File(name, H5F_ACC_RDONLY, H5::FileCreatPropList::DEFAULT, access);
}

// A new, empty file that lives only in memory (`name` appears in HDF5's messages).
inline H5::H5File create_file_in_memory(const std::string& name) {
  H5::FileAccPropList access;
  H5Pset_fapl_core(access.getId(), 1 << 20, 0);
  return H5::H5File(name, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
}

// The bytes of a file made by create_file_in_memory, as they would be on disk.
inline std::vector<char> file_image_of(H5::H5File& file) {
  file.flush(H5F_SCOPE_GLOBAL);
  const ssize_t size = H5Fget_file_image(file.getId(), nullptr, 0);
  if (size < 0) throw H5::FileIException("file_image_of", "cannot take the file image");
  std::vector<char> image(static_cast<std::size_t>(size));
  if (H5Fget_file_image(file.getId(), image.data(), image.size()) != size)
    throw H5::FileIException("file_image_of", "cannot take the file image");
  return image;
}

}  // namespace gdcbf::neural
