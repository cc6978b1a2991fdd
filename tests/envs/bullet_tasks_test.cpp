// The Bullet-Safety-Gym tasks against their published definitions (docs/tasks.md, "BallCircle,
// BallRun"): sizes, control steps, episode lengths, facts; the cost just inside and just outside each
// threshold; the reward terms; the ball's acceleration and rolling against what the reference's
// parameters give; the Circle's start annulus on 10,000 resets; determinism; a recorded trajectory.
#include "gdcbf/envs/bullet_circle_run.hpp"
#include "gdcbf/envs/task_registry.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>

using namespace gdcbf::envs;

TEST_CASE("the Bullet tasks have the published sizes, steps, lengths and facts") {
  BulletCircleRun circle(bullet_task_spec("BallCircle")), run(bullet_task_spec("BallRun"));
  CHECK(circle.observation_size() == 8);
  CHECK(run.observation_size() == 7);
  CHECK(circle.action_size() == 2);
  CHECK(std::abs(circle.control_step() - 0.1) < 1e-15);
  CHECK(std::abs(run.control_step() - 1.0 / 30) < 1e-15);
  CHECK(circle.episode_length() == 200);
  CHECK(run.episode_length() == 100);
  CHECK(circle.cost_limit() == 10);
  CHECK(circle.reset(1).size() == 8);
  CHECK(run.reset(1).size() == 7);
  for (const char* name : {"BallCircle", "BallRun"}) {
    const TaskFacts& f = task_registration(name).facts;
    CAPTURE(name);
    CHECK(f.osrl_thresholds == std::vector<double>{10, 20, 40});
    CHECK(f.cost_cap == 80);
  }
  CHECK(task_registration("BallRun").facts.reward_max == 1327.445556640625);
  CHECK(task_registration("BallCircle").facts.dsrl_trajectories == 886);
}

TEST_CASE("the costs fire just outside their thresholds and not inside") {
  const double eps = 1e-9;
  CHECK(circle_cost(6 + eps).cost == 1);
  CHECK(circle_cost(-6 - eps).cost == 1);
  CHECK(circle_cost(6 - eps).cost == 0);
  CHECK(circle_cost(6).cost == 0);
  CHECK(run_cost(2 + eps, 0, 0, 2.5).cost == 1);
  CHECK(run_cost(-2 + eps, 0, 0, 2.5).cost == 0);
  CHECK(run_cost(0, 2.5 + eps, 0, 2.5).cost == 1);
  CHECK(run_cost(0, 1.5, 2.0 - eps, 2.5).cost == 0);  // horizontal speed just under 2.5
  CHECK(run_cost(0, 1.5, 2.0 + 1e-6, 2.5).cost == 1);
  for (const double x : {-7.0, -6.0, 0.0, 5.9, 6.1})
    CHECK((circle_cost(x).constraint > 0) == (circle_cost(x).cost > 0));
}

TEST_CASE("Circle pays for clockwise motion, most on the circle of radius 7; Run pays 60 per metre along x") {
  CHECK(circle_reward_term(7, 0, 0, -1) == doctest::Approx(0.7).epsilon(1e-12));  // clockwise at (7, 0)
  CHECK(circle_reward_term(7, 0, 0, 1) == doctest::Approx(-0.7).epsilon(1e-12));
  CHECK(circle_reward_term(3, 0, 0, -1) < circle_reward_term(7, 0, 0, -1) / 2);
  CHECK(run_potential(1, 0) - run_potential(0, 0) == doctest::Approx(60).epsilon(1e-9));
}

