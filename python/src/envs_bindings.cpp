// The built-in continuous tasks from Python, as the C++ Task: reset(seed) and step(action) on numpy
// vectors. python/gdcbf/envs.py wraps it in Gymnasium's API.
#include "bindings.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/envs/task.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>

namespace gdcbf::python {
namespace {

py::array_t<double> array_of(const envs::State& x) {
  py::array_t<double> a(py::ssize_t(x.size()));
  std::copy(x.data(), x.data() + x.size(), a.mutable_data());
  return a;
}

std::unique_ptr<envs::Task> task_of(const std::string& spec) {
  try {
    return envs::make_task(spec);
  } catch (const std::invalid_argument& e) {
    throw InputError(spec, "", e.what());
  }
}

}  // namespace

void bind_envs(py::module_& m) {
  // dynamic_attr: the Python object remembers whether reset() has given it an episode to step.
  py::class_<envs::Task>(m, "Task", "A built-in task: reset(seed) -> observation, step(action) -> (observation, reward, cost, terminal, timeout, constraint); constraint is NaN for a task without one.",
                         py::dynamic_attr())
      .def(py::init(&task_of), py::arg("spec"))
      .def_property_readonly("name", [](const envs::Task& t) { return std::string(t.name()); })
      .def_property_readonly("observation_size", &envs::Task::observation_size)
      .def_property_readonly("action_size", &envs::Task::action_size)
      .def_property_readonly("action_low", &envs::Task::action_low)
      .def_property_readonly("action_high", &envs::Task::action_high)
      .def_property_readonly("episode_length", &envs::Task::episode_length)
      .def_property_readonly("cost_limit", &envs::Task::cost_limit)
      .def_property_readonly("parameters", &envs::Task::parameters)
      .def(
          "reset",
          [](py::object self, std::uint64_t seed) {
            auto observation = array_of(self.cast<envs::Task&>().reset(seed));
            self.attr("_has_episode") = true;
            return observation;
          },
          py::arg("seed"))
      .def(
          "step",
          [](py::object self, const py::array_t<double, py::array::c_style | py::array::forcecast>& action) {
            envs::Task& t = self.cast<envs::Task&>();
            // A task's state before its first reset is no episode's: stepping it gave numbers from nowhere.
            if (!py::hasattr(self, "_has_episode"))
              throw InputError(std::string(t.name()), "step", "no episode yet: call reset(seed) first");
            if (action.ndim() != 1 || action.shape(0) != t.action_size())
              throw InputError(std::string(t.name()), "action", fmt::format("expected {} numbers", t.action_size()));
            envs::State a(t.action_size());
            std::copy(action.data(), action.data() + a.size(), a.data());
            for (Eigen::Index i = 0; i < a.size(); ++i)
              if (!std::isfinite(a(i))) throw InputError(std::string(t.name()), fmt::format("action[{}]", i), "not a finite number");
            const envs::StepResult r = t.step(a);
            return py::make_tuple(array_of(r.observation), r.reward, r.cost, r.terminal, r.timeout, r.constraint);
          },
          py::arg("action"));
  m.def("task_names", &envs::task_names, "The built-in tasks' names.");
}

}  // namespace gdcbf::python
