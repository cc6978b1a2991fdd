// How much memory one input may make gdcbf allocate. Readers and generators check the sizes that a
// header, a spec or a file's shape claims against it before allocating, so a hostile or mistaken size
// gets one clear error line naming the size and the limit instead of an out-of-memory kill or a
// std::bad_alloc. The limit is GDCBF_MAX_MEMORY when set (bytes, or a number with a K, M, G or T
// suffix, powers of 1024), else the machine's physical memory.
#pragma once

#include "gdcbf/core/input_error.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>

namespace gdcbf {

// GDCBF_MAX_MEMORY's text as bytes; 0 for text that is not a size.
inline std::uint64_t parse_memory_size(std::string_view text) {
  std::uint64_t value = 0;
  std::size_t i = 0;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
    if (value > (std::numeric_limits<std::uint64_t>::max() - 9) / 10) return 0;
    value = value * 10 + std::uint64_t(text[i] - '0');
  }
  if (i == 0) return 0;
  int shift = 0;
  if (i < text.size()) {
    switch (text[i]) {
      case 'K': case 'k': shift = 10; break;
      case 'M': case 'm': shift = 20; break;
      case 'G': case 'g': shift = 30; break;
      case 'T': case 't': shift = 40; break;
      default: return 0;
    }
    if (++i != text.size()) return 0;
  }
  if (value > (std::numeric_limits<std::uint64_t>::max() >> shift)) return 0;
  return value << shift;
}

inline std::uint64_t physical_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : std::uint64_t(1) << 34;
}

// Read once per call: tests and the fuzz targets set the variable at run time.
inline std::uint64_t memory_limit() {
  if (const char* text = std::getenv("GDCBF_MAX_MEMORY")) {
    const std::uint64_t bytes = parse_memory_size(text);
    if (bytes == 0)
      throw InputError("GDCBF_MAX_MEMORY", text, "expected a size in bytes, optionally with K, M, G or T (such as 4G)");
    return bytes;
  }
  return physical_memory();
}

inline std::string memory_text(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) bytes /= 1024, ++u;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buffer;
}

// Throws InputError(source, position, ...) when `count` items of `bytes_each` bytes (a size `what`
// claims, such as "12000000000 states") would exceed the memory limit; overflow-safe.
inline void check_memory(double count, double bytes_each, const std::string& source, const std::string& position,
                         std::string_view what) {
  const std::uint64_t limit = memory_limit();
  const double bytes = count * bytes_each;
  if (!(bytes <= double(limit)))
    throw InputError(source, position,
                     std::string(what) + " would need " + memory_text(bytes) + ", more than the memory limit of " +
                         memory_text(double(limit)) + " (set GDCBF_MAX_MEMORY to change it)");
}

}  // namespace gdcbf
