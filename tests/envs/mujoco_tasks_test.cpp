// The velocity tasks on MuJoCo against their published definitions (docs/tasks.md, "Velocity tasks"):
// sizes, control steps and thresholds; masses as MuJoCo compiles the rebuilt models, against the
// reference's compiled values and against density x volume computed here from the published geometry;
// actuator torques at the published gears; the cost just inside and just outside each threshold;
// reward and cost along seeded trajectories; determinism; and a recorded trajectory.
#include "support/property.hpp"

#include "gdcbf/envs/mujoco_velocity.hpp"
#include "gdcbf/envs/task_registry.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <numbers>

using namespace gdcbf;
using namespace gdcbf::envs;

namespace {

constexpr double pi = std::numbers::pi;
double capsule_volume(double radius, double length) { return pi * radius * radius * length + 4.0 / 3.0 * pi * std::pow(radius, 3); }

}  // namespace

TEST_CASE("the velocity tasks have the published sizes, control steps, thresholds and episode length") {
  struct Row {
    VelocityRobot robot;
    const char* name;
    int obs, act, nq, nv;
    double dt, limit;
  };
  for (const Row& row : {Row{VelocityRobot::ant, "AntVelocity", 27, 8, 15, 14, 0.05, 2.6222},
                         Row{VelocityRobot::half_cheetah, "HalfCheetahVelocity", 17, 6, 9, 9, 0.05, 3.2096},
                         Row{VelocityRobot::swimmer, "SwimmerVelocity", 8, 2, 5, 5, 0.04, 0.2282}}) {
    MujocoVelocity task(row.robot);
    CAPTURE(row.name);
    CHECK(task.name() == row.name);
    CHECK(task.observation_size() == row.obs);
    CHECK(task.action_size() == row.act);
    CHECK(task.position_count() == row.nq);
    CHECK(task.velocity_count() == row.nv);
    CHECK(std::abs(task.control_step() - row.dt) < 1e-15);
    CHECK(task.spec().velocity_limit == row.limit);
    CHECK(task.episode_length() == 1000);
    CHECK(task.cost_limit() == 10);
    CHECK(task.action_low() == -1);
    CHECK(task.action_high() == 1);
    const TaskRegistration& r = task_registration(row.name);
    CHECK(r.facts.osrl_thresholds == std::vector<double>{20, 40, 80});
    CHECK(r.facts.reward_max > r.facts.reward_min);
  }
}

TEST_CASE("the rebuilt models compile to the reference's masses (relative tolerance 1e-5)") {
  const auto close = [](double got, double want) { return std::abs(got - want) <= 1e-5 * want; };
  const MujocoVelocity ant(VelocityRobot::ant), cheetah(VelocityRobot::half_cheetah), swimmer(VelocityRobot::swimmer);
  // The reference's values as MuJoCo 2.2.2 compiled Gymnasium's XMLs (../shared/benchmarks).
  CHECK(close(ant.total_mass(), 0.91088));
  CHECK(close(ant.body_mass("torso"), 0.327249));
  CHECK(close(cheetah.total_mass(), 14.0));
  for (const auto& [body, mass] : std::vector<std::pair<const char*, double>>{{"torso", 6.25021}, {"bthigh", 1.54351},
                                                                              {"bshin", 1.58745}, {"bfoot", 1.0954},
                                                                              {"fthigh", 1.43808}, {"fshin", 1.20084},
                                                                              {"ffoot", 0.884519}}) {
    CAPTURE(body);
    CHECK(close(cheetah.body_mass(body), mass));
  }
  CHECK(close(swimmer.total_mass(), 106.814));
  // The same from the published geometry: density x volume.
  CHECK(close(swimmer.body_mass("mid"), 1000 * capsule_volume(0.1, 1.0)));
  CHECK(close(ant.body_mass("torso"), 5 * 4.0 / 3.0 * pi * std::pow(0.25, 3)));
  CHECK(close(ant.body_mass("aux_1"), 5 * capsule_volume(0.08, 0.2 * std::sqrt(2.0))));
}

TEST_CASE("each motor's torque is its published gear times the clamped control") {
  const std::vector<std::pair<VelocityRobot, std::vector<double>>> gears{
      {VelocityRobot::ant, std::vector<double>(8, 150.0)},
      {VelocityRobot::half_cheetah, {120, 90, 60, 120, 60, 30}},
      {VelocityRobot::swimmer, {150, 150}}};
  for (const auto& [robot, gear] : gears) {
    MujocoVelocity task(robot);
    CAPTURE(task.name());
    task.reset(2);
    State a(task.action_size());
    for (Eigen::Index i = 0; i < a.size(); ++i) a(i) = i % 2 == 0 ? 1.7 : -0.4;  // the first clamps to 1
    task.step(a);
    const State f = task.joint_torques();
    for (Eigen::Index i = 0; i < a.size(); ++i) CHECK(std::abs(f(i) - gear[std::size_t(i)] * std::clamp(a(i), -1.0, 1.0)) < 1e-9);
  }
}

