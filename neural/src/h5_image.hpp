// An HDF5 file opened from bytes in memory (HDF5's core driver and file-image API): the readers' fuzz
// targets and tests feed files without touching the disk.
#pragma once

#include <H5Cpp.h>

#include <span>
#include <string>

namespace gdcbf::neural {

inline H5::H5File open_file_image(std::span<const char> image, const std::string& name) {
  H5::FileAccPropList access;
  // No backing store: nothing is ever written to `name`; HDF5 copies the image.
  H5Pset_fapl_core(access.getId(), 1 << 16, 0);
  if (H5Pset_file_image(access.getId(), const_cast<char*>(image.data()), image.size()) < 0)
    throw H5::FileIException("open_file_image", "cannot use the file image");
  return H5::H5File(name, H5F_ACC_RDONLY, H5::FileCreatPropList::DEFAULT, access);
}

}  // namespace gdcbf::neural
