// What the scripted behaviour policies of the task families share; each family's *_behaviour.cpp
// also holds its registrations (task_registry.hpp).
#pragma once

#include "gdcbf/envs/behaviour.hpp"
#include "gdcbf/envs/task_registry.hpp"
#ifdef GDCBF_WITH_MUJOCO
#include "gdcbf/envs/mujoco_velocity.hpp"
#endif

#include <algorithm>
#include <memory>
#include <random>

namespace gdcbf::envs {

// Gaussian noise of standard deviation `std` on every entry, then clipped to [-1, 1].
inline State with_action_noise(State a, double std, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, std);
  for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = std::clamp(a(k) + normal(rng), -1.0, 1.0);
  return a;
}

}  // namespace gdcbf::envs
