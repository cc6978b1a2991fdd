// Keeps oneDNN's calls on the calling thread.
#pragma once

#include <omp.h>

namespace gdcbf::neural::detail {

// oneDNN sizes its thread team by the calling thread's OpenMP setting, read at each call: one thread
// inside the scope, so that a product's sums never depend on how many threads train.
class SingleThreadedScope {
 public:
  SingleThreadedScope() : saved_(omp_get_max_threads()) {
    if (saved_ != 1) omp_set_num_threads(1);
  }
  SingleThreadedScope(const SingleThreadedScope&) = delete;
  SingleThreadedScope& operator=(const SingleThreadedScope&) = delete;
  ~SingleThreadedScope() {
    if (saved_ != 1) omp_set_num_threads(saved_);
  }

 private:
  int saved_;
};

}  // namespace gdcbf::neural::detail
