// The one list of tasks with capabilities beyond simulation (task_capabilities.hpp).
#include "gdcbf/experiments/task_capabilities.hpp"

#include <utility>
#include <vector>

namespace gdcbf::experiments {

TaskCapabilities double_integrator_capabilities();
TaskCapabilities dubins_car_capabilities();

namespace {

const std::vector<std::pair<std::string_view, TaskCapabilities>>& table() {
  static const std::vector<std::pair<std::string_view, TaskCapabilities>> entries{
      {"DoubleIntegrator", double_integrator_capabilities()},
      {"DubinsCar", dubins_car_capabilities()},
  };
  return entries;
}

}  // namespace

TaskCapabilities task_capabilities(std::string_view task_name) {
  for (const auto& [name, capabilities] : table())
    if (name == task_name) return capabilities;
  return {};
}

std::string certifiable_task_names() {
  std::string names;
  for (const auto& [name, capabilities] : table())
    if (capabilities.certification) names += (names.empty() ? "" : ", ") + std::string(name);
  return names;
}

}  // namespace gdcbf::experiments
