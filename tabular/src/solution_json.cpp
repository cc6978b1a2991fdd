#include "gdcbf/tabular/solution_json.hpp"

#include "gdcbf/tabular/file_io.hpp"
#include "gdcbf/tabular/input_error.hpp"

#include <boost/crc.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <ostream>

namespace gdcbf::tabular {

std::string to_string(Aggregation::Kind kind) {
  switch (kind) {
    case Aggregation::Kind::max: return "max";
    case Aggregation::Kind::expectile: return "expectile";
    case Aggregation::Kind::quantile: return "quantile";
  }
  return "?";
}

void write_solution_json(const Model& m, const Solution& solution, const SolutionHeader& header, std::ostream& out) {
  using nlohmann::ordered_json;
  ordered_json root;
  root["format"] = "gdcbf-solution/1";
  root["model"] = m.name;
  root["psi"] = header.psi;
  root["gamma"] = header.gamma;
  ordered_json aggregation{{"kind", to_string(header.aggregation.kind)}};
  if (header.aggregation.kind != Aggregation::Kind::max) aggregation["tau"] = header.aggregation.tau;
  root["aggregation"] = aggregation;
  root["iterations"] = solution.iterations;
  root["residual"] = solution.residual;
  // JSON has no infinity: null says that nothing bounds the distance (no sweep, or no contraction).
  if (std::isfinite(solution.error_bound)) root["error_bound"] = solution.error_bound;
  else root["error_bound"] = nullptr;
  root["converged"] = solution.converged;
  ordered_json states = ordered_json::array();
  for (Index s = 0; s < m.num_states(); ++s) {
    ordered_json state;
    state["name"] = m.state_names[s];
    state["V"] = solution.v[s];
    state["persistently_safe"] = solution.v[s] <= 0.0;
    if (header.exact) {
      state["exact_safe"] = header.exact->safe_state[s] != 0;
      if (!header.exact->safe_state[s]) state["steps_to_violation"] = header.exact->state_steps[s];
    }
    ordered_json choices = ordered_json::array();
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
      ordered_json choice{{"action", m.action_name(c)},
                          {"Q", solution.q[c]},
                          {"safe", solution.q[c] <= 0.0},
                          {"certain", verdict_certain(solution.q[c], solution.error_bound)}};
      if (header.seen) choice["in_data"] = (*header.seen)[c] != 0;
      if (header.exact) {
        choice["exact_safe"] = header.exact->safe_choice[c] != 0;
        if (!header.exact->safe_choice[c]) choice["steps_to_violation"] = header.exact->choice_steps[c];
      }
      choices.push_back(std::move(choice));
    }
    state["choices"] = std::move(choices);
    states.push_back(std::move(state));
  }
  root["states"] = std::move(states);
  // The checksum covers every byte before its own member, so a truncated or altered file is refused.
  std::string text = root.dump(1);
  text.pop_back();  // the closing brace
  while (!text.empty() && text.back() == '\n') text.pop_back();
  out << text << solution_checksum_member(text) << "\n}\n";
}

std::string solution_checksum_member(std::string_view before) {
  boost::crc_32_type crc;
  crc.process_bytes(before.data(), before.size());
  return fmt::format(",\n \"checksum\": \"crc32:{:08x}\"", crc.checksum());
}

std::vector<double> read_solution_q(const Model& m, const std::string& path) {
  return parse_solution_q(m, read_text_file(path), path);
}

std::vector<double> parse_solution_q(const Model& m, const std::string& text, const std::string& path) {
  using nlohmann::json;
  json root;
  // Files written before the checksum have none and are read as they are.
  if (const auto at = text.rfind(",\n \"checksum\": \"crc32:"); at != std::string::npos) {
    const std::string expected = solution_checksum_member(std::string_view(text).substr(0, at));
    if (text.compare(at, expected.size(), expected) != 0)
      throw InputError(path, "checksum", "does not match the contents: the file is damaged or was edited");
  } else if (text.find("\"checksum\"") != std::string::npos) {
    throw InputError(path, "checksum", "malformed checksum member");
  }
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(path, fmt::format("byte {}", e.byte), "invalid JSON");
  } catch (const json::exception& e) {  // a number too large for a double, say (found by fuzzing)
    throw InputError(path, "", fmt::format("invalid JSON ({})", e.what()));
  }
  // A member's text, empty where it is missing or not a string (json::value would throw type_error on
  // `"format": 315`: found by fuzzing).
  const auto text_of = [](const json& object, const char* key) {
    const auto it = object.find(key);
    return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  if (!root.is_object() || text_of(root, "format") != "gdcbf-solution/1")
    throw InputError(path, "format", "not a gdcbf-solution/1 file");
  const json* states = root.contains("states") ? &root["states"] : nullptr;
  if (!states || !states->is_array()) throw InputError(path, "states", "expected an array of states");
  if (states->size() != m.num_states())
    throw InputError(path, "states", fmt::format("has {} states, the model {}", states->size(), m.num_states()));
  std::vector<double> q(m.num_choices());
  for (Index s = 0; s < m.num_states(); ++s) {
    const json& state = (*states)[s];
    const std::string where = fmt::format("states[{}]", s);
    if (!state.is_object() || text_of(state, "name") != m.state_names[s])
      throw InputError(path, where + ".name", fmt::format("expected the model's state '{}'", m.state_names[s]));
    const json* choices = state.contains("choices") ? &state["choices"] : nullptr;
    const std::size_t k = m.end_choice(s) - m.first_choice(s);
    if (!choices || !choices->is_array() || choices->size() != k)
      throw InputError(path, where + ".choices", fmt::format("expected {} choices, as in the model", k));
    for (std::size_t j = 0; j < k; ++j) {
      const json& choice = (*choices)[j];
      const std::string at = fmt::format("{}.choices[{}].Q", where, j);
      if (!choice.is_object() || !choice.contains("Q") || !choice["Q"].is_number())
        throw InputError(path, at, "expected a number");
      q[m.first_choice(s) + j] = choice["Q"].get<double>();
      if (!std::isfinite(q[m.first_choice(s) + j])) throw InputError(path, at, "expected a finite number");
    }
  }
  return q;
}

}  // namespace gdcbf::tabular
