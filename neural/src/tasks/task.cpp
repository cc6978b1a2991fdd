#include "gdcbf/neural/tasks/task.hpp"

#include "gdcbf/neural/tasks/double_integrator.hpp"

#include <stdexcept>

namespace gdcbf::neural::tasks {

std::vector<std::string> task_names() { return {"DoubleIntegrator"}; }

std::unique_ptr<Task> make_task(std::string_view name) {
  if (name == "DoubleIntegrator") return std::make_unique<DoubleIntegrator>();
  std::string known;
  for (const auto& n : task_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown task '" + std::string(name) + "' (built in: " + known + ")");
}

}  // namespace gdcbf::neural::tasks
