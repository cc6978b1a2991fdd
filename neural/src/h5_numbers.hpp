// What a number stored in an HDF5 dataset may look like before the readers convert it. HDF5 lets a
// file declare a float or integer type of any size, and converts element by element through buffers
// of that size: a 3 KB file declaring 1.6 GB floats made HDF5 allocate 1.85 GB under a memory limit
// of 256 MiB (found by fuzzing), outside anything the readers' own limit counts. No numeric type a
// writer produces is wider than 16 bytes (long double), so a wider one means a damaged file.
#pragma once

#include "gdcbf/core/input_error.hpp"

#include <H5Cpp.h>
#include <fmt/format.h>

#include <string>

namespace gdcbf::neural {

inline constexpr std::size_t widest_stored_number = 16;

inline void check_number_width(const H5::DataSet& ds, const std::string& path, const std::string& name) {
  const std::size_t bytes = ds.getDataType().getSize();
  if (bytes > widest_stored_number)
    throw InputError(path, name,
                     fmt::format("each value takes {} bytes, more than the {} of any number type: the file is damaged",
                                 bytes, widest_stored_number));
}

}  // namespace gdcbf::neural
