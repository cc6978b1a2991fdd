// The reward side of the exact engine: value iteration of the reward critic with the standard target
// r + g E V_r(s') and with the safety-aware target of Eq. 12 given the safety fixed point Q_h*, and the
// leakage measure: what each critic promises at a state against the best value achievable while
// staying in the exact safe set.
#pragma once

#include "gdcbf/core/targets.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/model.hpp"

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace gdcbf::tabular {

// The reward critic's target (core/targets.hpp); extraction_only learns the standard one.
using RewardTarget = RewardTargetMode;

struct RewardSolution {
  std::vector<double> q;  // per choice
  std::vector<double> v;  // per state, max_a Q_r(s,a)
  std::size_t iterations = 0;
  double residual = 0.0;
  // |Q_r - Q_r*| <= error_bound, rounding included (core/error_bound.hpp); infinite after no sweep.
  double error_bound = std::numeric_limits<double>::infinity();
  bool converged = false;
};

struct RewardOptions {
  double tol = 1e-10;
  std::size_t max_iter = 1000000;
};

// r_min for Eq. 12: the smallest reward of any choice (the dataset's minimum, for a model).
double minimum_reward(const Model& model);

// `q_h` (per choice) is only read for the safety-aware target; a size other than the choice count is
// an InputError.
RewardSolution solve_reward_critic(const Model& model, RewardTarget target, std::span<const double> q_h,
                                   const RewardOptions& options = {});

// The best discounted reward from each state using only exact-safe choices (whose successors are all
// safe states); -infinity at states outside the exact safe set.
RewardSolution solve_safe_reward(const Model& model, const ExactSafeSet& safe, const RewardOptions& options = {});

struct Leakage {
  // Per state: V_r of the critic minus the best safe value (0 where the critic is honest); NaN outside
  // the exact safe set, where no safe value exists.
  std::vector<double> standard_excess, safety_aware_excess;
  double max_standard_excess = 0.0, max_safety_aware_excess = 0.0;
  std::size_t states_where_standard_prefers_unsafe = 0, states_where_safety_aware_prefers_unsafe = 0;
};

// Compares the critics on the exact safe states: how much value each claims beyond what can be earned
// safely, and at how many states its greedy action leaves the exact safe set.
Leakage measure_leakage(const Model& model, const ExactSafeSet& safe, const RewardSolution& standard,
                        const RewardSolution& safety_aware, const RewardSolution& best_safe);

// The greedy action of a critic at state s (first among equals).
Index greedy_choice(const Model& model, std::span<const double> q_r, Index s);

}  // namespace gdcbf::tabular
