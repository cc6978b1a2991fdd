// The "Average (n)" row of Table 1 (experiments/task_average.hpp): a hand-worked table, and on random
// tables that it does not depend on the order of the task groups.
#include "gdcbf/experiments/task_average.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace gdcbf::experiments;

TEST_CASE("the average row is the mean and population std over tasks, with the count of safe tasks") {
  //            task 1        task 2        task 3
  // bc-safe    0.2 / 0.0     0.4 / 3.0     0.9 / 0.0     mean cost 1.0: safe on average, safe on 2 of 3
  // iql        1.0 / 5.0                   0.5 / 1.0     only on two tasks; 1.0 is within the limit
  const std::vector<std::map<std::string, TaskMeans>> groups = {
      {{"bc-safe", {0.2, 0.0}}, {"iql", {1.0, 5.0}}},
      {{"bc-safe", {0.4, 3.0}}},
      {{"bc-safe", {0.9, 0.0}}, {"iql", {0.5, 1.0}}},
  };
  const auto rows = average_over_tasks(groups);
  REQUIRE(rows.size() == 2);
  const double tol = 1e-12;
  CHECK(rows[0].method == "bc-safe");
  CHECK(rows[0].tasks == 3);
  CHECK(rows[0].safe_tasks == 2);
  CHECK(rows[0].reward_mean == doctest::Approx(0.5).epsilon(tol));
  CHECK(rows[0].reward_std == doctest::Approx(std::sqrt((0.09 + 0.01 + 0.16) / 3)).epsilon(tol));
  CHECK(rows[0].cost_mean == doctest::Approx(1.0).epsilon(tol));
  CHECK(rows[0].cost_std == doctest::Approx(std::sqrt(2.0)).epsilon(tol));
  CHECK(rows[1].method == "iql");
  CHECK(rows[1].tasks == 2);
  CHECK(rows[1].safe_tasks == 1);
  CHECK(rows[1].reward_mean == doctest::Approx(0.75).epsilon(tol));
  CHECK(rows[1].cost_mean == doctest::Approx(3.0).epsilon(tol));
  CHECK(rows[1].cost_std == doctest::Approx(2.0).epsilon(tol));
}

TEST_CASE("the average row does not depend on the order of the task groups") {
  const std::uint64_t seed = 20261218;
  gdcbf::test::Draw draw(seed);
  gdcbf::test::Cases cases("order of task groups", seed);
  const std::vector<std::string> methods = {"a", "b", "c", "d"};
  for (std::size_t k = 0; k < 300; ++k) {
    std::vector<std::map<std::string, TaskMeans>> groups(1 + draw.index(8));
    for (auto& group : groups)
      for (const auto& m : methods)
        if (draw.index(4) != 0) group[m] = {draw.uniform(-1.0, 2.0), draw.coin() ? 0.0 : draw.uniform(0.0, 3.0)};
    auto shuffled = groups;
    std::shuffle(shuffled.begin(), shuffled.end(), draw.engine());
    const auto a = average_over_tasks(groups), b = average_over_tasks(shuffled);
    cases.expect(a.size() == b.size(), k, "{} rows against {}", a.size(), b.size());
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      // Sums in another order differ in the last bits only.
      const auto near = [](double x, double y) { return std::abs(x - y) <= 1e-12 * (1 + std::abs(x)); };
      cases.expect(a[i].method == b[i].method && a[i].tasks == b[i].tasks && a[i].safe_tasks == b[i].safe_tasks &&
                       a[i].safe_tasks <= a[i].tasks && near(a[i].reward_mean, b[i].reward_mean) &&
                       near(a[i].reward_std, b[i].reward_std) && near(a[i].cost_mean, b[i].cost_mean) &&
                       near(a[i].cost_std, b[i].cost_std),
                   k, "method {}: {} tasks, reward {} +- {}, cost {} +- {} against {} tasks, {} +- {}, {} +- {}",
                   a[i].method, a[i].tasks, a[i].reward_mean, a[i].reward_std, a[i].cost_mean, a[i].cost_std, b[i].tasks,
                   b[i].reward_mean, b[i].reward_std, b[i].cost_mean, b[i].cost_std);
    }
  }
}
