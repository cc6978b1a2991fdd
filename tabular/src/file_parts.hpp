// What the readers that cut a large file in two parts (tra_rows.cpp, drn.cpp) share: the first error
// of a part, kept until the parts are joined, and the thread the second part runs on. Private to the
// tabular readers.
#pragma once

#include "gdcbf/tabular/input_error.hpp"
#include "text_lines.hpp"

#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <utility>

namespace gdcbf::tabular::detail {

// A part's first error and the line it names. A part whose place in the file is not known while it
// is read counts its lines from its own start; rethrow() moves the line on by the lines before it.
class PartError {
 public:
  // In a catch block: the exception being handled, on `line`.
  void keep(std::size_t line) {
    error_ = std::current_exception();
    line_ = line;
  }
  bool failed() const { return error_ != nullptr; }
  void rethrow(std::size_t lines_before) const {
    if (!error_) return;
    if (lines_before == 0) std::rethrow_exception(error_);
    try {
      std::rethrow_exception(error_);
    } catch (const InputError& e) {  // every error of a part names one of its lines
      throw InputError(e.source(), line_position(line_ + lines_before), e.problem());
    }
  }

 private:
  std::exception_ptr error_;
  std::size_t line_ = 0;
};

// Runs `part(stop)` on another thread. Whatever ends the caller's scope (an error included), the
// thread is told to stop (`stop` becomes true; the part checks it now and then) and is waited for.
class PartThread {
 public:
  template <class Part>
  explicit PartThread(Part&& part) : thread_([this, part = std::forward<Part>(part)]() mutable { part(stop_); }) {}
  PartThread(const PartThread&) = delete;
  PartThread& operator=(const PartThread&) = delete;
  ~PartThread() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  void join() { thread_.join(); }

 private:
  std::atomic<bool> stop_ = false;
  std::thread thread_;  // after stop_, which it reads from its first instruction
};

}  // namespace gdcbf::tabular::detail
