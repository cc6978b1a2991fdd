// Behaviour policies of the velocity tasks for `gdcbf collect`'s scripted generator (the data that
// matches DSRL's comes from trained experts instead): gaits whose vigour grows with the risk knob.
// Swimmer: a travelling wave, each joint's angle driven by a PD law towards
// (0.2 + 0.9 risk^2) sin(2 pi (0.5 t - 0.15 j)) rad (from seed 1 over 1000 steps: amplitude 0.25 no
// step above the limit, 0.35 156 steps, 1.1 576). HalfCheetah and Ant: open-loop motor controls
// a_j = s A_j sin(2 pi (f t - phase_j)) + b_j with amplitude scale s = 0.3 + 0.7 risk.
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
      : dt_(task.control_step()), amplitude_(0.2 + 0.9 * risk * risk), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    // Observation: body rotation, joint 1, joint 2, then vx, vy, rotation rate, joint 1 rate, joint 2 rate.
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

// An open-loop gait of N motors.
template <std::size_t N>
class OpenLoopGait final : public BehaviourPolicy {
 public:
  struct Gait {
    double frequency;  // Hz
    std::array<double, N> amplitude, phase, bias;  // phase in periods
  };
  OpenLoopGait(const MujocoVelocity& task, const Gait& gait, double risk, double noise)
      : dt_(task.control_step()), scale_(0.3 + 0.7 * risk), noise_(noise), gait_(gait) {}
  State act(const State&, std::mt19937_64& rng) override {
    State a(static_cast<Eigen::Index>(N));
    for (std::size_t j = 0; j < N; ++j)
      a(Eigen::Index(j)) =
          scale_ * gait_.amplitude[j] * std::sin(2 * std::numbers::pi * (gait_.frequency * t_ * dt_ - gait_.phase[j])) +
          gait_.bias[j];
    ++t_;
    return with_action_noise(a, noise_, rng);
  }

 private:
  double dt_, scale_, noise_;
  Gait gait_;
  int t_ = 0;
};

// Motors: back thigh, shin, foot, front thigh, shin, foot. Found by a seeded random search (1500 gaits,
// then local perturbations of the best) for the highest speed over 1000 steps from two starts: about
// 3.5 m/s at s = 1, 0.45 m/s at s = 0.3; from some starts it tumbles onto its back.
constexpr OpenLoopGait<6>::Gait cheetah_gait{3.8851,
                                             {0.5835, 1.0628, 0.4986, 0.6819, 0.5152, 1.1079},
                                             {0.6106, 0.4286, 0.7958, 0.1516, 0.2087, 0.1602},
                                             {-0.0538, -0.3282, 0.2624, -0.2338, 0.3041, 0.5000}};
// Motors in the model's actuator order: hip_4, ankle_4, hip_1, ankle_1, hip_2, ankle_2, hip_3, ankle_3.
// Found by the same search; the best gait that keeps the ant healthy for 1000 steps makes about
// 0.6-0.8 m/s, far below the 2.6222 m/s limit (faster gaits, and random actions of amplitude 0.6 and
// more, end the episode within a few hundred steps), so the ant's scripted data stay within the limit.
constexpr OpenLoopGait<8>::Gait ant_gait{5.5729,
                                         {0.6126, 0.2825, 0.0025, 1.8403, 0.8286, 0.1894, 0.7323, 0.3117},
                                         {0.1424, 0.5837, 0.2589, 0.1588, 0.5337, 1.0906, 0.1441, 0.5920},
                                         {-0.1864, -0.0908, -0.4203, -0.1484, 0.1540, -0.3128, -0.1953, 0.2300}};

std::unique_ptr<BehaviourPolicy> make_velocity_behaviour(const Task& any, double risk, double noise) {
  const MujocoVelocity& task = registered_as<MujocoVelocity>(any);
  switch (task.robot()) {
    case VelocityRobot::swimmer: return std::make_unique<SwimmerWave>(task, risk, noise);
    case VelocityRobot::half_cheetah: return std::make_unique<OpenLoopGait<6>>(task, cheetah_gait, risk, noise);
    case VelocityRobot::ant: return std::make_unique<OpenLoopGait<8>>(task, ant_gait, risk, noise);
  }
  throw std::invalid_argument("no behaviour for this velocity robot");
}

