// The streamed gdcbf-solution/1 writer against the whole-tree document it replaced (kept here as the
// reference, as the writer built it with nlohmann-json): byte for byte on random models, solutions
// with tiny, huge, signed-zero and non-finite values, names that need escaping, and every optional
// part of the header; and the document is one nlohmann would lay out the same way.
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/tabular/solution_json.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <sstream>

namespace {

using namespace gdcbf;
using namespace gdcbf::tabular;

std::string tree_document(const Model& m, const Solution& solution, const SolutionHeader& header) {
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
  std::string text = root.dump(1);
  text.pop_back();
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text + solution_checksum_member(text) + "\n}\n";
}

std::string streamed(const Model& m, const Solution& solution, const SolutionHeader& header) {
  std::ostringstream out;
  write_solution_json(m, solution, header, out);
  return out.str();
}

double drawn_value(test::Draw& draw) {
  switch (draw.index(12)) {
    case 0: return -0.0;
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return std::numeric_limits<double>::denorm_min();
    default: return draw.value();
  }
}

}  // namespace

TEST_CASE("the streamed solution is byte for byte the whole-tree document") {
  const std::uint64_t seed = 20261217;
  test::Draw draw(seed);
  test::Cases cases("streamed == tree", seed);
  const char* names[] = {"plain", "quote\"d", "back\\slash", "tab\there", "new\nline", "\x01ctl", "ünï", "(3,0,true)", ""};
  for (std::size_t k = 0; k < 150; ++k) {
    const std::size_t states = 3 + draw.index(10);
    const Model base = generate(fmt::format("gen:random:{}:actions={}:branching={}:unsafe=0.3:seed={}", states,
                                            1 + draw.index(3), 1 + draw.index(3), k + 1));
    Model m = base;
    for (Index s = 0; s < m.num_states(); ++s)
      if (draw.index(3) == 0) m.state_names.set(s, names[draw.index(std::size(names))]);
    if (draw.coin()) m.name = names[draw.index(std::size(names))];
    for (auto& action : m.action_names)
      if (draw.index(3) == 0) action = names[draw.index(std::size(names))];
    Solution solution;
    for (std::size_t c = 0; c < m.num_choices(); ++c) solution.q.push_back(drawn_value(draw));
    for (std::size_t s = 0; s < m.num_states(); ++s) solution.v.push_back(drawn_value(draw));
    solution.iterations = draw.index(1000000);
    solution.residual = drawn_value(draw);
    solution.error_bound = draw.coin() ? std::numeric_limits<double>::infinity() : std::abs(draw.value());
    solution.converged = draw.coin();
    const ExactSafeSet exact = compute_exact_safe_set(m);
    std::vector<std::uint8_t> seen(m.num_choices());
    for (auto& flag : seen) flag = draw.coin();
    SolutionHeader header{draw.coin() ? "smooth" : "max\"imum", drawn_value(draw),
                          draw.coin() ? Aggregation::max() : Aggregation::expectile(draw.uniform(0.5, 1.0)),
                          draw.coin() ? &exact : nullptr, draw.coin() ? &seen : nullptr};
    const std::string text = streamed(m, solution, header);
    const std::string reference = tree_document(m, solution, header);
    cases.expect(text == reference, k, "{} bytes streamed, {} in the tree document; first difference at byte {}",
                 text.size(), reference.size(),
                 std::mismatch(text.begin(), text.end(), reference.begin(), reference.end()).first - text.begin());
  }
}

TEST_CASE("a solution larger than the writer's 1 MiB block is the same document, and it reads back") {
  const Model m = generate("gen:grid:60x60:slip=0.1:hazards=0.1:seed=3");
  const Solution solution = solve(m, Smooth{m.gamma});
  const ExactSafeSet exact = compute_exact_safe_set(m);
  const SolutionHeader header{"smooth", m.gamma, Aggregation::max(), &exact, nullptr};
  const std::string text = streamed(m, solution, header);
  REQUIRE(text.size() > (2u << 20));
  CHECK(text == tree_document(m, solution, header));
  CHECK(parse_solution_q(m, text, "big.json") == solution.q);
}
