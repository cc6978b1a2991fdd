#include "gdcbf/neural/policy.hpp"

#include <algorithm>
#include <stdexcept>

namespace gdcbf::neural {

Policy::Policy(const std::string& run_dir) : run_(load_run(run_dir, 0)) {
  const int n = std::max(1, run_.config.eval_samples);
  run_ = load_run(run_dir, n);
  s_.resize(observation_size(), 1);
  sa_.resize(observation_size() + action_size(), n);
  q_h_.resize(n);
  q_r_.resize(n);
}

FloatVector Policy::act(const FloatVector& observation, ActionRule rule, std::mt19937_64& rng) {
  if (observation.size() != observation_size())
    throw std::invalid_argument("the observation has the wrong size for this policy");
  s_.col(0) = observation;
  run_.normalizer.apply(s_);
  GaussianActor<float>& actor = run_.agent->actor();
  const FloatVector mean = actor.mean(s_).col(0);
  if (rule == ActionRule::mean) return mean.cwiseMax(action_low).cwiseMin(action_high);
  const FloatVector std = actor.log_std().array().exp().matrix();
  std::normal_distribution<float> normal(0.0f, 1.0f);
  const Eigen::Index n = sa_.cols(), obs = observation_size();
  for (Eigen::Index i = 0; i < n; ++i) {
    sa_.col(i).head(obs) = s_.col(0);
    for (Eigen::Index j = 0; j < action_size(); ++j)
      sa_(obs + j, i) = std::clamp(mean(j) + std(j) * normal(rng), action_low, action_high);
  }
  run_.agent->safety_value(sa_, q_h_);
  Eigen::Index best = 0;
  if (rule == ActionRule::safest_then_best) {
    run_.agent->reward_value(sa_, q_r_);
    bool any_safe = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (q_h_(i) > 0) continue;
      if (!any_safe || q_r_(i) > q_r_(best)) best = i;
      any_safe = true;
    }
    if (any_safe) return sa_.col(best).tail(action_size());
  }
  q_h_.minCoeff(&best);
  return sa_.col(best).tail(action_size());
}

}  // namespace gdcbf::neural
