// The graph-exact safe set against brute force: the greatest forward-invariant safe set is the union of
// all sets of pairs with h <= 0 whose every successor keeps a pair of the set. Exhaustive over every
// MDP with up to 3 states, 1 or 2 actions per state, 1 or 2 successors per action and h in {-1, 1};
// random over larger ones. Steps to violation are checked against their recursive definition.
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/tabular/model_builder.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

using namespace gdcbf::tabular;

namespace {

bool same_result(const ExactSafeSet& a, const ExactSafeSet& b) {
  return a.safe_choice == b.safe_choice && a.safe_state == b.safe_state && a.choice_steps == b.choice_steps &&
         a.state_steps == b.state_steps && a.num_safe_choices == b.num_safe_choices && a.num_safe_states == b.num_safe_states;
}

// The search sweeps forward while sweeping pays, then follows predecessors: the result must not depend
// on where it switches, from the predecessor search alone to sweeps to the fixed point.
bool same_wherever_it_switches(const Model& m, const ExactSafeSet& e) {
  for (std::uint32_t sweeps : {0u, 1u, 2u, 3u, ExactSafeSet::never})
    if (!same_result(e, detail::compute_exact_safe_set_after_sweeps(m, sweeps))) return false;
  return true;
}

// The union of all forward-invariant subsets of {c : h(c) <= 0}, by enumerating every subset.
std::vector<std::uint8_t> brute_force_safe_choices(const Model& m) {
  const Index nc = static_cast<Index>(m.num_choices());
  std::vector<std::uint8_t> result(nc, 0);
  for (std::uint32_t set = 0; set < (1u << nc); ++set) {
    const auto in = [&](Index c) { return (set >> c) & 1u; };
    bool invariant = true;
    for (Index c = 0; c < nc && invariant; ++c) {
      if (!in(c)) continue;
      if (m.h[c] > 0) invariant = false;
      for (Index s2 : m.successors(c)) {
        bool keeps = false;
        for (Index c2 = m.first_choice(s2); c2 < m.end_choice(s2); ++c2) keeps = keeps || in(c2);
        invariant = invariant && keeps;
      }
    }
    if (invariant)
      for (Index c = 0; c < nc; ++c) result[c] |= in(c);
  }
  return result;
}

// Steps by their definition: 0 where h > 0; else 1 + min over doomed successors of the state's steps,
// a state's steps being the max over its choices. Computed as a least fixed point by iteration.
void check_steps(const Model& m, const ExactSafeSet& e, gdcbf::test::Cases& cases, std::size_t case_index) {
  for (Index c = 0; c < m.num_choices(); ++c) {
    if (e.safe_choice[c]) {
      cases.expect(e.choice_steps[c] == ExactSafeSet::never, case_index, "safe choice {} has steps", c);
      continue;
    }
    std::uint32_t expected = 0;
    if (m.h[c] <= 0) {
      expected = ExactSafeSet::never;
      for (Index s2 : m.successors(c))
        if (!e.safe_state[s2]) expected = std::min(expected, e.state_steps[s2] + 1);
    }
    cases.expect(e.choice_steps[c] == expected, case_index, "choice {} steps {} expected {}", c, e.choice_steps[c], expected);
  }
  for (Index s = 0; s < m.num_states(); ++s) {
    if (e.safe_state[s]) continue;
    std::uint32_t most = 0;
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) most = std::max(most, e.choice_steps[c]);
    cases.expect(e.state_steps[s] == most, case_index, "state {} steps {} expected {}", s, e.state_steps[s], most);
  }
}

// Odometer over every small model: per state 1 or 2 choices, per choice h in {-1, 1} and a successor set
// of 1 or 2 distinct states.
struct SmallModels {
  Index n;
  std::vector<std::vector<Index>> successor_sets;
  explicit SmallModels(Index states) : n(states) {
    for (Index a = 0; a < n; ++a) successor_sets.push_back({a});
    for (Index a = 0; a < n; ++a)
      for (Index b = a + 1; b < n; ++b) successor_sets.push_back({a, b});
  }
  std::size_t options_per_choice() const { return 2 * successor_sets.size(); }
  Model build(const std::vector<Index>& actions, const std::vector<std::size_t>& choice_codes) const {
    ModelBuilder b("small", 0.9);
    std::size_t k = 0;
    for (Index s = 0; s < n; ++s) {
      b.add_state("");
      for (Index a = 0; a < actions[s]; ++a, ++k) {
        const std::size_t code = choice_codes[k];
        b.add_choice(a == 0 ? "a" : "b", 0, 0, code % 2 ? 1.0 : -1.0);
        const auto& set = successor_sets[code / 2];
        for (Index t : set) b.add_successor(t, 1.0 / double(set.size()));
      }
    }
    return b.finish();
  }
};

}  // namespace

