// One libFuzzer program per reader: GDCBF_FUZZ_READER names it (fuzz/CMakeLists.txt).
#include "readers.hpp"

#include <cstdlib>
#include <stdexcept>

namespace {

const gdcbf::fuzz::Reader& reader() {
  static const gdcbf::fuzz::Reader* found = [] {
    for (const auto& r : gdcbf::fuzz::readers())
      if (r.name == GDCBF_FUZZ_READER) return &r;
    throw std::logic_error("no reader " GDCBF_FUZZ_READER);
  }();
  return *found;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Well below libFuzzer's own limit, so that a claimed size is refused by the readers' check.
  setenv("GDCBF_MAX_MEMORY", "256M", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gdcbf::fuzz::run(reader(), {data, size});
  return 0;
}
