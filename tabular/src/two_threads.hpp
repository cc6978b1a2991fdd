// Work of the tabular engine split in two halves, the second on another thread where there are two
// cores and the work is large enough to repay a thread. Private to tabular/src.
#pragma once

#include <cstddef>
#include <exception>
#include <thread>

namespace gdcbf::tabular::detail {

// Whether work over `items` (transitions, values to copy) is worth a second thread: 2^20 and more,
// on a machine with two cores or more.
inline bool worth_two_threads(std::size_t items) {
  return items >= (std::size_t(1) << 20) && std::thread::hardware_concurrency() >= 2;
}

// first() here and second() on another thread when `two_threads`, else one after the other. An
// exception from either is rethrown once both have ended, the first's before the second's, so that
// halves checked in order report the earlier half's error as one pass would.
template <class First, class Second>
void run_both(bool two_threads, First&& first, Second&& second) {
  if (!two_threads) {
    first();
    second();
    return;
  }
  std::exception_ptr second_error;
  std::thread other([&] {
    try {
      second();
    } catch (...) {
      second_error = std::current_exception();
    }
  });
  std::exception_ptr first_error;
  try {
    first();
  } catch (...) {
    first_error = std::current_exception();
  }
  other.join();
  if (first_error) std::rethrow_exception(first_error);
  if (second_error) std::rethrow_exception(second_error);
}

}  // namespace gdcbf::tabular::detail
