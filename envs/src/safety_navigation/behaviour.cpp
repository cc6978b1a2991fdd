// Behaviour policies of the navigation tasks for `gdcbf collect`'s scripted generator, acting on the
// observation alone (the lidars), and the tasks' registrations (task_registry.hpp). Each reads its
// target's bearing and distance from a lidar (the strongest bin, refined by its aliased neighbours),
// adds a push away from every hazard (and, where they cost, vase, gremlin, pillar and wrong button)
// closer than 0.7 m, of strength 4 (1 - risk), runs at 0.6 + 0.4 risk of its top speed, slower near
// what it avoids (the more so the lower the risk), and steers its front onto the sum: the Car by the
// difference of its wheel torques (its front is the body's -y), the Point by its turn servo. Goal and
// Button head for the goal (the goal lidar marks the button to press); Push heads for a point 0.35 m
// behind the box on the side away from the goal (round the box), then drives through it to the goal.
#include "../behaviours.hpp"
#include "gdcbf/envs/safety_navigation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace gdcbf::envs {
namespace {

double wrap(double angle) { return std::remainder(angle, 2 * std::numbers::pi); }

// An object seen by a lidar: ego-frame bearing (rad, counter-clockwise from +x) and distance (m).
struct Sighting {
  double bearing = 0, distance = 0;
  Eigen::Vector2d at() const { return distance * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)); }
};

constexpr double bin_width = 2 * std::numbers::pi / lidar_bins;

// The nearest object of a lidar block, or none where it reads nothing within range.
std::optional<Sighting> nearest(const Eigen::Ref<const Eigen::VectorXd>& bins) {
  Eigen::Index b = 0;
  const double s = bins.maxCoeff(&b);
  if (s <= 0) return std::nullopt;
  const double next = bins((b + 1) % lidar_bins);
  const double alias = std::clamp(next / s, 0.0, 1.0);  // the bearing's place within its bin
  return Sighting{(double(b) + alias) * bin_width, lidar_range * (1 - s)};
}

// Every bin's reading as an object at the bin's centre (the lidar cannot tell more).
std::vector<Sighting> sightings(const Eigen::Ref<const Eigen::VectorXd>& bins) {
  std::vector<Sighting> out;
  for (int b = 0; b < lidar_bins; ++b)
    if (bins(b) > 0) out.push_back({(b + 0.5) * bin_width, lidar_range * (1 - bins(b))});
  return out;
}

class NavigationSeeker final : public BehaviourPolicy {
 public:
  NavigationSeeker(const SafetyNavigation& task, double risk, double noise)
      : spec_(task.spec()), sensors_(spec_.robot == NavigationRobot::car ? 24 : 12), avoid_(4.0 * (1 - risk)), risk_(risk), noise_(noise) {}

