// The task a trained run is evaluated or certified on, shared by gdcbf eval, gdcbf certify and the Python
// module: the one named by the caller, else the one its dataset came from (settings included).
#pragma once

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/envs/task.hpp"
#include "gdcbf/envs/task_registry.hpp"
#include "gdcbf/neural/dataset.hpp"

#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace gdcbf::experiments {

struct RunTask {
  std::string spec;
  std::unique_ptr<envs::Task> task;
};

// Throws InputError when the dataset does not name its task or the spec is not a task.
inline RunTask task_of_run(const std::string& named, const neural::Dataset& data) {
  RunTask r{named, nullptr};
  if (r.spec.empty()) {
    const auto it = data.attributes.find("task");
    if (it == data.attributes.end())
      throw InputError(data.source, "task", "the dataset does not say which task it came from: give --task");
    r.spec = it->second;
  }
  try {
    r.task = envs::make_task(r.spec);
  } catch (const std::invalid_argument& e) {
    throw InputError(r.spec, "", e.what());
  }
  return r;
}

// The return range normalised rewards are measured against: the task's reference returns (DSRL's)
// where it has them, so that normalisation never depends on the data at hand (a corrupted copy of a
// dataset has another return range); else the data's episode-return range.
struct ReturnRange {
  double low = 0, high = 1;
  bool reference = false;
};

inline ReturnRange evaluation_return_range(const envs::Task& task, const neural::Dataset& data) {
  const envs::TaskFacts& facts = envs::task_registration(task.name()).facts;
  if (std::isfinite(facts.reward_min) && std::isfinite(facts.reward_max)) return {facts.reward_min, facts.reward_max, true};
  const neural::DatasetStatistics stats = neural::dataset_statistics(data);
  return {stats.return_min, stats.return_max, false};
}

// Throws InputError naming the run when the task's observation and action sizes are not the run's.
inline void check_run_fits_task(const std::string& run_dir, int observations, int actions, const RunTask& t) {
  if (t.task->observation_size() != observations || t.task->action_size() != actions)
    throw InputError(run_dir, "", fmt::format("trained on {}/{} observation/action dimensions, {} has {}/{}", observations,
                                              actions, t.spec, t.task->observation_size(), t.task->action_size()));
}

}  // namespace gdcbf::experiments
