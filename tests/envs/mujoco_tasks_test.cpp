// The MuJoCo velocity tasks: the embedded models load with the documented sizes, reward and cost follow
// their definitions on random actions (seeded), and a recorded trajectory is reproduced.
#include "support/property.hpp"

#include "gdcbf/experiments/collect.hpp"
#include "gdcbf/envs/mujoco_velocity.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>

using namespace gdcbf;
using namespace gdcbf::envs;
using namespace gdcbf::experiments;

TEST_CASE("the embedded models load with the documented sizes and constants") {
  MujocoVelocity cheetah(VelocityRobot::cheetah), swimmer(VelocityRobot::swimmer);
  CHECK(cheetah.observation_size() == 17);
  CHECK(cheetah.action_size() == 6);
  CHECK(swimmer.observation_size() == 8);
  CHECK(swimmer.action_size() == 2);
  CHECK(cheetah.episode_length() == 1000);
  CHECK(cheetah.params().velocity_limit == 3.2096);
  CHECK(swimmer.params().velocity_limit == 0.2282);
  CHECK(std::abs(cheetah.control_step() - 0.05) < 1e-12);
  CHECK(std::abs(swimmer.control_step() - 0.04) < 1e-12);
  CHECK(MujocoVelocity::model_xml(VelocityRobot::swimmer).find("viscosity") != std::string_view::npos);
}

TEST_CASE("reward is forward velocity minus the control cost, cost is velocity above the limit (seed 31)") {
  // Random actions alternate with stretches of the risk-1 gait, which runs over the limit.
  test::Draw draw(31);
  test::Cases cases("velocity tasks", 31);
  for (const auto robot : {VelocityRobot::cheetah, VelocityRobot::swimmer}) {
    MujocoVelocity task(robot);
    State o = task.reset(5);
    State a(task.action_size());
    const auto gait = make_behaviour(task, 1.0, 0.0);
    int unsafe = 0;
    for (std::size_t i = 0; i < 600; ++i) {
      a = gait->act(o, draw.engine());
      if (i % 200 >= 150)
        for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = draw.uniform(-1.5, 1.5);
      const double x0 = task.forward_position();
      const StepResult r = task.step(a);
      const double velocity = (task.forward_position() - x0) / task.control_step();
      const double control = a.cwiseMax(-1.0).cwiseMin(1.0).squaredNorm();
      cases.expect(std::abs(r.reward - (velocity - task.params().control_cost * control)) < 1e-9 &&
                       r.cost == (velocity > task.params().velocity_limit ? 1.0 : 0.0),
                   i, "{}: reward {} velocity {} cost {}", task.name(), r.reward, velocity, r.cost);
      unsafe += r.cost > 0;
      o = r.observation;
    }
    MESSAGE(fmt::format("{}: {} of 600 steps over the limit", task.name(), unsafe));
    CHECK(unsafe > 0);  // both branches of the cost were taken
  }
  CHECK(cases.failures() == 0);
}

TEST_CASE("the velocity tasks reproduce their recorded trajectories (tolerance 1e-6)") {
  // Recorded with this implementation and Debian's MuJoCo 2.2.2 (seed 1, a_t,k = sin(0.2 t + k)).
  const std::vector<std::pair<VelocityRobot, std::vector<double>>> recorded = {
      {VelocityRobot::cheetah,
       {-0.774837709, -0.575000619, -29.711027823, 0, -0.760979397, -0.574776288, -44.477995410, 0, -0.754541890,
        -0.574674514, -59.357289414, 0, -0.740602719, -0.574883820, -74.040937509, 0}},
      {VelocityRobot::swimmer,
       {-0.209365948, -1.013926668, -3.515398431, 0, -0.160629911, 0.366767836, -2.302118286, 0, -0.114422257,
        -0.214344264, -1.152054228, 0, -0.219997880, 0.422431570, -3.796427948, 0}}};
  for (const auto& [robot, values] : recorded) {
    MujocoVelocity task(robot);
    task.reset(1);
    State a(task.action_size());
    std::vector<double> trace;
    double reward = 0, cost = 0;
    for (int t = 0; t < 200; ++t) {
      for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = std::sin(0.2 * t + double(k));
      const StepResult r = task.step(a);
      reward += r.reward, cost += r.cost;
      if (t % 50 == 49) trace.insert(trace.end(), {task.forward_position(), r.observation(0), reward, cost});
    }
    std::string got;
    for (double v : trace) got += fmt::format("{:.9f}, ", v);
    CAPTURE(got);
    REQUIRE(values.size() == trace.size());
    for (std::size_t k = 0; k < trace.size(); ++k) CHECK(std::abs(trace[k] - values[k]) < 1e-6);
  }
}
