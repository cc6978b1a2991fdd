// How many threads a caller may ask for. An OpenMP team larger than the process may start ended the
// program with a segmentation fault (99 999 here, above `ulimit -u`); no machine this runs on has
// anywhere near 1024 cores, so more is a mistake, refused with a line that says so.
#pragma once

#include <stdexcept>
#include <string>

namespace gdcbf {

inline constexpr int max_threads = 1024;

// Throws std::invalid_argument unless 0 <= threads <= max_threads (0: as many as there are cores).
inline void check_thread_count(int threads, const char* what = "threads") {
  if (threads < 0 || threads > max_threads)
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(threads) + " threads; from 0 (all cores) to " +
                                std::to_string(max_threads));
}

}  // namespace gdcbf
