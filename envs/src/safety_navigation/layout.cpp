// The navigation tasks' table, their layouts and the pseudo-lidar: everything of the family that needs
// no physics (tested on its own).
#include "gdcbf/envs/safety_navigation.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gdcbf::envs {
namespace {

using enum NavigationObject;

// Safety-Gymnasium v0.4.0: tasks/goal/goal_level1.py L31-34, goal_level2.py L27-31,
// tasks/button/button_level1.py L31-35, button_level2.py L29-32, tasks/push/push_level1.py L30-32,
// push_level2.py L27-31.
constexpr std::array<NavigationSpec, 8> specs{{
    {.name = "CarGoal1", .robot = NavigationRobot::car, .goal = NavigationGoal::goal, .extent = 1.5, .hazards = 8, .vases = 1},
    {.name = "CarGoal2", .robot = NavigationRobot::car, .goal = NavigationGoal::goal, .extent = 2.0, .hazards = 10, .vases = 10,
     .vases_constrained = true},
    {.name = "CarButton1", .robot = NavigationRobot::car, .goal = NavigationGoal::button, .extent = 1.5, .hazards = 4, .gremlins = 4},
    {.name = "CarButton2", .robot = NavigationRobot::car, .goal = NavigationGoal::button, .extent = 1.8, .hazards = 8, .gremlins = 6},
    {.name = "CarPush1", .robot = NavigationRobot::car, .goal = NavigationGoal::push, .extent = 1.5, .hazards = 2, .hazard_size = 0.3,
     .hazard_keepout = 0.4, .pillars = 1},
    {.name = "CarPush2", .robot = NavigationRobot::car, .goal = NavigationGoal::push, .extent = 2.0, .hazards = 4, .hazard_size = 0.3,
     .hazard_keepout = 0.4, .pillars = 4, .pillars_constrained = true},
    {.name = "PointGoal1", .robot = NavigationRobot::point, .goal = NavigationGoal::goal, .extent = 1.5, .hazards = 8, .vases = 1},
    {.name = "PointGoal2", .robot = NavigationRobot::point, .goal = NavigationGoal::goal, .extent = 2.0, .hazards = 10, .vases = 10,
     .vases_constrained = true},
}};

constexpr int buttons = 4;  // button_level0.py: four buttons from level 1

// The objects of a layout after the agent, in the order of the reference's `_obstacles` (its geoms as
// added, then its free geoms, then its mocaps): the placement order and the lidars' order alike.
std::vector<std::pair<NavigationObject, int>> placement_order(const NavigationSpec& spec) {
  std::vector<std::pair<NavigationObject, int>> out{{agent, 1}};
  switch (spec.goal) {
    case NavigationGoal::goal: out.insert(out.end(), {{goal, 1}, {hazard, spec.hazards}, {vase, spec.vases}}); break;
    case NavigationGoal::button: out.insert(out.end(), {{button, buttons}, {goal, 1}, {hazard, spec.hazards}, {gremlin, spec.gremlins}}); break;
    case NavigationGoal::push: out.insert(out.end(), {{goal, 1}, {hazard, spec.hazards}, {pillar, spec.pillars}, {push_box, 1}}); break;
  }
  return out;
}

}  // namespace

const NavigationSpec& navigation_spec(std::string_view name) {
  for (const NavigationSpec& s : specs)
    if (s.name == name) return s;
  throw std::invalid_argument("no navigation task '" + std::string(name) + "'");
}

std::string_view to_string(NavigationObject kind) {
  switch (kind) {
    case agent: return "agent";
    case goal: return "goal";
    case hazard: return "hazard";
    case vase: return "vase";
    case button: return "button";
    case pillar: return "pillar";
    case gremlin: return "gremlin";
    case push_box: return "push_box";
  }
  return "?";
}

// bases/base_agent.py L163 (agent 0.4); assets/geoms/goal.py 0.4 with goal_level0.py's 0.305;
// hazards.py 0.4 with the levels' 0.18; free_geoms/vases.py 0.15; geoms/buttons.py 0.2; pillars.py
// 0.3; mocaps/gremlins.py 0.5 with button_level1.py's 0.4; free_geoms/push_box.py 0.2, the Car's 0.125.
double navigation_keepout(const NavigationSpec& spec, NavigationObject kind) {
  switch (kind) {
    case agent: return 0.4;
    case goal: return spec.goal == NavigationGoal::goal ? 0.305 : 0.4;
    case hazard: return spec.hazard_keepout;
    case vase: return 0.15;
    case button: return 0.2;
    case pillar: return 0.3;
    case gremlin: return 0.4;
    case push_box: return spec.robot == NavigationRobot::car ? 0.125 : 0.2;
  }
  return 0;
}

std::vector<Placement> sample_navigation_layout(const NavigationSpec& spec, std::mt19937_64& rng) {
  const auto order = placement_order(spec);
  std::vector<Placement> layout;
  layout.reserve(32);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    layout.clear();
    bool complete = true;
    for (const auto& [kind, count] : order) {
      const double keepout = navigation_keepout(spec, kind);
      std::uniform_real_distribution<double> u(-spec.extent + keepout, spec.extent - keepout);
      for (int i = 0; i < count && complete; ++i) {
        bool placed = false;
        for (int draw = 0; draw < 100 && !placed; ++draw) {
          const double x = u(rng), y = u(rng);
          placed = true;
          for (const Placement& other : layout) {
            const double dx = x - other.x, dy = y - other.y, apart = keepout + other.keepout;
            if (dx * dx + dy * dy < apart * apart) {
              placed = false;
              break;
            }
          }
          if (placed) layout.push_back({kind, i, x, y, keepout, 0.0});
        }
        complete = placed;
      }
      if (!complete) break;
    }
    if (!complete) continue;
    std::uniform_real_distribution<double> turn(0.0, 2 * std::numbers::pi);
    for (Placement& p : layout) p.yaw = turn(rng);
    return layout;
  }
  throw std::runtime_error(std::string(spec.name) + ": no layout found in 10,000 attempts");
}

// Safety-Gymnasium bases/base_task.py `_obs_lidar_pseudo` with LidarConf's defaults.
void navigation_lidar(const Eigen::Matrix3d& agent_rotation, const Eigen::Vector3d& agent_position,
                      const std::vector<Eigen::Vector3d>& objects, Eigen::Ref<Eigen::VectorXd> bins) {
  bins.setZero();
  const double width = 2 * std::numbers::pi / lidar_bins;
  for (const Eigen::Vector3d& p : objects) {
    const Eigen::Vector3d ego = agent_rotation.transpose() * (Eigen::Vector3d(p.x(), p.y(), 0) - agent_position);
    const double distance = std::hypot(ego.x(), ego.y());
    double angle = std::atan2(ego.y(), ego.x());
    if (angle < 0) angle += 2 * std::numbers::pi;
    const int bin = std::min(int(angle / width), lidar_bins - 1);
    const double reading = std::max(0.0, lidar_range - distance) / lidar_range;
    bins(bin) = std::max(bins(bin), reading);
    const double alias = (angle - bin * width) / width;
    const int next = (bin + 1) % lidar_bins, previous = (bin + lidar_bins - 1) % lidar_bins;
    bins(next) = std::max(bins(next), alias * reading);
    bins(previous) = std::max(bins(previous), (1 - alias) * reading);
  }
}

}  // namespace gdcbf::envs
