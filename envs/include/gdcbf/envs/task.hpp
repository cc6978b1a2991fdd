// The interface of a built-in continuous task: reset(seed) -> observation; step(action) -> observation,
// reward, cost, constraint value, terminal, timeout; sizes and bounds; episode length and cost limit. A task is
// deterministic for a given seed: the same seed and actions give the same trajectory, bit for bit.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::envs {

using State = Eigen::VectorXd;

struct StepResult {
  State observation;
  double reward = 0, cost = 0;
  // How far the state after the step is from the constraint's boundary, positive exactly where the cost
  // is (so g > 0 <=> cost > 0): a graded safety indicator h (the paper's Section 2.2 names "distance to a
  // safety boundary" as one), where the cost only says violated or not. NaN for a task without one.
  double constraint = std::numeric_limits<double>::quiet_NaN();
  bool terminal = false, timeout = false;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual std::string_view name() const = 0;
  virtual int observation_size() const = 0;
  virtual int action_size() const = 0;
  virtual double action_low() const { return -1.0; }
  virtual double action_high() const { return 1.0; }
  virtual int episode_length() const = 0;
  virtual double control_step() const = 0;  // s of simulated time per step
  virtual double cost_limit() const { return 10.0; }
  // Every physical parameter as `key=value:...` (what a task spec may set), for the record a dataset
  // keeps; empty for tasks without settings.
  virtual std::string parameters() const { return {}; }

  virtual State reset(std::uint64_t seed) = 0;
  // `action` is clipped to the bounds before it acts; after `episode_length` steps `timeout` is set.
  virtual StepResult step(const State& action) = 0;
};

// The built-in tasks by spec, a name with optional settings ("DoubleIntegrator:dt=0.05:max_force=2";
// only DoubleIntegrator takes settings); throws std::invalid_argument listing the names or settings.
std::unique_ptr<Task> make_task(std::string_view spec);
std::vector<std::string> task_names();
std::string_view task_name(std::string_view spec);  // the name part of a spec

}  // namespace gdcbf::envs
