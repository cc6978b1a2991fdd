#include "gdcbf/experiments/task_average.hpp"

#include "gdcbf/experiments/evaluate.hpp"

#include <tuple>

namespace gdcbf::experiments {

std::vector<MethodAverage> average_over_tasks(const std::vector<std::map<std::string, TaskMeans>>& groups) {
  struct Columns {
    std::vector<double> reward, cost;
  };
  std::map<std::string, Columns> by_method;
  for (const auto& group : groups)
    for (const auto& [method, means] : group) {
      by_method[method].reward.push_back(means.reward);
      by_method[method].cost.push_back(means.cost);
    }
  std::vector<MethodAverage> rows;
  for (const auto& [method, columns] : by_method) {
    MethodAverage row{.method = method, .tasks = columns.reward.size()};
    for (double c : columns.cost) row.safe_tasks += is_safe(c) ? 1 : 0;
    std::tie(row.reward_mean, row.reward_std) = mean_and_std(columns.reward);
    std::tie(row.cost_mean, row.cost_std) = mean_and_std(columns.cost);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace gdcbf::experiments
