// A .tra row, `src [choice] dst probability [action]`: the fast path, parsed straight from the text,
// which either gives what the checked line reader gives for the row (trim, fields split at blanks,
// std::from_chars) or declines; and the checked path the reader then takes, which names any problem.
// Private to the PRISM reader (tra_rows.cpp).
#pragma once

#include "text_lines.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <string_view>

namespace gdcbf::tabular::detail {

struct PlainRow {
  Index src = 0, dst = 0;
  std::size_t choice = 0;  // 0 in a file without a choice column
  double probability = 0.0;
  std::string_view action;  // empty when the row has none
  const char* line_end = nullptr;  // the row's '\n', or the end of the text
};

// Numbers with one blank or more between them, then an action or none, then the line's end, byte by
// byte. Declines anything else: a '\r', a blank after the action, leading blanks.
[[gnu::always_inline]] inline bool take_plain_row(const char* at, const char* text_end, bool nondeterministic,
                                                  RepeatedProbability& probability, PlainRow& row) {
  // The fields go straight to `row`, which the caller keeps in registers (the whole path inlines):
  // a row assembled in memory and then read back whole waits on those stores (store forwarding).
  if (!(at != text_end && *at >= '0' && *at <= '9' && take_field(at, text_end, row.src, false) &&
        (!nondeterministic || take_field(at, text_end, row.choice, false)) && take_field(at, text_end, row.dst, false) &&
        probability.take(at, text_end, row.probability)))
    return false;
  const char* action_end = at;
  while (action_end != text_end && *action_end != '\n' && !is_blank(*action_end) && *action_end != '\r') ++action_end;
  if (action_end != text_end && *action_end != '\n') return false;
  row.action = std::string_view(at, static_cast<std::size_t>(action_end - at));
  row.line_end = action_end;
  return true;
}

// The same row by the checked helpers, from the line the line reader gave (trimmed, not empty, not a
// comment): they name the problem of a row that is not one.
inline PlainRow take_checked_row(const TextLines& lines, std::string_view line, bool nondeterministic) {
  PlainRow row;
  row.src = parse_integer<Index>(lines, next_field(line), "the source state");
  if (nondeterministic) row.choice = parse_integer<std::size_t>(lines, next_field(line), "the choice index");
  row.dst = parse_integer<Index>(lines, next_field(line), "the successor state");
  row.probability = parse_real(lines, next_field(line), "the probability");
  row.action = next_field(line);
  if (!line.empty()) lines.fail(fmt::format("unexpected text after the action: '{}'", line));
  return row;
}

}  // namespace gdcbf::tabular::detail
