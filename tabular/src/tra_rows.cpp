#include "tra_rows.hpp"

#include "gdcbf/tabular/model_builder.hpp"
#include "file_parts.hpp"
#include "pending_choice.hpp"
#include "text_lines.hpp"
#include "tra_row.hpp"

#include <fmt/format.h>

#include <atomic>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

namespace gdcbf::tabular::detail {

namespace {

// One part of the rows, parsed and built on one thread into a builder of its own: the states from
// `first_state` on. Every check a single pass makes between rows is made here, but for two, which the
// join makes once the part before is known: how the part's first row follows the rows before it, and
// the sum of the last choice of a part that is not the last (left open by parse()).
class TraPart {
 public:
  TraPart(const std::string& path, const TraHeader& header, const std::vector<std::uint8_t>& initial, Index first_state)
      : path_(&path), n_(header.states), nondeterministic_(header.nondeterministic), initial_(&initial),
        first_state_(first_state), builder_(std::filesystem::path(path).stem().string()) {}

  ModelBuilder& builder() { return builder_; }
  std::size_t end_line() const { return end_line_; }  // the last line of the part's text

  // Every row of `text`, whose first line is line lines_before + 1 (0 for a part whose place in the
  // file is not known yet: its errors then count lines from its own start until rethrow_error moves
  // them on). The first error ends the part, kept for rethrow_error; so does `stop`, between pieces.
  // The last part closes its last choice, as a single pass does at the end of the file.
  void parse(TextPieces& text, std::size_t lines_before, bool last_part, const std::atomic<bool>* stop);

  // The error that ended parse(), if any, rethrown with its line moved on by `lines_before` (the
  // lines before the part, when its own count started at 0).
  void rethrow_error(std::size_t lines_before) const { error_.rethrow(lines_before); }

  // Whether a row of state `src`, choice `k`, on `line`, may start a choice after the part's rows, as
  // a single pass checks it: true when it starts the next state; an error otherwise.
  bool check_next_choice(Index src, std::size_t k, std::size_t line) const;
  void close_choice() { pending_.close(builder_, *path_); }

 private:
  [[noreturn]] void fail(std::size_t line, std::string problem) const {
    throw InputError(*path_, line_position(line), std::move(problem));
  }
  void take_row(Index src, std::size_t k, Index dst, double probability, std::string_view action, std::size_t line);

