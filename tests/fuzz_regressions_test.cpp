// Every input the fuzzers found a bug with (tests/fuzz_regressions/READER/) and every seed they start
// from (fuzz/corpus/READER/), replayed through the same reader calls as the fuzz programs
// (fuzz/readers.hpp), in the normal builds: each must be read or refused with an InputError, nothing
// else. Under the debug preset's sanitizers this is also the crash, leak and undefined-behaviour check.
#include "readers.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace fs = std::filesystem;

namespace {

std::vector<std::uint8_t> bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The files of `dir` in name order, so that a failure names the same file every run.
std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("every fuzz finding and every seed is read or refused with one InputError") {
  setenv("GDCBF_MAX_MEMORY", "256M", 1);  // as in the fuzz programs
  const fs::path root(GDCBF_SOURCE_DIR);
  std::size_t inputs = 0;
  for (const gdcbf::fuzz::Reader& reader : gdcbf::fuzz::readers()) {
    for (const fs::path& dir : {root / "tests/fuzz_regressions" / reader.name, root / "fuzz/corpus" / reader.name})
      for (const fs::path& file : files_in(dir)) {
        const std::vector<std::uint8_t> data = bytes_of(file);
        INFO(reader.name << ": " << file.string());
        CHECK_NOTHROW(gdcbf::fuzz::run(reader, data));
        ++inputs;
      }
  }
  MESSAGE(inputs << " inputs replayed");
  CHECK(inputs >= 20);  // the seeds are there: the test is not vacuous
  unsetenv("GDCBF_MAX_MEMORY");
}
