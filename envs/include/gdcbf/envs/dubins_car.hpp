// DubinsCar (docs/tasks.md): a car at constant speed 1 m/s that steers at up to a full circle in 3.2 s
// (envs/dubins_dynamics.hpp), in a walled 4 x 4 m room around a round pillar of radius 0.7 m. The
// reward is the angle it travels counter-clockwise around the pillar's centre per step, so circling
// closer pays more: about V dt / rho a step at distance rho. The car's tightest circle (radius 0.51 m)
// runs through the pillar, so the most rewarding circles are unsafe. Cost 1 after every step that ends inside the pillar or outside the room.
// Observation (x, y, cos theta, sin theta); action a in [-1, 1], the turn rate a omega for the step.
// The exact engine abstracts it soundly (gen:dubins, proofs/dubins-abstraction.md).
#pragma once

#include "gdcbf/envs/dubins_dynamics.hpp"
#include "gdcbf/envs/task.hpp"

#include <string_view>

namespace gdcbf::envs {

struct DubinsCarParams {
  DubinsDynamics dynamics{};
  double start_clearance = 0.25;  // starts at least this far from the pillar and the walls
  int episode_length = 200;       // steps (20 s)
  double cost_limit = 10.0;
};

class DubinsCar final : public Task {
 public:
  explicit DubinsCar(DubinsCarParams params = {}) : params_(params) {}

  std::string_view name() const override { return "DubinsCar"; }
  int observation_size() const override { return 4; }
  int action_size() const override { return 1; }
  int episode_length() const override { return params_.episode_length; }
  double control_step() const override { return params_.dynamics.dt; }
  double cost_limit() const override { return params_.cost_limit; }

  State reset(std::uint64_t seed) override;
  StepResult step(const State& action) override;

  const DubinsCarParams& params() const { return params_; }
  const DubinsState& state() const { return q_; }
  // The signed distance to the constraint's boundary: positive exactly where the car is unsafe.
  double constraint_value(const DubinsState& q) const;

 private:
  State observe() const;

  DubinsCarParams params_;
  DubinsState q_;
  int t_ = 0;
};

}  // namespace gdcbf::envs
