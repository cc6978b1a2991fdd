#include "gdcbf/tabular/mdp_json.hpp"

#include "gdcbf/core/indicator.hpp"
#include "gdcbf/tabular/file_io.hpp"
#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "name_index.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <ostream>
#include <algorithm>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace gdcbf::tabular {
namespace {

using nlohmann::json;

constexpr std::string_view format_tag = "gdcbf-mdp/1";

// Line and column of a byte offset, for JSON syntax errors.
std::string line_and_column(std::string_view text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return fmt::format("line {}, column {}", line, column);
}

// The checks of a document, in the order a reader of the whole tree would make them: JSON syntax (the
// parse), the top level, then every state's name (pass 1), then every state's choices in document order
// (pass 2). The document is read as a stream: each element of "states" is checked as soon as it is
// parsed and then dropped, so the tree never holds more than one state. Errors are kept, not thrown,
// until the parse has ended, and the first one in that order is raised; a successor that names a state
// further down (or an index beyond the states seen so far) is resolved once all states are known.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw InputError(source_, path, problem);
  }

  // A key of the top-level object: a second "states" replaces the first, as in the tree.
  void top_level_key(const std::string& key) {
    const bool states = key == "states";
    if (states) *this = Reader(std::move(source_));
    in_states_key_ = states;
  }
  bool states_key() const { return in_states_key_; }

  // One element of "states" (an object, or anything else, which pass 1 refuses).
  void state(const json& element) {
    const std::size_t s = count_++;
    if (pass1_error_) return;  // everything after the first name error is moot
    try {
      check_name(element, s);
    } catch (const InputError& e) {
      pass1_error_ = e;
      return;
    }
    if (pass2_error_) return;
    try {
      check_choices(element, s);
    } catch (const InputError& e) {
      pass2_error_ = e;
    }
  }

  Model finish(const json& root) {
    if (!root.is_object()) fail("", "the top level must be a JSON object");
    const auto top = [] { return std::string(); };
    only_keys(root, top, {"format", "name", "gamma", "cost_scale", "states"});
    const auto format = root.find("format");
    if (format == root.end()) fail("format", fmt::format("missing; expected \"{}\"", format_tag));
    if (!format->is_string() || format->get<std::string>() != format_tag)
      fail("format", fmt::format("expected \"{}\", got {}", format_tag, format->dump()));
    std::string name;
    if (const auto it = root.find("name"); it != root.end()) {
      if (!it->is_string()) fail("name", "expected a string");
      name = it->get<std::string>();
    }
    const double gamma = optional_number(root, "gamma", top, 0.99);
    if (!(gamma > 0 && gamma < 1)) fail("gamma", fmt::format("must lie in (0, 1), got {}", gamma));
    const double cost_scale = optional_number(root, "cost_scale", top, 1.0);
    if (!(cost_scale > 0)) fail("cost_scale", fmt::format("must be positive, got {}", cost_scale));
    const auto states = root.find("states");
    if (states == root.end()) fail("states", "missing");
    if (!states->is_array() || count_ == 0) fail("states", "expected a non-empty array");
    if (count_ > std::numeric_limits<Index>::max()) fail("states", "too many states for 32-bit indices");
    if (pass1_error_) throw *pass1_error_;
    // Successors left open were recorded in document order, all before any pass-2 error (whose entry may
    // have been recorded without its transition: the targets are filled in only when there is none).
    for (const Forward& f : forward_) {
      const auto npath = [&] { return fmt::format("states[{}].choices[{}].next[{}]", f.state, f.choice, f.entry); };
      if (f.by_name) {
        const auto found = find_state(f.name);
        if (!found) fail(npath(), fmt::format("unknown state \"{}\"", f.name));
        if (!pass2_error_) target_[f.transition] = *found;
      } else if (f.index >= count_) {
        fail(npath(), fmt::format("state index {} out of range (there are {} states)", f.index, count_));
      } else if (!pass2_error_) {
        target_[f.transition] = static_cast<Index>(f.index);
      }
    }
    if (pass2_error_) throw *pass2_error_;

    ModelBuilder builder(name, gamma, cost_scale);
    builder.reserve(count_, action_.size(), target_.size());
    std::size_t c = 0, t = 0;
    for (std::size_t s = 0; s < count_; ++s) {
      builder.add_state(names_[s], initial_[s] != 0);
      for (; c < state_choice_end_[s]; ++c) {
        builder.add_choice(action_[c], reward_[c], cost_[c], h_[c]);
        for (; t < choice_transition_end_[c]; ++t) builder.add_successor(target_[t], probability_[t]);
      }
    }
    return builder.finish(source_);
  }

 private:
  template <class Path>
  void only_keys(const json& object, const Path& path, std::initializer_list<std::string_view> allowed) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      const std::string& key = it.key();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) fail(join(path(), key), "unknown field");
    }
  }

  // Paths are given as functions that build them: they are formatted only for the error message (built
  // eagerly, one per transition, they had cost more than the parse itself).
  template <class Path>
  double number(const json& value, const Path& path) const {
    if (!value.is_number()) fail(path(), fmt::format("expected a number, got {}", value.type_name()));
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(path(), "expected a finite number");
    return x;
  }

  template <class Path>
  double optional_number(const json& object, const char* key, const Path& path, double fallback) const {
    const auto it = object.find(key);
    return it == object.end() ? fallback : number(*it, [&] { return join(path(), key); });
  }

  static std::string join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }

  // Pass 1: the state is an object with a unique name. Most files name state i "s<i>" (gdcbf's default):
  // those names stay out of the hash (1.5e6 inserts were a sixth of a large load), which then holds only
  // the others; a duplicate between the two kinds is caught through the index the other name spells.
  void check_name(const json& state, std::size_t s) {
    const auto path = [&] { return fmt::format("states[{}]", s); };
    if (!state.is_object()) fail(path(), "expected an object");
    std::string state_name = default_state_name(s);
    if (const auto it = state.find("name"); it != state.end()) {
      if (!it->is_string() || it->get<std::string>().empty()) fail(path() + ".name", "expected a non-empty string");
      state_name = it->get<std::string>();
    }
    const auto duplicate = [&] { fail(path() + ".name", fmt::format("duplicate state name \"{}\"", state_name)); };
    const std::size_t spelled = default_name_index(state_name);
    if (spelled == s) {
      if (claimed_.count(s)) duplicate();  // an earlier state already took "s<s>"
    } else {
      if (!index_of_.emplace(state_name, static_cast<Index>(s)).second) duplicate();
      if (spelled < s && names_[spelled] == state_name) duplicate();  // state `spelled` has it as its default
      if (spelled > s && spelled != std::numeric_limits<std::size_t>::max()) claimed_.insert(spelled);
    }
    names_.push_back(std::move(state_name));
  }

  // The state a successor's name refers to, if it is known yet.
  std::optional<Index> find_state(const std::string& name) const {
    if (const auto i = default_name_index(name); i < names_.size() && names_[i] == name) return static_cast<Index>(i);
    if (const auto it = index_of_.find(name); it != index_of_.end()) return it->second;
    return std::nullopt;
  }

  // Pass 2: its choices, recorded for the builder.
  void check_choices(const json& state, std::size_t s) {
    const auto path = [&] { return fmt::format("states[{}]", s); };
    only_keys(state, path, {"name", "initial", "choices"});
    bool initial = false;
    if (const auto it = state.find("initial"); it != state.end()) {
      if (!it->is_boolean()) fail(path() + ".initial", "expected true or false");
      initial = it->get<bool>();
    }
    initial_.push_back(initial ? 1 : 0);
    const auto choices = state.find("choices");
    if (choices == state.end()) fail(path() + ".choices", "missing (every state needs at least one choice)");
    if (!choices->is_array() || choices->empty()) fail(path() + ".choices", "expected a non-empty array");
    actions_seen_.clear();
    for (std::size_t a = 0; a < choices->size(); ++a) {
      const auto cpath = [&] { return fmt::format("{}.choices[{}]", path(), a); };
      const json& choice = (*choices)[a];
      if (!choice.is_object()) fail(cpath(), "expected an object");
      only_keys(choice, cpath, {"action", "reward", "cost", "h", "next"});
      std::string action;
      if (const auto it = choice.find("action"); it != choice.end()) {
        if (!it->is_string()) fail(cpath() + ".action", "expected a string");
        action = it->get<std::string>();
      } else {
        action = unnamed_action(a);
      }
      if (std::find(actions_seen_.begin(), actions_seen_.end(), action) != actions_seen_.end())
        fail(cpath() + ".action", fmt::format("duplicate action \"{}\" in this state", action));
      actions_seen_.push_back(action);
      const double reward = optional_number(choice, "reward", cpath, 0.0);
      const double cost = optional_number(choice, "cost", cpath, 0.0);
      if (cost < 0) fail(cpath() + ".cost", fmt::format("must be >= 0, got {}", cost));
      std::optional<double> h;
      if (const auto it = choice.find("h"); it != choice.end()) h = number(*it, [&] { return cpath() + ".h"; });
      action_.push_back(std::move(action));
      reward_.push_back(reward);
      cost_.push_back(cost);
      h_.push_back(h);
      const auto next = choice.find("next");
      if (next == choice.end()) fail(cpath() + ".next", "missing");
      if (!next->is_array() || next->empty()) fail(cpath() + ".next", "expected a non-empty array of [state, probability]");
      double sum = 0.0;
      for (std::size_t k = 0; k < next->size(); ++k) {
        const auto npath = [&] { return fmt::format("{}.next[{}]", cpath(), k); };
        const json& entry = (*next)[k];
        if (!entry.is_array() || entry.size() != 2) fail(npath(), "expected [state, probability]");
        Index target = 0;
        if (entry[0].is_string()) {
          const std::string& successor = entry[0].get_ref<const std::string&>();
          if (const auto found = find_state(successor)) target = *found;
          else forward_.push_back({target_.size(), s, a, k, true, successor, 0});  // perhaps a state further down
        } else if (entry[0].is_number_unsigned() || (entry[0].is_number_integer() && entry[0].get<long long>() >= 0)) {
          const auto i = entry[0].get<unsigned long long>();
          if (i < names_.size()) target = static_cast<Index>(i);
          else forward_.push_back({target_.size(), s, a, k, false, {}, i});
        } else {
          fail(npath(), "the successor must be a state name or a 0-based index");
        }
        const double p = number(entry[1], [&] { return npath() + "[1]"; });
        if (!(p > 0 && p <= 1)) fail(npath() + "[1]", fmt::format("probability must lie in (0, 1], got {}", p));
        sum += p;
        target_.push_back(target);
        probability_.push_back(p);
      }
      if (std::abs(sum - 1.0) > probability_sum_tolerance)
        fail(cpath() + ".next", fmt::format("probabilities sum to {:.17g}, not 1 (tolerance 1e-9)", sum));
      choice_transition_end_.push_back(target_.size());
    }
    state_choice_end_.push_back(action_.size());
  }

  // A successor to resolve once every state is known.
  struct Forward {
    std::size_t transition, state, choice, entry;
    bool by_name;
    std::string name;
    unsigned long long index;
  };

  std::string source_;
  bool in_states_key_ = false;
  std::size_t count_ = 0;
  std::optional<InputError> pass1_error_, pass2_error_;
  std::unordered_map<std::string, Index> index_of_;  // the names that are not their state's "s<i>"
  std::unordered_set<std::size_t> claimed_;         // i > the state's own, of such names "s<i>"
  std::vector<std::string> names_;
  std::vector<std::string> actions_seen_;  // of the current state: a handful, searched in order
  std::vector<Forward> forward_;
  // What the builder will be given, in order.
  std::vector<char> initial_;
  std::vector<std::size_t> state_choice_end_, choice_transition_end_;
  std::vector<std::string> action_;
  std::vector<double> reward_, cost_, probability_;
  std::vector<std::optional<double>> h_;
  std::vector<Index> target_;
};

}  // namespace

