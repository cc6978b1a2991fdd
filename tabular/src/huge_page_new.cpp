// Replaces the global operator new of the gdcbf program and its benchmarks so that every large array,
// including those inside Boost.Graph and Eigen, may live on transparent huge pages (see
// tabular/huge_pages.hpp for why that matters on virtual machines). Small requests are untouched.
// Left out of sanitizer builds, whose runtime provides its own operator new.
#include "huge_pages.hpp"

#include "gdcbf/tabular/huge_page_setting.hpp"

#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t huge_page = std::size_t{2} << 20;
constexpr std::size_t large = std::size_t{1} << 20;

// nullptr when out of memory. A block of 1 MiB or more starts on a huge-page boundary and fills whole
// huge pages, and is advised before anything touches it: malloc's own blocks start anywhere, which left
// up to 511 ordinary 4 KiB pages at each end of every array, and blocks of 1-4 MiB (per-state bytes of
// a million-state model) were all 4 KiB pages: 13 000 of the 14 450 page faults of loading the
// csma-like model, at 4-18 us each on these machines against 35 ms for 250 MB on huge pages. The
// rounding costs at most one huge page per block.
void* try_allocate(std::size_t size) noexcept {
  if (size < large || !gdcbf::tabular::huge_pages_enabled()) return std::malloc(size ? size : 1);
  const std::size_t rounded = (size + huge_page - 1) & ~(huge_page - 1);
  void* p = std::aligned_alloc(huge_page, rounded);
  if (p) gdcbf::tabular::advise_huge_pages(p, rounded);
  return p;
}

void* allocate(std::size_t size) {
  void* p = try_allocate(size);
  if (!p) throw std::bad_alloc();
  return p;
}

}  // namespace

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return try_allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return try_allocate(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
