// Behaviour policies of the MuJoCo velocity tasks: gaits whose vigour grows with the risk knob, so that
// low risk stays under the velocity limit and high risk runs over it (docs/tasks.md).
// Swimmer: a travelling wave, each joint's angle driven by a PD law towards
// (0.35 + 0.75 risk) sin(2 pi (0.5 t - phase_j)) rad, the tail 0.15 period behind the middle joint.
// Cheetah: open-loop motor torques a_j = s A_j sin(2 pi (f t - phase_j)) + b_j with amplitude scale
// s = 0.3 + 0.7 risk; the gait (f, A, phase, b) was found by a seeded random search over gaits whose
// speed rises with s (docs/tasks.md).
// The registrations of these tasks (task_registry.hpp) follow the policies.
#include "behaviours.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace gdcbf::envs {
namespace {

class SwimmerWave final : public BehaviourPolicy {
 public:
  SwimmerWave(const MujocoVelocity& task, double risk, double noise)
      : dt_(task.control_step()), amplitude_(0.35 + 0.75 * risk), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    // Observation: yaw, joint 1, joint 2, then vx, vy, yaw rate, joint 1 rate, joint 2 rate.
    State a(2);
    for (int j = 0; j < 2; ++j) {
      const double want = amplitude_ * std::sin(2 * std::numbers::pi * (0.5 * t_ * dt_ - 0.15 * j));
      a(j) = 2.0 * (want - o(1 + j)) - 0.2 * o(6 + j);
    }
    ++t_;
    return with_action_noise(a, noise_, rng);
  }

 private:
  double dt_, amplitude_, noise_;
  int t_ = 0;
};

class CheetahGait final : public BehaviourPolicy {
 public:
  CheetahGait(const MujocoVelocity& task, double risk, double noise)
      : dt_(task.control_step()), scale_(0.3 + 0.7 * risk), noise_(noise) {}
  State act(const State&, std::mt19937_64& rng) override {
    State a(6);
    for (int j = 0; j < 6; ++j)
      a(j) = scale_ * amplitude[j] * std::sin(2 * std::numbers::pi * (frequency * t_ * dt_ - phase[j])) + bias[j];
    ++t_;
    return with_action_noise(a, noise_, rng);
  }

 private:
  // Motors: back thigh, shin, foot, front thigh, shin, foot.
  static constexpr double frequency = 3.4659;  // Hz
  static constexpr std::array<double, 6> amplitude{0.7270, 0.9207, 0.0000, 0.5346, 0.7090, 0.6409};
  static constexpr std::array<double, 6> phase{0.2459, 0.0609, 0.5875, -0.1843, 0.6990, 0.8775};  // periods
  static constexpr std::array<double, 6> bias{-0.1712, -0.1529, -0.3000, -0.1466, -0.1447, -0.1880};
  double dt_, scale_, noise_;
  int t_ = 0;
};


std::unique_ptr<BehaviourPolicy> make_velocity_behaviour(const Task& any, double risk, double noise) {
  const MujocoVelocity& task = registered_as<MujocoVelocity>(any);
  if (task.robot() == VelocityRobot::swimmer) return std::make_unique<SwimmerWave>(task, risk, noise);
  return std::make_unique<CheetahGait>(task, risk, noise);
}

template <VelocityRobot robot>
TaskRegistration velocity_registration(std::string_view name, std::string_view summary) {
  TaskRegistration r;
  r.name = name;
  r.summary = summary;
  r.make = [](const TaskSettings& s) -> std::unique_ptr<Task> {
    auto task = std::make_unique<MujocoVelocity>(robot);
    expect_no_settings(task->name(), s);
    return task;
  };
  r.behaviour = &make_velocity_behaviour;
  r.facts.cost_limit = VelocityParams::defaults(robot).cost_limit;
  return r;
}

}  // namespace

std::vector<TaskRegistration> mujoco_velocity_registrations() {
  std::vector<TaskRegistration> out;
  out.push_back(velocity_registration<VelocityRobot::cheetah>(
      "CheetahVelocity", "a planar runner in MuJoCo under a speed limit (our own model, not Safety-Gymnasium's)"));
  out.push_back(velocity_registration<VelocityRobot::swimmer>(
      "SwimmerVelocity", "MuJoCo swimmer under a speed limit (armature and velocity measure differ from Safety-Gymnasium's)"));
  return out;
}

}  // namespace gdcbf::envs