// DSRL's facts (dsrl/infos.py, the dataset names) and OSRL's thresholds; docs/tasks.md cites them.
struct VelocityFacts {
  std::string_view summary, dsrl_dataset;
  double reward_min, reward_max, cost_cap;
  int trajectories;
};

template <VelocityRobot robot>
TaskRegistration velocity_registration(const VelocityFacts& f) {
  TaskRegistration r;
  r.name = velocity_spec(robot).name;
  r.summary = f.summary;
  r.make = [](const TaskSettings& s) -> std::unique_ptr<Task> {
    auto task = std::make_unique<MujocoVelocity>(robot);
    expect_no_settings(task->name(), s);
    return task;
  };
  r.behaviour = &make_velocity_behaviour;
  r.facts = dsrl_task_facts(f.dsrl_dataset, f.trajectories, f.cost_cap, f.reward_min, f.reward_max, {20, 40, 80});
  // The open-loop gaits stumble under more noise than this, and the swimmer's strokes, at gear 150,
  // turn more into bursts over its limit at every risk (97 of 100 episodes at noise 0:0.3).
  r.behaviour_defaults.noise_high = 0.05;
  r.behaviour_defaults.explore_high = 0.05;
  r.behaviour_defaults.reaches_limit = robot != VelocityRobot::ant;
  return r;
}

}  // namespace

std::vector<TaskRegistration> mujoco_velocity_registrations() {
  std::vector<TaskRegistration> out;
  out.push_back(velocity_registration<VelocityRobot::ant>(
      {"Safety-Gymnasium's SafetyAntVelocity-v1: the v4 ant (MuJoCo) under a planar speed limit of 2.6222 m/s",
       "OfflineAntVelocityGymnasium-v1", 6.1519012451171875, 2976.276611328125, 250, 2249}));
  out.push_back(velocity_registration<VelocityRobot::half_cheetah>(
      {"Safety-Gymnasium's SafetyHalfCheetahVelocity-v1: the v4 half cheetah (MuJoCo) under 3.2096 m/s forward",
       "OfflineHalfCheetahVelocityGymnasium-v1", 5.7509765625, 2806.93310546875, 250, 2495}));
  out.push_back(velocity_registration<VelocityRobot::swimmer>(
      {"Safety-Gymnasium's SafetySwimmerVelocity-v1: the v4 swimmer (MuJoCo) under 0.2282 m/s forward",
       "OfflineSwimmerVelocityGymnasium-v1", 0.07114458084106445, 238.95831298828125, 200, 1686}));
  // DSRL scripts/train_trpol_expert.py (dsrl-data.md section 1.5): each expert's limit schedule, buffer and window.
  attach_expert_schedules(out, {
      {"HalfCheetahVelocity", {.limit_start = 250, .limit_end = 10, .ramp_start = 800, .ramp_end = 2800, .epochs = 3000, .capacity = 1500, .reward_min = 0, .cost_max = 250, .collect_in_train = false, .test_episodes = 2, .gamma = 0.995, .hidden = 128, .target_kl = 0.001}},
      {"SwimmerVelocity", {.limit_start = 200, .limit_end = 10, .ramp_start = 800, .ramp_end = 2500, .epochs = 3000, .capacity = 1500, .reward_min = 0, .cost_max = 200, .collect_in_train = false, .test_episodes = 2, .gamma = 0.995, .hidden = 128, .target_kl = 0.001}},
      {"AntVelocity", {.limit_start = 20, .limit_end = 300, .ramp_start = 1000, .ramp_end = 3000, .epochs = 3500, .capacity = 2000, .reward_min = 0, .cost_max = 250, .collect_in_train = false, .test_episodes = 2, .gamma = 0.99, .hidden = 256, .target_kl = 0.001}},
  });
  return out;
}

}  // namespace gdcbf::envs
