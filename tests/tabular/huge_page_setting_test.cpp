// GDCBF_HUGE_PAGES (gdcbf/tabular/huge_page_setting.hpp): a misspelt setting is refused with one line
// naming it, and with "off" (this suite runs under GDCBF_HUGE_PAGES=off, tests/CMakeLists.txt) the
// arrays gdcbf would put on huge pages stay on ordinary ones.
#include "gdcbf/tabular/huge_page_setting.hpp"
#include "gdcbf/core/input_error.hpp"
#include "huge_pages.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace {

// The process's anonymous memory on huge pages, in kB (/proc/self/smaps_rollup); -1 where unreadable.
long anon_huge_pages_kb() {
  std::ifstream in("/proc/self/smaps_rollup");
  for (std::string key; in >> key;) {
    long kb = 0;
    if (key == "AnonHugePages:" && in >> kb) return kb;
    in.ignore(1 << 20, '\n');
  }
  return -1;
}

// Whether the kernel puts every anonymous mapping on huge pages, asked or not.
bool huge_pages_for_everything() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(in, modes);
  return modes.find("[always]") != std::string::npos;
}

}  // namespace

TEST_CASE("GDCBF_HUGE_PAGES takes on or off and refuses anything else in one line") {
  const std::string before = std::getenv("GDCBF_HUGE_PAGES") ? std::getenv("GDCBF_HUGE_PAGES") : "";
  setenv("GDCBF_HUGE_PAGES", "maybe", 1);
  CHECK_THROWS_WITH_AS(gdcbf::tabular::check_huge_page_setting(), "GDCBF_HUGE_PAGES: maybe: expected on or off",
                       gdcbf::InputError);
  setenv("GDCBF_HUGE_PAGES", "OFF", 1);
  CHECK_THROWS_AS(gdcbf::tabular::check_huge_page_setting(), gdcbf::InputError);
  for (const char* accepted : {"on", "off"}) {
    setenv("GDCBF_HUGE_PAGES", accepted, 1);
    CHECK_NOTHROW(gdcbf::tabular::check_huge_page_setting());
  }
  unsetenv("GDCBF_HUGE_PAGES");
  CHECK_NOTHROW(gdcbf::tabular::check_huge_page_setting());
  if (!before.empty()) setenv("GDCBF_HUGE_PAGES", before.c_str(), 1);
}

TEST_CASE("with GDCBF_HUGE_PAGES=off no array lands on huge pages") {
  REQUIRE(std::getenv("GDCBF_HUGE_PAGES") == std::string("off"));
  CHECK_FALSE(gdcbf::tabular::huge_pages_enabled());
  // 64 MiB through the path the exact safe set and the solution writer take, touched whole.
  std::vector<double> values;
  gdcbf::tabular::reserve_on_huge_pages(values, std::size_t{8} << 20);
  values.assign(std::size_t{8} << 20, 1.0);
  const long kb = anon_huge_pages_kb();
  if (kb < 0 || huge_pages_for_everything()) {
    MESSAGE("the kernel's huge pages cannot be told apart here (no smaps_rollup, or THP for everything)");
    return;
  }
  CHECK(kb == 0);
}