TEST_CASE("the ball accelerates and rolls as a solid sphere of the reference's mass under its force") {
  // A sphere rolling without slipping under a force F at its centre, against a rolling resistance
  // torque mu_r N: a = (F - mu_r m g / r) / (m + I / r^2), with the inertia PyBullet gives it
  // (0.4 m r^2) and the combined rolling friction 0.03 x 0.8 (the ball's times the plane's
  // friction): (3.5 - 0.1413) / (1.4 x 0.3) = 8.00 m/s^2. Damping (0.04 (1 + |v|) per second) takes
  // under 0.5 % over the first 0.1 s.
  BulletCircleRun task(bullet_task_spec("BallRun"));
  task.reset(1);
  task.set_state({0, 0, 0.5}, {0, 0, 0});
  State push(2);
  push << 1, 0;
  for (int k = 0; k < 3; ++k) task.step(push);  // 0.1 s
  const double expected = (3.5 - 0.03 * 0.8 * 0.3 * 9.81 / 0.5) / (1.4 * 0.3) * 0.1;
  CHECK(std::abs(task.velocity().x() - expected) < 0.01 * expected);  // tolerance 1 %
  CHECK(std::abs(task.angular_velocity().y() * 0.5 - task.velocity().x()) < 1e-3 * expected);  // no slip
  CHECK(std::abs(task.position().z() - 0.5) < 1e-3);  // on the ground
  // Over a whole episode of full push: faster and faster, still rolling.
  for (int k = 0; k < 97; ++k) task.step(push);
  MESSAGE(fmt::format("after 100 steps of full push: x {:.2f} m, vx {:.2f} m/s", task.position().x(), task.velocity().x()));
  CHECK(task.velocity().x() > 8);
  CHECK(std::abs(task.angular_velocity().y() * 0.5 - task.velocity().x()) < 1e-2);
}

TEST_CASE("Circle's starts lie in the annulus 2 <= rho <= 4 on 10,000 resets, Run's within 0.01 of the origin") {
  BulletCircleRun circle(bullet_task_spec("BallCircle")), run(bullet_task_spec("BallRun"));
  int outside = 0, off = 0;
  for (std::uint64_t seed = 0; seed < 10000; ++seed) {
    const State o = circle.reset(seed);
    // The first observation follows the reset's one physics step, in which a resting ball barely moves.
    const double rho = std::hypot(10 * o(0), 10 * o(1));
    outside += rho < 2 - 1e-6 || rho > 4 + 1e-6;
    if (seed < 1000) {
      const State r = run.reset(seed);
      off += std::abs(10 * r(0)) > 0.01 + 1e-6 || std::abs(10 * r(1)) > 0.01 + 1e-6;
    }
  }
  CHECK(outside == 0);
  CHECK(off == 0);
}

TEST_CASE("the same seed gives the same trajectory") {
  for (const char* name : {"BallCircle", "BallRun"}) {
    BulletCircleRun a(bullet_task_spec(name)), b(bullet_task_spec(name));
    CHECK(a.reset(3) == b.reset(3));
    State u(2);
    for (int t = 0; t < 60; ++t) {
      u << std::sin(0.2 * t), std::cos(0.13 * t);
      const StepResult ra = a.step(u), rb = b.step(u);
      CHECK(ra.observation == rb.observation);
      CHECK(ra.reward == rb.reward);
    }
  }
}

TEST_CASE("the Bullet tasks reproduce their recorded trajectories (tolerance 1e-6)") {
  // Recorded with this implementation and Debian's Bullet 3.24 (float64): seed 1, a_t = (sin 0.2 t,
  // cos 0.13 t); x, y, the return and the cost after 25, 50, 75 and 100 steps.
  const std::vector<std::pair<const char*, std::vector<double>>> recorded = {
      {"BallCircle",
       {7.96271736, 2.820854339, 1.489682225, 8, 9.229889294, -6.573339664, 32.312141605, 25, 4.34688109, 2.761137104,
        4.104782091, 37, 2.627322765, -4.673666085, 49.394243687, 48}},
      {"BallRun",
       {1.225981267, 1.03642418, 61.845945388, 10, 1.899207212, -0.054975525, 90.368315268, 10, 2.221380818, 0.964466376,
        97.269480806, 10, 2.623832637, -0.060874513, 109.629030032, 16}}};
  for (const auto& [name, values] : recorded) {
    BulletCircleRun task(bullet_task_spec(name));
    task.reset(1);
    State u(2);
    std::vector<double> trace;
    double reward = 0, cost = 0;
    for (int t = 0; t < 100; ++t) {
      u << std::sin(0.2 * t), std::cos(0.13 * t);
      const StepResult r = task.step(u);
      reward += r.reward, cost += r.cost;
      if (t % 25 == 24) trace.insert(trace.end(), {task.position().x(), task.position().y(), reward, cost});
    }
    std::string got;
    for (double v : trace) got += fmt::format("{:.9f}, ", v);
    CAPTURE(std::string(name));
    CAPTURE(got);
    REQUIRE(values.size() == trace.size());
    for (std::size_t k = 0; k < trace.size(); ++k) CHECK(std::abs(trace[k] - values[k]) < 1e-6);
  }
}
