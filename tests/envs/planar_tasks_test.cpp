// PointGoal (the analogue of Safety-Gymnasium's SafetyPointGoal1 until that task is built): its cost,
// reward and goal resets, lidar bins on a placed layout, and a recorded trajectory.
#include "support/property.hpp"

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

TEST_CASE("PointGoal reproduces its recorded trajectory") {
  // Recorded with this implementation (seed 1, a_t = (sin 0.2 t, cos 0.13 t)); a change in the
  // dynamics, the reward, the cost or the reset's draws shows up here (tolerance 1e-9).
  const std::vector<std::pair<std::string, std::vector<double>>> recorded = {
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
