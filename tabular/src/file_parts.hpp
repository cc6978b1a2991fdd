// What the readers that cut a large file in two parts (tra_rows.cpp, drn.cpp) share: where to cut,
// the first error of a part, kept until the parts are joined, and the thread the second part runs
// on. Private to the tabular readers.
#pragma once

#include "gdcbf/core/input_error.hpp"
#include "line_pieces.hpp"
#include "text_lines.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <utility>

namespace gdcbf::tabular::detail {

// What a reader's judge says of a line, looking for where its second part may start.
enum class CutLine { skip, here, refuse };

// The offset in `text` of the first line, from the first line start after its middle, that
// `judge(line, lines)` (the line trimmed, and the checked helpers' TextLines) says a second part may
// start at. None where the text is not to be cut (one core, text in memory under 1 MiB), where the
// judge refuses, or where it throws an InputError (a line a single pass would refuse).
template <class Judge>
std::optional<std::uint64_t> cut_after_middle(const TextRange& text, const std::string& path, Judge&& judge) {
  if (!text.may_cut() || std::thread::hardware_concurrency() < 2) return std::nullopt;
  const std::uint64_t start = text.line_start_after(text.size() / 2);
  if (start >= text.size()) return std::nullopt;
  PieceLines lines(text.pieces(start, text.size()), path);
  std::uint64_t line_start = 0;  // from `start`
  try {
    for (std::string_view line; lines.next(line);) {
      const std::uint64_t this_line = line_start;
      line_start = lines.range_offset_of_next_line();
      switch (judge(line, static_cast<const TextLines&>(lines))) {
        case CutLine::skip: continue;
        case CutLine::here: return start + this_line;
        case CutLine::refuse: return std::nullopt;
      }
    }
  } catch (const InputError&) {
  }
  return std::nullopt;
}

// Room for a part's share of a count, by its share of the text, with some to spare.
inline std::size_t share_of(std::size_t count, double fraction) { return std::size_t(double(count) * fraction * 1.05) + 64; }

// A part's first error and the line it names. A part whose place in the file is not known while it
// is read counts its lines from its own start; rethrow() moves the line on by the lines before it.
class PartError {
 public:
  // In a catch block: the exception being handled, on `line`.
  void keep(std::size_t line) {
    error_ = std::current_exception();
    line_ = line;
  }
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
