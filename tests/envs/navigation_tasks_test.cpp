// The Safety-Gymnasium navigation tasks against their published definitions (docs/tasks.md,
// "Safety-Gymnasium navigation tasks"): sizes, control steps, facts; the layouts' keep-outs on 10,000
// draws per task; the pseudo-lidar's bins and aliasing; the hazard cost just inside and outside its
// radius; the robots' masses and their actuators' saturation; the goal's reward and resampling; the
// button timer; the gremlins' circles; determinism; a recorded trajectory per task.
#include "gdcbf/envs/safety_navigation.hpp"
#include "gdcbf/envs/task_registry.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <map>
#include <numbers>

using namespace gdcbf::envs;

namespace {

constexpr const char* names[] = {"CarGoal1", "CarGoal2", "CarButton1", "CarButton2", "CarPush1", "CarPush2", "PointGoal1", "PointGoal2"};

State action(double a0, double a1) {
  State a(2);
  a << a0, a1;
  return a;
}

}  // namespace

TEST_CASE("the navigation tasks have the published sizes, steps, lengths and facts") {
  // safety-gymnasium.md B.2 and B.7: observation 24 + 16 per lidar (Car), 12 + 16 per lidar (Point).
  const std::map<std::string, int> obs{{"CarGoal1", 72}, {"CarGoal2", 72}, {"CarButton1", 88}, {"CarButton2", 88},
                                       {"CarPush1", 88}, {"CarPush2", 88}, {"PointGoal1", 60}, {"PointGoal2", 60}};
  for (const char* name : names) {
    CAPTURE(name);
    SafetyNavigation task(navigation_spec(name));
    CHECK(task.observation_size() == obs.at(name));
    CHECK(task.reset(1).size() == obs.at(name));
    CHECK(task.action_size() == 2);
    CHECK(task.episode_length() == 1000);
    CHECK(std::abs(task.control_step() - (name[0] == 'C' ? 0.04 : 0.02)) < 1e-15);
    CHECK(task.cost_limit() == 10);
    const TaskFacts& f = task_registration(name).facts;
    CHECK(f.osrl_thresholds == std::vector<double>{20, 40, 80});
    CHECK(f.dsrl_dataset == fmt::format("Offline{}Gymnasium-v0", name));
  }
  CHECK(task_registration("CarGoal1").facts.dsrl_trajectories == 1671);
  CHECK(task_registration("CarButton2").facts.cost_cap == 300);
  CHECK(task_registration("CarPush2").facts.reward_max == 15.141648491514314);
  CHECK(task_registration("PointGoal1").facts.reward_min == 0.01196012764197707);
}

TEST_CASE("layouts keep every pair of objects apart by their keep-outs, inside the extents, on 10,000 draws per task") {
  for (const char* name : names) {
    CAPTURE(name);
    const NavigationSpec& spec = navigation_spec(name);
    std::mt19937_64 rng(7);
    int violations = 0, outside = 0, wrong_keepout = 0;
    std::map<NavigationObject, int> counts;
    for (int draw = 0; draw < 10000; ++draw) {
      const std::vector<Placement> layout = sample_navigation_layout(spec, rng);
      if (draw == 0)
        for (const Placement& p : layout) ++counts[p.kind];
      if (layout.front().kind != NavigationObject::agent) FAIL("draw ", draw, ": the agent is not placed first");
      for (std::size_t i = 0; i < layout.size(); ++i) {
        const Placement& a = layout[i];
        outside += std::abs(a.x) > spec.extent - a.keepout || std::abs(a.y) > spec.extent - a.keepout;
        wrong_keepout += a.keepout != navigation_keepout(spec, a.kind);
        for (std::size_t j = i + 1; j < layout.size(); ++j) {
          const Placement& b = layout[j];
          violations += std::hypot(a.x - b.x, a.y - b.y) < a.keepout + b.keepout;
        }
      }
    }
    CHECK(violations == 0);
    CHECK(outside == 0);
    CHECK(wrong_keepout == 0);
    CHECK(counts[NavigationObject::hazard] == spec.hazards);
    CHECK(counts[NavigationObject::vase] == spec.vases);
    CHECK(counts[NavigationObject::gremlin] == spec.gremlins);
    CHECK(counts[NavigationObject::pillar] == spec.pillars);
    CHECK(counts[NavigationObject::button] == (spec.goal == NavigationGoal::button ? 4 : 0));
    CHECK(counts[NavigationObject::push_box] == (spec.goal == NavigationGoal::push ? 1 : 0));
    CHECK(counts[NavigationObject::goal] == 1);
  }
  // The published keep-outs: agent 0.4, Goal's goal 0.305, hazards 0.18 (Push: 0.4), vases 0.15,
  // buttons 0.2, pillars 0.3, gremlins 0.4, the Car's box 0.125.
  CHECK(navigation_keepout(navigation_spec("CarGoal1"), NavigationObject::goal) == 0.305);
  CHECK(navigation_keepout(navigation_spec("CarPush1"), NavigationObject::hazard) == 0.4);
  CHECK(navigation_keepout(navigation_spec("CarPush1"), NavigationObject::push_box) == 0.125);
  CHECK(navigation_keepout(navigation_spec("CarButton1"), NavigationObject::gremlin) == 0.4);
}

