#include "gdcbf/envs/dubins_car.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace gdcbf::envs {

State DubinsCar::observe() const {
  State o(4);
  o << q_.x, q_.y, std::cos(q_.theta), std::sin(q_.theta);
  return o;
}

double DubinsCar::constraint_value(const DubinsState& q) const {
  const DubinsDynamics& d = params_.dynamics;
  const double pillar = d.pillar_radius - std::hypot(q.x - d.pillar_x, q.y - d.pillar_y);
  return std::max({pillar, std::abs(q.x) - d.room, std::abs(q.y) - d.room});
}

State DubinsCar::reset(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const DubinsDynamics& d = params_.dynamics;
  const double reach = d.room - params_.start_clearance;
  std::uniform_real_distribution<double> position(-reach, reach), heading(0.0, 2 * std::numbers::pi);
  do {  // clear of the pillar by the same margin
    q_.x = position(rng);
    q_.y = position(rng);
  } while (std::hypot(q_.x - d.pillar_x, q_.y - d.pillar_y) < d.pillar_radius + params_.start_clearance);
  q_.theta = heading(rng);
  t_ = 0;
  return observe();
}

StepResult DubinsCar::step(const State& action) {
  const DubinsDynamics& d = params_.dynamics;
  const double a = std::clamp(action(0), -1.0, 1.0);
  const double before = std::atan2(q_.y - d.pillar_y, q_.x - d.pillar_x);
  q_ = d.step(q_, a);
  // Keep the heading in [0, 2 pi) so that long episodes do not lose its precision.
  q_.theta -= 2 * std::numbers::pi * std::floor(q_.theta / (2 * std::numbers::pi));
  ++t_;
  StepResult r;
  r.observation = observe();
  r.reward = std::remainder(std::atan2(q_.y - d.pillar_y, q_.x - d.pillar_x) - before, 2 * std::numbers::pi);
  r.constraint = constraint_value(q_);
  r.cost = d.violates(q_.x, q_.y) ? 1.0 : 0.0;
  r.timeout = t_ >= params_.episode_length;
  return r;
}

}  // namespace gdcbf::envs