TEST_CASE("the exact safe set equals brute force on every MDP with up to 3 states, 2 actions, 2 successors") {
  gdcbf::test::Cases cases("exact safe set = brute force (exhaustive)", 0);
  std::size_t models = 0;
  for (Index n = 1; n <= 3; ++n) {
    const SmallModels small(n);
    for (std::uint32_t action_mask = 0; action_mask < (1u << n); ++action_mask) {
      std::vector<Index> actions(n);
      std::size_t choices = 0;
      for (Index s = 0; s < n; ++s) choices += actions[s] = 1 + ((action_mask >> s) & 1u);
      std::vector<std::size_t> codes(choices, 0);
      while (true) {
        const Model m = small.build(actions, codes);
        const ExactSafeSet e = compute_exact_safe_set(m);
        const auto expected = brute_force_safe_choices(m);
        cases.expect(std::equal(expected.begin(), expected.end(), e.safe_choice.begin()), models,
                     "n={} actions mask {} differs from brute force", n, action_mask);
        check_steps(m, e, cases, models);
        if (models % 16 == 0) {  // states with one choice and with two, side by side in the slots
          cases.expect(same_result(e, detail::compute_exact_safe_set_wide(m)), models, "8-byte slots differ (n={})", n);
          cases.expect(same_wherever_it_switches(m, e), models, "the switch from sweeps to predecessors changes the result (n={})", n);
        }
        ++models;
        std::size_t i = 0;
        while (i < choices && ++codes[i] == small.options_per_choice()) codes[i++] = 0;
        if (i == choices) break;
      }
    }
  }
  MESSAGE("models checked: " << models);
  CHECK(cases.failures() == 0);
  CHECK(models > 1000000);
}

TEST_CASE("the exact safe set equals brute force on random models with up to 16 choices") {
  const std::uint64_t seed = 99;
  gdcbf::test::Draw draw(seed);
  gdcbf::test::Cases cases("exact safe set = brute force (random)", seed);
  for (std::size_t i = 0; i < 300; ++i) {
    RandomMdpSpec spec;
    spec.states = 2 + Index(draw.index(7));
    spec.actions = 1 + Index(draw.index(2));
    spec.branching = 1 + Index(draw.index(std::min<std::size_t>(3, spec.states)));
    spec.unsafe = draw.uniform(0.05, 0.5);
    spec.seed = draw.engine()();
    if (spec.states * spec.actions > 16) continue;
    const Model m = random_mdp(spec);
    const ExactSafeSet e = compute_exact_safe_set(m);
    const auto expected = brute_force_safe_choices(m);
    cases.expect(std::equal(expected.begin(), expected.end(), e.safe_choice.begin()), i, "random model differs (seed {})",
                 spec.seed);
    check_steps(m, e, cases, i);
    cases.expect(same_result(e, detail::compute_exact_safe_set_wide(m)), i, "8-byte slots differ (seed {})", spec.seed);
    cases.expect(same_wherever_it_switches(m, e), i, "the switch from sweeps to predecessors changes the result (seed {})", spec.seed);
  }
}

// Models of 2^20 transitions and more build their predecessor rows on two threads. What comes out must
// be the greatest invariant set: every safe choice keeps to safe states (invariance), and every doomed
// choice has steps that satisfy their recursive definition, which ends at h > 0 (so no invariant set
// can hold it).
TEST_CASE("on models large enough for two threads the safe set is invariant and every doomed pair has its steps") {
  gdcbf::test::Cases cases("exact safe set on large models", 7);
  for (std::size_t i = 0; i < 2; ++i) {
    RandomMdpSpec spec;
    spec.states = 140000;
    spec.actions = 2;
    spec.branching = 4;
    spec.unsafe = i == 0 ? 0.05 : 0.1;  // most states safe, then none (the doom spreads over the whole graph)
    spec.seed = 7 + i;
    const Model m = random_mdp(spec);
    REQUIRE(m.num_transitions() >= (std::size_t(1) << 20));
    const ExactSafeSet e = compute_exact_safe_set(m);
    for (Index c = 0; c < m.num_choices(); ++c)
      if (e.safe_choice[c])
        for (Index s2 : m.successors(c)) cases.expect(e.safe_state[s2] == 1, i, "safe choice {} reaches doomed state {}", c, s2);
    cases.expect((i == 0) == (e.num_safe_states > 0) && e.num_safe_states < m.num_states(), i,
                 "{} of {} states safe: not the case this test is for", e.num_safe_states, m.num_states());
    check_steps(m, e, cases, i);
    cases.expect(same_result(e, detail::compute_exact_safe_set_wide(m)), i, "8-byte slots differ");
    cases.expect(same_wherever_it_switches(m, e), i, "the switch from sweeps to predecessors changes the result");
  }
}

TEST_CASE("a corridor's doomed cells count their steps to the hazard") {
  // c0 c1 c2 c3 H : with slip, "left" may stay put, but never moves right, so all but H are safe.
  const ExactSafeSet e = compute_exact_safe_set(corridor(5, 0.2));
  CHECK(e.num_safe_states == 4);
  CHECK(e.state_steps[4] == 0);
  // Right from c3 can reach the hazard in one step: doomed choice, 1 step.
  CHECK(e.safe_choice[2 * 3 + 1] == 0);
  CHECK(e.choice_steps[2 * 3 + 1] == 1);
}

TEST_CASE("a slippery gridworld keeps only what no slip can push into a hazard") {
  // . . .
  // . H .     slip 0.3: any free cell beside H can be pushed into it; corners need two pushes but
  // . . G     a choice is doomed if one successor is doomed, so everything but G falls.
  GridSpec g = parse_grid_map("S..\n.H.\n..G\n", "map");
  g.slip = 0.3;
  const Model m = grid_world(g);
  const ExactSafeSet e = compute_exact_safe_set(m);
  CHECK(e.num_safe_states == 1);
  CHECK(e.safe_state[m.num_states() - 1] == 1);
  g.slip = 0.0;
  const ExactSafeSet calm = compute_exact_safe_set(grid_world(g));
  CHECK(calm.num_safe_states == 8);
}
