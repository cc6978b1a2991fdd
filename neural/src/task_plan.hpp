// Which thread runs which of a parallel phase's independent tasks: the longest first, each to the
// least-loaded thread (ties to the lower index), from estimated costs. The tasks write disjoint state, so
// the plan decides only the speed, never the numbers.
#pragma once

#include <algorithm>
#include <numeric>
#include <vector>

namespace gdcbf::neural {

inline std::vector<std::vector<int>> plan_tasks(const std::vector<double>& cost, int threads) {
  std::vector<int> order(cost.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cost[std::size_t(a)] > cost[std::size_t(b)]; });
  std::vector<std::vector<int>> plan(std::size_t(std::max(threads, 1)));
  std::vector<double> load(plan.size(), 0.0);
  for (int task : order) {
    const auto t = std::size_t(std::min_element(load.begin(), load.end()) - load.begin());
    plan[t].push_back(task);
    load[t] += cost[std::size_t(task)];
  }
  return plan;
}

}  // namespace gdcbf::neural
