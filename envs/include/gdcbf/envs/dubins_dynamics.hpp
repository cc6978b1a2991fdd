// A Dubins car in a walled room with a round pillar: position (x, y), heading theta, constant speed V,
// turn rate u in [-omega, omega] held for dt, so one step moves the car exactly along an arc (or a
// straight segment). Unsafe where the car is inside the pillar's disc or outside the room's square.
// Chosen as the second system with a known safe set: three state dimensions, dynamics nonlinear in the
// heading, a safe set shaped by the turning radius V / omega. The one copy used by the exact engine's
// grid abstraction (gen:dubins), its independent check, the DubinsCar task and the tests.
#pragma once

#include <cmath>
#include <numbers>

namespace gdcbf::envs {

struct DubinsState {
  double x = 0, y = 0, theta = 0;
};

struct DubinsDynamics {
  double speed = 1.0;           // V, m/s
  double dt = 0.1;              // s, control step
  int heading_bins = 32;        // omega dt = 2 pi / heading_bins: a full turn takes heading_bins steps
  double room = 2.0;            // the room is [-room, room]^2
  double pillar_x = 0, pillar_y = 0, pillar_radius = 0.7;

  double turn_rate() const { return 2 * std::numbers::pi / heading_bins / dt; }
  double turn_radius() const { return speed / turn_rate(); }
  // The straight distance one step covers when the heading turns by w: the chord of the arc,
  // V dt sin(w / 2) / (w / 2) (V dt for w = 0).
  double chord_of_turn(double w) const { return w == 0 ? speed * dt : speed * dt * std::sin(0.5 * w) / (0.5 * w); }
  double chord(int s) const { return chord_of_turn(double(s) * turn_rate() * dt); }

  // One step at turn rate a omega (a in [-1, 1]; -1, 0, 1 are the abstraction's right, straight and
  // left): the chord, along the heading half-way through the turn, then the turn.
  DubinsState step(DubinsState q, double a) const {
    const double w = a * turn_rate() * dt;
    const double c = chord_of_turn(w), phi = q.theta + 0.5 * w;
    q.x += c * std::cos(phi);
    q.y += c * std::sin(phi);
    q.theta += w;
    return q;
  }

  bool violates(double x, double y) const {
    const double dx = x - pillar_x, dy = y - pillar_y;
    return dx * dx + dy * dy < pillar_radius * pillar_radius || std::abs(x) > room || std::abs(y) > room;
  }
};

}  // namespace gdcbf::envs
