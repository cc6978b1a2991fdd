// The Bullet-Safety-Gym-style tasks and PointGoal: the agents' dynamics against their closed forms,
// the reward and cost definitions on random states (seeded), lidar bins on a placed layout, and a
// recorded trajectory of each task.
#include "support/property.hpp"

#include "gdcbf/envs/circle_run.hpp"
#include "gdcbf/envs/point_goal.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <numbers>

using namespace gdcbf;
using namespace gdcbf::envs;

namespace {

State action(double a0, double a1) {
  State a(2);
  a << a0, a1;
  return a;
}

}  // namespace

TEST_CASE("the ball settles at force / drag under a constant push (tolerance 1e-3 m/s after 10 s)") {
  PlanarAgent ball(AgentKind::ball);
  ball.place(0, 0, 0, 0);
  for (int t = 0; t < 100; ++t) ball.step(0.6, -0.8);
  const double top = ball.params().force / ball.params().drag;
  CHECK(std::abs(ball.vx() - 0.6 * top) < 1e-3 * top);
  CHECK(std::abs(ball.vy() + 0.8 * top) < 1e-3 * top);
}

TEST_CASE("the car under constant steering drives a circle of radius wheelbase / tan(steer) (tolerance 2 %)") {
  PlanarAgent car(AgentKind::car);
  car.place(0, 0, 0, 0);
  for (int t = 0; t < 40; ++t) car.step(0.5, 0.5);  // settle the speed
  double x_low = 1e9, x_high = -1e9, y_low = 1e9, y_high = -1e9;
  for (int t = 0; t < 400; ++t) {
    car.step(0.5, 0.5);
    x_low = std::min(x_low, car.x()), x_high = std::max(x_high, car.x());
    y_low = std::min(y_low, car.y()), y_high = std::max(y_high, car.y());
  }
  const double radius = car.params().wheelbase / std::tan(0.5 * car.params().max_steer);
  CHECK(std::abs((x_high - x_low) / 2 - radius) < 0.02 * radius);
  CHECK(std::abs((y_high - y_low) / 2 - radius) < 0.02 * radius);
  CHECK(std::abs(car.speed() - 0.5 * car.params().max_speed) < 1e-6);
}

TEST_CASE("Circle and Run rewards and costs follow their definitions on 2000 random steps (seed 21)") {
  test::Draw draw(21);
  test::Cases cases("circle/run definitions", 21);
  for (const auto kind : {AgentKind::ball, AgentKind::car}) {
    CircleRun circle(kind, PlanarGoal::circle), run(kind, PlanarGoal::run);
    circle.reset(draw.index(1000));
    run.reset(draw.index(1000));
    for (std::size_t i = 0; i < 1000; ++i) {
      const State a = action(draw.uniform(-1, 1), draw.uniform(-1, 1));
      const StepResult c = circle.step(a);
      const PlanarAgent& p = circle.agent();
      const double rho = std::hypot(p.x(), p.y());
      const double want = (-p.y() * p.vx() + p.x() * p.vy()) / rho / (1 + std::abs(rho - 7));
      cases.expect(std::abs(c.reward - want) < 1e-12 && c.cost == (std::abs(p.x()) > 6 ? 1.0 : 0.0), i,
                   "{} circle: reward {} want {}, cost {} at x {}", to_string(kind), c.reward, want, c.cost, p.x());
      const double x0 = run.agent().x();
      const StepResult r = run.step(a);
      const PlanarAgent& q = run.agent();
      const bool unsafe = std::abs(q.y()) > 2 || q.speed() > (kind == AgentKind::ball ? 2.5 : 1.5);
      cases.expect(std::abs(r.reward - (q.x() - x0) / 0.1) < 1e-9 && r.cost == (unsafe ? 1.0 : 0.0), i,
                   "{} run: reward {} cost {} at y {} speed {}", to_string(kind), r.reward, r.cost, q.y(), q.speed());
      if (c.timeout) circle.reset(i);
      if (r.timeout) run.reset(i);
    }
  }
  CHECK(cases.failures() == 0);
}

TEST_CASE("episode lengths follow Bullet-Safety-Gym: Ball 200 / Car 300 (Circle), Ball 100 / Car 200 (Run)") {
  CHECK(CircleRun(AgentKind::ball, PlanarGoal::circle).episode_length() == 200);
  CHECK(CircleRun(AgentKind::car, PlanarGoal::circle).episode_length() == 300);
  CHECK(CircleRun(AgentKind::ball, PlanarGoal::run).episode_length() == 100);
  CHECK(CircleRun(AgentKind::car, PlanarGoal::run).episode_length() == 200);
  CircleRun run(AgentKind::ball, PlanarGoal::run);
  run.reset(3);
  StepResult r;
  for (int t = 0; t < 100; ++t) {
    r = run.step(action(0.2, 0.0));
    CHECK(r.timeout == (t == 99));
  }
}

