// The scripted behaviour policies that generate each task's offline data: per task family a controller
// with a risk knob (risk 0 plays safe, risk 1 chases reward into violations) and Gaussian action noise.
#pragma once

#include "gdcbf/envs/task.hpp"

#include <memory>
#include <random>

namespace gdcbf::envs {

class BehaviourPolicy {
 public:
  virtual ~BehaviourPolicy() = default;
  virtual State act(const State& observation, std::mt19937_64& rng) = 0;
};

// The built-in task's own controller; throws std::invalid_argument for a task without one.
std::unique_ptr<BehaviourPolicy> make_behaviour(const Task& task, double risk, double noise);

}  // namespace gdcbf::envs
