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
#include <utility>

namespace gdcbf::app {

namespace detail {

// The option's text as a number, or why it is none ("" when it is one). Integer options are
// converted by CLI11 afterwards; main.cpp words its refusal of a fraction (conversion_message).
inline std::string read_number(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc::result_out_of_range) return fmt::format("{} is out of the range of numbers", text);
  if (ec != std::errc{} || stop != end || !std::isfinite(value)) return fmt::format("expected a number, got '{}'", text);
  return {};
}

// A bound as a person writes it: 1e-12, 0.999999999999, 256.
inline std::string bound_text(double bound) { return fmt::format("{}", bound); }

// A validator shown as `description` in --help: text that is no number is refused as such, a number
// for which `holds` is false with "<rule>, got <text>".
template <class Holds>
CLI::Validator number_check(Holds holds, std::string rule, std::string description) {
  return CLI::Validator(
      [holds, rule = std::move(rule)](std::string& text) {
        double value = 0;
        if (std::string why = read_number(text, value); !why.empty()) return why;
        return holds(value) ? std::string() : fmt::format("{}, got {}", rule, text);
      },
      std::move(description));
}

}  // namespace detail

// value > 0
inline CLI::Validator positive_number() {
  return detail::number_check([](double v) { return v > 0; }, "must be greater than 0", "> 0");
}

// value >= 0
inline CLI::Validator non_negative_number() {
  return detail::number_check([](double v) { return v >= 0; }, "must be 0 or more", ">= 0");
}

// low <= value <= high
inline CLI::Validator number_from(double low, double high) {
  const std::string low_text = detail::bound_text(low), high_text = detail::bound_text(high);
  return detail::number_check([low, high](double v) { return v >= low && v <= high; },
                              fmt::format("must be from {} to {}", low_text, high_text),
                              fmt::format("in [{}, {}]", low_text, high_text));
}

}  // namespace gdcbf::app
