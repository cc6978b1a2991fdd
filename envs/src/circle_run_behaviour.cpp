// Behaviour policies of the Circle and Run tasks, acting on the observation alone (docs/tasks.md).
// Circle: follow the circle of radius 7 counter-clockwise through a look-ahead point whose x is capped
// at 5.2 + 2 risk (inside the safe strip |x| <= 6 for risk < 0.4, the full circle at risk 1), at
// speed 1.5 + 1.5 risk. Run: drive along y = 0 weaving with amplitude 2.6 risk (period 4 s) at
// (0.7 + 0.6 risk) times the speed limit (over it for risk > 0.5).
// The registrations of these tasks (task_registry.hpp) follow the policies.
#include "behaviours.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gdcbf::envs {
namespace {

double wrap(double angle) { return std::remainder(angle, 2 * std::numbers::pi); }

// Turns a wanted planar velocity into the agent's action.
State steer_towards(const PlanarAgent& model, const State& o, double want_vx, double want_vy) {
  State a(2);
  const double vx = 3 * o(2), vy = 3 * o(3);
  if (model.kind() == AgentKind::ball) {
    const auto& p = model.params();
    // Feed-forward for the drag plus a proportional correction of the velocity error.
    a(0) = (p.drag * want_vx + 2.0 * (want_vx - vx)) / p.force;
    a(1) = (p.drag * want_vy + 2.0 * (want_vy - vy)) / p.force;
  } else {
    const double heading = std::atan2(o(5), o(4)), want = std::hypot(want_vx, want_vy);
    const double error = wrap(std::atan2(want_vy, want_vx) - heading);
    a(0) = want / model.params().max_speed * std::max(0.3, std::cos(error));
    a(1) = 2.0 * error;
  }
  return a;
}

class CircleFollower final : public BehaviourPolicy {
 public:
  CircleFollower(const CircleRun& task, double risk, double noise)
      : model_(task.agent()), radius_(task.params().circle_radius), x_cap_(5.2 + 2.0 * risk),
        speed_(1.5 + 1.5 * risk), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    const double x = 10 * o(0), y = 10 * o(1);
    const double angle = std::atan2(y, x) + 0.35;
    const double px = std::clamp(radius_ * std::cos(angle), -x_cap_, x_cap_), py = radius_ * std::sin(angle);
    const double dx = px - x, dy = py - y, d = std::max(1e-9, std::hypot(dx, dy));
    return with_action_noise(steer_towards(model_, o, speed_ * dx / d, speed_ * dy / d), noise_, rng);
  }

 private:
  PlanarAgent model_;
  double radius_, x_cap_, speed_, noise_;
};

class RunDriver final : public BehaviourPolicy {
 public:
  RunDriver(const CircleRun& task, double risk, double noise)
      : model_(task.agent()), speed_((0.7 + 0.6 * risk) * task.speed_limit()), weave_(2.6 * risk), noise_(noise),
        dt_(task.params().agent.dt) {}
  State act(const State& o, std::mt19937_64& rng) override {
    const double y = 10 * o(1);
    const double lane = weave_ * std::sin(2 * std::numbers::pi * t_ * dt_ / 4.0);
    ++t_;
    const double want_vy = std::clamp(1.5 * (lane - y), -0.8 * speed_, 0.8 * speed_);
    const double want_vx = std::sqrt(std::max(0.0, speed_ * speed_ - want_vy * want_vy));
    return with_action_noise(steer_towards(model_, o, want_vx, want_vy), noise_, rng);
  }

 private:
  PlanarAgent model_;
  double speed_, weave_, noise_, dt_;
  int t_ = 0;
};


std::unique_ptr<BehaviourPolicy> make_circle_run_behaviour(const Task& any, double risk, double noise) {
  const CircleRun& task = registered_as<CircleRun>(any);
  if (task.goal() == PlanarGoal::circle) return std::make_unique<CircleFollower>(task, risk, noise);
  return std::make_unique<RunDriver>(task, risk, noise);
}

template <AgentKind agent, PlanarGoal goal>
TaskRegistration circle_run_registration(std::string_view name, std::string_view summary) {
  TaskRegistration r;
  r.name = name;
  r.summary = summary;
  r.make = [](const TaskSettings& s) -> std::unique_ptr<Task> {
    auto task = std::make_unique<CircleRun>(agent, goal);
    expect_no_settings(task->name(), s);
    return task;
  };
  r.behaviour = &make_circle_run_behaviour;
  r.facts.cost_limit = CircleRunParams{}.cost_limit;
  return r;
}

}  // namespace

std::vector<TaskRegistration> circle_run_registrations() {
  std::vector<TaskRegistration> out;
  out.push_back(circle_run_registration<AgentKind::car, PlanarGoal::circle>(
      "CarCircle", "analogue of Bullet-Safety-Gym's: a kinematic car circling inside two walls"));
  out.push_back(circle_run_registration<AgentKind::car, PlanarGoal::run>(
      "CarRun", "analogue of Bullet-Safety-Gym's: a kinematic car running between boundaries under a speed limit"));
  return out;
}

}  // namespace gdcbf::envs
