// Checks of numeric options that say what the option takes. CLI11's own (PositiveNumber, Range) print
// their bounds with six decimals, so `--tol 0` was refused as "not in range 0.000000 to" the 309
// digits of the largest double, `--gamma 1` as "not in range 0.000000 to 1.000000", and text that is
// not a number as a value out of range.
#pragma once

#include "gdcbf/core/thread_count.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <string>

namespace gdcbf::app {

namespace detail {

// The option's text as a number, or why it is none ("" when it is one). Integer options are
// converted by CLI11 afterwards, which refuses a fraction with a message of its own.
inline std::string read_number(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc::result_out_of_range) return fmt::format("{} is out of the range of numbers", text);
  if (ec != std::errc{} || stop != end || !std::isfinite(value)) return fmt::format("expected a number, got '{}'", text);
  return {};
}

// A bound as a person writes it: 1e-12, 0.999999999999, 256.
inline std::string bound_text(double bound) { return fmt::format("{}", bound); }

}  // namespace detail

// value > 0
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) {
        double value = 0;
        if (std::string why = detail::read_number(text, value); !why.empty()) return why;
        return value > 0 ? std::string() : fmt::format("must be greater than 0, got {}", text);
      },
      "> 0");
}

// value >= 0
inline CLI::Validator non_negative_number() {
  return CLI::Validator(
      [](std::string& text) {
        double value = 0;
        if (std::string why = detail::read_number(text, value); !why.empty()) return why;
        return value >= 0 ? std::string() : fmt::format("must be 0 or more, got {}", text);
      },
      ">= 0");
}

// low <= value <= high
inline CLI::Validator number_from(double low, double high) {
  return CLI::Validator(
      [low, high](std::string& text) {
        double value = 0;
        if (std::string why = detail::read_number(text, value); !why.empty()) return why;
        return value >= low && value <= high
                   ? std::string()
                   : fmt::format("must be from {} to {}, got {}", detail::bound_text(low), detail::bound_text(high), text);
      },
      fmt::format("in [{}, {}]", detail::bound_text(low), detail::bound_text(high)));
}

}  // namespace gdcbf::app
