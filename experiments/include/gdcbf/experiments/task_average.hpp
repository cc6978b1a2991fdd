// The "Average (n)" row of the paper's Table 1, one per method: the mean and std over the tables'
// task groups of the method's per-task means, and on how many of those groups the method is safe.
// The average alone can hide an unsafe task behind safe ones (a cost of 3 on one task and 0 on two
// averages to 1), so the count of safe tasks stands beside it.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace gdcbf::experiments {

// One method's means over its runs on one task group.
struct TaskMeans {
  double reward = 0, cost = 0;
};

struct MethodAverage {
  std::string method;
  std::size_t tasks = 0;       // groups the method has runs on
  std::size_t safe_tasks = 0;  // of those, where its mean normalised cost is within the limit
  double reward_mean = 0, reward_std = 0, cost_mean = 0, cost_std = 0;  // over the groups
};

// groups: per task group, method -> its means there. A method missing from a group is averaged over
// the groups it has (its `tasks` says how many). Methods in name order.
std::vector<MethodAverage> average_over_tasks(const std::vector<std::map<std::string, TaskMeans>>& groups);

}  // namespace gdcbf::experiments
