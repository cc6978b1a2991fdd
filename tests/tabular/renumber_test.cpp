// Renumbering states moves values in memory, never changes them: Jacobi fixed points and exact safe
// sets are the same, bit for bit, in any order.
#include "gdcbf/core/psi.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/renumber.hpp"
#include "gdcbf/tabular/solve_pipeline.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

#include <algorithm>

using namespace gdcbf;
using namespace gdcbf::tabular;

TEST_CASE("breadth-first order lists every state once, initial states first") {
  const Model m = generate("gen:grid:20x15:slip=0.1:walls=0.2:seed=5");
  const auto order = breadth_first_order(m);
  REQUIRE(order.size() == m.num_states());
  std::vector<Index> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (Index k = 0; k < sorted.size(); ++k) CHECK(sorted[k] == k);
  CHECK(m.initial[order[0]] == 1);
}

TEST_CASE("solutions and exact safe sets do not depend on the state order") {
  const std::uint64_t seed = 77;
  test::Cases cases("renumbering invariance", seed);
  for (std::size_t k = 0; k < 60; ++k) {
    const Model m = k % 2 ? generate(fmt::format("gen:grid:{}x{}:slip=0.2:hazards=0.15:seed={}", 3 + k % 7, 2 + k % 5, k))
                          : generate(fmt::format("gen:random:{}:actions=3:branching=3:unsafe=0.2:seed={}", 5 + k, seed + k));
    const Smooth psi{0.95};
    SolveOptions options;
    options.tol = 1e-12;
    const Solution reference = solve(m, psi, options);
    const ExactSafeSet exact = compute_exact_safe_set(m);
    for (const auto& order : {breadth_first_order(m), shuffled_order(m.num_states(), seed + k)}) {
      const Renumbering r = renumber_states(m, order);
      const Solution back = restore_order(r, solve(r.model, psi, options));
      cases.expect(back.q == reference.q, k, "Jacobi Q differs after renumbering");
      cases.expect(back.v == reference.v, k, "V differs after renumbering");
      cases.expect(back.iterations == reference.iterations, k, "iteration count differs");
      const ExactSafeSet renumbered = compute_exact_safe_set(r.model);
      for (Index c = 0; c < r.old_choice.size(); ++c) {
        cases.expect(renumbered.safe_choice[c] == exact.safe_choice[r.old_choice[c]], k, "exact verdict of choice {}", c);
        cases.expect(renumbered.choice_steps[c] == exact.choice_steps[r.old_choice[c]], k, "steps of choice {}", c);
      }
    }
  }
}

TEST_CASE("an order that misses or repeats a state is refused") {
  const Model m = corridor(3);
  CHECK_THROWS_AS(renumber_states(m, std::vector<Index>{0, 1}), std::invalid_argument);
  CHECK_THROWS_AS(renumber_states(m, std::vector<Index>{0, 1, 1}), std::invalid_argument);
  CHECK_THROWS_AS(renumber_states(m, std::vector<Index>{0, 1, 7}), std::invalid_argument);
}

// solve_model (the pipeline of `gdcbf solve`): restriction, breadth-first order and a warm start give,
// mapped back, exactly what the steps give by hand.
TEST_CASE("the solve pipeline equals restricting, renumbering and warm-starting by hand") {
  const Model m = generate("gen:grid:6x5:slip=0.2:hazards=0.2:seed=3");
  std::vector<TransitionSample> samples;
  for (Index c = 0; c < m.num_choices(); c += 2) samples.push_back({c, m.successor[m.first_transition(c)]});
  const BuiltinPsi psi = Smooth{0.9};
  SolveOptions options;
  options.tol = 1e-12;
  const Solution warm = solve(m, psi, options);
  PipelineOptions pipeline;
  pipeline.dataset = samples;
  pipeline.breadth_first = true;
  pipeline.q0 = warm.q;
  const PipelineResult piped = solve_model(m, psi, pipeline, options);
  REQUIRE(piped.restricted);

  const RestrictedModel r = restrict_to_dataset(m, samples);
  const Renumbering order = renumber_states(r.model, breadth_first_order(r.model));
  SolveOptions by_hand = options;
  std::vector<double> q0;
  for (Index k : r.original) q0.push_back(warm.q[k]);
  std::vector<double> q0_ordered;
  for (Index k : order.old_choice) q0_ordered.push_back(q0[k]);
  by_hand.q0 = q0_ordered;
  const Solution expected = expand_solution(m, r, restore_order(order, solve(order.model, psi, by_hand)));
  CHECK(piped.solution.q == expected.q);
  CHECK(piped.solution.v == expected.v);
  CHECK(piped.solution.iterations == expected.iterations);
  pipeline.q0 = std::vector<double>(2, 0.0);
  CHECK_THROWS_AS(solve_model(m, psi, pipeline, options), InputError);
}
