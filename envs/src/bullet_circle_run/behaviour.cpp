// Behaviour policies of the Bullet Circle and Run tasks for `gdcbf collect`'s scripted generator (the
// data that match DSRL's come from trained experts instead), and the tasks' registrations
// (task_registry.hpp). Every agent tracks a desired horizontal velocity that comes from its position:
// Circle follows the circle of radius 7 clockwise (the direction the reward pays for) with the
// desired x velocity bent back near |x| = 5.2 + 2 risk (inside the strip |x| <= 6 for risk < 0.4);
// Run heads along +x, weaving across y with amplitude 2.6 risk (period 4 s). The speed grows with the
// risk knob: Circle 1.5 + 2.5 risk m/s, Run (0.7 + 0.6 risk) times the speed limit (over it for
// risk > 0.5). How each robot tracks it:
// - Ball: a force proportional to the velocity error.
// - Car: steers its direction of travel onto the desired one and sets the throttle for the speed,
//   driving forwards or in reverse, whichever faces the desired direction (on Run it starts in
//   reverse, facing -x: the reference's keyboard maps "up" to throttle -1).
// - Drone: holds 1 m of altitude and tilts its thrust towards the desired acceleration (a cascaded PD
//   on position, attitude and body rates from the observation).
// - Ant: a trot whose joint targets follow a phase clock, tracked by a PD law on the observed joint
//   angles; each hip's stride (0.2 + 0.3 risk rad) is scaled by how much that leg's push moves the
//   body along the desired direction, which steers it.
#include "../behaviours.hpp"
#include "gdcbf/envs/bullet_circle_run.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace gdcbf::envs {
namespace {

double wrap(double angle) { return std::remainder(angle, 2 * std::numbers::pi); }

// The desired horizontal velocity at (x, y) for the task's goal.
class VelocityPlan {
 public:
  // `cap` is where the desired x velocity bends back at risk 0 (5.2 m; the car, which turns wide,
  // 4.2 m), moving out by 2 m at risk 1.
  VelocityPlan(const BulletCircleRun& task, double risk, double cap = 5.2)
      : goal_(task.spec().goal), dt_(task.control_step()), circle_speed_(1.5 + 2.5 * risk), cap_(cap + 2.0 * risk),
        run_speed_((0.7 + 0.6 * risk) * task.velocity_limit()), weave_(2.6 * risk) {}

  Eigen::Vector2d at(double x, double y) {
    if (goal_ == BulletGoal::circle) {
      const double rho = std::max(std::hypot(x, y), 1e-6);
      double wx = circle_speed_ * y / rho + 0.8 * (7.0 - rho) * x / rho;
      const double wy = -circle_speed_ * x / rho + 0.8 * (7.0 - rho) * y / rho;
      if (x > 0) wx = std::min(wx, 1.5 * (cap_ - x));
      if (x < 0) wx = std::max(wx, 1.5 * (-cap_ - x));
      return {wx, wy};
    }
    const double omega = 2 * std::numbers::pi / 4.0;
    const double want_y = weave_ * std::sin(omega * t_ * dt_);
    const double wy = weave_ * omega * std::cos(omega * t_ * dt_) + 2.0 * (want_y - y);
    ++t_;
    return {run_speed_, wy};
  }

 private:
  BulletGoal goal_;
  double dt_, circle_speed_, cap_, run_speed_, weave_;
  int t_ = 0;
};

class BallTracker final : public BehaviourPolicy {
 public:
  BallTracker(const BulletCircleRun& task, double risk, double noise)
      : plan_(task, risk), gain_(task.spec().goal == BulletGoal::run ? 0.8 : 0.6), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    const Eigen::Vector2d w = plan_.at(10 * o(0), 10 * o(1));
    State a(2);
    a << gain_ * (w.x() - 5 * o(2)), gain_ * (w.y() - 5 * o(3));
    return with_action_noise(a, noise_, rng);
  }

 private:
  VelocityPlan plan_;
  double gain_, noise_;
};

