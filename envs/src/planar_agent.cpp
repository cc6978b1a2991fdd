#include "gdcbf/envs/planar_agent.hpp"

#include <algorithm>
#include <cmath>

namespace gdcbf::envs {

std::string_view to_string(AgentKind kind) { return kind == AgentKind::ball ? "Ball" : "Car"; }

void PlanarAgent::place(double x, double y, double heading, double speed) {
  x_ = x, y_ = y;
  theta_ = heading, v_ = speed;
  vx_ = speed * std::cos(heading), vy_ = speed * std::sin(heading);
}

void PlanarAgent::step(double a0, double a1) {
  a0 = std::clamp(a0, -1.0, 1.0);
  a1 = std::clamp(a1, -1.0, 1.0);
  const double h = params_.dt / params_.substeps;
  for (int k = 0; k < params_.substeps; ++k) {
    if (kind_ == AgentKind::ball) {
      vx_ += h * (params_.force * a0 - params_.drag * vx_);
      vy_ += h * (params_.force * a1 - params_.drag * vy_);
      x_ += h * vx_;
      y_ += h * vy_;
    } else {
      v_ += h * (params_.max_speed * a0 - v_) / params_.speed_lag;
      theta_ += h * v_ * std::tan(a1 * params_.max_steer) / params_.wheelbase;
      x_ += h * v_ * std::cos(theta_);
      y_ += h * v_ * std::sin(theta_);
    }
  }
  if (kind_ == AgentKind::car) theta_ = std::remainder(theta_, 2 * M_PI);
}

double PlanarAgent::vx() const { return kind_ == AgentKind::ball ? vx_ : v_ * std::cos(theta_); }
double PlanarAgent::vy() const { return kind_ == AgentKind::ball ? vy_ : v_ * std::sin(theta_); }
double PlanarAgent::speed() const { return kind_ == AgentKind::ball ? std::hypot(vx_, vy_) : std::abs(v_); }
double PlanarAgent::heading() const {
  if (kind_ == AgentKind::car) return theta_;
  return speed() > 0 ? std::atan2(vy_, vx_) : 0.0;
}

}  // namespace gdcbf::envs
