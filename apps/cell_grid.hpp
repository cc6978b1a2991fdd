// A certification grid given as PxV on the command line (gdcbf certify --cells, gdcbf train
// --certify-cells): each axis 2 or more, and refused beyond the memory limit before anything is built
// (the domain, its transitions and the verdicts took 9.75 GB at 1000x1000 with the default options,
// about 10 KB a cell; 100000x100000 ended in std::bad_alloc).
#pragma once

#include <string>
#include <utility>

namespace gdcbf::app {

// Throws InputError naming `option` and the text.
std::pair<unsigned, unsigned> cell_grid(const std::string& text, const std::string& option = "--cells");

}  // namespace gdcbf::app