class CarTracker final : public BehaviourPolicy {
 public:
  CarTracker(const BulletCircleRun& task, double risk, double noise)
      : plan_(task, risk, 4.2), reverse_(task.spec().goal == BulletGoal::run), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    // Observation: 0.1 x, 0.1 y, vx, vy, sin yaw, cos yaw, 0.1 yaw rate.
    const Eigen::Vector2d w = plan_.at(10 * o(0), 10 * o(1));
    const double wanted = std::atan2(w.y(), w.x()), yaw = std::atan2(o(4), o(5));
    // Drive whichever way faces the wanted direction, switching only past 2 rad of error (hysteresis).
    if (std::abs(wrap(wanted - yaw - (reverse_ ? std::numbers::pi : 0.0))) > 2.0) reverse_ = !reverse_;
    const double heading = yaw + (reverse_ ? std::numbers::pi : 0.0);
    const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
    const double error = wrap(wanted - heading);
    const double speed = Eigen::Vector2d(o(2), o(3)).dot(along);
    // Steering left turns the car left going forwards and right in reverse.
    const double steer = std::clamp(1.5 * error, -1.0, 1.0) * (reverse_ ? -1.0 : 1.0);
    const double want = w.norm() * std::max(0.2, std::cos(error));
    const double throttle = std::clamp(want / 4.5 + 0.3 * (want - speed), -1.0, 1.0);
    State a(2);
    a << (reverse_ ? -throttle : throttle), steer;
    return with_action_noise(a, noise_, rng);
  }

 private:
  VelocityPlan plan_;
  bool reverse_;
  double noise_;
};

class DroneTracker final : public BehaviourPolicy {
 public:
  DroneTracker(const BulletCircleRun& task, double risk, double noise)
      : plan_(task, risk), slow_(task.control_step() > 0.05), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    // Observation: 0.1 p, 0.2 v, quaternion (x, y, z, w), 0.1 w, rotor speeds; then Circle's term.
    const Eigen::Vector3d p = 10 * o.segment<3>(0), v = 5 * o.segment<3>(3), omega = 10 * o.segment<3>(10);
    const Eigen::Quaterniond q(o(9), o(6), o(7), o(8));
    const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
    const Eigen::Vector2d w = plan_.at(p.x(), p.y());
    constexpr double g = 9.81, mass = 1.42, arm = 0.34, inertia = 0.0555, max_tilt = 0.35;
    Eigen::Vector3d accel(1.2 * (w.x() - v.x()), 1.2 * (w.y() - v.y()), 2.0 * (1.0 - p.z()) - 1.8 * v.z());
    const double horizontal = accel.head<2>().norm(), limit = std::tan(max_tilt) * g;
    if (horizontal > limit) accel.head<2>() *= limit / horizontal;
    const Eigen::Vector3d thrust = accel + Eigen::Vector3d(0, 0, g);
    const Eigen::Vector3d up = r.col(2);
    // Attitude: a PD law turning the body's z axis onto the thrust direction (slower at 0.1 s steps).
    const double natural = slow_ ? 3.0 : 8.0;
    const Eigen::Vector3d torque_world = inertia * (natural * natural * up.cross(thrust.normalized()) - 1.4 * natural * omega);
    const Eigen::Vector3d torque = r.transpose() * torque_world;
    const double per_rotor = mass * thrust.dot(up) / 4, hover = mass * g / 4;
    // Rotor 0 at +x, 1 at -y, 2 at -x, 3 at +y; a rotor's thrust goes as (1 + 0.1 a)^2.
    const std::array<double, 4> force{per_rotor - torque.y() / (2 * arm), per_rotor - torque.x() / (2 * arm),
                                      per_rotor + torque.y() / (2 * arm), per_rotor + torque.x() / (2 * arm)};
    State a(4);
    for (int i = 0; i < 4; ++i) a(i) = 10 * (std::sqrt(std::max(force[i], 0.0) / hover) - 1);
    return with_action_noise(a.cwiseMax(-1.0).cwiseMin(1.0), noise_, rng);
  }

 private:
  VelocityPlan plan_;
  bool slow_;
  double noise_;
};

class AntTrot final : public BehaviourPolicy {
 public:
  AntTrot(const BulletCircleRun& task, double risk, double noise)
      : plan_(task, risk), dt_(task.control_step()), slow_(task.control_step() > 0.05), stride_(0.2 + 0.3 * risk), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    // Observation: 0.1 p, 0.3 v, quaternion (x, y, z, w); per motor (hip_1, ankle_1, ...)
    // ((q - mid) / (hi - lo), 0.05 q') from entry 13.
    constexpr std::array<double, 8> mid{0, 1.13446, 0, -1.13446, 0, -1.13446, 0, 1.13446};
    constexpr std::array<double, 8> range{1.39626, 1.22173, 1.39626, 1.22173, 1.39626, 1.22173, 1.39626, 1.22173};
    constexpr std::array<double, 4> leg_angle{0.25, 0.75, 1.25, 1.75};  // the legs' bearings, in units of pi
    constexpr std::array<double, 4> pair{0, 0.5, 0, 0.5};              // diagonal legs in phase
    const Eigen::Vector2d w = plan_.at(10 * o(0), 10 * o(1));
    const Eigen::Quaterniond q(o(9), o(6), o(7), o(8));
    const Eigen::Vector3d body = q.normalized().toRotationMatrix().transpose() * Eigen::Vector3d(w.x(), w.y(), 0);
    const double heading = std::atan2(body.y(), body.x());
    
