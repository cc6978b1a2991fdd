#include "gdcbf/tabular/file_io.hpp"

#include "gdcbf/tabular/input_error.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace gdcbf::tabular {

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "read error");
  return buffer.str();
}

}  // namespace gdcbf::tabular
