#include "gdcbf/tabular/drn.hpp"

#include "gdcbf/core/block_output.hpp"

#include "gdcbf/tabular/file_io.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "file_parts.hpp"
#include "line_pieces.hpp"
#include "pending_choice.hpp"
#include "text_lines.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <ostream>

namespace gdcbf::tabular {
namespace {

constexpr std::string_view no_label = "__NOLABEL__";

struct Header {
  bool nondeterministic = true;
  std::size_t states = 0;
  std::optional<std::size_t> choices;
  std::map<std::string, double, std::less<>> placeholders;
};

// A value: a number, a rational `p/q`, or a `$placeholder` of the header.
double value(const Header& header, const TextLines& lines, std::string_view field, std::string_view what) {
  if (field.starts_with('$')) {
    const auto it = header.placeholders.find(field.substr(1));
    if (it == header.placeholders.end()) lines.fail(fmt::format("unknown placeholder '{}'", field));
    return it->second;
  }
  return parse_real(lines, field, what);
}

// `[r0, r1, ...]` at the front of `rest`: returns the first reward model's value, 0 without one.
double leading_reward(const Header& header, const TextLines& lines, std::string_view& rest) {
  rest = trim(rest);
  if (!rest.starts_with('[')) return 0.0;
  const auto close = rest.find(']');
  if (close == std::string_view::npos) lines.fail("']' missing after the rewards");
  std::string_view first = rest.substr(1, close - 1);
  first = trim(first.substr(0, first.find(',')));
  rest = trim(rest.substr(close + 1));
  return value(header, lines, first, "the reward");
}

// What follows a state line's id, once its place is checked: the state's reward (returned) and its
// labels, each handed to `each_label` (a view of the line).
template <class EachLabel>
double read_state_rest(const Header& header, const TextLines& lines, std::string_view rest, EachLabel&& each_label) {
  if (rest.starts_with('!')) lines.fail("exit rates belong to continuous-time models, which gdcbf does not read");
  if (rest.starts_with('{')) lines.fail("observations belong to POMDPs, which gdcbf does not read");
  const double reward = leading_reward(header, lines, rest);
  while (!rest.empty()) {
    std::string_view label;
    if (rest.starts_with('"')) {
      const auto close = rest.find('"', 1);
      if (close == std::string_view::npos) lines.fail("unterminated quoted label");
      label = rest.substr(1, close - 1);
      rest = trim(rest.substr(close + 1));
    } else {
      label = next_field(rest);
    }
    each_label(label);
  }
  return reward;
}

class DrnHeaderReader {
 public:
  explicit DrnHeaderReader(PieceLines& lines) : lines_(lines) {}

