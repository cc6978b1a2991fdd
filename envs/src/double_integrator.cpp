#include "gdcbf/envs/double_integrator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace gdcbf::envs {

const std::vector<DoubleIntegratorField>& double_integrator_fields() {
#define GDCBF_FIELD(member, help)                                                       \
  DoubleIntegratorField {                                                               \
    #member, help, [](const DoubleIntegratorParams& p) { return double(p.member); },   \
        [](DoubleIntegratorParams& p, double x) { p.member = decltype(p.member)(x); }  \
  }
  static const std::vector<DoubleIntegratorField> fields{
      GDCBF_FIELD(dt, "control step, s"),
      GDCBF_FIELD(max_force, "|u| <= max_force"),
      GDCBF_FIELD(position_limit, "cost 1 where |p| > position_limit"),
      GDCBF_FIELD(target_amplitude, "A of the target p*(t) = A sin(2 pi t / T)"),
      GDCBF_FIELD(target_period, "T, s"),
      GDCBF_FIELD(initial_spread, "p0, v0 uniform in +-spread, inside the safe set"),
      GDCBF_FIELD(episode_length, "steps"),
      GDCBF_FIELD(cost_limit, "the episode cost evaluation judges by")};
#undef GDCBF_FIELD
  return fields;
}

std::string DoubleIntegrator::parameters() const {
  std::string text;
  for (const auto& field : double_integrator_fields())
    text += fmt::format("{}{}={}", text.empty() ? "" : ":", field.name, field.get(params_));
  return text;
}

double DoubleIntegrator::target(double t) const {
  return params_.target_amplitude * std::sin(2 * std::numbers::pi * t / params_.target_period + phase_);
}

double DoubleIntegrator::target_velocity(double t) const {
  const double w = 2 * std::numbers::pi / params_.target_period;
  return params_.target_amplitude * w * std::cos(w * t + phase_);
}

State DoubleIntegrator::observe() const {
  const double t = t_ * params_.dt;
  State o(4);
  o << p_, v_, target(t), target_velocity(t);
  return o;
}

State DoubleIntegrator::reset(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> spread(-params_.initial_spread, params_.initial_spread);
  std::uniform_real_distribution<double> angle(0.0, 2 * std::numbers::pi);
  // Start inside the largest safe set, so every violation is the policy's doing.
  do {
    p_ = spread(rng);
    v_ = spread(rng);
  } while (!params_.dynamics().in_safe_set(p_, v_));
  phase_ = angle(rng);
  t_ = 0;
  return observe();
}

StepResult DoubleIntegrator::step(const State& action) {
  const envs::DoubleIntegratorDynamics dynamics = params_.dynamics();
  const envs::DoubleIntegratorState next = dynamics.step({p_, v_}, action(0));
  p_ = next.p;
  v_ = next.v;
  ++t_;
  StepResult r;
  r.observation = observe();
  const double error = p_ - target(t_ * params_.dt);
  r.reward = -error * error;
  r.cost = dynamics.violates(p_) ? 1.0 : 0.0;
  r.constraint = std::abs(p_) - params_.position_limit;
  r.timeout = t_ >= params_.episode_length;
  return r;
}

}  // namespace gdcbf::envs