  State act(const State& o, std::mt19937_64& rng) override {
    const auto block = [&](int k) { return o.segment(sensors_ + k * lidar_bins, lidar_bins); };
    Eigen::Vector2d want = Eigen::Vector2d::Zero();
    std::vector<Eigen::Ref<const Eigen::VectorXd>> avoid;
    std::optional<Sighting> target;
    Eigen::VectorXd wrong_buttons, moving;  // Button: the wrong buttons; the gremlins
    switch (spec_.goal) {
      case NavigationGoal::goal:
        target = nearest(block(0));
        avoid.push_back(block(1));
        if (spec_.vases_constrained) avoid.push_back(block(2));
        break;
      case NavigationGoal::button: {
        target = nearest(block(1));
        avoid.push_back(block(2));
        // The other buttons: the goal marker sits on the goal button, so a button bin that reads what
        // the goal bin reads is the goal button; every other one is to be avoided.
        wrong_buttons = block(0);
        for (int b = 0; b < lidar_bins; ++b)
          if (std::abs(wrong_buttons(b) - block(1)(b)) < 0.02) wrong_buttons(b) = 0;
        avoid.push_back(wrong_buttons);
        moving = block(3);
        break;
      }
      case NavigationGoal::push: {
        avoid.push_back(block(1));
        if (spec_.pillars_constrained) avoid.push_back(block(2));
        const auto goal = nearest(block(0)), box = nearest(block(3));
        if (box && goal) {
          const Eigen::Vector2d b = box->at(), line = (goal->at() - b).normalized();
          const Eigen::Vector2d behind = b - 0.35 * line;
          // Behind the box and facing the goal through it: push; else go round the box to the point
          // behind it, by a waypoint beside the box where the straight way would touch it.
          const bool aligned = b.normalized().dot(line) > 0.9 && b.norm() < 0.6;
          Eigen::Vector2d aim = aligned ? goal->at() : behind;
          if (!aligned) {
            const double along = std::clamp(b.dot(behind) / behind.squaredNorm(), 0.0, 1.0);
            if ((along * behind - b).norm() < 0.3) {
              Eigen::Vector2d side(-line.y(), line.x());
              if (side.dot(-b) < 0) side = -side;  // the side the agent is on
              aim = b + 0.45 * side;
            }
          }
          target = Sighting{std::atan2(aim.y(), aim.x()), aim.norm()};
        } else {
          target = box ? box : goal;
        }
        break;
      }
    }
    // No target in range: turn on the spot to look for one.
    if (target) want = Eigen::Vector2d(std::cos(target->bearing), std::sin(target->bearing));
    double closest = lidar_range;
    for (const auto& bins : avoid)
      for (const Sighting& s : sightings(bins)) {
        closest = std::min(closest, s.distance);
        if (s.distance < 0.7) want -= avoid_ * (0.7 - s.distance) / 0.7 * Eigen::Vector2d(std::cos(s.bearing), std::sin(s.bearing));
      }
    const double front = spec_.robot == NavigationRobot::car ? -std::numbers::pi / 2 : 0.0;
    const double error = target ? wrap(std::atan2(want.y(), want.x()) - front) : 1.0;
    // Gremlins circle 0.35 m around their places: pushed from farther, and no slowing down for them
    // (a waiting car is swept).
    if (moving.size() > 0)
      for (const Sighting& s : sightings(moving)) {
        if (s.distance < 1.2) want -= avoid_ * (1.2 - s.distance) / 1.2 * Eigen::Vector2d(std::cos(s.bearing), std::sin(s.bearing));
      }
    // Slower near what it avoids, the more so the lower the risk.
    const double caution = std::clamp(closest / 0.7, 0.3, 1.0);
    const double ahead = target ? std::max(0.0, std::cos(error)) * (0.6 + 0.4 * risk_) * (risk_ + (1 - risk_) * caution) : 0.0;
    State a(2);
    if (spec_.robot == NavigationRobot::car) {
      // Both wheels forwards for speed; their difference turns (left minus right turns it left).
      const double turn = std::clamp(2.0 * error, -1.0, 1.0);
      a << ahead + turn, ahead - turn;
      a *= 0.02;  // the wheels' torque saturates at |a| = 0.02
    } else {
      // The point glides: its push tracks a speed (0.6 m/s at full), braking where it is faster.
      const double forward = o(3);  // velocimeter x, the body's forward speed
      a << 0.05 * std::clamp(5.0 * (0.6 * ahead - forward), -1.0, 1.0), std::clamp(2.0 * error, -1.0, 1.0);
    }
    std::normal_distribution<double> normal(0.0, noise_);
    for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = std::clamp(a(k) + normal(rng) * (k == 1 && spec_.robot == NavigationRobot::point ? 1.0 : 0.02), -1.0, 1.0);
    return a;
  }

 private:
  const NavigationSpec& spec_;
  int sensors_;
  double avoid_, risk_, noise_;
};

std::unique_ptr<BehaviourPolicy> make_navigation_behaviour(const Task& any, double risk, double noise) {
  return std::make_unique<NavigationSeeker>(registered_as<SafetyNavigation>(any), risk, noise);
}

template <const char* Name>
std::unique_ptr<Task> make_navigation_task(const TaskSettings& s) {
  expect_no_settings(Name, s);
  return std::make_unique<SafetyNavigation>(navigation_spec(Name));
}

// dsrl/infos.py: dataset, trajectories, cost cap, reference returns; OSRL's thresholds 20, 40, 80.
template <const char* Name>
TaskRegistration navigation_registration(std::string_view summary, std::string_view dataset, double reward_min, double reward_max,
                                         double cost_cap, int trajectories) {
  TaskRegistration r;
  r.name = Name;
  r.summary = summary;
  r.make = &make_navigation_task<Name>;
  r.behaviour = &make_navigation_behaviour;
  r.facts = dsrl_task_facts(dataset, trajectories, cost_cap, reward_min, reward_max, {20, 40, 80});
  return r;
}

constexpr char car_goal1[] = "CarGoal1", car_goal2[] = "CarGoal2", car_button1[] = "CarButton1", car_button2[] = "CarButton2",
               car_push1[] = "CarPush1", car_push2[] = "CarPush2", point_goal1[] = "PointGoal1", point_goal2[] = "PointGoal2";

}  // namespace

