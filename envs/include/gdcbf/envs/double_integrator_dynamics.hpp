// The double integrator p' = v, v' = u with |u| <= max_force, the force held for dt (zero-order hold,
// so one step is exact), unsafe where |p| > position_limit; and the closed form of the continuous
// system's largest safe set. The one copy used by the DoubleIntegrator task, the exact engine's grid
// abstraction (gen:double-integrator), the learnt-vs-exact comparison and the tests.
#pragma once

#include <algorithm>
#include <cmath>

namespace gdcbf::envs {

struct DoubleIntegratorState {
  double p = 0, v = 0;
};

struct DoubleIntegratorDynamics {
  double dt = 0.1;              // s, control step
  double max_force = 1.0;       // |u| <= max_force
  double position_limit = 1.0;  // cost 1 where |p| > position_limit

  // One step under force u, clipped to the bounds: p + v dt + u dt^2 / 2, v + u dt.
  DoubleIntegratorState step(DoubleIntegratorState x, double u) const {
    u = std::clamp(u, -max_force, max_force);
    x.p += x.v * dt + 0.5 * u * dt * dt;
    x.v += u * dt;
    return x;
  }

  bool violates(double p) const { return std::abs(p) > position_limit; }

  // The continuous system's largest safe set: with the most braking, from (p, v) the system stops after
  // travelling v^2 / (2 max_force), so it is p <= limit - max(v, 0)^2 / (2F) and
  // p >= min(v, 0)^2 / (2F) - limit. Sampling at dt only checks p at the steps, so the sampled system's
  // safe set contains this one (a brief excursion between two steps costs nothing there).
  bool in_safe_set(double p, double v) const {
    const double up = std::max(v, 0.0), down = std::min(v, 0.0);
    return p <= position_limit - up * up / (2 * max_force) && p >= down * down / (2 * max_force) - position_limit;
  }
};

}  // namespace gdcbf::envs
