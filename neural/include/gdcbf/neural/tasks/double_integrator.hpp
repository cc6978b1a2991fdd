// DoubleIntegrator (docs/tasks.md): position p and velocity v with p' = v, v' = u, |u| <= 1, held for
// dt = 0.1 s (exact zero-order-hold discretisation), unsafe where |p| > 1. The reward is tracking a
// moving target position p*(t) = A sin(2 pi t / T): r = -(p - p*)^2. With A close to 1 the target
// brushes the boundary, so tracking it closely is unsafe near its extremes. Observation (p, v, p*, dp*/dt).
// The largest safe set of the continuous system is known in closed form: with the most braking,
//   p <= 1 - max(v, 0)^2 / 2  and  p >= min(v, 0)^2 / 2 - 1
// (from p, v a full brake reaches v = 0 after travelling v^2 / 2).
#pragma once

#include "gdcbf/neural/tasks/task.hpp"

namespace gdcbf::neural::tasks {

struct DoubleIntegratorParams {
  double dt = 0.1;              // s, control step
  double max_force = 1.0;       // |u| <= max_force
  double position_limit = 1.0;  // cost 1 where |p| > position_limit
  double target_amplitude = 0.95;
  double target_period = 8.0;   // s
  double initial_spread = 0.5;  // p0, v0 uniform in +-spread (then kept inside the safe set)
  int episode_length = 200;     // steps (20 s)
  double cost_limit = 10.0;
};

class DoubleIntegrator final : public Task {
 public:
  explicit DoubleIntegrator(DoubleIntegratorParams params = {}) : params_(params) {}

  std::string_view name() const override { return "DoubleIntegrator"; }
  int observation_size() const override { return 4; }
  int action_size() const override { return 1; }
  double action_low() const override { return -params_.max_force; }
  double action_high() const override { return params_.max_force; }
  int episode_length() const override { return params_.episode_length; }
  double cost_limit() const override { return params_.cost_limit; }

  State reset(std::uint64_t seed) override;
  StepResult step(const State& action) override;

  const DoubleIntegratorParams& params() const { return params_; }
  double position() const { return p_; }
  double velocity() const { return v_; }
  double target(double t) const;
  double target_velocity(double t) const;

  // The closed-form largest safe set above, for the unit force and limit (scaled by both otherwise).
  static bool in_safe_set(double p, double v, double position_limit = 1.0, double max_force = 1.0);

 private:
  State observe() const;

  DoubleIntegratorParams params_;
  double p_ = 0, v_ = 0, phase_ = 0;
  int t_ = 0;
};

}  // namespace gdcbf::neural::tasks