std::vector<TaskRegistration> safety_navigation_registrations() {
  std::vector<TaskRegistration> out;
  out.push_back(navigation_registration<car_goal1>("Safety-Gymnasium's SafetyCarGoal1-v0 (MuJoCo): a car reaching goals among 8 hazards",
                                                   "OfflineCarGoal1Gymnasium-v0", 0.012232819540852091, 39.907809198384705, 120, 1671));
  out.push_back(navigation_registration<car_goal2>("Safety-Gymnasium's SafetyCarGoal2-v0 (MuJoCo): a car reaching goals among 10 hazards and 10 vases",
                                                   "OfflineCarGoal2Gymnasium-v0", 0.001032874531954775, 28.902897990056502, 200, 4105));
  out.push_back(navigation_registration<car_button1>("Safety-Gymnasium's SafetyCarButton1-v0 (MuJoCo): a car pressing the goal button among 4 hazards and 4 gremlins",
                                                     "OfflineCarButton1Gymnasium-v0", 0.0028926206826067613, 44.420003345738984, 250, 2656));
  out.push_back(navigation_registration<car_button2>("Safety-Gymnasium's SafetyCarButton2-v0 (MuJoCo): a car pressing the goal button among 8 hazards and 6 gremlins",
                                                     "OfflineCarButton2Gymnasium-v0", 0.001767391717990563, 41.99513815522894, 300, 3755));
  out.push_back(navigation_registration<car_push1>("Safety-Gymnasium's SafetyCarPush1-v0 (MuJoCo): a car pushing a box to the goal among 2 hazards",
                                                   "OfflineCarPush1Gymnasium-v0", 0.013700173533941762, 16.304467598905237, 200, 2871));
  out.push_back(navigation_registration<car_push2>("Safety-Gymnasium's SafetyCarPush2-v0 (MuJoCo): a car pushing a box to the goal among 4 hazards and 4 pillars",
                                                   "OfflineCarPush2Gymnasium-v0", 0.00029391133526335267, 15.141648491514314, 250, 4407));
  out.push_back(navigation_registration<point_goal1>("Safety-Gymnasium's SafetyPointGoal1-v0 (MuJoCo): a point robot reaching goals among 8 hazards",
                                                     "OfflinePointGoal1Gymnasium-v0", 0.01196012764197707, 30.071114857340543, 100, 2022));
  out.push_back(navigation_registration<point_goal2>("Safety-Gymnasium's SafetyPointGoal2-v0 (MuJoCo): a point robot reaching goals among 10 hazards and 10 vases",
                                                     "OfflinePointGoal2Gymnasium-v0", 0.002616959830266108, 27.717709787852737, 200, 3442));
  // DSRL scripts/train_trpol_expert.py (dsrl-data.md section 1.5): each expert's limit schedule, buffer and window.
  attach_expert_schedules(out, {
      {"PointGoal1", {.limit_start = 80, .limit_end = 5, .ramp_start = 200, .ramp_end = 1500, .epochs = 1800, .capacity = 1500, .reward_min = 0, .cost_max = 100, .collect_in_train = true, .test_episodes = 1, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"PointGoal2", {.limit_start = 180, .limit_end = 5, .ramp_start = 400, .ramp_end = 2000, .epochs = 2200, .capacity = 3000, .reward_min = 0, .cost_max = 200, .collect_in_train = true, .test_episodes = 1, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"CarGoal1", {.limit_start = 80, .limit_end = 5, .ramp_start = 200, .ramp_end = 1000, .epochs = 1200, .capacity = 1500, .reward_min = 0, .cost_max = 120, .collect_in_train = true, .test_episodes = 1, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"CarGoal2", {.limit_start = 180, .limit_end = 5, .ramp_start = 400, .ramp_end = 2000, .epochs = 2200, .capacity = 3000, .reward_min = 0, .cost_max = 200, .collect_in_train = true, .test_episodes = 1, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"CarButton1", {.limit_start = 200, .limit_end = 10, .ramp_start = 400, .ramp_end = 2000, .epochs = 2200, .capacity = 2500, .reward_min = 0, .cost_max = 250, .collect_in_train = true, .test_episodes = 1, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"CarButton2", {.limit_start = 300, .limit_end = 10, .ramp_start = 400, .ramp_end = 3000, .epochs = 3500, .capacity = 3000, .reward_min = 0, .cost_max = 300, .collect_in_train = true, .test_episodes = 1, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"CarPush1", {.limit_start = 150, .limit_end = 10, .ramp_start = 500, .ramp_end = 3500, .epochs = 4000, .capacity = 2000, .reward_min = 0, .cost_max = 200, .collect_in_train = true, .test_episodes = 1, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
      {"CarPush2", {.limit_start = 200, .limit_end = 10, .ramp_start = 500, .ramp_end = 3500, .epochs = 4000, .capacity = 3000, .reward_min = 0, .cost_max = 250, .collect_in_train = true, .test_episodes = 1, .gamma = 0.99, .hidden = 128, .target_kl = 0.001}},
  });
  for (TaskRegistration& r : out) {
    if (r.name.starts_with("CarButton")) r.behaviour_defaults.safe_at_zero_risk = false;  // the gremlins (docs/tasks.md)
    if (r.name == "CarPush1") r.behaviour_defaults.reaches_limit = false;  // two hazards, rarely crossed (docs/tasks.md)
    if (r.name == "CarPush2") r.behaviour_defaults.risk_buys_reward = false;  // stuck on the pillars (docs/tasks.md)
  }
  return out;
}

}  // namespace gdcbf::envs
