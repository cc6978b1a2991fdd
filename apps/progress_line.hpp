// Where a long run is, on stderr: on a terminal one line rewritten in place a few times a second, and
// elsewhere (a log file, Slurm's output) a line every 10 s once a stage has run that long, and its last
// count, so that a run of minutes says where it is either way while a short one off a terminal prints
// nothing beside its result or its one error line. Each stage (what is counted) has its own elapsed
// time and ETA.
#pragma once

#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

namespace gdcbf::app {

class ProgressLine {
 public:
  explicit ProgressLine(std::string verb) : verb_(std::move(verb)), terminal_(::isatty(STDERR_FILENO) != 0) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { end_line(); }

  // `done` of `total` `what` ("models", "cells bounded"): shown when due, and when the stage ends.
  void update(std::string_view what, std::size_t done, std::size_t total) {
    const auto now = Clock::now();
    if (what != stage_) {
      end_line();
      stage_ = what;
      stage_began_ = now;
      // On a terminal a new stage is shown at once; elsewhere after its first 10 s.
      last_ = terminal_ ? now - interval() : now;
      printed_in_stage_ = false;
    }
    if (done == total) {
      if (!terminal_ && !printed_in_stage_) return;  // a stage shorter than 10 s, off a terminal: nothing
      if (shown_ && done == shown_done_) return;     // its end, once
    } else if (now - last_ < interval()) {
      return;
    }
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - stage_began_).count();
    const double eta = done > 0 ? elapsed * double(total - done) / double(done) : 0.0;
    fmt::print(stderr, "{}{}: {}/{} {}, {:.0f} s{}{}", terminal_ ? "\r" : "", verb_, done, total, what, elapsed,
               done > 0 && done < total ? fmt::format(", ETA {:.0f} s", eta) : "", terminal_ ? "   " : "\n");
    shown_ = true;
    printed_in_stage_ = true;
    shown_done_ = done;
  }

  // Ends a line left open on a terminal, before the run prints its results.
  void end_line() {
    if (terminal_ && shown_) fmt::print(stderr, "\n");
    shown_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::duration interval() const {
    return terminal_ ? Clock::duration(std::chrono::milliseconds(250)) : Clock::duration(std::chrono::seconds(10));
  }

  std::string verb_, stage_;
  bool terminal_;
  bool shown_ = false;             // a line of this stage is on the screen (left open on a terminal)
  bool printed_in_stage_ = false;
  std::size_t shown_done_ = 0;
  Clock::time_point stage_began_{}, last_{};
};

}  // namespace gdcbf::app
