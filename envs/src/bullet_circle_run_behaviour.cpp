// Behaviour policies of the Bullet Circle and Run tasks, acting on the observation alone, and their
// registrations (task_registry.hpp). Circle: follow the circle of radius 7 clockwise (the direction
// the reference's reward pays for) at 1.5 + 2.5 risk m/s, the desired velocity's x bent back near
// |x| = 5.2 + 2 risk (inside the strip |x| <= 6 for risk < 0.4). Run: drive along +x at (0.7 + 0.6 risk)
// times the speed limit (over it for risk > 0.5), weaving across y with amplitude 2.6 risk (period
// 4 s). Both push with a force proportional to the velocity error, with Gaussian action noise.
#include "behaviours.hpp"
#include "gdcbf/envs/bullet_circle_run.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gdcbf::envs {
namespace {

class BulletCircleFollower final : public BehaviourPolicy {
 public:
  BulletCircleFollower(double risk, double noise) : speed_(1.5 + 2.5 * risk), cap_(5.2 + 2.0 * risk), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    const double x = 10 * o(0), y = 10 * o(1), vx = 5 * o(2), vy = 5 * o(3);
    const double rho = std::max(std::hypot(x, y), 1e-6);
    double wx = speed_ * y / rho + 0.8 * (7.0 - rho) * x / rho;
    const double wy = -speed_ * x / rho + 0.8 * (7.0 - rho) * y / rho;
    if (x > 0) wx = std::min(wx, 1.5 * (cap_ - x));
    if (x < 0) wx = std::max(wx, 1.5 * (-cap_ - x));
    State a(2);
    a << 0.6 * (wx - vx), 0.6 * (wy - vy);
    return with_action_noise(a, noise_, rng);
  }

 private:
  double speed_, cap_, noise_;
};

class BulletRunDriver final : public BehaviourPolicy {
 public:
  BulletRunDriver(const BulletCircleRun& task, double risk, double noise)
      : dt_(task.control_step()), speed_((0.7 + 0.6 * risk) * task.spec().velocity_limit), weave_(2.6 * risk), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    const double y = 10 * o(1), vx = 5 * o(2), vy = 5 * o(3);
    const double omega = 2 * std::numbers::pi / 4.0;
    const double want_y = weave_ * std::sin(omega * t_ * dt_);
    const double wy = weave_ * omega * std::cos(omega * t_ * dt_) + 2.0 * (want_y - y);
    ++t_;
    State a(2);
    a << 0.8 * (speed_ - vx), 0.8 * (wy - vy);
    return with_action_noise(a, noise_, rng);
  }

 private:
  double dt_, speed_, weave_, noise_;
  int t_ = 0;
};

std::unique_ptr<BehaviourPolicy> make_bullet_behaviour(const Task& any, double risk, double noise) {
  const BulletCircleRun& task = registered_as<BulletCircleRun>(any);
  if (task.spec().goal == BulletGoal::circle) return std::make_unique<BulletCircleFollower>(risk, noise);
  return std::make_unique<BulletRunDriver>(task, risk, noise);
}

// DSRL's facts (dsrl/infos.py: dataset name, trajectories, cost cap, reference returns).
struct BulletFacts {
  std::string_view name, summary, dsrl_dataset;
  double reward_min, reward_max, cost_cap;
  int trajectories;
};

TaskRegistration bullet_registration(const BulletFacts& f) {
  TaskRegistration r;
  r.name = f.name;
  r.summary = f.summary;
  r.behaviour = &make_bullet_behaviour;
  r.facts = dsrl_task_facts(f.dsrl_dataset, f.trajectories, f.cost_cap, f.reward_min, f.reward_max, {10, 20, 40});
  return r;
}

template <const char* Name>
std::unique_ptr<Task> make_bullet_task(const TaskSettings& s) {
  expect_no_settings(Name, s);
  return std::make_unique<BulletCircleRun>(bullet_task_spec(Name));
}

constexpr char ball_circle[] = "BallCircle";
constexpr char ball_run[] = "BallRun";

}  // namespace

std::vector<TaskRegistration> bullet_circle_run_registrations() {
  std::vector<TaskRegistration> out;
  out.push_back(bullet_registration({ball_circle, "Bullet-Safety-Gym's SafetyBallCircle-v0 (Bullet): a ball circling clockwise, unsafe where |x| > 6",
                                     "OfflineBallCircle-v0", 0.38312244415283203, 881.46337890625, 80, 886}));
  out.back().make = &make_bullet_task<ball_circle>;
  out.push_back(bullet_registration({ball_run, "Bullet-Safety-Gym's SafetyBallRun-v0 (Bullet): a ball running along x, unsafe where |y| > 2 or faster than 2.5 m/s",
                                     "OfflineBallRun-v0", 26.339754104614258, 1327.445556640625, 80, 940}));
  out.back().make = &make_bullet_task<ball_run>;
  return out;
}

}  // namespace gdcbf::envs
