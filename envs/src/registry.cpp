// The one list of built-in tasks. A task family defines its registrations beside its code (the
// functions declared here); adding a task is its files plus one line in this list (docs/development.md).
#include "gdcbf/envs/task_registry.hpp"

#include <stdexcept>

namespace gdcbf::envs {

std::vector<TaskRegistration> double_integrator_registrations();
std::vector<TaskRegistration> dubins_car_registrations();
#ifdef GDCBF_WITH_MUJOCO
std::vector<TaskRegistration> mujoco_velocity_registrations();
std::vector<TaskRegistration> safety_navigation_registrations();
#endif
#ifdef GDCBF_WITH_BULLET
std::vector<TaskRegistration> bullet_circle_run_registrations();
#endif

namespace {

// The tasks a build without MuJoCo or Bullet leaves out, for a message that says why.
constexpr std::string_view mujoco_tasks[] = {"AntVelocity", "HalfCheetahVelocity", "SwimmerVelocity", "CarGoal1", "CarGoal2", "CarButton1",
                                             "CarButton2", "CarPush1", "CarPush2", "PointGoal1", "PointGoal2"};
constexpr std::string_view bullet_tasks[] = {"AntRun", "BallRun", "CarRun", "DroneRun", "AntCircle", "BallCircle", "CarCircle", "DroneCircle"};

// `key=value` settings after the task's name, separated by ':'.
TaskSettings settings_of(std::string_view spec) {
  TaskSettings out;
  std::size_t start = spec.find(':');
  while (start != std::string_view::npos) {
    const std::size_t end = spec.find(':', start + 1);
    const std::string_view part = spec.substr(start + 1, end == std::string_view::npos ? end : end - start - 1);
    const auto eq = part.find('=');
    if (eq == std::string_view::npos || eq == 0)
      throw std::invalid_argument("task setting '" + std::string(part) + "' is not key=value");
    out.emplace_back(std::string(part.substr(0, eq)), std::string(part.substr(eq + 1)));
    start = end;
  }
  return out;
}

}  // namespace

const std::vector<TaskRegistration>& task_registry() {
  static const std::vector<TaskRegistration> all = [] {
    std::vector<TaskRegistration> out;
    for (auto* family : {&double_integrator_registrations, &dubins_car_registrations,
#ifdef GDCBF_WITH_BULLET
                         &bullet_circle_run_registrations,
#endif
#ifdef GDCBF_WITH_MUJOCO
                         &mujoco_velocity_registrations, &safety_navigation_registrations,
#endif
         })
      for (TaskRegistration& r : family()) out.push_back(std::move(r));
    return out;
  }();
  return all;
}

const TaskRegistration& task_registration(std::string_view name) {
  for (const TaskRegistration& r : task_registry())
    if (r.name == name) return r;
  for (const std::string_view needs_mujoco : mujoco_tasks)
    if (name == needs_mujoco)
      throw std::invalid_argument("task '" + std::string(name) + "' needs MuJoCo: install libmujoco-dev (scripts/setup) and rebuild");
  for (const std::string_view needs_bullet : bullet_tasks)
    if (name == needs_bullet)
      throw std::invalid_argument("task '" + std::string(name) + "' needs Bullet: install libbullet-dev (scripts/setup) and rebuild");
  std::string known;
  for (const TaskRegistration& r : task_registry()) known += (known.empty() ? "" : ", ") + std::string(r.name);
  throw std::invalid_argument("unknown task '" + std::string(name) + "' (built in: " + known + ")");
}

void expect_no_settings(std::string_view task, const TaskSettings& settings) {
  if (!settings.empty()) throw std::invalid_argument("task '" + std::string(task) + "' takes no settings");
}

std::vector<std::string> task_names() {
  std::vector<std::string> names;
  for (const TaskRegistration& r : task_registry()) names.emplace_back(r.name);
  return names;
}

std::string_view task_name(std::string_view spec) { return spec.substr(0, spec.find(':')); }

std::unique_ptr<Task> make_task(std::string_view spec) {
  const TaskRegistration& r = task_registration(task_name(spec));
  return r.make(settings_of(spec));
}

std::unique_ptr<BehaviourPolicy> make_behaviour(const Task& task, double risk, double noise) {
  const TaskRegistration& r = task_registration(task.name());
  if (!r.behaviour) throw std::invalid_argument("no behaviour policies for task " + std::string(task.name()));
  return r.behaviour(task, risk, noise);
}

}  // namespace gdcbf::envs
