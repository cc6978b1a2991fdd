// A certification grid given as PxV on the command line (gdcbf certify --cells, gdcbf train
// --certify-cells), checked as experiments::check_certification_grid checks every caller's.
#pragma once

#include <string>
#include <utility>

namespace gdcbf::app {

// Throws InputError naming `option` and the text.
std::pair<unsigned, unsigned> cell_grid(const std::string& text, const std::string& option = "--cells");

}  // namespace gdcbf::app