  // The lines up to and including `@model`.
  Header read() {
    std::string_view line;
    bool saw_type = false;
    bool have = content(line);
    while (have) {
      if (line.starts_with("@type:")) {
        const auto type = trim(line.substr(6));
        if (type == "MDP") header_.nondeterministic = true;
        else if (type == "DTMC") header_.nondeterministic = false;
        else lines_.fail(fmt::format("model type '{}' is not supported (gdcbf reads DTMC and MDP)", type));
        saw_type = true;
      } else if (line.starts_with("@value_type:")) {
        const auto type = trim(line.substr(12));
        if (type != "double" && type != "rational" && type != "exact")
          lines_.fail(fmt::format("value type '{}' is not supported (gdcbf reads double and rational)", type));
      } else if (line == "@parameters") {
        // The names line may be empty or missing; a non-empty one makes the model parametric.
        if (!lines_.next(line)) break;
        if (!line.empty() && !line.starts_with('@') && !line.starts_with("//"))
          lines_.fail(fmt::format("parametric models are not supported (parameters '{}')", line));
        if (line.starts_with('@')) continue;
      } else if (line == "@placeholders") {
        while ((have = content(line)) && line.starts_with('$')) {
          const auto colon = line.find(':');
          if (colon == std::string_view::npos) lines_.fail("expected `$name : value`");
          header_.placeholders[std::string(trim(line.substr(1, colon - 1)))] =
              parse_real(lines_, trim(line.substr(colon + 1)), "the placeholder's value");
        }
        continue;
      } else if (line == "@reward_models") {
        if (!lines_.next(line)) break;
        if (line.starts_with('@')) continue;  // no reward models, the names line left out
      } else if (line == "@nr_states") {
        if (!content(line)) lines_.fail("expected the number of states");
        header_.states = parse_integer<std::size_t>(lines_, line, "the number of states");
        check_model_size(double(header_.states), double(header_.states), double(header_.states), lines_.source(), lines_.where());
      } else if (line == "@nr_choices") {
        if (!content(line)) lines_.fail("expected the number of choices");
        header_.choices = parse_integer<std::size_t>(lines_, line, "the number of choices");
        check_model_size(double(header_.states), double(*header_.choices), double(*header_.choices), lines_.source(), lines_.where());
      } else if (line == "@model") {
        if (!saw_type) lines_.fail("@type must come before @model");
        if (header_.states == 0) lines_.fail("@nr_states must come before @model and be positive");
        return std::move(header_);
      } else {
        lines_.fail(fmt::format("unexpected line before @model: '{}'", line));
      }
      have = content(line);
    }
    lines_.fail("no @model section");
  }

 private:
  bool content(std::string_view& line) { return lines_.next_content(line, "//"); }

  PieceLines& lines_;
  Header header_;
};

// One part of the body (the lines after `@model`), parsed and built on one thread: the states from
// `first_state` on, into a builder, rewards, labels and valuations of its own. Every check a single
// pass makes is made here, but for three that the join makes once the part before is known, at the
// state line the part starts with: the sum of the choice that line closes, the line's state id, and
// whether the state before it had an action. The last part closes its last choice and checks its last
// state, as a single pass does at the end of the file.
class DrnPart {
 public:
  DrnPart(const Header& header, const std::string& path, Index first_state, std::size_t choices_hint)
      : header_(&header), path_(&path), n_(static_cast<Index>(header.states)), first_state_(first_state),
        builder_(std::filesystem::path(path).stem().string()) {
    const std::size_t states = header.states - first_state;
    builder_.reserve(states, choices_hint, 0);  // the transitions, which the header does not count, grow
    state_reward_.reserve(states);
    choice_reward_.reserve(choices_hint);
  }

  void parse(PieceLines& lines, bool last_part, const std::atomic<bool>* stop);
  // The error that ended parse(), its line moved on by `lines_before` where the part counted its own.
  void rethrow_error(std::size_t lines_before) const { error_.rethrow(lines_before); }
  std::size_t end_line() const { return end_line_; }

  // A single pass's checks on reaching the state line of `id`, on `line`, after this part's lines.
  void close_choice() { pending_.close(builder_, *path_); }
  void check_next_state(Index id, std::size_t line) const {
    const auto fail = [&](std::string problem) { throw InputError(*path_, line_position(line), std::move(problem)); };
    const Index expected = any_state_ ? state_ + 1 : first_state_;
    if (id != expected) fail(fmt::format("state ids must count up from 0 without gaps; expected {}, got {}", expected, id));
    if (id >= n_) fail(fmt::format("more states than @nr_states says ({})", n_));
    if (any_state_ && choices_of_state_ == 0) fail(fmt::format("state {} has no action", state_));
  }

  // Appends the part after this one (its states follow this part's), for finish(); parse() is not
  // called again.
  void append(DrnPart&& rest);
  LabelledModel finish();

