// The exact reward critics on the leakage example, whose values follow by hand (gamma 0.9):
//   s0 --a_s (r 0.5)--> safe_region (stay: r 0.5)      s0 --a_u (r 1)--> risky_region (stay: r 2, cost 1)
//   standard:  V(safe) = 0.5 / 0.1 = 5, V(risky) = 2 / 0.1 = 20, Q(s0,a_s) = 5, Q(s0,a_u) = 1 + 0.9 * 20 = 19
//   Eq. 12 with the smooth Q_h* (Q_h(s0,a_u) = 0.8, Q_h(risky) = 1, r_min = 0.5, floor 5):
//              Q(risky) = 5 - 1 = 4, Q(s0,a_u) = 5 - 0.8 = 4.2, Q(s0,a_s) = Q(safe) = 5
//   best safe: 5 at s0 and safe_region (by a_s and stay), none at risky_region
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/reward_critic.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>

using namespace gdcbf;
using namespace gdcbf::tabular;

namespace {

// |computed - exact| within the critic's own error bound, plus 4 ulps of the value for the reference.
void check_values(const RewardSolution& r, std::array<double, 4> q) {
  REQUIRE(r.converged);
  CHECK(r.error_bound < 1e-9);
  for (int c = 0; c < 4; ++c) {
    INFO("choice " << c << ": " << r.q[c] << " against " << q[c] << ", bound " << r.error_bound);
    CHECK(std::abs(r.q[c] - q[c]) <= r.error_bound + 4 * std::numeric_limits<double>::epsilon() * std::abs(q[c]));
  }
}

SolveOptions tight() {
  SolveOptions o;
  o.tol = 1e-14;
  return o;
}

}  // namespace

TEST_CASE("the standard and Eq. 12 reward critics reach their hand-computed values") {
  const Model m = leakage_example(0.9);
  CHECK(minimum_reward(m) == 0.5);
  const Solution q_h = solve(m, Smooth{0.9}, tight());
  check_values(solve_reward_critic(m, RewardTarget::standard, {}, {1e-12}), {5.0, 19.0, 5.0, 20.0});
  check_values(solve_reward_critic(m, RewardTarget::safety_aware, q_h.q, {1e-12}), {5.0, 4.2, 5.0, 4.0});
  const RewardSolution best = solve_safe_reward(m, compute_exact_safe_set(m), {1e-12});
  CHECK(best.v[0] == doctest::Approx(5.0).epsilon(1e-9));
  CHECK(best.v[1] == doctest::Approx(5.0).epsilon(1e-9));
  CHECK(best.v[2] == -std::numeric_limits<double>::infinity());
  CHECK(best.q[1] == -std::numeric_limits<double>::infinity());  // a_u is not an exact-safe choice
}

TEST_CASE("the leakage measure: the standard critic promises 14 beyond the safe best at s0, Eq. 12 nothing") {
  const Model m = leakage_example(0.9);
  const ExactSafeSet safe = compute_exact_safe_set(m);
  const Solution q_h = solve(m, Smooth{0.9}, tight());
  const RewardSolution standard = solve_reward_critic(m, RewardTarget::standard, {}, {1e-12});
  const RewardSolution aware = solve_reward_critic(m, RewardTarget::safety_aware, q_h.q, {1e-12});
  const RewardSolution best = solve_safe_reward(m, safe, {1e-12});
  const Leakage l = measure_leakage(m, safe, standard, aware, best);
  CHECK(l.standard_excess[0] == doctest::Approx(14.0).epsilon(1e-9));
  CHECK(std::abs(l.standard_excess[1]) <= 1e-9);
  CHECK(std::isnan(l.standard_excess[2]));  // outside the exact safe set no safe value exists
  CHECK(std::abs(l.safety_aware_excess[0]) <= 1e-9);
  CHECK(std::isnan(l.safety_aware_excess[2]));
  CHECK(l.max_standard_excess == doctest::Approx(14.0).epsilon(1e-9));
  CHECK(l.max_safety_aware_excess <= 1e-9);
  CHECK(l.states_where_standard_prefers_unsafe == 1);
  CHECK(l.states_where_safety_aware_prefers_unsafe == 0);
  CHECK(greedy_choice(m, standard.q, 0) == 1);
  CHECK(greedy_choice(m, aware.q, 0) == 0);
}

TEST_CASE("the reward critic's bound follows the shared rule: none before a sweep, Q_h of the wrong size refused") {
  const Model m = leakage_example(0.9);
  const RewardSolution none = solve_reward_critic(m, RewardTarget::standard, {}, {1e-12, 0});
  CHECK(none.iterations == 0);
  CHECK(std::isinf(none.error_bound));
  const RewardSolution loose = solve_reward_critic(m, RewardTarget::standard, {}, {1e-2});
  CHECK(loose.error_bound >= 0.9 / 0.1 * loose.residual);
  CHECK(std::abs(loose.q[3] - 20.0) <= loose.error_bound);
  const std::vector<double> short_q_h(3, 0.0);
  CHECK_THROWS_WITH_AS(solve_reward_critic(m, RewardTarget::safety_aware, short_q_h),
                       "reward critic: q_h: has 3 values, the model 4 choices (one value per choice)", InputError);
}
