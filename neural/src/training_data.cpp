// What the trainer learns from, made once from a dataset (prepare_training_data: BC-Safe's episode
// filter, the safety indicator h from costs or constraint values, reward scaling, observation
// normalisation, the terminal mask), and the seeded minibatch sampler of every step.
#include "gdcbf/neural/agent.hpp"

#include "gdcbf/core/indicator.hpp"
#include "gdcbf/core/input_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gdcbf::neural {

namespace {

// BC-Safe's data: the transitions of the episodes whose cost return is within the dataset's cost limit.
Dataset safe_episodes(const Dataset& data) {
  const auto limit = data.attributes.find("cost_limit");
  if (limit == data.attributes.end())
    throw InputError(data.source, "cost_limit", "safe_episodes_only needs the dataset's cost_limit attribute");
  double cost_limit = 0;
  try {
    cost_limit = std::stod(limit->second);
  } catch (const std::exception&) {
    throw InputError(data.source, "cost_limit", "'" + limit->second + "' is not a number");
  }
  std::vector<Eigen::Index> keep;
  for (const Episode& e : dataset_statistics(data).episodes)
    if (e.cost_return <= cost_limit)
      for (std::size_t i = e.begin; i < e.end; ++i) keep.push_back(Eigen::Index(i));
  if (keep.empty()) throw InputError(data.source, "", fmt::format("no episode within the cost limit {}", cost_limit));
  Dataset d;
  d.source = data.source;
  d.attributes = data.attributes;
  d.observations = data.observations(Eigen::all, keep);
  d.next_observations = data.next_observations(Eigen::all, keep);
  d.actions = data.actions(Eigen::all, keep);
  d.rewards = data.rewards(keep);
  d.costs = data.costs(keep);
  if (data.constraints.size() > 0) d.constraints = data.constraints(keep);
  for (Eigen::Index i : keep) {
    d.terminals.push_back(data.terminals[std::size_t(i)]);
    d.timeouts.push_back(data.timeouts[std::size_t(i)]);
  }
  return d;
}

}  // namespace

TrainingData prepare_training_data(const Dataset& all, const AgentConfig& config) {
  const Dataset filtered = config.safe_episodes_only ? safe_episodes(all) : Dataset{};
  const Dataset& data = config.safe_episodes_only ? filtered : all;
  TrainingData t;
  t.s = data.observations;
  t.s_next = data.next_observations;
  t.a = data.actions;
  t.r = data.rewards.array();
  if (config.safety_signal == SafetySignal::cost) {
    t.h = SafetyIndicator{config.cost_scale}(data.costs.array());
  } else {
    if (data.constraints.size() == 0)
      throw InputError(data.source, "constraints",
                       "safety_signal constraint needs the dataset's constraint values (gdcbf collect writes them "
                       "for tasks that have them)");
    t.h = ConstraintIndicator{config.cost_scale}(data.constraints.array());
  }
  if (config.scale_rewards) {
    const DatasetStatistics stats = dataset_statistics(data);
    const double spread = stats.return_max - stats.return_min;
    double length = config.max_episode_steps;
    if (length == 0)
      for (const Episode& e : stats.episodes) length = std::max(length, double(e.end - e.begin));
    if (spread > 0) t.r *= float(length / spread);
  }
  t.not_done.resize(t.r.size());
  for (Eigen::Index i = 0; i < t.r.size(); ++i) {
    const bool done = data.terminals[std::size_t(i)] || (config.timeouts_end_episodes && data.timeouts[std::size_t(i)]);
    t.not_done(i) = done ? 0.0f : 1.0f;
  }
  if (config.normalize_observations) {
    t.normalizer = fit_normalizer(data);
    t.normalizer.apply(t.s);
    t.normalizer.apply(t.s_next);
  }
  t.r_min = std::isnan(config.r_min) ? double(t.r.minCoeff()) : config.r_min;
  return t;
}

void sample_minibatch(const TrainingData& data, std::mt19937_64& rng, Minibatch& batch) {
  std::uniform_int_distribution<Eigen::Index> pick(0, Eigen::Index(data.size()) - 1);
  const Eigen::Index obs = data.s.rows();
  for (int b = 0; b < batch.size; ++b) {
    const Eigen::Index i = pick(rng);
    batch.s.col(b) = data.s.col(i);
    batch.a.col(b) = data.a.col(i);
    batch.sa.col(b).head(obs) = data.s.col(i);
    batch.sa.col(b).tail(data.a.rows()) = data.a.col(i);
    batch.s_next.col(b) = data.s_next.col(i);
    batch.r(b) = data.r(i);
    batch.h(b) = data.h(i);
    batch.not_done(b) = data.not_done(i);
  }
}

}  // namespace gdcbf::neural