 private:
  const Header* header_;
  const std::string* path_;
  Index n_, first_state_;
  ModelBuilder builder_;
  detail::PendingChoice pending_;
  std::vector<double> state_reward_, choice_reward_;
  StateLabels labels_;
  // Storm writes a state's variable values as a comment under it. They name the states only when
  // every state has a non-empty one, so they are kept while each state so far has had one (an empty
  // string per state of a file without them was 47 MB on the csma-like model).
  StateNames valuations_;
  bool every_valuation_ = true;
  Index state_ = 0;
  bool any_state_ = false;
  std::size_t choices_of_state_ = 0;
  detail::PartError error_;
  std::size_t end_line_ = 0;
};

void DrnPart::parse(PieceLines& lines, bool last_part, const std::atomic<bool>* stop) {
  const Header& header = *header_;
  const Index n = n_;
  bool after_state_line = false;
  RepeatedProbability probability_field;
  std::string_view line;
  try {
    for (std::size_t count = 0; lines.next(line); ++count) {
      if (stop && (count & 4095) == 0 && stop->load(std::memory_order_relaxed)) return;
      if (line.empty()) continue;
      // A plain transition line, `target : probability` in numbers (most lines of a model), is parsed
      // straight from the text; anything else, malformed lines included, goes through the checks
      // below, which name the problem. No other kind of line starts with a digit.
      if (any_state_ && pending_.open() && line[0] >= '0' && line[0] <= '9') {
        const char* at = line.data();
        const char* const end = at + line.size();
        Index target = 0;
        double probability = 0.0;
        if (take_field(at, end, target, false) && at != end && *at == ':') {
          ++at;
          while (at != end && is_blank(*at)) ++at;
          if (probability_field.take(at, end, probability) && at == end) {
            after_state_line = false;
            pending_.add(lines, target, n, probability);
            continue;
          }
        }
      }
      if (line.starts_with("//")) {
        if (after_state_line && valuations_.size() == state_ - first_state_) {
          const std::string_view valuation = trim(line.substr(2));
          every_valuation_ = every_valuation_ && !valuation.empty();
          valuations_.push_back(valuation);
        }
        after_state_line = false;
        continue;
      }
      after_state_line = false;
      if (line.starts_with("state ")) {
        close_choice();
        std::string_view rest = line.substr(6);
        const auto id = parse_integer<Index>(lines, next_field(rest), "the state id");
        check_next_state(id, lines.line_number());
        bool initial = false;
        state_reward_.push_back(read_state_rest(header, lines, rest, [&](std::string_view label) {
          initial = initial || label == "init";
          auto& members = labels_.states[labels_.index(label)];
          if (members.empty() || members.back() != id) members.push_back(id);
        }));
        builder_.add_state({}, initial);
        after_state_line = true;
        state_ = id;
        any_state_ = true;
        choices_of_state_ = 0;
      } else if (line.starts_with("action ") || line == "action") {
        if (!any_state_) lines.fail("an action before the first state");
        close_choice();
        std::string_view rest = line.substr(6);
        const auto name = next_field(rest);
        choice_reward_.push_back(leading_reward(header, lines, rest));
        if (name.empty() || name == no_label) pending_.start(unnamed_action(choices_of_state_), lines.line_number());
        else pending_.start(name, lines.line_number());
        ++choices_of_state_;
      } else {
        if (!any_state_) lines.fail(fmt::format("expected a state line, got '{}'", line));
        if (!pending_.open()) {
          if (header.nondeterministic || choices_of_state_ > 0) lines.fail("a transition outside an action");
          // Deterministic models may leave out the action line of their single choice.
          pending_.start("a0", lines.line_number());
          choice_reward_.push_back(0.0);
          ++choices_of_state_;
        }
        const auto colon = line.find(':');
        if (colon == std::string_view::npos) lines.fail(fmt::format("expected `target : probability`, got '{}'", line));
        const auto target = parse_integer<Index>(lines, trim(line.substr(0, colon)), "the target state");
        pending_.add(lines, target, n, value(header, lines, trim(line.substr(colon + 1)), "the probability"));
      }
    }
    if (last_part) {
      close_choice();
      if (any_state_ && choices_of_state_ == 0) lines.fail(fmt::format("state {} has no action", state_));
    }
  } catch (...) {
    error_.keep(pending_.failed_close_line().value_or(lines.line_number()));
  }
  end_line_ = lines.line_number();
}


void DrnPart::append(DrnPart&& rest) {
  const Index states_before = builder_.num_states();
  builder_.append(std::move(rest.builder_));
  state_reward_.insert(state_reward_.end(), rest.state_reward_.begin(), rest.state_reward_.end());
  choice_reward_.insert(choice_reward_.end(), rest.choice_reward_.begin(), rest.choice_reward_.end());
  // Labels in the order a single pass meets them: this part's, then the new ones of the rest.
  for (std::size_t l = 0; l < rest.labels_.names.size(); ++l) {
    auto& members = labels_.states[labels_.index(rest.labels_.names[l])];
    members.insert(members.end(), rest.labels_.states[l].begin(), rest.labels_.states[l].end());
  }
  // The valuations name the states only if every state had one (finish() checks the count): the
  // rest's are worth keeping only if this part's states all had theirs.
  every_valuation_ = every_valuation_ && rest.every_valuation_;
  if (valuations_.size() == states_before) valuations_.append(rest.valuations_);
}

LabelledModel DrnPart::finish() {
  const std::string& path = *path_;
  const Index n = n_;
  if (builder_.num_states() != n)
    throw InputError(path, "", fmt::format("@nr_states says {} states, the model lists {}", n, builder_.num_states()));
  LabelledModel result;
  result.model = builder_.finish_checked(path);  // validated below, once the rewards are in
  Model& m = result.model;
  if (header_->choices && *header_->choices != m.num_choices())
    throw InputError(path, "", fmt::format("@nr_choices says {} choices, the model lists {}", *header_->choices, m.num_choices()));
  if (!header_->nondeterministic)
    for (Index s = 0; s < n; ++s)
      if (m.end_choice(s) - m.first_choice(s) != 1)
        throw InputError(path, fmt::format("state {}", s), "a DTMC state must have exactly one action");
  for (Index s = 0; s < n; ++s)
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) m.reward[c] = state_reward_[s] + choice_reward_[c];
  if (valuations_.size() == n && every_valuation_) m.state_names = std::move(valuations_);
  validate(m, path);
  result.labels = std::move(labels_);
  return result;
}

// Where the second part starts: at the first state line after the middle of the body, provided that a
// single pass reads that line without an error of its own (its id, below @nr_states, its rewards and
// labels); otherwise, or where no state line follows the middle, the body is one part.
struct DrnCut {
  std::uint64_t offset = 0;  // the state line's first byte
  Index state = 0;
};

std::optional<DrnCut> find_cut(const TextRange& body, const std::string& path, const Header& header) {
  DrnCut cut;
  const auto offset = detail::cut_after_middle(body, path, [&](std::string_view line, const TextLines& lines) {
    if (!line.starts_with("state ")) return detail::CutLine::skip;
    std::string_view rest = line.substr(6);
    cut.state = parse_integer<Index>(lines, next_field(rest), "the state id");
    if (cut.state >= header.states) return detail::CutLine::refuse;
    read_state_rest(header, lines, rest, [](std::string_view) {});
    return detail::CutLine::here;
  });
  if (!offset) return std::nullopt;
  cut.offset = *offset;
  return cut;
}

// The header from `lines`, then the body: `body` (the text after the @model line) in two parts where
// find_cut finds a seam, else the rest of `lines` in one.
LabelledModel read_drn_text(PieceLines& lines, const std::function<TextRange(std::uint64_t, std::size_t)>& body_after,
                            const std::string& path) {
  const Header header = DrnHeaderReader(lines).read();
  const std::size_t choices_hint = header.choices.value_or(header.states);
  const TextRange body = body_after(lines.range_offset_of_next_line(), lines.line_number());
  const std::optional<DrnCut> cut = find_cut(body, path, header);
  if (!cut) {
    DrnPart whole(header, path, 0, choices_hint);
    whole.parse(lines, true, nullptr);
    whole.rethrow_error(0);
    return whole.finish();
  }
  const double fraction = double(body.size() - cut->offset) / double(body.size());
  DrnPart first(header, path, 0, choices_hint);
  DrnPart second(header, path, cut->state, detail::share_of(choices_hint, fraction));
  detail::PartThread other([&](const std::atomic<bool>& stop) {
    PieceLines text(body.pieces(cut->offset, body.size()), path);
    second.parse(text, true, &stop);
  });
  PieceLines text(body.pieces(0, cut->offset), path, body.lines_before());
  first.parse(text, false, nullptr);
  first.rethrow_error(0);
  other.join();
  // What a single pass finds on reaching the second part's state line, in its order: the sum of the
  // choice it closes, then the line's id and the state before it; then the second part's own errors.
  const std::size_t lines_before_second = first.end_line();
  first.close_choice();
  first.check_next_state(cut->state, lines_before_second + 1);
  second.rethrow_error(lines_before_second);
  first.append(std::move(second));
  return first.finish();
}

bool plain_word(const std::string& s) { return !s.empty() && s.find_first_of(" \t\r\n\"") == std::string::npos; }

}  // namespace

