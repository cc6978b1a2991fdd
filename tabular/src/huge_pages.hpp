// Large arrays on transparent huge pages. On this project's virtual machines (THP in "madvise" mode)
// first touching 4 KiB pages cost about 2.5 ms per MB on one (the AMD machine of docs/performance.md),
// more than building a safe set itself, and 2 MiB pages cut that about twentyfold. Only a hint: where
// the kernel declines, or GDCBF_HUGE_PAGES=off (gdcbf/tabular/huge_page_setting.hpp), the arrays are
// ordinary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gdcbf::tabular {

void advise_huge_pages(void* data, std::size_t bytes);

// Reserves room for n elements (without touching it) and asks for huge pages behind it.
template <class T, class A>
void reserve_on_huge_pages(std::vector<T, A>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

}  // namespace gdcbf::tabular
