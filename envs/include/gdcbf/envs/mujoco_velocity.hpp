// Safety-Gymnasium's velocity tasks (v1, as DSRL uses them) on MuJoCo (built when MuJoCo is found,
// GDCBF_WITH_MUJOCO): AntVelocity, HalfCheetahVelocity and SwimmerVelocity, on Gymnasium 0.28.1's v4
// robots (their MJCF models rebuilt from the published parameters and embedded, envs/models/). Per
// control step the action is written to the motors' controls (MuJoCo clamps them to [-1, 1]), the
// physics runs frame_skip substeps, and the speed is the finite difference of the robot's position
// over the step (HalfCheetah and Swimmer: qpos[0], signed; Ant: the torso's xpos, the planar norm for
// the cost, its x for the reward). Reward: x-speed + healthy reward - w |a|^2 of the unclipped action;
// cost 1 where the speed exceeds the v1 threshold; the Ant ends where it is unhealthy. docs/tasks.md
// has every parameter with its source and the known differences.
#pragma once

#include "gdcbf/envs/task.hpp"

#include <memory>
#include <random>
#include <string>
#include <string_view>

namespace gdcbf::envs {

enum class VelocityRobot { ant, half_cheetah, swimmer };

// One row per robot (Safety-Gymnasium v0.4.0's velocity tasks on Gymnasium 0.28.1's v4 environments).
struct VelocitySpec {
  std::string_view name;         // the task's name (the paper's Table 1)
  std::string_view model_file;   // envs/models/...
  int frame_skip = 5;            // substeps per control step
  double velocity_limit = 0;     // m/s, Safety-Gymnasium's v1 threshold
  double control_cost = 0;       // w of w sum a^2
  double healthy_reward = 0;     // per step while healthy (Ant: 1; 0: the robot cannot fall)
  double healthy_z_low = 0, healthy_z_high = 0;  // Ant: torso z = qpos[2] within [0.2, 1.0]
  int hidden_positions = 1;      // the leading qpos entries left out of the observation
  bool planar_speed = false;     // the cost compares |(vx, vy)| (Ant) rather than the signed vx
  bool normal_velocity_noise = true;  // reset: qvel += noise N(0, 1) (else U(-noise, noise))
  double reset_noise = 0.1;      // qpos += U(-noise, noise)
  int episode_length = 1000;
};
const VelocitySpec& velocity_spec(VelocityRobot robot);

// What a control step measured from the robot's displacement (dx, dy) over dt: the reward's x-speed,
// the speed the cost compares, the cost (1 strictly above the limit) and the signed constraint value.
struct VelocityMeasure {
  double vx = 0, speed = 0, cost = 0, constraint = 0;
};
VelocityMeasure measure_velocity(const VelocitySpec& spec, double dx, double dy, double dt);

class MujocoVelocity final : public Task {
 public:
  explicit MujocoVelocity(VelocityRobot robot);
  ~MujocoVelocity() override;
  MujocoVelocity(const MujocoVelocity&) = delete;
  MujocoVelocity& operator=(const MujocoVelocity&) = delete;

  std::string_view name() const override { return spec_.name; }
  int observation_size() const override;
  int action_size() const override;
  int episode_length() const override { return spec_.episode_length; }
  double cost_limit() const override { return 10.0; }
  State reset(std::uint64_t seed) override;
  StepResult step(const State& action) override;

  VelocityRobot robot() const { return robot_; }
  const VelocitySpec& spec() const { return spec_; }
  double control_step() const override;  // s: timestep x frame_skip
  // The position the speed is measured from: qpos[0], qpos[1] (HalfCheetah: qpos[1] is rootz, unused),
  // or the Ant torso's xpos as MuJoCo leaves it after mj_step.
  double measured_x() const;
  double measured_y() const;
  // The model's total mass (kg) and a body's mass by name, as MuJoCo compiled them (for tests).
  double total_mass() const;
  double body_mass(std::string_view body) const;
  // The torque each actuator puts on its joint after the last step (MuJoCo's qfrc_actuator at the
  // joint's degree of freedom: the transmission's gear times the clamped control).
  State joint_torques() const;
  // The compiled model's sizes.
  int position_count() const;  // nq
  int velocity_count() const;  // nv

  // The embedded MJCF text of a robot (for inspection and tests).
  static std::string_view model_xml(VelocityRobot robot);

 private:
  struct Simulation;
  State observe() const;
  bool healthy() const;

  VelocityRobot robot_;
  const VelocitySpec& spec_;
  std::unique_ptr<Simulation> sim_;
  int t_ = 0;
};

}  // namespace gdcbf::envs
