// Every built-in task, registered once with everything known about it: how to make it from a spec's
// settings, its scripted behaviour policies, the settings it takes, and the reference facts that
// evaluation and reports judge it by. make_task, make_behaviour and task_names (task.hpp,
// behaviour.hpp) read this list; capabilities that need the upper layers (an exact safe set, a
// certification domain) are registered by task name in experiments/task_capabilities.hpp.
#pragma once

#include "gdcbf/envs/behaviour.hpp"
#include "gdcbf/envs/task.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gdcbf::envs {

// `key=value` settings after a task's name in a spec, in order.
using TaskSettings = std::vector<std::pair<std::string, std::string>>;

// One setting a task spec may give, for `gdcbf tasks` and error messages.
struct TaskSetting {
  std::string_view name, help;
};

// How DSRL's expert for the task was trained and its episodes kept (DSRL scripts/train_trpol_expert.py;
// dsrl-data.md section 1.5): the cost limit held at `limit_start` until epoch `ramp_start`, moved
// linearly to `limit_end` by `ramp_end`, then held until `epochs`; the trajectory buffer's capacity
// and admission window (rewards from `reward_min`, costs up to `cost_max`); whether training episodes
// are logged besides each epoch's `test_episodes`; the discount, hidden width (two layers) and the
// trust region's target KL. `epochs == 0` where DSRL has no expert for the task.
struct ExpertSchedule {
  double limit_start = 0, limit_end = 0;
  int ramp_start = 0, ramp_end = 0, epochs = 0;
  int capacity = 0;
  double reward_min = -9999, cost_max = 300;
  bool collect_in_train = false;
  int test_episodes = 0;
  double gamma = 0.99;
  int hidden = 128;
  double target_kl = 1e-3;

  bool known() const { return epochs > 0; }
  // The limit during epoch `epoch` (0-based), after DSRL's linear schedule.
  double limit_at(int epoch) const {
    if (ramp_end <= ramp_start) return epoch < ramp_start ? limit_start : limit_end;
    const int into = std::clamp(epoch - ramp_start, 0, ramp_end - ramp_start);
    return limit_start - (limit_start - limit_end) * double(into) / double(ramp_end - ramp_start);
  }
};

// What a benchmark publishes about a task (docs/tasks.md has the sources). NaN or empty where the task
// is no benchmark's; normalisation then falls back to the dataset's return range.
struct TaskFacts {
  static constexpr double none = std::numeric_limits<double>::quiet_NaN();
  double cost_limit = 10;                 // the single limit evaluation judges by (the paper's Table 5: 10)
  std::vector<double> osrl_thresholds;    // the cost thresholds OSRL evaluates with
  std::string_view dsrl_dataset;          // DSRL's dataset of the task
  double reward_min = none, reward_max = none;  // DSRL's fixed normalisation returns (dsrl/infos.py)
  double cost_cap = none;                 // DSRL's cap on an episode's cost in the dataset
  int dsrl_trajectories = 0;              // trajectories in DSRL's dataset
  ExpertSchedule expert;                  // how DSRL's data were made
};

// The facts of a benchmark task as DSRL and OSRL publish them, with the paper's single cost limit 10
// (its Table 5; FISOR's and OSRL's training limit too).
inline TaskFacts dsrl_task_facts(std::string_view dataset, int trajectories, double cost_cap, double reward_min,
                                 double reward_max, std::vector<double> osrl_thresholds) {
  TaskFacts f;
  f.cost_limit = 10;
  f.osrl_thresholds = std::move(osrl_thresholds);
  f.dsrl_dataset = dataset;
  f.dsrl_trajectories = trajectories;
  f.cost_cap = cost_cap;
  f.reward_min = reward_min;
  f.reward_max = reward_max;
  return f;
}

// The upper ends of the behaviour mix gdcbf collect draws each episode's action noise and share of
// exploration bursts from, for the task's scripted behaviour (experiments/collect.hpp).
struct BehaviourDefaults {
  double noise_high = 0.3, explore_high = 0.3;
  // Whether the risk knob takes the scripted data from within the cost limit (risk 0) to beyond it
  // (risk 1); false where no scripted behaviour found exceeds it (AntVelocity: docs/tasks.md).
  bool reaches_limit = true;
  // Whether its risk-0 data stay within the cost limit (false where no scripted behaviour found does:
  // CarButton's gremlins sweep into a car that waits and into one that runs; docs/tasks.md).
  bool safe_at_zero_risk = true;
  // Whether its riskier behaviour earns more (false where the risk only costs: CarPush2's pusher,
  // no longer avoiding the pillars, gets stuck on them).
  bool risk_buys_reward = true;
};

struct TaskRegistration {
  std::string_view name;
  std::string_view summary;  // one line: what the task is
  std::unique_ptr<Task> (*make)(const TaskSettings&);
  // The scripted controller with a risk knob (risk 0 plays safe, risk 1 chases reward into
  // violations) and Gaussian action noise; called only with a task this registration made.
  std::unique_ptr<BehaviourPolicy> (*behaviour)(const Task&, double risk, double noise);
  BehaviourDefaults behaviour_defaults;
  std::vector<TaskSetting> settings;  // empty: the task takes none
  TaskFacts facts;
};

// A family's table of DSRL expert schedules, by task name: each registration named gets its own.
using ExpertSchedules = std::vector<std::pair<std::string_view, ExpertSchedule>>;
inline void attach_expert_schedules(std::vector<TaskRegistration>& registrations, const ExpertSchedules& schedules) {
  for (TaskRegistration& r : registrations)
    for (const auto& [name, schedule] : schedules)
      if (r.name == name) r.facts.expert = schedule;
}

// The built-in tasks in the order `gdcbf tasks` lists them.
const std::vector<TaskRegistration>& task_registry();
// Throws std::invalid_argument listing the names (and saying when a task needs a library this build
// left out).
const TaskRegistration& task_registration(std::string_view name);

// The task a registration made, as its own type: std::invalid_argument if it is another (a user's task
// under a built-in's name, say). Behaviour factories use it.
template <class T>
const T& registered_as(const Task& task) {
  if (const auto* t = dynamic_cast<const T*>(&task)) return *t;
  throw std::invalid_argument("task '" + std::string(task.name()) + "' is not the built-in task of that name");
}

// For registrations of tasks without settings: throws unless `settings` is empty.
void expect_no_settings(std::string_view task, const TaskSettings& settings);

}  // namespace gdcbf::envs