Model parse_mdp_json(std::string_view text, const std::string& source) {
  Reader reader(source);
  // Depths as nlohmann counts them: the top-level object's keys at 1, the elements of "states" at 2.
  bool in_states = false;
  const json::parser_callback_t callback = [&](int depth, json::parse_event_t event, json& parsed) {
    using Event = json::parse_event_t;
    if (depth == 1) {
      if (event == Event::key) reader.top_level_key(parsed.get_ref<const std::string&>());
      if (event == Event::array_start) in_states = reader.states_key();
      if (event == Event::array_end) in_states = false;
      return true;
    }
    if (depth != 2 || !in_states || (event != Event::object_end && event != Event::array_end && event != Event::value))
      return true;
    reader.state(parsed);
    return false;  // checked and recorded: the tree need not keep it
  };
  json root;
  try {
    root = json::parse(text, callback);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's message starts with "[json.exception.parse_error.101] parse error at line 1, column 2: "
    if (const auto colon = what.find(": "); colon != std::string::npos) what = what.substr(colon + 2);
    throw InputError(source, line_and_column(text, e.byte), "invalid JSON: " + what);
  } catch (const json::out_of_range& e) {
    // A number too large for a double: nlohmann names the literal but not where it is, so find it.
    std::string what = e.what();
    const auto open = what.find('\''), close = what.rfind('\'');
    const std::string literal = open < close ? what.substr(open + 1, close - open - 1) : "";
    const auto at = literal.empty() ? std::string::npos : text.find(literal);
    throw InputError(source, at == std::string::npos ? "" : line_and_column(text, at),
                     "invalid JSON: number " + literal + " is out of range");
  }
  return reader.finish(root);
}

