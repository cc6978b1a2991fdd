#include "all_verbs.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace gdcbf::app {

bool runs_here(std::span<char*> arguments) {
  if (arguments.size() < 2) return false;
  const std::string_view verb = arguments[1];
  return std::find(std::begin(exact_engine_verbs), std::end(exact_engine_verbs), verb) != std::end(exact_engine_verbs);
}

int run_all_verbs(char** argv) {
  std::error_code error;
  // The executable's own path, not argv[0]: a gdcbf found through PATH or a symbolic link still finds
  // the gdcbf-all installed beside it.
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) {
    fmt::print(stderr, "gdcbf: cannot find this program's own directory (/proc/self/exe: {})\n", error.message());
    return 1;
  }
  const std::string all = (self.parent_path() / "gdcbf-all").string();
  ::execv(all.c_str(), argv);
  const std::span<const std::string_view> verbs(exact_engine_verbs);
  fmt::print(stderr, "gdcbf: cannot run {}: {} (it holds every verb but {} and {}, and belongs beside gdcbf)\n", all,
             std::strerror(errno), fmt::join(verbs.first(verbs.size() - 1), ", "), verbs.back());
  return 1;
}

}  // namespace gdcbf::app
