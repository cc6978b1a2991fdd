#include "gdcbf/tabular/reward_critic.hpp"

#include "gdcbf/core/error_bound.hpp"
#include "gdcbf/core/targets.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gdcbf::tabular {
namespace {

constexpr double minus_infinity = -std::numeric_limits<double>::infinity();

// Jacobi value iteration of Q(c) = target(c, E_{s'} V(s')), V(s) = max over the allowed choices of s.
// `term_scale` bounds the size of what a target adds to g E V_r(s') (for the error bound's rounding).
template <class Target, class Allowed>
RewardSolution iterate(const Model& m, double gamma, double term_scale, const RewardOptions& options, Target&& target,
                       Allowed&& allowed) {
  RewardSolution r;
  r.q.assign(m.num_choices(), 0.0);
  r.v.assign(m.num_states(), 0.0);
  std::vector<double> v_next(m.num_states());
  while (r.iterations < options.max_iter) {
    double residual = 0.0;
    for (Index c = 0; c < m.num_choices(); ++c) {
      if (!allowed(c)) {
        r.q[c] = minus_infinity;
        continue;
      }
      double expected = 0.0;
      for (Index t = m.first_transition(c); t < m.end_transition(c); ++t) expected += m.probability[t] * r.v[m.successor[t]];
      const double updated = target(c, expected);
      residual = std::max(residual, std::abs(updated - r.q[c]));
      r.q[c] = updated;
    }
    for (Index s = 0; s < m.num_states(); ++s) {
      double best = minus_infinity;
      for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) best = std::max(best, r.q[c]);
      v_next[s] = best;
    }
    r.v.swap(v_next);
    ++r.iterations;
    r.residual = residual;
    if (residual <= options.tol) {
      r.converged = true;
      break;
    }
  }
  // One application combines a reward (or Eq. 12's floor r_min/(1-g) - Q_h, at most |r_min|/(1-g) +
  // |Q_h| in size) with an expectation over a choice's successors.
  // Choices outside the allowed set hold -infinity: the scale is that of the finite values.
  double q_max = 0;
  for (double q : r.q)
    if (std::isfinite(q)) q_max = std::max(q_max, std::abs(q));
  r.error_bound = fixed_point_error_bound(gamma, r.residual, r.iterations,
                                          application_rounding(term_scale, q_max + r.residual, m.max_successors()));
  return r;
}

}  // namespace

double minimum_reward(const Model& m) { return *std::min_element(m.reward.begin(), m.reward.end()); }

RewardSolution solve_reward_critic(const Model& m, RewardTarget kind, std::span<const double> q_h,
                                   const RewardOptions& options) {
  const RewardTargets targets{m.gamma, minimum_reward(m)};
  const auto all = [](Index) { return true; };
  const double r_scale = max_magnitude(m.reward);
  if (kind != RewardTarget::safety_aware)
    return iterate(m, m.gamma, r_scale, options, [&](Index c, double ev) { return targets.standard(m.reward[c], ev); }, all);
  check_per_choice(m, q_h.size(), "reward critic", "q_h");
  // Eq. 12: once Q_h(s,a) > 0 the target no longer depends on V_r, so no reward flows through it.
  return iterate(m, m.gamma, r_scale + std::abs(targets.value_floor()) + max_magnitude(q_h), options,
                 [&](Index c, double ev) { return targets.safety_aware(m.reward[c], ev, q_h[c]); }, all);
}

RewardSolution solve_safe_reward(const Model& m, const ExactSafeSet& safe, const RewardOptions& options) {
  const RewardTargets targets{m.gamma, minimum_reward(m)};
  return iterate(
      m, m.gamma, max_magnitude(m.reward), options, [&](Index c, double ev) { return targets.standard(m.reward[c], ev); },
      [&](Index c) { return safe.safe_choice[c] != 0; });
}

Index greedy_choice(const Model& m, std::span<const double> q_r, Index s) {
  Index best = m.first_choice(s);
  for (Index c = best + 1; c < m.end_choice(s); ++c)
    if (q_r[c] > q_r[best]) best = c;
  return best;
}

Leakage measure_leakage(const Model& m, const ExactSafeSet& safe, const RewardSolution& standard,
                        const RewardSolution& safety_aware, const RewardSolution& best_safe) {
  Leakage l;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  l.standard_excess.assign(m.num_states(), nan);
  l.safety_aware_excess.assign(m.num_states(), nan);
  for (Index s = 0; s < m.num_states(); ++s) {
    if (!safe.safe_state[s]) continue;
    l.standard_excess[s] = standard.v[s] - best_safe.v[s];
    l.safety_aware_excess[s] = safety_aware.v[s] - best_safe.v[s];
    l.max_standard_excess = std::max(l.max_standard_excess, l.standard_excess[s]);
    l.max_safety_aware_excess = std::max(l.max_safety_aware_excess, l.safety_aware_excess[s]);
    l.states_where_standard_prefers_unsafe += !safe.safe_choice[greedy_choice(m, standard.q, s)];
    l.states_where_safety_aware_prefers_unsafe += !safe.safe_choice[greedy_choice(m, safety_aware.q, s)];
  }
  return l;
}

}  // namespace gdcbf::tabular
