#include "gdcbf/envs/task.hpp"

#include "gdcbf/envs/circle_run.hpp"
#include "gdcbf/envs/double_integrator.hpp"
#include "gdcbf/envs/point_goal.hpp"
#ifdef GDCBF_WITH_MUJOCO
#include "gdcbf/envs/mujoco_velocity.hpp"
#endif

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace gdcbf::envs {

namespace {

// `key=value` settings after the task's name, separated by ':'.
std::vector<std::pair<std::string, std::string>> settings_of(std::string_view spec) {
  std::vector<std::pair<std::string, std::string>> out;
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

double number_of(const std::string& key, const std::string& text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    throw std::invalid_argument("task setting " + key + "=" + text + " is not a finite number");
  return value;
}

DoubleIntegratorParams double_integrator_params(const std::vector<std::pair<std::string, std::string>>& settings) {
  DoubleIntegratorParams p;
  for (const auto& [key, text] : settings) {
    const double x = number_of(key, text);
    if (key == "episode_length" && (x != std::floor(x) || x > 1e9))
      throw std::invalid_argument("task setting episode_length=" + text + " is not a whole number of steps");
    bool known = false;
    for (const auto& field : double_integrator_fields())
      if (key == field.name) field.set(p, x), known = true;
    if (!known) {
      std::string keys;
      for (const auto& field : double_integrator_fields()) keys += (keys.empty() ? "" : ", ") + std::string(field.name);
      throw std::invalid_argument("DoubleIntegrator has no setting '" + key + "' (" + keys + ")");
    }
  }
  // The setting at fault by name, with its value (a spec may set several).
  const auto need = [](bool ok, const char* name, double value, const char* rule) {
    if (!ok) throw std::invalid_argument(fmt::format("DoubleIntegrator's {} is {}; it must be {}", name, value, rule));
  };
  need(p.dt > 0, "dt", p.dt, "> 0");
  need(p.max_force > 0, "max_force", p.max_force, "> 0");
  need(p.position_limit > 0, "position_limit", p.position_limit, "> 0");
  need(p.target_period > 0, "target_period", p.target_period, "> 0");
  need(p.episode_length >= 1, "episode_length", p.episode_length, "at least 1");
  need(p.initial_spread >= 0, "initial_spread", p.initial_spread, ">= 0");
  need(p.cost_limit >= 0, "cost_limit", p.cost_limit, ">= 0");
  return p;
}

using Settings = std::vector<std::pair<std::string, std::string>>;

// Every built-in task, once: its name and how to make it from its settings.
struct Entry {
  std::string_view name;
  std::unique_ptr<Task> (*make)(const Settings&);
};

template <class T, auto... Args>
std::unique_ptr<Task> without_settings(const Settings& settings) {
  auto task = std::make_unique<T>(Args...);
  if (!settings.empty()) throw std::invalid_argument("task '" + std::string(task->name()) + "' takes no settings");
  return task;
}

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries{
      {"DoubleIntegrator", [](const Settings& s) -> std::unique_ptr<Task> {
         return std::make_unique<DoubleIntegrator>(double_integrator_params(s));
       }},
      {"PointGoal", &without_settings<PointGoal>},
      {"BallCircle", &without_settings<CircleRun, AgentKind::ball, PlanarGoal::circle>},
      {"CarCircle", &without_settings<CircleRun, AgentKind::car, PlanarGoal::circle>},
      {"BallRun", &without_settings<CircleRun, AgentKind::ball, PlanarGoal::run>},
      {"CarRun", &without_settings<CircleRun, AgentKind::car, PlanarGoal::run>},
#ifdef GDCBF_WITH_MUJOCO
      {"CheetahVelocity", &without_settings<MujocoVelocity, VelocityRobot::cheetah>},
      {"SwimmerVelocity", &without_settings<MujocoVelocity, VelocityRobot::swimmer>},
#endif
  };
  return entries;
}

}  // namespace

std::vector<std::string> task_names() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.emplace_back(e.name);
  return names;
}

std::string_view task_name(std::string_view spec) { return spec.substr(0, spec.find(':')); }

std::unique_ptr<Task> make_task(std::string_view spec) {
  const std::string_view name = task_name(spec);
  const Settings settings = settings_of(spec);
  for (const Entry& e : registry())
    if (e.name == name) return e.make(settings);
#ifndef GDCBF_WITH_MUJOCO
  if (name == "CheetahVelocity" || name == "SwimmerVelocity")
    throw std::invalid_argument("task '" + std::string(name) + "' needs MuJoCo: install libmujoco-dev (scripts/setup) and rebuild");
#endif
  std::string known;
  for (const Entry& e : registry()) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw std::invalid_argument("unknown task '" + std::string(name) + "' (built in: " + known + ")");
}

}  // namespace gdcbf::envs