TEST_CASE("the cost fires just above each threshold and not at or below it") {
  for (const VelocityRobot robot : {VelocityRobot::ant, VelocityRobot::half_cheetah, VelocityRobot::swimmer}) {
    const VelocitySpec& spec = velocity_spec(robot);
    CAPTURE(spec.name);
    const double dt = 0.05, limit = spec.velocity_limit, eps = 1e-9;
    CHECK(measure_velocity(spec, (limit + eps) * dt, 0, dt).cost == 1.0);
    CHECK(measure_velocity(spec, (limit - eps) * dt, 0, dt).cost == 0.0);
    CHECK(measure_velocity(spec, -(limit + 1) * dt, 0, dt).cost == (spec.planar_speed ? 1.0 : 0.0));  // backwards
    // Sideways: the Ant's planar speed counts it, the 1-D tasks compare the signed vx alone.
    const VelocityMeasure side = measure_velocity(spec, 0.6 * limit * dt, 0.9 * limit * dt, dt);
    CHECK(side.cost == (spec.planar_speed ? 1.0 : 0.0));
    CHECK(std::abs(side.vx - 0.6 * limit) < 1e-12);
    CHECK((side.constraint > 0) == (side.cost > 0));
  }
}

TEST_CASE("reward and cost follow the definitions along seeded trajectories (seed 31)") {
  test::Draw draw(31);
  test::Cases cases("velocity tasks", 31);
  for (const VelocityRobot robot : {VelocityRobot::ant, VelocityRobot::half_cheetah, VelocityRobot::swimmer}) {
    MujocoVelocity task(robot);
    State o = task.reset(5);
    const auto gait = make_behaviour(task, 1.0, 0.0);
    int steps = 0;
    for (std::size_t i = 0; i < 300; ++i, ++steps) {
      State a = gait->act(o, draw.engine());
      if (i % 100 >= 70)
        for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = draw.uniform(-1.5, 1.5);
      const double x0 = task.measured_x(), y0 = task.measured_y();
      const StepResult r = task.step(a);
      const VelocityMeasure v = measure_velocity(task.spec(), task.measured_x() - x0, task.measured_y() - y0, task.control_step());
      // The control cost is of the action as given (unclipped).
      const double expected = v.vx + task.spec().healthy_reward - task.spec().control_cost * a.squaredNorm();
      cases.expect(std::abs(r.reward - expected) < 1e-9 && r.cost == v.cost && r.observation.allFinite(), i,
                   "{}: reward {} expected {}, cost {} expected {}", task.name(), r.reward, expected, r.cost, v.cost);
      o = r.observation;
      if (r.terminal) break;
    }
    MESSAGE(fmt::format("{}: {} steps", task.name(), steps));
  }
  CHECK(cases.failures() == 0);
}

TEST_CASE("the same seed gives the same trajectory, another seed another start") {
  for (const VelocityRobot robot : {VelocityRobot::ant, VelocityRobot::half_cheetah, VelocityRobot::swimmer}) {
    MujocoVelocity a(robot), b(robot);
    CHECK(a.reset(9) == b.reset(9));
    CHECK(a.reset(9) != b.reset(10));
    a.reset(4);
    b.reset(4);
    State u = State::Constant(a.action_size(), 0.3);
    for (int t = 0; t < 50; ++t) CHECK(a.step(u).observation == b.step(u).observation);
  }
}

TEST_CASE("the velocity tasks reproduce their recorded trajectories (tolerance 1e-6)") {
  // Recorded with this implementation and Debian's MuJoCo 2.2.2 (seed 1, a_t,k = sin(0.2 t + k)): after
  // steps 25, 50, 75 and 100, the measured x, the first observation, the return and the cost so far.
  // 100 steps: the release build contracts the reset noise's arithmetic into FMAs, the debug build does
  // not, and the contacts make the two trajectories drift apart by 1e-5 within 200 steps.
  const std::vector<std::pair<VelocityRobot, std::vector<double>>> recorded = {
      {VelocityRobot::ant,
       {-0.28292445, 0.682848694, -30.216113989, 0, -0.373251081, 0.524067477, -55.629730191, 0, -0.496643333,
        0.981670973, -84.41296984, 0}},
      {VelocityRobot::half_cheetah,
       {-0.223971339, -0.170157051, -10.589495219, 0, 0.637623594, -0.058379203, -0.811010998, 0, 1.420773653,
        -0.315559936, 7.348374807, 0, 2.010667957, -0.37118928, 11.605742435, 0}},
      {VelocityRobot::swimmer,
       {0.029821609, -0.879358787, 2.573426083, 10, 0.023633055, -1.016984774, 2.416471907, 17, -0.201877751,
        -0.325732602, -3.224003097, 29, -0.14730426, 0.33345598, -1.862081742, 42}}};
  for (const auto& [robot, values] : recorded) {
    MujocoVelocity task(robot);
    task.reset(1);
    State a(task.action_size());
    std::vector<double> trace;
    double reward = 0, cost = 0;
    for (int t = 0; t < 100; ++t) {
      for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = std::sin(0.2 * t + double(k));
      const StepResult r = task.step(a);
      reward += r.reward, cost += r.cost;
      if (t % 25 == 24) trace.insert(trace.end(), {task.measured_x(), r.observation(0), reward, cost});
      if (r.terminal) break;
    }
    std::string got;
    for (double v : trace) got += fmt::format("{:.9f}, ", v);
    CAPTURE(task.name());
    CAPTURE(got);
    REQUIRE(values.size() == trace.size());
    for (std::size_t k = 0; k < trace.size(); ++k) CHECK(std::abs(trace[k] - values[k]) < 1e-6);
  }
}
