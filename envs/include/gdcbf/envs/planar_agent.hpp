// The two agents of the Bullet-Safety-Gym-style tasks, on the plane (docs/tasks.md):
// - Ball: a point mass pushed by a force, action (Fx, Fy) in [-1, 1]^2 scaled to `force` (m/s^2 per
//   unit mass) against linear drag, so its speed settles at force / drag under full push;
// - Car: a kinematic bicycle with speed and steering: action (speed command, steering) in [-1, 1]^2;
//   the speed follows max_speed * command with a first-order lag, the heading turns at
//   v tan(steering * max_steer) / wheelbase.
// Both integrate a control step of dt with `substeps` semi-implicit Euler steps.
#pragma once

#include "gdcbf/envs/task.hpp"

#include <string_view>

namespace gdcbf::envs {

enum class AgentKind { ball, car };
std::string_view to_string(AgentKind kind);

struct PlanarAgentParams {
  double dt = 0.1;       // s, control step
  int substeps = 10;
  double force = 4.0;    // Ball: m/s^2 at full push
  double drag = 1.0;     // Ball: 1/s (top speed force / drag = 4 m/s)
  double max_speed = 3.0;       // Car: m/s at full throttle
  double speed_lag = 0.25;      // Car: s, time constant of the speed
  double max_steer = 0.6;       // Car: rad
  double wheelbase = 0.5;       // Car: m
};

class PlanarAgent {
 public:
  PlanarAgent(AgentKind kind, PlanarAgentParams params = {}) : kind_(kind), params_(params) {}

  void place(double x, double y, double heading, double speed);
  void step(double a0, double a1);  // clipped to [-1, 1]

  AgentKind kind() const { return kind_; }
  double x() const { return x_; }
  double y() const { return y_; }
  double vx() const;
  double vy() const;
  double speed() const;
  double heading() const;  // Car: its body; Ball: the direction of motion (0 at rest)
  const PlanarAgentParams& params() const { return params_; }

 private:
  AgentKind kind_;
  PlanarAgentParams params_;
  double x_ = 0, y_ = 0;
  double vx_ = 0, vy_ = 0;       // Ball
  double theta_ = 0, v_ = 0;     // Car
};

}  // namespace gdcbf::envs
