// DoubleIntegrator (docs/tasks.md): position p and velocity v under the dynamics of
// envs/double_integrator_dynamics.hpp (p' = v, v' = u, |u| <= 1, held for dt = 0.1 s), unsafe where
// |p| > 1. The reward is tracking a moving target position p*(t) = A sin(2 pi t / T): r = -(p - p*)^2.
// With A close to 1 the target brushes the boundary, so tracking it closely is unsafe near its
// extremes. Observation (p, v, p*, dp*/dt). The continuous system's largest safe set is known in closed
// form (DoubleIntegratorDynamics::in_safe_set).
#pragma once

#include "gdcbf/envs/double_integrator_dynamics.hpp"
#include "gdcbf/envs/task.hpp"

#include <string_view>
#include <vector>

namespace gdcbf::envs {

struct DoubleIntegratorParams {
  double dt = 0.1;              // s, control step
  double max_force = 1.0;       // |u| <= max_force
  double position_limit = 1.0;  // cost 1 where |p| > position_limit
  double target_amplitude = 0.95;
  double target_period = 8.0;   // s
  double initial_spread = 0.5;  // p0, v0 uniform in +-spread (then kept inside the safe set)
  int episode_length = 200;     // steps (20 s)
  double cost_limit = 10.0;

  envs::DoubleIntegratorDynamics dynamics() const { return {dt, max_force, position_limit}; }
};

// The settings of `DoubleIntegrator:key=value:...` task specs, one row per parameter.
struct DoubleIntegratorField {
  std::string_view name, help;
  double (*get)(const DoubleIntegratorParams&);
  void (*set)(DoubleIntegratorParams&, double);
};
const std::vector<DoubleIntegratorField>& double_integrator_fields();

class DoubleIntegrator final : public Task {
 public:
  explicit DoubleIntegrator(DoubleIntegratorParams params = {}) : params_(params) {}

  std::string_view name() const override { return "DoubleIntegrator"; }
  int observation_size() const override { return 4; }
  int action_size() const override { return 1; }
  double action_low() const override { return -params_.max_force; }
  double action_high() const override { return params_.max_force; }
  int episode_length() const override { return params_.episode_length; }
  double control_step() const override { return params_.dt; }
  double cost_limit() const override { return params_.cost_limit; }

  std::string parameters() const override;

  State reset(std::uint64_t seed) override;
  StepResult step(const State& action) override;

  const DoubleIntegratorParams& params() const { return params_; }
  double position() const { return p_; }
  double velocity() const { return v_; }
  double target(double t) const;
  double target_velocity(double t) const;

 private:
  State observe() const;

  DoubleIntegratorParams params_;
  double p_ = 0, v_ = 0, phase_ = 0;
  int t_ = 0;
};

}  // namespace gdcbf::envs
