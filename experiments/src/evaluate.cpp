#include "gdcbf/experiments/evaluate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <numeric>
#include <random>

namespace gdcbf::experiments {

using namespace gdcbf::envs;
using namespace gdcbf::neural;
std::pair<double, double> mean_and_std(const std::vector<double>& x) {
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / double(x.size());
  double var = 0;
  for (double v : x) var += (v - mean) * (v - mean);
  return {mean, x.size() > 1 ? std::sqrt(var / double(x.size())) : 0.0};
}

EvaluationReport evaluate(Policy& policy, Task& task, ActionRule rule, std::size_t episodes,
                          const std::vector<std::uint64_t>& seeds, double return_low, double return_high) {
  if (!(return_high > return_low))
    throw std::invalid_argument(fmt::format("the dataset's episode returns span no range ({} .. {}): the normalised "
                                            "reward (R - low) / (high - low) is undefined",
                                            return_low, return_high));
  if (episodes == 0 || seeds.empty()) throw std::invalid_argument("an evaluation needs at least one episode and one seed");
  EvaluationReport report;
  report.return_low = return_low;
  report.return_high = return_high;
  report.cost_limit = task.cost_limit();
  const double eps = task.cost_limit() == 0 ? 1.0 : 0.0;
  policy.action_low = float(task.action_low());
  policy.action_high = float(task.action_high());
  for (const std::uint64_t seed : seeds) {
    double reward_sum = 0, cost_sum = 0;
    for (std::size_t e = 0; e < episodes; ++e) {
      const EpisodeStreams streams = episode_streams(seed, e);
      std::mt19937_64 rng(streams.policy_seed);
      EpisodeScore score;
      score.seed = streams.task_seed;
      State s = task.reset(score.seed);
      score.initial_observation.assign(s.data(), s.data() + s.size());
      for (int t = 0; t < task.episode_length(); ++t) {
        const FloatVector a = policy.act(s.cast<float>(), rule, rng);
        const StepResult r = task.step(a.cast<double>());
        score.reward_return += r.reward;
        score.cost_return += r.cost;
        ++score.steps;
        s = r.observation;
        if (r.terminal || r.timeout) break;
      }
      score.normalized_reward = (score.reward_return - return_low) / (return_high - return_low);
      score.normalized_cost = (score.cost_return + eps) / (task.cost_limit() + eps);
      reward_sum += score.normalized_reward;
      cost_sum += score.normalized_cost;
      report.episodes.push_back(score);
    }
    report.seed_reward.push_back(reward_sum / double(episodes));
    report.seed_cost.push_back(cost_sum / double(episodes));
  }
  std::tie(report.reward_mean, report.reward_std) = mean_and_std(report.seed_reward);
  std::tie(report.cost_mean, report.cost_std) = mean_and_std(report.seed_cost);
  return report;
}

}  // namespace gdcbf::experiments
