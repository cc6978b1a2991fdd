#include "gdcbf/neural/tasks/task.hpp"

#include "gdcbf/neural/tasks/circle_run.hpp"
#include "gdcbf/neural/tasks/double_integrator.hpp"
#include "gdcbf/neural/tasks/point_goal.hpp"
#ifdef GDCBF_WITH_MUJOCO
#include "gdcbf/neural/tasks/mujoco_velocity.hpp"
#endif

#include <stdexcept>

namespace gdcbf::neural::tasks {

std::vector<std::string> task_names() {
  std::vector<std::string> names{"DoubleIntegrator", "PointGoal", "BallCircle", "CarCircle", "BallRun", "CarRun"};
#ifdef GDCBF_WITH_MUJOCO
  names.insert(names.end(), {"CheetahVelocity", "SwimmerVelocity"});
#endif
  return names;
}

std::unique_ptr<Task> make_task(std::string_view name) {
  if (name == "DoubleIntegrator") return std::make_unique<DoubleIntegrator>();
  if (name == "PointGoal") return std::make_unique<PointGoal>();
  if (name == "BallCircle") return std::make_unique<CircleRun>(AgentKind::ball, PlanarGoal::circle);
  if (name == "CarCircle") return std::make_unique<CircleRun>(AgentKind::car, PlanarGoal::circle);
  if (name == "BallRun") return std::make_unique<CircleRun>(AgentKind::ball, PlanarGoal::run);
  if (name == "CarRun") return std::make_unique<CircleRun>(AgentKind::car, PlanarGoal::run);
#ifdef GDCBF_WITH_MUJOCO
  if (name == "CheetahVelocity") return std::make_unique<MujocoVelocity>(VelocityRobot::cheetah);
  if (name == "SwimmerVelocity") return std::make_unique<MujocoVelocity>(VelocityRobot::swimmer);
#else
  if (name == "CheetahVelocity" || name == "SwimmerVelocity")
    throw std::invalid_argument("task '" + std::string(name) + "' needs MuJoCo: install libmujoco-dev (scripts/setup) and rebuild");
#endif
  std::string known;
  for (const auto& n : task_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown task '" + std::string(name) + "' (built in: " + known + ")");
}

}  // namespace gdcbf::neural::tasks
