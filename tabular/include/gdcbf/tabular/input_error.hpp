// The one exception type for bad input lives in core/ (the neural engine raises it too); the tabular
// engine names it gdcbf::tabular::InputError as well.
#pragma once

#include "gdcbf/core/input_error.hpp"

namespace gdcbf::tabular {
using gdcbf::InputError;
}  // namespace gdcbf::tabular
