#include "gdcbf/tabular/solution_json.hpp"

#include "gdcbf/tabular/file_io.hpp"
#include "gdcbf/core/input_error.hpp"
#include "json_stream.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <zlib.h>

#include <cmath>
#include <ostream>

namespace gdcbf::tabular {

namespace {

// The checksum member's value, as the writer puts it and the reader expects it.
std::string crc_label(uLong crc) { return fmt::format("crc32:{:08x}", crc); }

}  // namespace

std::string to_string(Aggregation::Kind kind) {
  switch (kind) {
    case Aggregation::Kind::max: return "max";
    case Aggregation::Kind::expectile: return "expectile";
    case Aggregation::Kind::quantile: return "quantile";
  }
  return "?";
}

// Streamed (detail::JsonStream): the 1e6-state gridworld's solution is 760 MB, which as a tree took
// 15.5 s and several GB; the stream writes the same bytes.
void write_solution_json(const Model& m, const Solution& solution, const SolutionHeader& header, std::ostream& out) {
  detail::JsonStream json(out);
  json.begin_object();
  json.key("format").value("gdcbf-solution/1");
  json.key("model").value(m.name);
  json.key("psi").value(header.psi);
  json.key("gamma").value(header.gamma);
  json.key("aggregation").begin_object();
  json.key("kind").value(to_string(header.aggregation.kind));
  if (header.aggregation.kind != Aggregation::Kind::max) json.key("tau").value(header.aggregation.tau);
  json.end_object();
  json.key("iterations").value(static_cast<std::uint64_t>(solution.iterations));
  json.key("residual").value(solution.residual);
  // JSON has no infinity: null says that nothing bounds the distance (no sweep, or no contraction).
  json.key("error_bound").value(solution.error_bound);
  json.key("converged").value(solution.converged);
  json.key("states").begin_array();
  std::string default_name;
  for (Index s = 0; s < m.num_states(); ++s) {
    json.begin_object();
    json.key("name").value(m.state_names.view(s, default_name));
    json.key("V").value(solution.v[s]);
    json.key("persistently_safe").value(solution.v[s] <= 0.0);
    if (header.exact) {
      json.key("exact_safe").value(header.exact->safe_state[s] != 0);
      if (!header.exact->safe_state[s]) json.key("steps_to_violation").value(header.exact->state_steps[s]);
    }
    json.key("choices").begin_array();
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
      json.begin_object();
      json.key("action").value(m.action_name(c));
      json.key("Q").value(solution.q[c]);
      json.key("safe").value(solution.q[c] <= 0.0);
      json.key("certain").value(verdict_certain(solution.q[c], solution.error_bound));
      if (header.seen) json.key("in_data").value((*header.seen)[c] != 0);
      if (header.exact) {
        json.key("exact_safe").value(header.exact->safe_choice[c] != 0);
        if (!header.exact->safe_choice[c]) json.key("steps_to_violation").value(header.exact->choice_steps[c]);
      }
      json.end_object();
    }
    json.end_array();
    json.end_object();
  }
  json.end_array();
  // The checksum covers every byte before its own member, so a truncated or altered file is refused.
  const std::uint32_t crc = json.checksum();
  json.key("checksum").value(crc_label(crc));
  json.end_object();
  json.raw("\n");
  json.flush();
}

std::string solution_checksum_member(std::string_view before) {
  const uLong crc = crc32_z(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(before.data()), before.size());
  return fmt::format(",\n \"checksum\": \"{}\"", crc_label(crc));
}

std::vector<double> read_solution_q(const Model& m, const std::string& path) {
  return parse_solution_q(m, FileText(path).text(), path);
}

std::vector<double> parse_solution_q(const Model& m, std::string_view text, const std::string& path) {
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