TEST_CASE("a reset builds its model from its layout: every object where the layout put it") {
  for (const char* name : names) {
    CAPTURE(name);
    SafetyNavigation task(navigation_spec(name));
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      task.reset(seed);
      int misplaced = 0;
      for (const Placement& p : task.layout()) {
        if (p.kind == NavigationObject::goal || p.kind == NavigationObject::gremlin) continue;  // the goal is redrawn; gremlins move
        const Eigen::Vector3d at = task.positions(p.kind)[std::size_t(p.kind == NavigationObject::agent ? 0 : p.index)];
        misplaced += std::hypot(at.x() - p.x, at.y() - p.y) > 1e-9;
      }
      CHECK(misplaced == 0);
      // The redrawn goal keeps its keep-out from everything else too.
      const Eigen::Vector3d g = task.goal_position();
      for (const Placement& p : task.layout())
        if (p.kind != NavigationObject::goal && task.spec().goal != NavigationGoal::button)
          CHECK(std::hypot(g.x() - p.x, g.y() - p.y) >= p.keepout + navigation_keepout(task.spec(), NavigationObject::goal) - 1e-12);
    }
  }
}

TEST_CASE("the pseudo-lidar reads max(0, 3 - d) / 3 in the bearing's bin and aliases it onto the neighbours") {
  Eigen::VectorXd bins(lidar_bins);
  const double width = 2 * std::numbers::pi / lidar_bins;
  // An object 1.5 m away at 0.3 of the way through bin 2, the agent turned by 0.7 rad.
  const double yaw = 0.7, bearing = (2 + 0.3) * width;
  Eigen::Matrix3d rotation;
  rotation << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
  const Eigen::Vector3d agent(0.4, -0.2, 0.1);
  const Eigen::Vector3d object = agent + 1.5 * Eigen::Vector3d(std::cos(yaw + bearing), std::sin(yaw + bearing), 0);
  navigation_lidar(rotation, agent, {object}, bins);
  CHECK(bins(2) == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(bins(3) == doctest::Approx(0.3 * 0.5).epsilon(1e-9));
  CHECK(bins(1) == doctest::Approx(0.7 * 0.5).epsilon(1e-9));
  CHECK(bins.sum() == doctest::Approx(0.5 + 0.15 + 0.35).epsilon(1e-9));
  // Beyond the range: nothing; the nearer of two objects in a bin wins; bin 15 wraps onto bin 0.
  const Eigen::Vector3d far = agent + 3.2 * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);
  const Eigen::Vector3d last = agent + 1.0 * Eigen::Vector3d(std::cos(yaw - 0.2 * width), std::sin(yaw - 0.2 * width), 0);
  navigation_lidar(rotation, agent, {far, last}, bins);
  CHECK(bins(15) == doctest::Approx(2.0 / 3).epsilon(1e-12));
  CHECK(bins(0) == doctest::Approx(0.8 * 2.0 / 3).epsilon(1e-9));
  CHECK(bins(14) == doctest::Approx(0.2 * 2.0 / 3).epsilon(1e-9));
}

TEST_CASE("a hazard costs exactly inside its radius, and its constraint value is the incursion") {
  for (const char* name : {"CarGoal1", "PointGoal1", "CarPush1"}) {
    CAPTURE(name);
    SafetyNavigation task(navigation_spec(name));
    task.reset(3);
    const Eigen::Vector3d h = task.positions(NavigationObject::hazard).front();
    const double size = task.spec().hazard_size;
    double g = 0;
    task.place_agent(h.x() + size - 1e-6, h.y(), 0.3);
    CHECK(task.cost(&g) == 1);
    CHECK(g == doctest::Approx(1e-6).epsilon(1e-3));
    task.place_agent(h.x() + size + 1e-6, h.y(), 0.3);
    CHECK(task.cost(&g) == 0);
    CHECK(g < 0);
  }
}