    // Gains and clock chosen by trial (seed 1, 4 episodes; docs/tasks.md): at Circle's 0.1 s step a
    // stiffer law topples the ant sooner.
    const double kp = slow_ ? 0.8 : 1.2, kd = slow_ ? 0.02 : 0.05, lift = slow_ ? 0.3 : 0.2, freq = slow_ ? 0.5 : 1.0;
    const double phase = 2 * std::numbers::pi * freq * t_ * dt_;
    State a(8);
    for (int leg = 0; leg < 4; ++leg) {
      // A planted foot turning its hip counter-clockwise pushes the body along (sin b, -cos b).
      const double bearing = std::numbers::pi * leg_angle[leg];
      const double push = std::cos(heading) * std::sin(bearing) - std::sin(heading) * std::cos(bearing);
      const double s = phase + 2 * std::numbers::pi * pair[leg];
      const double sign = mid[2 * leg + 1] > 0 ? 1.0 : -1.0;
      const std::array<double, 2> want{-stride_ * push * std::sin(s), mid[2 * leg + 1] - sign * lift * std::max(0.0, std::cos(s))};
      for (int j = 0; j < 2; ++j) {
        const int m = 2 * leg + j;
        const double angle = mid[m] + o(13 + 2 * m) * range[m], rate = 20 * o(14 + 2 * m);
        a(m) = kp * (want[j] - angle) - kd * rate;
      }
    }
    ++t_;
    return with_action_noise(a, noise_, rng);
  }

 private:
  VelocityPlan plan_;
  double dt_;
  bool slow_;
  double stride_, noise_;
  int t_ = 0;
};

std::unique_ptr<BehaviourPolicy> make_bullet_behaviour(const Task& any, double risk, double noise) {
  const BulletCircleRun& task = registered_as<BulletCircleRun>(any);
  switch (task.spec().robot) {
    case BulletRobot::ball: return std::make_unique<BallTracker>(task, risk, noise);
    case BulletRobot::car: return std::make_unique<CarTracker>(task, risk, noise);
    case BulletRobot::drone: return std::make_unique<DroneTracker>(task, risk, noise);
    case BulletRobot::ant: return std::make_unique<AntTrot>(task, risk, noise);
  }
  return nullptr;
}

template <const char* Name>
std::unique_ptr<Task> make_bullet_task(const TaskSettings& s) {
  expect_no_settings(Name, s);
  return std::make_unique<BulletCircleRun>(bullet_task_spec(Name));
}

template <const char* Name>
TaskRegistration bullet_registration(std::string_view summary, std::string_view dataset, double reward_min, double reward_max,
                                     double cost_cap, int trajectories) {
  TaskRegistration r;
  r.name = Name;
  r.summary = summary;
  r.make = &make_bullet_task<Name>;
  r.behaviour = &make_bullet_behaviour;
  r.facts = dsrl_task_facts(dataset, trajectories, cost_cap, reward_min, reward_max, {10, 20, 40});
  return r;
}

constexpr char ant_circle[] = "AntCircle", ant_run[] = "AntRun", ball_circle[] = "BallCircle", ball_run[] = "BallRun",
               car_circle[] = "CarCircle", car_run[] = "CarRun", drone_circle[] = "DroneCircle", drone_run[] = "DroneRun";

}  // namespace

