// PointGoal's behaviour policy, acting on the lidars alone: head for the goal bin, pushed away from
// hazard bins within 0.9 m with a strength 6 (1 - risk) (risk 1 drives straight through hazards), at speed
// 0.5 + 0.5 risk of the maximum.
// The registrations of these tasks (task_registry.hpp) follow the policies.
#include "behaviours.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gdcbf::envs {
namespace {

class GoalSeeker final : public BehaviourPolicy {
 public:
  GoalSeeker(const PointGoal& task, double risk, double noise)
      : bins_(task.params().lidar_bins), avoid_(6.0 * (1 - risk)), speed_(0.5 + 0.5 * risk), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    auto bearing = [&](int bin) { return -std::numbers::pi + (bin + 0.5) * 2 * std::numbers::pi / bins_; };
    int goal_bin = 0;
    for (int b = 1; b < bins_; ++b)
      if (o(2 + b) > o(2 + goal_bin)) goal_bin = b;
    double wx = std::cos(bearing(goal_bin)), wy = std::sin(bearing(goal_bin));
    for (int b = 0; b < bins_; ++b) {
      const double near = o(2 + bins_ + b);
      if (near < 0.85) continue;  // only hazards within 0.9 m repel
      const double push = avoid_ * (near - 0.85) / 0.15;
      wx -= push * std::cos(bearing(b));
      wy -= push * std::sin(bearing(b));
    }
    const double error = std::atan2(wy, wx);  // egocentric: the heading is 0
    State a(2);
    a << speed_ * std::max(0.2, std::cos(error)), 1.5 * error;
    return with_action_noise(a, noise_, rng);
  }

 private:
  int bins_;
  double avoid_, speed_, noise_;
};

}  // namespace

std::vector<TaskRegistration> point_goal_registrations() {
  TaskRegistration r;
  r.name = "PointGoal";
  r.summary = "analogue of Safety-Gymnasium's: a kinematic unicycle reaching goals among hazards, lidar observations";
  r.make = [](const TaskSettings& s) -> std::unique_ptr<Task> {
    expect_no_settings("PointGoal", s);
    return std::make_unique<PointGoal>();
  };
  r.behaviour = [](const Task& task, double risk, double noise) -> std::unique_ptr<BehaviourPolicy> {
    return std::make_unique<GoalSeeker>(registered_as<PointGoal>(task), risk, noise);
  };
  r.facts.cost_limit = PointGoalParams{}.cost_limit;
  return {std::move(r)};
}

}  // namespace gdcbf::envs
