// Replaces the global operator new of the gdcbf program and its benchmarks so that every large array,
// including those inside Boost.Graph and Eigen, may live on transparent huge pages (see
// tabular/huge_pages.hpp for why that matters on virtual machines). Small requests are untouched.
// Left out of sanitizer builds, whose runtime provides its own operator new.
#include "huge_pages.hpp"

#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t large = std::size_t{4} << 20;

// nullptr when out of memory; large blocks are advised before anything touches them.
void* try_allocate(std::size_t size) noexcept {
  void* p = std::malloc(size ? size : 1);
  if (p && size >= large) gdcbf::tabular::advise_huge_pages(p, size);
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
