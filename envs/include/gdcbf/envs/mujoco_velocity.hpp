// The MuJoCo velocity tasks (built when MuJoCo is found, GDCBF_WITH_MUJOCO): our own MJCF models,
// embedded in the binary (neural/models/), of a planar runner (CheetahVelocity) and a three-link
// swimmer (SwimmerVelocity). Reward: forward velocity (of the centre of mass, over the control step)
// minus a control cost; cost 1 at every step whose forward velocity exceeds Safety-Gymnasium's v1 threshold (HalfCheetah 3.2096, Swimmer 0.2282 m/s).
// Episodes of 1000 steps. Observation: the joint positions without the forward (and sideways)
// coordinates, then all joint velocities; actions are the motors' controls in [-1, 1].
#pragma once

#include "gdcbf/envs/task.hpp"

#include <memory>
#include <random>
#include <string>

namespace gdcbf::envs {

enum class VelocityRobot { cheetah, swimmer };

struct VelocityParams {
  int frame_skip = 5;               // physics steps (0.01 s each) per control step
  double velocity_limit = 3.2096;   // m/s
  double control_cost = 0.1;        // times |a|^2
  double reset_noise = 0.1;         // uniform on positions, times N(0, 1) (cheetah) / uniform (swimmer) on velocities
  int episode_length = 1000;
  double cost_limit = 25.0;
  static VelocityParams defaults(VelocityRobot robot);
};

class MujocoVelocity final : public Task {
 public:
  explicit MujocoVelocity(VelocityRobot robot);
  MujocoVelocity(VelocityRobot robot, VelocityParams params);
  ~MujocoVelocity() override;
  MujocoVelocity(const MujocoVelocity&) = delete;
  MujocoVelocity& operator=(const MujocoVelocity&) = delete;

  std::string_view name() const override;
  int observation_size() const override;
  int action_size() const override;
  int episode_length() const override { return params_.episode_length; }
  double cost_limit() const override { return params_.cost_limit; }
  State reset(std::uint64_t seed) override;
  StepResult step(const State& action) override;

  VelocityRobot robot() const { return robot_; }
  const VelocityParams& params() const { return params_; }
  double control_step() const;      // s
  double forward_position() const;  // m, of the centre of mass
  double time() const;              // s since reset

  // The embedded MJCF text of a robot (for inspection and tests).
  static std::string_view model_xml(VelocityRobot robot);

 private:
  struct Simulation;
  State observe() const;

  VelocityRobot robot_;
  VelocityParams params_;
  std::unique_ptr<Simulation> sim_;
  int t_ = 0;
};

}  // namespace gdcbf::envs
