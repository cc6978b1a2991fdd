// A trained run as a policy: observation in, action out, with the evaluation rule of the configuration
// or another one (argmin Q_h over N actor samples, the actor's mean, or safest-then-best). The tasks
// issue's `gdcbf eval` and `gdcbf critics` use it.
#pragma once

#include "gdcbf/neural/trainer.hpp"

#include <random>
#include <string>

namespace gdcbf::neural {

class Policy {
 public:
  explicit Policy(const std::string& run_dir);

  // `observation` is raw (the run's normaliser is applied here); actions are clipped to [low, high].
  FloatVector act(const FloatVector& observation, ActionRule rule, std::mt19937_64& rng);
  FloatVector act(const FloatVector& observation, std::mt19937_64& rng) { return act(observation, config().action_rule, rng); }

  int observation_size() const { return run_.agent->observation_size(); }
  int action_size() const { return run_.agent->action_size(); }
  const AgentConfig& config() const { return run_.config; }
  Agent& agent() { return *run_.agent; }
  const Normalizer& normalizer() const { return run_.normalizer; }
  float action_low = -1.0f, action_high = 1.0f;

 private:
  LoadedRun run_;
  FloatMatrix s_, sa_;
  FloatVector q_h_, q_r_;
};

}  // namespace gdcbf::neural
