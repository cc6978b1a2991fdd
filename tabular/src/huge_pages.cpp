#include "huge_pages.hpp"

#include "gdcbf/tabular/huge_page_setting.hpp"
#include "gdcbf/core/input_error.hpp"

#include <sys/mman.h>

#include <cstdlib>
#include <string_view>

namespace gdcbf::tabular {

namespace {

// Read without allocating: the first caller may be operator new (huge_page_new.cpp).
const char* setting_text() { return std::getenv("GDCBF_HUGE_PAGES"); }

}  // namespace

void check_huge_page_setting() {
  const char* text = setting_text();
  if (!text) return;
  const std::string_view value(text);
  if (value != "on" && value != "off") throw InputError("GDCBF_HUGE_PAGES", text, "expected on or off");
}

bool huge_pages_enabled() {
  static const bool enabled = [] {
    const char* text = setting_text();
    return !(text && std::string_view(text) == "off");
  }();
  return enabled;
}

void advise_huge_pages(void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  if (bytes < huge || !huge_pages_enabled()) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t lo = (begin + huge - 1) & ~(huge - 1);
  const std::uintptr_t hi = (begin + bytes) & ~(huge - 1);
  if (hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace gdcbf::tabular
