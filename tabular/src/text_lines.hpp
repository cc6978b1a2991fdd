// Line-oriented reading for the explicit text formats (PRISM .tra/.lab/.sta/.srew/.trew, Storm DRN):
// a cursor over a whole file's text that knows the line number, and number parsing that fails with an
// InputError naming the file and line. Models of 1e7 transitions are read without per-line allocation.
#pragma once

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace gdcbf::tabular {

inline std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

// The position of a line in errors: "line N" (line 1 for an empty file).
inline std::string line_position(std::size_t line) { return fmt::format("line {}", std::max<std::size_t>(line, 1)); }

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

// Equality of two short texts (actions, probabilities) compared once a row: a byte loop, because the
// call to memcmp that `==` makes cost more than the comparison of the few bytes (7 % of a .tra load).
inline bool same_text(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return false;
  return true;
}

class TextLines {
 public:
  // `lines_before`: the lines of the file before `text` (its first line is line lines_before + 1).
  TextLines(std::string_view text, std::string source, std::size_t lines_before = 0)
      : rest_(text), source_(std::move(source)), line_number_(lines_before) {}

  // The next line (trimmed), or false at the end of the text.
  bool next(std::string_view& line) {
    if (rest_.empty()) return false;
    const auto end = rest_.find('\n');
    line = trim(rest_.substr(0, end));
    rest_ = end == std::string_view::npos ? std::string_view{} : rest_.substr(end + 1);
    ++line_number_;
    return true;
  }
  // The next line that is neither empty nor a comment starting with `comment`.
  bool next_content(std::string_view& line, std::string_view comment) {
    while (next(line))
      if (!line.empty() && !line.starts_with(comment)) return true;
    return false;
  }

  // The text from the start of the next line, for a caller that parses a line in place and then
  // consumes it with skip_line(the line's '\n', or the end of the text).
  std::string_view rest() const { return rest_; }
  void skip_line(const char* line_end) {
    const auto length = static_cast<std::size_t>(line_end - rest_.data());
    rest_.remove_prefix(std::min(rest_.size(), length + 1));
    ++line_number_;
  }

  std::size_t line_number() const { return line_number_; }
  const std::string& source() const { return source_; }
  std::string where() const { return line_position(line_number_); }
  [[noreturn]] void fail(const std::string& problem) const { throw InputError(source_, where(), problem); }

 private:
  std::string_view rest_;
  std::string source_;
  std::size_t line_number_ = 0;
};

// Splits off the next whitespace-separated field of `line` (empty when none is left).
inline std::string_view next_field(std::string_view& line) {
  line = trim(line);
  std::size_t end = 0;
  while (end < line.size() && !is_blank(line[end])) ++end;
  const auto field = line.substr(0, end);
  line = trim(line.substr(end));
  return field;
}

template <class Int>
Int parse_integer(const TextLines& lines, std::string_view field, std::string_view what) {
  Int value{};
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (field.empty() || ec != std::errc{} || end != field.data() + field.size())
    lines.fail(fmt::format("expected {} (a non-negative integer), got '{}'", what, field));
  return value;
}

// A finite decimal number, or a rational `p/q` as Storm writes exact values.
inline double parse_real(const TextLines& lines, std::string_view field, std::string_view what) {
  const auto parse_one = [&](std::string_view text, double& out) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
    return !text.empty() && ec == std::errc{} && end == text.data() + text.size();
  };
  double value = 0.0;
  bool ok = false;
  if (const auto slash = field.find('/'); slash != std::string_view::npos) {
    double denominator = 0.0;
    ok = parse_one(field.substr(0, slash), value) && parse_one(field.substr(slash + 1), denominator) &&
         denominator != 0.0;
    if (ok) value /= denominator;
  } else {
    ok = parse_one(field, value);
  }
  if (!ok) lines.fail(fmt::format("expected {} (a number), got '{}'", what, field));
  if (!std::isfinite(value)) lines.fail(fmt::format("{} must be finite, got '{}'", what, field));
  return value;
}

// The fast path for rows of numbers, parsed straight from a file's text: the next field when it is a
// whole number followed by blanks (then `at` moves past them) or, where `may_end_line`, by the line's
// end (then `at` stops on it). On false the caller parses the line again with the checked helpers
// above, which name the problem exactly as they always have. The cursor is a pair of pointers, not a
// string_view: a string_view updated through a reference is stored as two halves and read back
// whole, which stalls on every field (store forwarding).
//
// end_field takes over once a field's text [at, stop) is known: it checks what follows and moves the
// cursor as described, for take_field and for callers that know a field's value without converting it.
inline bool end_field(const char*& at, const char* stop, const char* end, bool may_end_line) {
  if (stop == end || *stop == '\n') {
    at = stop;
    return may_end_line;
  }
  if (!is_blank(*stop)) return false;
  at = stop;
  while (at != end && is_blank(*at)) ++at;
  return true;
}