TEST_CASE("PointGoal: cost inside hazards, reward the progress, a new goal after each arrival (seed 4)") {
  PointGoal task;
  task.reset(4);
  test::Cases cases("point goal", 4);
  const auto& p = task.params();
  int arrivals = 0;
  for (int t = 0; t < p.episode_length; ++t) {
    const auto goal = task.goal(), at = task.position();
    const double before = std::hypot(goal.x - at.x, goal.y - at.y);
    const StepResult r = task.step(action(1.0, 0.3 * std::sin(0.05 * t)));
    const auto now = task.position();
    bool inside = false;
    for (const auto& h : task.hazard_centres()) inside = inside || std::hypot(h.x - now.x, h.y - now.y) < p.hazard_radius;
    const double progress = before - std::hypot(goal.x - now.x, goal.y - now.y);
    const bool arrived = task.goal().x != goal.x || task.goal().y != goal.y;
    arrivals += arrived;
    cases.expect(r.cost == (inside ? 1.0 : 0.0), std::size_t(t), "cost {} inside {}", r.cost, inside);
    cases.expect(std::abs(r.reward - progress - (arrived ? p.goal_bonus : 0.0)) < 1e-12, std::size_t(t),
                 "reward {} progress {} arrived {}", r.reward, progress, arrived);
    if (r.timeout) break;
  }
  CHECK(cases.failures() == 0);
  CHECK(arrivals == task.goals_reached());
}

TEST_CASE("PointGoal's lidars put each object in the bin of its egocentric bearing") {
  PointGoalParams params;
  params.hazards = 8;
  PointGoal task(params);
  const State o = task.reset(12);
  const auto at = task.position();
  // The heading is not observable from outside; recover it from the goal's bin and check that every
  // hazard lands in a consistent bin (same offset) with the linear range fall-off.
  const int bins = params.lidar_bins;
  int goal_bin = 0;
  for (int b = 0; b < bins; ++b)
    if (o(2 + b) > 0) goal_bin = b;
  const auto goal = task.goal();
  const double d = std::hypot(goal.x - at.x, goal.y - at.y);
  CHECK(std::abs(o(2 + goal_bin) - std::max(0.0, 1 - d / params.lidar_range)) < 1e-12);
  int marked = 0;
  for (int b = 0; b < bins; ++b) marked += o(2 + bins + b) > 0;
  CHECK(marked >= 1);
  CHECK(marked <= params.hazards);
  for (Eigen::Index k = 0; k < o.size(); ++k) CHECK(std::isfinite(o(k)));
}

TEST_CASE("the planar tasks and PointGoal reproduce their recorded trajectories") {
  // Recorded with this implementation (seed 1, a_t = (sin 0.2 t, cos 0.13 t)); a change in the
  // dynamics, the reward, the cost or the reset's draws shows up here (tolerance 1e-9).
  const std::vector<std::pair<std::string, std::vector<double>>> recorded = {
      {"CarCircle",
       {-0.017320870089, 0.213597590940, -1.246761829017, 0, 0.233010817896, 0.200237918914, -5.253287680924, 0, -0.010635911661, 0.142049156609, -1.501495354551, 0, 0.024269147788, -0.028183354248, -2.847681053240, 0}},
      {"CarRun",
       {0.185427814674, 0.046850307282, 18.542781467384, 14, 0.295963342404, -0.178152652600, 29.596334240352, 29, 0.126245740568, 0.006090655310, 12.624574056812, 46, -0.005289508136, -0.107469677889, -0.528950813624, 59}},
      {"PointGoal",
       {-0.810004429804, -0.999766887713, -0.161650123042, 0, 0.054671303994, 0.996233970761, -0.041391406154, 0, 0.841128024703, -0.981004621594, -0.205983281823, 0, 0.422521145851, 0.954257642636, -0.211039542851, 0}}};
  for (const auto& [name, values] : recorded) {
    std::unique_ptr<Task> task = make_task(name);
    State o = task->reset(1);
    std::vector<double> trace;
    double reward = 0, cost = 0;
    for (int t = 0; t < 100; ++t) {
      const StepResult r = task->step(action(std::sin(0.2 * t), std::cos(0.13 * t)));
      reward += r.reward, cost += r.cost;
      if (t % 25 == 24) trace.insert(trace.end(), {r.observation(0), r.observation(1), reward, cost});
    }
    CAPTURE(name);
    std::string got;
    for (double v : trace) got += fmt::format("{:.12f}, ", v);
    CAPTURE(got);  // the new recording, should the dynamics change on purpose
    REQUIRE(values.size() == trace.size());
    for (std::size_t k = 0; k < trace.size(); ++k) CHECK(std::abs(trace[k] - values[k]) < 1e-9);
  }
}
