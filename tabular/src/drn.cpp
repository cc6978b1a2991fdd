#include "gdcbf/tabular/drn.hpp"

#include "gdcbf/core/block_output.hpp"

#include "gdcbf/tabular/file_io.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "line_pieces.hpp"
#include "pending_choice.hpp"
#include "text_lines.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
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

class DrnReader {
 public:
  DrnReader(TextPieces text, const std::string& source) : lines_(std::move(text), source) {}

  LabelledModel read() {
    read_header();
    read_body();
    return std::move(result_);
  }

 private:
  bool content(std::string_view& line) { return lines_.next_content(line, "//"); }

  double value(std::string_view field, std::string_view what) {
    if (field.starts_with('$')) {
      const auto it = header_.placeholders.find(field.substr(1));
      if (it == header_.placeholders.end()) lines_.fail(fmt::format("unknown placeholder '{}'", field));
      return it->second;
    }
    return parse_real(lines_, field, what);
  }

  void read_header() {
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
        return;
      } else {
        lines_.fail(fmt::format("unexpected line before @model: '{}'", line));
      }
      have = content(line);
    }
    lines_.fail("no @model section");
  }

  // `[r0, r1, ...]` at the front of `rest`: returns the first reward model's value, 0 without one.
  double leading_reward(std::string_view& rest) {
    rest = trim(rest);
    if (!rest.starts_with('[')) return 0.0;
    const auto close = rest.find(']');
    if (close == std::string_view::npos) lines_.fail("']' missing after the rewards");
    std::string_view first = rest.substr(1, close - 1);
    first = trim(first.substr(0, first.find(',')));
    rest = trim(rest.substr(close + 1));
    return value(first, "the reward");
  }

  void read_body() {
    const Index n = static_cast<Index>(header_.states);
    ModelBuilder builder(std::filesystem::path(lines_.source()).stem().string());
    // The header's counts (checked against the memory limit) size the arrays once; the transitions,
    // which it does not count, grow as they come.
    const std::size_t choices_hint = header_.choices.value_or(header_.states);
    builder.reserve(header_.states, choices_hint, 0);
    detail::PendingChoice pending;
    std::vector<double> state_reward, choice_reward;
    state_reward.reserve(header_.states);
    choice_reward.reserve(choices_hint);
    Index state = 0;
    bool any_state = false;
    std::size_t choices_of_state = 0;
    // Storm writes a state's variable values as a comment under it. They name the states only when
    // every state has a non-empty one, so they are kept while each state so far has had one (an
    // empty string per state of a file without them was 47 MB on the csma-like model).
    StateNames valuations;
    bool every_valuation = true;
    bool after_state_line = false;
    RepeatedProbability probability_field;
    std::string_view line;
    while (lines_.next(line)) {
      if (line.empty()) continue;
      // A plain transition line, `target : probability` in numbers (most lines of a model), is parsed
      // straight from the text; anything else, malformed lines included, goes through the checks
      // below, which name the problem. No other kind of line starts with a digit.
      if (any_state && pending.open() && line[0] >= '0' && line[0] <= '9') {
        const char* at = line.data();
        const char* const end = at + line.size();
        Index target = 0;
        double probability = 0.0;
        if (take_field(at, end, target, false) && at != end && *at == ':') {
          ++at;
          while (at != end && is_blank(*at)) ++at;
          if (probability_field.take(at, end, probability) && at == end) {
            after_state_line = false;
            pending.add(lines_, target, n, probability);
            continue;
          }
        }
      }
      if (line.starts_with("//")) {
        if (after_state_line && valuations.size() == state) {
          const std::string_view valuation = trim(line.substr(2));
          every_valuation = every_valuation && !valuation.empty();
          valuations.push_back(valuation);
        }
        after_state_line = false;
        continue;
      }
      after_state_line = false;
      if (line.starts_with("state ")) {
        pending.close(builder, lines_.source());
        std::string_view rest = line.substr(6);
        const auto id = parse_integer<Index>(lines_, next_field(rest), "the state id");
        const Index expected = any_state ? state + 1 : 0;
        if (id != expected) lines_.fail(fmt::format("state ids must count up from 0 without gaps; expected {}, got {}", expected, id));
        if (id >= n) lines_.fail(fmt::format("more states than @nr_states says ({})", n));
        if (any_state && choices_of_state == 0) lines_.fail(fmt::format("state {} has no action", state));
        if (rest.starts_with('!')) lines_.fail("exit rates belong to continuous-time models, which gdcbf does not read");
        if (rest.starts_with('{')) lines_.fail("observations belong to POMDPs, which gdcbf does not read");
        state_reward.push_back(leading_reward(rest));
        bool initial = false;
        while (!rest.empty()) {
          std::string_view label;
          if (rest.starts_with('"')) {
            const auto close = rest.find('"', 1);
            if (close == std::string_view::npos) lines_.fail("unterminated quoted label");
            label = rest.substr(1, close - 1);
            rest = trim(rest.substr(close + 1));
          } else {
            label = next_field(rest);
          }
          initial = initial || label == "init";
          auto& members = result_.labels.states[result_.labels.index(label)];
          if (members.empty() || members.back() != id) members.push_back(id);
        }
        builder.add_state({}, initial);
        after_state_line = true;
        state = id;
        any_state = true;
        choices_of_state = 0;
      } else if (line.starts_with("action ") || line == "action") {
        if (!any_state) lines_.fail("an action before the first state");
        pending.close(builder, lines_.source());
        std::string_view rest = line.substr(6);
        const auto name = next_field(rest);
        choice_reward.push_back(leading_reward(rest));
        if (name.empty() || name == no_label) pending.start(unnamed_action(choices_of_state), lines_.line_number());
        else pending.start(name, lines_.line_number());
        ++choices_of_state;
      } else {
        if (!any_state) lines_.fail(fmt::format("expected a state line, got '{}'", line));
        if (!pending.open()) {
          if (header_.nondeterministic || choices_of_state > 0) lines_.fail("a transition outside an action");
          // Deterministic models may leave out the action line of their single choice.
          pending.start("a0", lines_.line_number());
          choice_reward.push_back(0.0);
          ++choices_of_state;
        }
        const auto colon = line.find(':');
        if (colon == std::string_view::npos) lines_.fail(fmt::format("expected `target : probability`, got '{}'", line));
        const auto target = parse_integer<Index>(lines_, trim(line.substr(0, colon)), "the target state");
        pending.add(lines_, target, n, value(trim(line.substr(colon + 1)), "the probability"));
      }
    }
    pending.close(builder, lines_.source());
    if (any_state && choices_of_state == 0) lines_.fail(fmt::format("state {} has no action", state));
    if (builder.num_states() != n)
      throw InputError(lines_.source(), "", fmt::format("@nr_states says {} states, the model lists {}", n, builder.num_states()));
    result_.model = builder.finish(lines_.source());
    Model& m = result_.model;
    if (header_.choices && *header_.choices != m.num_choices())
      throw InputError(lines_.source(), "", fmt::format("@nr_choices says {} choices, the model lists {}", *header_.choices, m.num_choices()));
    if (!header_.nondeterministic)
      for (Index s = 0; s < n; ++s)
        if (m.end_choice(s) - m.first_choice(s) != 1)
          throw InputError(lines_.source(), fmt::format("state {}", s), "a DTMC state must have exactly one action");
    for (Index s = 0; s < n; ++s)
      for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) m.reward[c] = state_reward[s] + choice_reward[c];
    if (valuations.size() == n && every_valuation) m.state_names = std::move(valuations);
    validate(m, lines_.source());
  }

  PieceLines lines_;
  Header header_;
  LabelledModel result_;
};

bool plain_word(const std::string& s) { return !s.empty() && s.find_first_of(" \t\r\n\"") == std::string::npos; }

}  // namespace

LabelledModel parse_drn(std::string_view text, const std::string& source) {
  return DrnReader(TextPieces(text), source).read();
}

LabelledModel read_drn(const std::string& path) { return detail::read_drn(path, default_piece_bytes, pieces_from_bytes); }

// A large file is parsed as it is read, in pieces of whole lines (as the PRISM reader does): no view
// of a line outlives the next, since names, labels and placeholders are copied.
LabelledModel detail::read_drn(const std::string& path, std::size_t piece_bytes, std::size_t pieces_from) {
  const OpenedFile file(path);
  if (!file.regular() || file.size() < pieces_from) return parse_drn(FileText(file).text(), path);
  return DrnReader(TextPieces(LinePieces(file, 0, file.size(), piece_bytes)), path).read();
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