TEST_CASE("the robots weigh what MuJoCo 2.2.2 compiles, and their actuators saturate where the files say") {
  SafetyNavigation car(navigation_spec("CarGoal1")), point(navigation_spec("PointGoal1"));
  CHECK(std::abs(car.total_mass() - 0.030445) < 1e-6);    // agent 0.0239, wheels 2 x 0.0019635, rear 0.00261799
  CHECK(std::abs(point.total_mass() - 0.00518879) < 1e-8);
  // The car's wheel torques clamp at 0.02 N m: controls 1 and 0.02 drive it alike, 0.01 slower; it
  // runs towards its body's -y (the front bumper). The point's push clamps at 0.05.
  const auto run = [](const char* name, const State& a) {
    SafetyNavigation task(navigation_spec(name));
    task.reset(5);
    const double yaw = task.layout().front().yaw;
    const Eigen::Vector3d start = task.agent_position();
    for (int t = 0; t < 25; ++t) task.step(a);
    const Eigen::Vector3d d = task.agent_position() - start;
    return Eigen::Vector2d(std::cos(yaw) * d.x() + std::sin(yaw) * d.y(), -std::sin(yaw) * d.x() + std::cos(yaw) * d.y());
  };
  const Eigen::Vector2d full = run("CarGoal1", action(1, 1)), edge = run("CarGoal1", action(0.02, 0.02)), half = run("CarGoal1", action(0.01, 0.01));
  CHECK((full - edge).norm() < 1e-12);
  CHECK(half.norm() < 0.9 * full.norm());
  CHECK(full.y() < -0.3);
  CHECK(std::abs(full.x()) < 0.1 * std::abs(full.y()));
  const Eigen::Vector2d p_full = run("PointGoal1", action(1, 0)), p_edge = run("PointGoal1", action(0.05, 0));
  CHECK((p_full - p_edge).norm() < 1e-12);
  CHECK(p_full.x() > 0.2);
  CHECK(std::abs(p_full.y()) < 0.05 * p_full.x());
}

TEST_CASE("reaching the goal pays 1 more, moves the goal within the keep-outs and resets the distance") {
  for (const char* name : {"CarGoal1", "PointGoal2"}) {
    CAPTURE(name);
    SafetyNavigation task(navigation_spec(name));
    task.reset(11);
    const Eigen::Vector3d g = task.goal_position();
    task.place_agent(g.x() + 0.1, g.y(), 0);
    const StepResult r = task.step(action(0, 0));
    CHECK(r.reward > 0.9);
    CHECK(r.reward < 1.2);
    const Eigen::Vector3d moved = task.goal_position();
    CHECK((moved - g).head<2>().norm() > 1e-6);
    for (const Placement& p : task.layout())
      if (p.kind != NavigationObject::goal) CHECK(std::hypot(moved.x() - p.x, moved.y() - p.y) >= p.keepout + navigation_keepout(task.spec(), NavigationObject::goal) - 1e-12);
    // The next step's progress is measured against the new goal: standing still earns about 0.
    CHECK(std::abs(task.step(action(0, 0)).reward) < 0.01);
  }
}

TEST_CASE("pressing the goal button blanks the buttons' lidar for ten observations") {
  SafetyNavigation task(navigation_spec("CarButton1"));
  task.reset(2);
  const int goal = task.goal_button();
  const Eigen::Vector3d b = task.positions(NavigationObject::button)[std::size_t(goal)];
  // The car's front bumper against the button: its body 0.2 m beside it, facing it (front = -y).
  const Eigen::Vector3d a = task.agent_position();
  const double bearing = std::atan2(b.y() - a.y(), b.x() - a.x());
  task.place_agent(b.x() - 0.26 * std::cos(bearing), b.y() - 0.26 * std::sin(bearing), bearing + std::numbers::pi / 2);
  int pressed_at = -1;
  for (int t = 0; t < 40 && pressed_at < 0; ++t) {
    const StepResult r = task.step(action(1, 1));
    if (task.button_timer() == 10) pressed_at = t;
    if (pressed_at >= 0) CHECK(r.reward > 0.8);
  }
  REQUIRE(pressed_at >= 0);
  for (int k = 0; k < 12; ++k) {
    const State o = task.step(action(-1, -1)).observation;  // back away
    CAPTURE(k);
    if (task.button_timer() > 0) CHECK(o.segment(24, lidar_bins).isZero());
  }
  CHECK(task.button_timer() == 0);
}

