// The root group's attributes of an HDF5 file, read where a crash cannot take the program down.
// Debian 12's HDF5 1.10.8 reads past its buffer in H5HG_read when a variable-length string attribute
// points into a corrupted global heap (found by fuzzing:
// tests/fuzz_regressions/dataset_h5/hdf5-corrupt-global-heap.h5); a damaged file must give one error
// line, not a segmentation fault; on others HDF5 loops for ever. So a child process reads them and
// sends them back through a pipe; if it dies, or takes more than 10 s, the file is refused.
#pragma once

#include <H5Cpp.h>

#include <string>
#include <vector>

namespace gdcbf::neural {

struct H5Attribute {
  std::string name, value;
  bool text = false;  // a string attribute (value holds it); otherwise value is empty
};

// Throws InputError naming `path` when the attributes cannot be read.
std::vector<H5Attribute> read_root_attributes(const H5::H5File& file, const std::string& path);

}  // namespace gdcbf::neural