// std::from_chars for unsigned decimals, with the common case (state and choice numbers of up to 7
// digits) converted inline, eight bytes at a time: the call, and the chain of a multiply-add per digit,
// were a sixth of a .tra load. Longer numbers, text that does not start with a digit, and the last
// few bytes of a text go to std::from_chars, so the result (value, end and error) is always the
// library's (tests/tabular/explicit_formats_test.cpp checks it against the library).
template <class Unsigned>
[[gnu::noinline]] std::from_chars_result from_chars_library(const char* first, const char* last, Unsigned& value) {
  return std::from_chars(first, last, value);
}

template <class Unsigned>
[[gnu::always_inline]] inline std::from_chars_result from_chars_unsigned(const char* first, const char* last, Unsigned& value) {
  static_assert(std::is_unsigned_v<Unsigned> && sizeof(Unsigned) >= 4);
  if constexpr (std::endian::native == std::endian::little) {
    if (last - first >= 8) {
      std::uint64_t chunk;
      std::memcpy(&chunk, first, 8);
      const std::uint64_t digits = chunk ^ 0x3030303030303030;  // a digit's byte becomes its value
      // The high bit of each byte that is not a digit: its value is 10 or more (no carry crosses
      // bytes: the low seven bits plus 0x76 stay below 0x100), or it had the high bit already.
      const std::uint64_t not_digit = (((digits & 0x7F7F7F7F7F7F7F7F) + 0x7676767676767676) | digits) & 0x8080808080808080;
      if (not_digit != 0) {
        const int count = std::countr_zero(not_digit) / 8;
        if (count == 0) return from_chars_library(first, last, value);
        // The digits moved to the high bytes, zeros before them: an eight-digit number, first digit in
        // the lowest byte, combined in pairs, fours, then eights.
        std::uint64_t v = digits << (8 * (8 - count));
        v = v * 10 + (v >> 8);
        v = ((v & 0x000000FF000000FF) * 0x000F424000000064 + ((v >> 16) & 0x000000FF000000FF) * 0x0000271000000001) >> 32;
        value = Unsigned(std::uint32_t(v));
        return {first + count, std::errc{}};
      }
    }
  }
  return from_chars_library(first, last, value);
}

template <class Number>
[[gnu::always_inline]] inline bool take_field(const char*& at, const char* end, Number& value, bool may_end_line) {
  const auto [stop, ec] = [&] {
    if constexpr (std::is_unsigned_v<Number>) return from_chars_unsigned(at, end, value);
    else return std::from_chars(at, end, value);
  }();
  if (ec != std::errc{} || stop == at) return false;
  if constexpr (std::is_floating_point_v<Number>)
    if (!std::isfinite(value)) return false;
  return end_field(at, stop, end, may_end_line);
}

// A probability field for the fast paths above, for files that repeat a few probabilities over and
// over (every row of the benchmark's model says 0.5): a field whose text equals the last one's takes
// the last value without converting again (std::from_chars is a function of the text alone, and
// converting a double was a fifth of a .tra load). It keeps its own copy of that text, since readers
// that read a file in pieces overwrite the text of the last one.
class RepeatedProbability {
 public:
  bool take(const char*& at, const char* end, double& value) {
    const char* field_end = at;
    while (field_end != end && !is_blank(*field_end) && *field_end != '\n') ++field_end;
    const std::string_view text(at, static_cast<std::size_t>(field_end - at));
    if (text.empty() || !same_text(text, {last_text_, last_size_})) {
      if (!take_field(at, end, value, true)) return false;
      // A longer text is converted every time (none is remembered).
      last_size_ = text.size() <= sizeof last_text_ ? text.size() : 0;
      std::copy_n(text.data(), last_size_, last_text_);
      last_value_ = value;
      return true;
    }
    value = last_value_;
    return end_field(at, field_end, end, true);
  }

 private:
  char last_text_[32] = {};
  std::size_t last_size_ = 0;
  double last_value_ = 0.0;
};

// PRISM and Storm print probabilities rounded (PRISM checks sums to 1e-6 itself); a choice whose
// probabilities sum to 1 within this is accepted, and rescaled where the sum is off by more than 1e-9.
inline constexpr double explicit_probability_tolerance = 1e-6;

}  // namespace gdcbf::tabular
