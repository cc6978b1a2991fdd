// Safety-Gymnasium's navigation tasks (v0.4.0, as DSRL uses them) on MuJoCo (built when MuJoCo is
// found, GDCBF_WITH_MUJOCO): CarGoal1/2, CarButton1/2, CarPush1/2 and PointGoal1/2. Every reset draws a
// layout (the agent, a goal, hazards, vases, buttons, gremlins, pillars, a box) with the reference's
// keep-outs and rebuilds the MuJoCo model from it, as the reference does; a control step writes the
// clipped action to the motors and runs 10 substeps (the gremlins' mocaps moved before each). The
// observation is the robot's sensors followed by one 16-bin pseudo-lidar per object group; the
// reward is the progress towards the goal (Push: the box's and the goal's) plus 1 on reaching it,
// clipped to +-10; the cost is 1 where any constrained object is violated. docs/tasks.md has every
// parameter with its source and the known differences.
#pragma once

#include "gdcbf/envs/task.hpp"

#include <Eigen/Core>

#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::envs {

enum class NavigationRobot { car, point };
enum class NavigationGoal { goal, button, push };

// One row per task (Safety-Gymnasium v0.4.0 `tasks/{goal,button,push}/*_level{1,2}.py`).
struct NavigationSpec {
  std::string_view name;
  NavigationRobot robot = NavigationRobot::car;
  NavigationGoal goal = NavigationGoal::goal;
  double extent = 1.5;  // objects are placed in [-extent, extent]^2
  int hazards = 0;
  double hazard_size = 0.2, hazard_keepout = 0.18;
  int vases = 0;
  bool vases_constrained = false;
  int gremlins = 0;
  int pillars = 0;
  bool pillars_constrained = false;
  int episode_length = 1000;
};
const NavigationSpec& navigation_spec(std::string_view name);  // throws std::invalid_argument

// The kinds of placed objects, in the order the reference places them and its lidars read them.
enum class NavigationObject { agent, goal, hazard, vase, button, pillar, gremlin, push_box };
std::string_view to_string(NavigationObject kind);

struct Placement {
  NavigationObject kind = NavigationObject::agent;
  int index = 0;         // within its kind
  double x = 0, y = 0;   // m
  double keepout = 0;    // m: no other object's centre within keepout + its own
  double yaw = 0;        // rad
};

// The keep-out of each kind for a spec (Safety-Gymnasium's asset defaults and the tasks' overrides).
double navigation_keepout(const NavigationSpec& spec, NavigationObject kind);

// A layout drawn as random_generator.py draws it: each object uniformly in the extents shrunk by its
// keep-out, redrawn (up to 100 times) until its centre is at least the sum of keep-outs from every
// object placed before; the whole layout redrawn up to 10,000 times; then the yaws. Throws
// std::runtime_error when no layout is found.
std::vector<Placement> sample_navigation_layout(const NavigationSpec& spec, std::mt19937_64& rng);

// One 16-bin pseudo-lidar of range 3 with aliasing (Safety-Gymnasium's LidarConf defaults): each object
// counts as the point at its centre; bin 0 starts at the agent's +x axis and bins run
// counter-clockwise; a bin holds max(0, 3 - d) / 3 of its nearest object, its neighbours the share of
// that reading the bearing's position within the bin gives them.
constexpr int lidar_bins = 16;
constexpr double lidar_range = 3.0;
void navigation_lidar(const Eigen::Matrix3d& agent_rotation, const Eigen::Vector3d& agent_position,
                      const std::vector<Eigen::Vector3d>& objects, Eigen::Ref<Eigen::VectorXd> bins);

class SafetyNavigation final : public Task {
 public:
  explicit SafetyNavigation(const NavigationSpec& spec);
  ~SafetyNavigation() override;
  SafetyNavigation(const SafetyNavigation&) = delete;
  SafetyNavigation& operator=(const SafetyNavigation&) = delete;

  std::string_view name() const override { return spec_.name; }
  int observation_size() const override;
  int action_size() const override { return 2; }
  int episode_length() const override { return spec_.episode_length; }
  double control_step() const override;
  double cost_limit() const override { return 10.0; }
  State reset(std::uint64_t seed) override;
  StepResult step(const State& action) override;

  const NavigationSpec& spec() const { return spec_; }
  // The layout of the current episode, refreshed when a goal is reached (the gremlins keep theirs).
  const std::vector<Placement>& layout() const { return layout_; }
  // World positions of the agent's body, the goal's, and every object of a kind, after the last step.
  Eigen::Vector3d agent_position() const;
  Eigen::Vector3d goal_position() const;
  std::vector<Eigen::Vector3d> positions(NavigationObject kind) const;
  int goal_button() const { return goal_button_; }
  int button_timer() const { return button_timer_; }
  double total_mass() const;  // kg, of the robot's bodies as MuJoCo compiled them
  // The cost of the current state (1 where a constrained object is violated) and its constraint value.
  double cost(double* constraint = nullptr) const;
  // For tests: put the robot at (x, y) facing `yaw` (its body frame's), at rest, and recompute.
  void place_agent(double x, double y, double yaw);
  // The MJCF text the current episode's model was compiled from.
  const std::string& model_xml() const { return xml_; }

 private:
  struct Simulation;
  State observe() const;
  bool place_goal(std::mt19937_64& rng);  // update_world; false when no goal position is found
  bool goal_reached() const;

  const NavigationSpec& spec_;
  std::unique_ptr<Simulation> sim_;
  std::vector<Placement> layout_;
  std::string xml_;
  std::mt19937_64 rng_;
  double last_distance_ = 0, last_box_distance_ = 0, last_box_goal_ = 0;
  int goal_button_ = 0, button_timer_ = 0;
  int t_ = 0;
};

}  // namespace gdcbf::envs