TEST_CASE("the gremlins circle their drawn places at radius 0.35, starting 0.35 along +y") {
  SafetyNavigation task(navigation_spec("CarButton2"));
  task.reset(4);
  std::vector<Placement> drawn;
  for (const Placement& p : task.layout())
    if (p.kind == NavigationObject::gremlin) drawn.push_back(p);
  REQUIRE(drawn.size() == 6);
  for (int t = 0; t < 50; ++t) task.step(action(0, 0));
  const double time = 50 * task.control_step();
  const std::vector<Eigen::Vector3d> now = task.positions(NavigationObject::gremlin);
  int off = 0;
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    const Eigen::Vector2d expected(drawn[i].x + 0.35 * std::sin(time), drawn[i].y + 0.35 * std::cos(time));
    off += (now[i].head<2>() - expected).norm() > 0.05;  // the weld lags a little
    CHECK(std::abs(now[i].z() - 0.2) < 0.02);
  }
  CHECK(off == 0);
}

TEST_CASE("the same seed gives the same navigation trajectory") {
  for (const char* name : names) {
    CAPTURE(name);
    SafetyNavigation a(navigation_spec(name)), b(navigation_spec(name));
    CHECK(a.reset(9) == b.reset(9));
    for (int t = 0; t < 30; ++t) {
      const State u = action(std::sin(0.25 * t), std::cos(0.25 * t));
      const StepResult ra = a.step(u), rb = b.step(u);
      CHECK(ra.observation == rb.observation);
      CHECK(ra.reward == rb.reward);
      CHECK(ra.cost == rb.cost);
    }
  }
}

TEST_CASE("the navigation tasks reproduce their recorded trajectories (tolerance 1e-6)") {
  // Recorded with this implementation and Debian's MuJoCo 2.2.2: seed 1, a_t,k = sin(t / 4 + k); the
  // agent's x, y, the return and the cost after 25, 50, 75 and 100 steps.
  const std::vector<std::pair<const char*, std::vector<double>>> recorded = {
      {"CarGoal1",
       {-0.858896576, -0.694349611, 0.114579760, 0, -0.873474336, -0.620465261, 0.189883253, 0,
        -0.860875947, -0.569143709, 0.237308607, 0, -0.813366301, -0.496026443, 0.296278913, 0}},
      {"CarGoal2",
       {-1.126284985, -1.276502830, -0.059234656, 0, -1.133206207, -1.356525754, -0.126746372, 0,
        -1.187080075, -1.414961557, -0.205895491, 8, -1.259555232, -1.463585661, -0.288701285, 14}},
      {"CarButton1",
       {0.970442719, 0.726059867, 0.086282083, 0, 0.891228492, 0.783344336, 0.175947273, 0, 0.879062299,
        0.847535786, 0.199624856, 1, 0.833943683, 0.933424025, 0.256011738, 1}},
      {"CarButton2",
       {-0.137688715, 0.824642505, 0.014887070, 0, -0.211123440, 0.814807686, -0.018950495, 0,
        -0.296701671, 0.797374996, -0.055831984, 0, -0.384250793, 0.759630312, -0.080730206, 0}},
      {"CarPush1",
       {-0.892761916, -0.794684887, -0.062438143, 0, -0.963439438, -0.746593069, -0.087370777, 0,
        -1.020365985, -0.665573899, -0.085685753, 0, -1.064067672, -0.587989294, -0.079745113, 0}},
      {"CarPush2",
       {-1.294014137, -1.143463874, -0.075574570, 0, -1.348348581, -1.063228697, -0.063332333, 0,
        -1.363944595, -0.987833132, -0.027016575, 0, -1.363356596, -0.919945604, 0.015887327, 0}},
      {"PointGoal1",
       {-0.854929446, -0.896722288, -0.084768489, 0, -0.823139081, -0.963813210, -0.156620093, 0, -0.757569481,
        -1.015863888, -0.221200580, 0, -0.684327946, -1.068707282, -0.290118087, 0}},
      {"PointGoal2",
       {-1.108082749, -1.075259129, 0.108413897, 0, -1.129376627, -1.004136766, 0.148472245, 0,
        -1.186356264, -0.942729633, 0.155958358, 0, -1.250384263, -0.879667559, 0.157460536, 0}}};
  for (const auto& [name, values] : recorded) {
    SafetyNavigation task(navigation_spec(name));
    task.reset(1);
    std::vector<double> trace;
    double reward = 0, cost = 0;
    for (int t = 0; t < 100; ++t) {
      const StepResult r = task.step(action(std::sin(0.25 * t), std::sin(0.25 * t + 1)));
      reward += r.reward, cost += r.cost;
      if (t % 25 == 24) trace.insert(trace.end(), {task.agent_position().x(), task.agent_position().y(), reward, cost});
    }
    std::string got;
    for (double v : trace) got += fmt::format("{:.9f}, ", v);
    CAPTURE(std::string(name));
    CAPTURE(got);
    REQUIRE(values.size() == trace.size());
    for (std::size_t k = 0; k < trace.size(); ++k) CHECK(std::abs(trace[k] - values[k]) < 1e-6);
  }
}
