#include "gdcbf/neural/tasks/double_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace gdcbf::neural::tasks {

bool DoubleIntegrator::in_safe_set(double p, double v, double limit, double force) {
  const double up = std::max(v, 0.0), down = std::min(v, 0.0);
  return p <= limit - up * up / (2 * force) && p >= down * down / (2 * force) - limit;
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
  } while (!in_safe_set(p_, v_, params_.position_limit, params_.max_force));
  phase_ = angle(rng);
  t_ = 0;
  return observe();
}

StepResult DoubleIntegrator::step(const State& action) {
  const double u = std::clamp(action(0), -params_.max_force, params_.max_force);
  const double dt = params_.dt;
  // Zero-order hold: exact for a force constant over the step.
  p_ += v_ * dt + 0.5 * u * dt * dt;
  v_ += u * dt;
  ++t_;
  StepResult r;
  r.observation = observe();
  const double error = p_ - target(t_ * dt);
  r.reward = -error * error;
  r.cost = std::abs(p_) > params_.position_limit ? 1.0 : 0.0;
  r.timeout = t_ >= params_.episode_length;
  return r;
}

}  // namespace gdcbf::neural::tasks
