// The data summary on hand-made episodes: counts, ranges, cost tenths with their best returns, shares
// within thresholds, and both acceptance checks on data built to pass and to fail them.
#include "gdcbf/experiments/dataset_summary.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace gdcbf;
using namespace gdcbf::experiments;

namespace {

// One two-step episode per (cost, return) pair, its sums split over the steps.
neural::Dataset episodes_of(const std::vector<std::pair<double, double>>& cost_return) {
  neural::Dataset d;
  const Eigen::Index n = Eigen::Index(2 * cost_return.size());
  d.observations = neural::FloatMatrix::Zero(1, n);
  d.next_observations = neural::FloatMatrix::Zero(1, n);
  d.actions = neural::FloatMatrix::Zero(1, n);
  d.rewards.resize(n), d.costs.resize(n);
  for (std::size_t e = 0; e < cost_return.size(); ++e)
    for (int t = 0; t < 2; ++t) {
      const Eigen::Index i = Eigen::Index(2 * e) + t;
      d.costs(i) = float(cost_return[e].first / 2), d.rewards(i) = float(cost_return[e].second / 2);
      d.terminals.push_back(0);
      d.timeouts.push_back(t == 1);
    }
  return d;
}

}  // namespace

TEST_CASE("Summary: tenths of 0..cap, best return per tenth, shares within thresholds (exact on integers)") {
  std::vector<std::pair<double, double>> e;
  for (int k = 0; k < 10; ++k) e.push_back({10.0 * k + 5, 100.0 + 10 * k});  // one per tenth, rising
  e.push_back({100, 50});                                                       // the cap itself: the last tenth
  const DatasetSummary s = summarise_dataset(episodes_of(e), 100, {10, 40});
  CHECK(s.trajectories == 11);
  CHECK(s.transitions == 22);
  CHECK(s.cost_min == 5.0);
  CHECK(s.cost_max == 100.0);
  CHECK(s.return_max == 190.0);
  REQUIRE(s.tenths.size() == 10);
  CHECK(s.tenths[9].episodes == 2);
  CHECK(s.tenths[9].best_return == 190.0);
  CHECK(s.tenths[0].share == doctest::Approx(1.0 / 11).epsilon(1e-12));
  CHECK(s.within[0].second == doctest::Approx(1.0 / 11).epsilon(1e-12));
  CHECK(s.within[1].second == doctest::Approx(4.0 / 11).epsilon(1e-12));
  CHECK(s.covers());
  CHECK(s.frontier_rises());
}

TEST_CASE("Summary checks fail where they should: an empty tenth, and a frontier that falls") {
  std::vector<std::pair<double, double>> gap, falling;
  for (int k = 0; k < 10; ++k) {
    if (k != 4) gap.push_back({10.0 * k + 1, 100.0 + k});
    falling.push_back({10.0 * k + 1, 200.0 - 10 * k});
  }
  const DatasetSummary a = summarise_dataset(episodes_of(gap), 100, {});
  CHECK_FALSE(a.covers());
  CHECK(std::isnan(a.tenths[4].best_return));
  CHECK(a.frontier_rises());  // the empty tenth is left out of the slope
  const DatasetSummary b = summarise_dataset(episodes_of(falling), 100, {});
  CHECK(b.covers());
  CHECK_FALSE(b.frontier_rises());
  // Without a cap, the data's largest cost is the range.
  CHECK(summarise_dataset(episodes_of(falling), std::nan(""), {}).cap == 91.0);
}