  const std::string* path_;
  Index n_;
  bool nondeterministic_;
  const std::vector<std::uint8_t>* initial_;
  Index first_state_;
  ModelBuilder builder_;
  PendingChoice pending_;
  Index state_ = 0;
  std::size_t choice_ = 0;
  bool any_ = false;
  // Whether the choice's first row left its action out: the choice is then named a<k>, and later rows
  // without an action match without formatting that name again.
  bool choice_unnamed_ = false;
  PartError error_;
  std::size_t end_line_ = 0;
};

bool TraPart::check_next_choice(Index src, std::size_t k, std::size_t line) const {
  const bool next_choice = any_ && src == state_ && k == choice_ + 1;
  const bool next_state = (!any_ && src == first_state_) || (any_ && src == state_ + 1);
  if (!next_choice && !(next_state && k == 0)) {
    if (any_ && (src < state_ || (src == state_ && k < choice_))) fail(line, "rows must be sorted by state, then choice");
    fail(line, fmt::format("expected state {} choice {} or state {} choice 0 (every state needs a choice, "
                           "choices count up from 0), got state {} choice {}",
                           state_, choice_ + 1, any_ ? state_ + 1 : first_state_, src, k));
  }
  return next_state;
}

void TraPart::take_row(Index src, std::size_t k, Index dst, double probability, std::string_view action, std::size_t line) {
  if (src >= n_) fail(line, fmt::format("state {} is not in the model (the header says {} states)", src, n_));
  const bool same_choice = any_ && src == state_ && k == choice_;
  if (!same_choice) {
    const bool next_state = check_next_choice(src, k, line);
    close_choice();
    if (next_state) {
      builder_.add_state({}, (*initial_)[src] != 0);  // the names, if any, are handed over whole later
      state_ = src;
    }
    choice_ = k;
    any_ = true;
    choice_unnamed_ = action.empty();
    if (action.empty()) pending_.start(unnamed_action(k), line);
    else pending_.start(action, line);
  } else if (!same_text(action, pending_.action()) &&
             !(action.empty() && (choice_unnamed_ || pending_.action() == unnamed_action(k)))) {
    fail(line, fmt::format("action '{}' differs from '{}' given earlier for this choice", action, pending_.action()));
  }
  pending_.add(*path_, line, dst, n_, probability);
}

// A plain row is parsed straight from the text (tra_row.hpp); anything else (a comment, a blank line,
// '\r', surplus fields, a malformed number) goes through the line reader and the checked helpers,
// which name the problem exactly as they always have.
void TraPart::parse(TextPieces& text, std::size_t lines_before, bool last_part, const std::atomic<bool>* stop) {
  TextLines lines({}, *path_, lines_before);
  RepeatedProbability probability_field;
  const bool nondeterministic = nondeterministic_;
  try {
    for (std::string_view piece; text.next(piece);) {
      if (stop && stop->load(std::memory_order_relaxed)) return;
      lines = TextLines(piece, *path_, lines.line_number());
      for (;;) {
        const std::string_view rest = lines.rest();
        PlainRow row;
        if (take_plain_row(rest.data(), rest.data() + rest.size(), nondeterministic, probability_field, row)) {
          lines.skip_line(row.line_end);
          // The action is a view of the piece: the pending choice copies it before the next piece.
          take_row(row.src, row.choice, row.dst, row.probability, row.action, lines.line_number());
          continue;
        }
        std::string_view line;
        if (!lines.next_content(line, "#")) break;
        const PlainRow checked = take_checked_row(lines, line, nondeterministic);
        take_row(checked.src, checked.choice, checked.dst, checked.probability, checked.action, lines.line_number());
      }
    }
    if (last_part) close_choice();
  } catch (...) {
    error_.keep(pending_.failed_close_line().value_or(lines.line_number()));
  }
  end_line_ = lines.line_number();
}

// Where the second part starts: at the first row, after the middle of the rows' text, whose state is
// not that of the first row after the middle, so that no state is cut in two. That row must be one
// that a single pass reads without an error of its own (its fields, its state and successor, its
// probability); otherwise, or where no such row is found, the rows are one part.
struct Cut {
  std::uint64_t offset = 0;  // the row's first byte
  Index state = 0;
  std::size_t choice = 0;
};

std::optional<Cut> find_cut(const TextRange& rows, const std::string& path, const TraHeader& header) {
  std::optional<Index> first_state;
  Cut cut;
  const auto offset = cut_after_middle(rows, path, [&](std::string_view line, const TextLines& lines) {
    if (line.empty() || line.starts_with('#')) return CutLine::skip;
    const PlainRow row = take_checked_row(lines, line, header.nondeterministic);
    if (!first_state) first_state = row.src;
    if (row.src == *first_state) return CutLine::skip;
    if (row.src >= header.states || row.dst >= header.states || !acceptable_probability(row.probability)) return CutLine::refuse;
    cut.state = row.src;
    cut.choice = row.choice;
    return CutLine::here;
  });
  if (!offset) return std::nullopt;
  cut.offset = *offset;
  return cut;
}

}  // namespace

Model read_tra_rows(const TextRange& rows, const std::string& path, const TraHeader& header, StateNames&& names,
                    const StateLabels& labels) {
  const Index n = header.states;
  std::vector<std::uint8_t> initial(n, 0);
  if (const auto* init = labels.find("init"))
    for (Index s : *init) initial[s] = 1;

  TraPart first(path, header, initial, 0);
  first.builder().reserve(n, header.choices, header.transitions);
  const std::optional<Cut> cut = find_cut(rows, path, header);
  if (!cut) {
    TextPieces text = rows.pieces(0, rows.size());
    first.parse(text, rows.lines_before(), true, nullptr);
    first.rethrow_error(0);
  } else {
    TraPart second(path, header, initial, cut->state);
    const double fraction = double(rows.size() - cut->offset) / double(rows.size());
    second.builder().reserve(n - cut->state, share_of(header.choices, fraction), share_of(header.transitions, fraction));
    PartThread other([&](const std::atomic<bool>& stop) {
      TextPieces text = rows.pieces(cut->offset, rows.size());
      second.parse(text, 0, true, &stop);
    });
    TextPieces text = rows.pieces(0, cut->offset);
    first.parse(text, rows.lines_before(), false, nullptr);
    first.rethrow_error(0);
    other.join();
    // What a single pass finds on reaching the second part's first row, in its order: the row's place
    // after the first part's last, then the sum of the choice that row closes; then the second part's
    // own errors.
    const std::size_t lines_before_second = first.end_line();
    first.check_next_choice(cut->state, cut->choice, lines_before_second + 1);
    first.close_choice();
    second.rethrow_error(lines_before_second);
    first.builder().append(std::move(second.builder()));
  }
  ModelBuilder& builder = first.builder();
  if (builder.num_states() != n)
    throw InputError(path, "", fmt::format("the header says {} states but rows stop at state {} (every state needs a choice)",
                                           n, builder.num_states()));
  if (!names.empty()) builder.set_state_names(std::move(names));
  Model model = builder.finish_checked(path);
  if (model.num_choices() != header.choices || model.num_transitions() != header.transitions)
    throw InputError(path, "line 1", fmt::format("the header says {} choices and {} transitions, the rows have {} and {}",
                                                 header.choices, header.transitions, model.num_choices(), model.num_transitions()));
  return model;
}

}  // namespace gdcbf::tabular::detail
