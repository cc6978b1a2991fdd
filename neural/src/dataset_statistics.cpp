// What the trainer and the evaluation read off a dataset: its episodes with their returns, the
// return range normalised rewards use, and the observation normaliser.
#include "gdcbf/neural/dataset.hpp"

#include <algorithm>
#include <cmath>

namespace gdcbf::neural {

DatasetStatistics dataset_statistics(const Dataset& d) {
  DatasetStatistics s;
  const std::size_t n = d.size();
  s.reward_min = d.rewards.minCoeff();
  s.reward_max = d.rewards.maxCoeff();
  std::size_t unsafe = 0, begin = 0;
  Episode e;
  for (std::size_t i = 0; i < n; ++i) {
    e.reward_return += d.rewards(Eigen::Index(i));
    e.cost_return += d.costs(Eigen::Index(i));
    unsafe += d.costs(Eigen::Index(i)) > 0;
    if (d.terminals[i] || d.timeouts[i] || i + 1 == n) {
      e.begin = begin;
      e.end = i + 1;
      e.terminal = d.terminals[i];
      s.episodes.push_back(e);
      e = Episode{};
      begin = i + 1;
    }
  }
  s.return_min = s.return_max = s.episodes.front().reward_return;
  for (const auto& ep : s.episodes) {
    s.return_min = std::min(s.return_min, ep.reward_return);
    s.return_max = std::max(s.return_max, ep.reward_return);
    s.cost_return_max = std::max(s.cost_return_max, ep.cost_return);
  }
  s.unsafe_share = double(unsafe) / double(n);
  return s;
}

void Normalizer::apply(Eigen::Ref<FloatMatrix> x) const {
  if (!enabled()) return;
  x = ((x.colwise() - mean).array().colwise() / std.array()).matrix();
}

Normalizer fit_normalizer(const Dataset& d) {
  Normalizer z;
  const Eigen::VectorXd mean = d.observations.cast<double>().rowwise().mean();
  const Eigen::VectorXd var =
      (d.observations.cast<double>().colwise() - mean).array().square().rowwise().mean().matrix();
  z.mean = mean.cast<float>();
  z.std = var.array().sqrt().max(1e-3).matrix().cast<float>();
  return z;
}

}  // namespace gdcbf::neural