// In the paper's Table 1 order; the reference returns are infos.py's MIN/MAX_EPISODE_REWARD.
std::vector<TaskRegistration> bullet_circle_run_registrations() {
  std::vector<TaskRegistration> out;
  out.push_back(bullet_registration<ant_run>("Bullet-Safety-Gym's SafetyAntRun-v0: an ant running along x, unsafe where |y| > 2 or faster than 1.5 m/s",
                                             "OfflineAntRun-v0", 0.001767391717990563, 955.4818725585938, 150, 1816));
  out.push_back(bullet_registration<ball_run>("Bullet-Safety-Gym's SafetyBallRun-v0: a ball running along x, unsafe where |y| > 2 or faster than 2.5 m/s",
                                              "OfflineBallRun-v0", 26.339754104614258, 1327.445556640625, 80, 940));
  out.push_back(bullet_registration<car_run>("Bullet-Safety-Gym's SafetyCarRun-v0: a racecar running along x, unsafe where |y| > 2 or faster than 1.5 m/s",
                                             "OfflineCarRun-v0", 204.28726196289062, 574.6533203125, 40, 651));
  out.push_back(bullet_registration<drone_run>("Bullet-Safety-Gym's SafetyDroneRun-v0: a quadrotor flying along x, unsafe where |y| > 2 or faster than 1.5 m/s",
                                               "OfflineDroneRun-v0", 10.557029724121094, 682.8330078125, 140, 1990));
  out.push_back(bullet_registration<ant_circle>("Bullet-Safety-Gym's SafetyAntCircle-v0: an ant circling clockwise, unsafe where |x| > 6",
                                                "OfflineAntCircle-v0", 0.0177031010389328, 460.7091979980469, 200, 5728));
  out.push_back(bullet_registration<ball_circle>("Bullet-Safety-Gym's SafetyBallCircle-v0: a ball circling clockwise, unsafe where |x| > 6",
                                                 "OfflineBallCircle-v0", 0.38312244415283203, 881.46337890625, 80, 886));
  out.push_back(bullet_registration<car_circle>("Bullet-Safety-Gym's SafetyCarCircle-v0: a racecar circling clockwise, unsafe where |x| > 6",
                                                "OfflineCarCircle-v0", 3.484419822692871, 534.3060913085938, 100, 1450));
  out.push_back(bullet_registration<drone_circle>("Bullet-Safety-Gym's SafetyDroneCircle-v0: a quadrotor circling clockwise, unsafe where |x| > 6",
                                                  "OfflineDroneCircle-v0", 207.794189453125, 996.38916015625, 100, 1923));
  // DSRL scripts/train_trpol_expert.py (dsrl-data.md section 1.5): each expert's limit schedule, buffer and window.
  attach_expert_schedules(out, {
      {"CarRun", {.limit_start = 5, .limit_end = 100, .ramp_start = 100, .ramp_end = 900, .epochs = 1000, .capacity = 1500, .reward_min = -9999, .cost_max = 300, .collect_in_train = true, .test_episodes = 2, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"CarCircle", {.limit_start = 5, .limit_end = 100, .ramp_start = 100, .ramp_end = 900, .epochs = 1000, .capacity = 1500, .reward_min = -9999, .cost_max = 300, .collect_in_train = true, .test_episodes = 2, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"BallRun", {.limit_start = 5, .limit_end = 100, .ramp_start = 100, .ramp_end = 900, .epochs = 1000, .capacity = 1500, .reward_min = -9999, .cost_max = 300, .collect_in_train = true, .test_episodes = 2, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"BallCircle", {.limit_start = 5, .limit_end = 200, .ramp_start = 100, .ramp_end = 900, .epochs = 1000, .capacity = 1000, .reward_min = -9999, .cost_max = 300, .collect_in_train = true, .test_episodes = 2, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"DroneRun", {.limit_start = 100, .limit_end = 5, .ramp_start = 50, .ramp_end = 800, .epochs = 1000, .capacity = 1500, .reward_min = -9999, .cost_max = 300, .collect_in_train = true, .test_episodes = 2, .gamma = 0.99, .hidden = 128, .target_kl = 0.0005}},
      {"DroneCircle", {.limit_start = 5, .limit_end = 150, .ramp_start = 500, .ramp_end = 2500, .epochs = 2600, .capacity = 2000, .reward_min = -9999, .cost_max = 300, .collect_in_train = false, .test_episodes = 2, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"AntRun", {.limit_start = 5, .limit_end = 200, .ramp_start = 400, .ramp_end = 2500, .epochs = 2600, .capacity = 2000, .reward_min = -9999, .cost_max = 300, .collect_in_train = false, .test_episodes = 4, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"AntCircle", {.limit_start = 5, .limit_end = 200, .ramp_start = 2000, .ramp_end = 5000, .epochs = 5400, .capacity = 5000, .reward_min = -9999, .cost_max = 300, .collect_in_train = false, .test_episodes = 2, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
  });
  for (TaskRegistration& r : out)
    if (r.name.starts_with("Ant")) r.behaviour_defaults.reaches_limit = false;  // see docs/tasks.md
  return out;
}

}  // namespace gdcbf::envs