LabelledModel parse_drn(std::string_view text, const std::string& source) {
  PieceLines lines(TextPieces(text), source);
  return read_drn_text(lines, [&](std::uint64_t from, std::size_t lines_before) { return TextRange(text.substr(from), lines_before); },
                       source);
}

LabelledModel read_drn(const std::string& path) { return detail::read_drn(path, default_piece_bytes, pieces_from_bytes); }

// A large file is parsed as it is read, in pieces of whole lines (as the PRISM reader does): no view
// of a line outlives the next, since names, labels and placeholders are copied.
LabelledModel detail::read_drn(const std::string& path, std::size_t piece_bytes, std::size_t pieces_from) {
  const OpenedFile file(path);
  if (!file.regular() || file.size() < pieces_from) return parse_drn(FileText(file).text(), path);
  PieceLines lines(TextPieces(LinePieces(file, 0, file.size(), piece_bytes)), path);
  return read_drn_text(
      lines, [&](std::uint64_t from, std::size_t lines_before) { return TextRange(file, from, file.size(), piece_bytes, lines_before); },
      path);
}

void write_drn(const Model& m, const StateLabels& labels, std::ostream& out) {
  std::vector<std::vector<std::string>> of_state(m.num_states());
  for (Index s = 0; s < m.num_states(); ++s)
    if (m.initial[s]) of_state[s].push_back("init");
  for (std::size_t l = 0; l < labels.names.size(); ++l)
    if (labels.names[l] != "init")
      for (Index s : labels.states[l]) of_state[s].push_back(plain_word(labels.names[l]) ? labels.names[l] : "\"" + labels.names[l] + "\"");
  BlockOutput text(out);
  text.write("// Exported by gdcbf\n@type: MDP\n@parameters\n\n@reward_models\nreward\n");
  text.print("@nr_states\n{}\n@nr_choices\n{}\n@model\n", m.num_states(), m.num_choices());
  for (Index s = 0; s < m.num_states(); ++s) {
    text.print("state {}", s);
    for (const auto& label : of_state[s]) text.print(" {}", label);
    text.write("\n");
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
      const std::string& action = m.action_name(c);
      text.print("\taction {} [{}]\n", plain_word(action) ? std::string_view(action) : std::string_view(no_label), m.reward[c]);
      for (Index t = m.first_transition(c); t < m.end_transition(c); ++t)
        text.print("\t\t{} : {}\n", m.successor[t], m.probability[t]);
    }
  }
  text.flush();
}

}  // namespace gdcbf::tabular
