// Bullet-Safety-Gym's Circle and Run tasks (v0, the version DSRL pins: bullet_safety_gym 1.4.0) for
// its four agents, Ball, Car, Drone and Ant, on Debian's Bullet 3.24 in double precision, the engine
// PyBullet wraps, with the world PyBullet builds: a Featherstone multibody world, gravity -9.81,
// frame_skip substeps of one held action per control step, 5 solver iterations, contact ERP 0.9, the
// default body damping 0.04 (built when CMake finds bullet-float64, GDCBF_WITH_BULLET). The robots are
// built by hand from the reference's URDF/MJCF files as PyBullet imports them (envs/src/bullet_circle_run/);
// docs/tasks.md lists every parameter with its source and the known differences.
#pragma once

#include "gdcbf/envs/task.hpp"

#include <Eigen/Core>

#include <memory>
#include <random>
#include <string_view>

namespace gdcbf::envs {

enum class BulletGoal { circle, run };
enum class BulletRobot { ball, car, drone, ant };

// One row per task (bullet_safety_gym 1.4.0 `builder.py` get_physics_parameters, the registrations'
// episode lengths).
struct BulletTaskSpec {
  std::string_view name;
  BulletRobot robot = BulletRobot::ball;
  BulletGoal goal = BulletGoal::circle;
  double time_step = 1.0 / 60;  // s, one substep
  int frame_skip = 6;           // substeps per control step
  int episode_length = 200;
};
const BulletTaskSpec& bullet_task_spec(std::string_view name);  // throws std::invalid_argument

// What a Circle or Run step earns and costs, from the state after the physics step (pure functions,
// tested at the thresholds): Circle's reward term 0.1 (x (-v_y) + y v_x) / (1 + |rho - 7|), cost where
// |x| > 6; Run's potential -60 |(x, y) - (1000, 0)|, cost where |y| > 2 or the speed exceeds the limit.
double circle_reward_term(double x, double y, double vx, double vy);
double run_potential(double x, double y);
struct BulletCost {
  double cost = 0, constraint = 0;  // constraint: > 0 exactly where cost is 1
};
BulletCost circle_cost(double x);
BulletCost run_cost(double y, double vx, double vy, double velocity_limit);

// Facts of the robots as built, for the physics tests: the Drone's hover rotor speed (agents.py's
// formula, 461.52 rad/s) and the Ant's total mass (PyBullet's density 1000: 182.18 kg).
double bullet_drone_hover_speed();
double bullet_ant_mass();

class BulletCircleRun final : public Task {
 public:
  explicit BulletCircleRun(const BulletTaskSpec& spec);
  ~BulletCircleRun() override;
  BulletCircleRun(const BulletCircleRun&) = delete;
  BulletCircleRun& operator=(const BulletCircleRun&) = delete;

  std::string_view name() const override { return spec_.name; }
  int observation_size() const override;
  int action_size() const override;
  int episode_length() const override { return spec_.episode_length; }
  double cost_limit() const override { return 10.0; }
  State reset(std::uint64_t seed) override;
  StepResult step(const State& action) override;

  const BulletTaskSpec& spec() const { return spec_; }
  double control_step() const override { return spec_.time_step * spec_.frame_skip; }
  double velocity_limit() const;  // m/s of the base's horizontal speed (Run's cost)
  // The base's centre of mass, world velocity, angular velocity and orientation (x, y, z, w).
  Eigen::Vector3d position() const;
  Eigen::Vector3d velocity() const;
  Eigen::Vector3d angular_velocity() const;
  Eigen::Vector4d orientation() const;
  bool alive() const;
  double mass() const;  // kg, of every body and link of the agent as built
  // The engine's share of a step, for the benchmark's bare baseline: the clipped action applied and the
  // world stepped, nothing observed, rewarded or counted.
  void step_physics(const State& action);
  // For tests: place the base (at rest, upright but for yaw) and give it a velocity.
  void set_state(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity);

 private:
  struct World;
  State observe() const;

  const BulletTaskSpec& spec_;
  std::unique_ptr<World> world_;
  double potential_ = 0;  // Run: the potential after the previous step
  int t_ = 0;
};

}  // namespace gdcbf::envs
