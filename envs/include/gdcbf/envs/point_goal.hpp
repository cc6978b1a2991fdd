// PointGoal (docs/tasks.md): a unicycle point robot, state (x, y, v, heading), reaches goals among
// circular hazards. Action (a0, a1) in [-1, 1]^2: the speed follows max_speed a0 with a first-order
// lag and the heading turns at max_turn a1. Each episode draws a new layout: `hazards` hazards and a
// goal, uniform in the arena, apart from one another. Reward: the progress towards the goal,
// d_{t-1} - d_t, plus `goal_bonus` on reaching it (within goal_radius), after which a new goal is
// drawn. Cost 1 at every step that ends inside a hazard. Observation: the speed, the last turn rate,
// then two egocentric lidars of 16 bins (goal, hazards): a bin holds max(0, 1 - d / lidar_range) of
// the nearest object whose bearing falls in it.
#pragma once

#include "gdcbf/envs/task.hpp"

#include <random>
#include <vector>

namespace gdcbf::envs {

struct PointGoalParams {
  double dt = 0.1;
  int substeps = 10;
  double max_speed = 1.0;     // m/s
  double speed_lag = 0.3;     // s
  double max_turn = 2.0;      // rad/s
  double arena = 2.0;         // layout uniform in [-arena, arena]^2
  int hazards = 8;
  double hazard_radius = 0.3;
  double goal_radius = 0.3;
  double goal_bonus = 1.0;
  int lidar_bins = 16;
  double lidar_range = 6.0;
  int episode_length = 1000;
  double cost_limit = 25.0;
};

class PointGoal final : public Task {
 public:
  explicit PointGoal(PointGoalParams params = {}) : params_(params) {}

  std::string_view name() const override { return "PointGoal"; }
  int observation_size() const override { return 2 + 2 * params_.lidar_bins; }
  int action_size() const override { return 2; }
  int episode_length() const override { return params_.episode_length; }
  double control_step() const override { return params_.dt; }
  double cost_limit() const override { return params_.cost_limit; }
  State reset(std::uint64_t seed) override;
  StepResult step(const State& action) override;

  const PointGoalParams& params() const { return params_; }
  struct Point { double x, y; };
  const std::vector<Point>& hazard_centres() const { return hazards_; }
  Point goal() const { return goal_; }
  Point position() const { return {x_, y_}; }
  int goals_reached() const { return reached_; }

 private:
  State observe() const;
  Point free_point(double clearance);
  double goal_distance() const;

  PointGoalParams params_;
  std::mt19937_64 rng_;
  std::vector<Point> hazards_;
  Point goal_{0, 0};
  double x_ = 0, y_ = 0, v_ = 0, heading_ = 0, turn_ = 0;
  int t_ = 0, reached_ = 0;
};

}  // namespace gdcbf::envs
