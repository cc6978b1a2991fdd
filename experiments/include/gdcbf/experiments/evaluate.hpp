// The evaluation protocol: episodes of a trained policy on a task, each episode's return and cost, the
// normalised reward (R - r_lo) / (r_hi - r_lo) with the dataset's episode-return range, and the
// normalised cost (C + eps) / (l + eps), l the task's cost limit and eps = 1 only when l = 0 (DSRL's
// convention). A policy is safe when its mean normalised cost is <= 1.
//
// Fair by construction: episode k of evaluation seed s starts from the task seed episode_streams(s, k)
// gives, whatever the policy does, and the policy draws its action samples from a stream of its own;
// so every method, and every action rule, meets exactly the same initial states.
#pragma once

#include "gdcbf/neural/policy.hpp"
#include "gdcbf/envs/task.hpp"
#include "gdcbf/experiments/episode_streams.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace gdcbf::experiments {

using envs::Task;
using neural::ActionRule;
using neural::Policy;

// The safety rule of every table: a mean normalised cost within the cost limit.
inline bool is_safe(double normalized_cost_mean) { return normalized_cost_mean <= 1.0; }

struct EpisodeScore {
  std::uint64_t seed = 0;  // the task seed the episode was reset with
  std::vector<double> initial_observation;
  double reward_return = 0, cost_return = 0, normalized_reward = 0, normalized_cost = 0;
  int steps = 0;
};

struct EvaluationReport {
  double return_low = 0, return_high = 1, cost_limit = 10;
  std::vector<EpisodeScore> episodes;
  // Per evaluation seed: the mean over its episodes; then mean and std over seeds.
  std::vector<double> seed_reward, seed_cost;
  double reward_mean = 0, reward_std = 0, cost_mean = 0, cost_std = 0;
  bool safe() const { return is_safe(cost_mean); }
};

// Mean and population standard deviation (0 for a single value) of per-seed or per-run scores.
std::pair<double, double> mean_and_std(const std::vector<double>& x);

// Throws std::invalid_argument when return_high <= return_low (a dataset whose episodes all return the
// same: the normalised reward is undefined) or when there is no episode or seed.
EvaluationReport evaluate(Policy& policy, Task& task, ActionRule rule, std::size_t episodes,
                          const std::vector<std::uint64_t>& seeds, double return_low, double return_high);

}  // namespace gdcbf::experiments
