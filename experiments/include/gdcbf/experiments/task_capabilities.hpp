// What some tasks offer beyond simulation, looked up by the task's name: an exact safe set to compare
// the learnt one with (gdcbf eval, the reports), and a certification domain with a check on the real
// dynamics (gdcbf certify). They need the trainer's policy and the exact engine, which envs/ must not
// depend on, so they are registered here rather than in envs/task_registry.hpp; the verbs ask for a
// capability and never test a task's type. A task's capabilities sit in one file of its own
// (DoubleIntegrator: src/double_integrator_capabilities.cpp) and one line of task_capabilities.cpp.
#pragma once

#include "gdcbf/envs/task.hpp"
#include "gdcbf/experiments/certify.hpp"
#include "gdcbf/experiments/double_integrator_safe_set.hpp"
#include "gdcbf/experiments/double_integrator_simulation.hpp"
#include "gdcbf/neural/policy.hpp"

#include <cstdint>
#include <memory>
#include <string_view>

namespace gdcbf::experiments {

// The learnt safe set {min_a Q_h <= 0} against the task's exact one on a grid of its states.
class ExactSafeSetCapability {
 public:
  virtual ~ExactSafeSetCapability() = default;
  // `task` is the task the run is evaluated on (its settings decide the exact set).
  virtual SafeSetComparison compare(neural::Policy& policy, const envs::Task& task) const = 0;
};

// What gdcbf certify asks of a domain: a plane grid (cells per axis), how many arcs the phase of a
// time-varying part is split into for the bounds, and whether that phase is tracked per step.
struct CertificationGrid {
  std::uint32_t cells_x = 81, cells_y = 81;
  int arcs = 1;
  bool track_phase = true;
};

class CertificationCapability {
 public:
  virtual ~CertificationCapability() = default;
  // Throws std::invalid_argument when the task's settings do not allow the grid.
  virtual std::unique_ptr<CertificationDomain> domain(const envs::Task& task, const CertificationGrid& grid) const = 0;
  // Random states of certified cells run under the float32 safety policy on the task's own dynamics.
  virtual SimulationCheck simulate(const CertificationDomain& domain, const SafetyCritic& critic, const CellVerdicts& verdicts,
                                   std::size_t starts, std::size_t steps, std::uint64_t seed, double tie_margin) const = 0;
};

struct TaskCapabilities {
  const ExactSafeSetCapability* exact_safe_set = nullptr;  // nullptr: the task has none
  const CertificationCapability* certification = nullptr;
};

// By the task's name; every pointer nullptr for a task without capabilities.
TaskCapabilities task_capabilities(std::string_view task_name);
// The names of the tasks with a certification domain, for messages.
std::string certifiable_task_names();

}  // namespace gdcbf::experiments