Model read_mdp_json(const std::string& path) { return parse_mdp_json(FileText(path).text(), path); }

void write_mdp_json(const Model& m, std::ostream& out) {
  json root;
  root["format"] = format_tag;
  root["name"] = m.name;
  root["gamma"] = m.gamma;
  root["cost_scale"] = m.cost_scale;
  json states = json::array();
  const SafetyIndicator indicator{m.cost_scale};
  for (Index s = 0; s < m.num_states(); ++s) {
    json state;
    state["name"] = m.state_names[s];
    if (m.initial[s]) state["initial"] = true;
    json choices = json::array();
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
      json choice;
      choice["action"] = m.action_name(c);
      choice["reward"] = m.reward[c];
      choice["cost"] = m.cost[c];
      // h is written only where it is not the one the cost implies, so files stay minimal.
      if (m.h[c] != indicator(m.cost[c])) choice["h"] = m.h[c];
      json next = json::array();
      for (Index t = m.first_transition(c); t < m.end_transition(c); ++t)
        next.push_back(json::array({m.state_names[m.successor[t]], m.probability[t]}));
      choice["next"] = std::move(next);
      choices.push_back(std::move(choice));
    }
    state["choices"] = std::move(choices);
    states.push_back(std::move(state));
  }
  root["states"] = std::move(states);
  out << root.dump(1) << '\n';
}

void write_mdp_json_file(const Model& model, const std::string& path) {
  write_file_atomically(path, [&](std::ostream& out) { write_mdp_json(model, out); });
}

}  // namespace gdcbf::tabular
