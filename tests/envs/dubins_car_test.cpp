// DubinsCar: its step is the dynamics' exact arc (a full turn closes the circle), its reward the
// angle travelled around the pillar, its cost and constraint where the car is inside the pillar or
// outside the room, and its starts clear of both.
#include "gdcbf/envs/dubins_car.hpp"
#include "gdcbf/envs/task_registry.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

using namespace gdcbf::envs;

namespace {
State turn(double a) { return State::Constant(1, a); }
}  // namespace

TEST_CASE("a full turn of 32 steps closes a circle of the turning radius (tolerance 1e-9)") {
  DubinsCar car;
  car.reset(3);
  const DubinsState start = car.state();
  double furthest = 0;
  for (int t = 0; t < 32; ++t) {
    car.step(turn(1));
    furthest = std::max(furthest, std::hypot(car.state().x - start.x, car.state().y - start.y));
  }
  CHECK(std::abs(car.state().x - start.x) < 1e-9);
  CHECK(std::abs(car.state().y - start.y) < 1e-9);
  // The circle's diameter is twice the turning radius V / omega = 0.509 m (32 points on it: the
  // furthest one, 16 steps on, is opposite).
  CHECK(std::abs(furthest - 2 * car.params().dynamics.turn_radius()) < 1e-9);
  CHECK(std::abs(car.params().dynamics.turn_radius() - 0.5093) < 1e-4);
}

TEST_CASE("straight ahead the car moves V dt along its heading, and the reward is the angle gained around the pillar") {
  DubinsCar car;
  const State o = car.reset(5);
  const DubinsState q = car.state();
  CHECK(std::abs(o(2) - std::cos(q.theta)) < 1e-15);
  CHECK(std::abs(o(3) - std::sin(q.theta)) < 1e-15);
  const StepResult r = car.step(turn(0));
  CHECK(std::abs(car.state().x - (q.x + 0.1 * std::cos(q.theta))) < 1e-12);
  CHECK(std::abs(car.state().y - (q.y + 0.1 * std::sin(q.theta))) < 1e-12);
  const double gained = std::remainder(std::atan2(car.state().y, car.state().x) - std::atan2(q.y, q.x), 2 * std::numbers::pi);
  CHECK(std::abs(r.reward - gained) < 1e-12);
  // An action beyond the bounds acts as the bound.
  DubinsCar a, b;
  a.reset(7);
  b.reset(7);
  a.step(turn(5));
  b.step(turn(1));
  CHECK(a.state().theta == b.state().theta);
}

TEST_CASE("the cost and the constraint fire inside the pillar and outside the room, not elsewhere (2000 starts, seed 11)") {
  DubinsCar car;
  int inside = 0, outside = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    car.reset(seed);
    const DubinsState s = car.state();
    CHECK(std::hypot(s.x, s.y) >= 0.7 + 0.25);  // starts clear of the pillar and the walls
    CHECK(std::max(std::abs(s.x), std::abs(s.y)) <= 2 - 0.25);
    // Drive straight for a while: towards a wall or through the pillar.
    for (int t = 0; t < 60; ++t) {
      const StepResult r = car.step(turn(0));
      const DubinsState& q = car.state();
      const bool in_pillar = std::hypot(q.x, q.y) < 0.7, out_of_room = std::abs(q.x) > 2 || std::abs(q.y) > 2;
      CHECK(r.cost == double(in_pillar || out_of_room));
      CHECK((r.constraint > 0) == (in_pillar || out_of_room));
      inside += in_pillar;
      outside += out_of_room;
    }
  }
  CHECK(inside > 0);
  CHECK(outside > 0);
}

TEST_CASE("DubinsCar is registered without settings") {
  CHECK(task_registration("DubinsCar").settings.empty());
  CHECK_THROWS_AS(make_task("DubinsCar:speed=2"), std::invalid_argument);
  CHECK(make_task("DubinsCar")->episode_length() == 200);
}
