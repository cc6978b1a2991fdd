// Small file helpers shared by the readers and writers: whole-file reads with a clear error, and
// atomic writes (core's: temporary file, flushed, then renamed) so that a failure never leaves half a
// file behind.
#pragma once

#include "gdcbf/core/atomic_file.hpp"

#include <string>

namespace gdcbf::tabular {

std::string read_text_file(const std::string& path);
using gdcbf::write_file_atomically;

}  // namespace gdcbf::tabular
