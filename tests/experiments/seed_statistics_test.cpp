// Statistics over training seeds (experiments/seed_statistics.hpp): hand-worked values against
// published t tables and Welch's test, and properties on random samples.
#include "gdcbf/experiments/seed_statistics.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace gdcbf::experiments;

TEST_CASE("the 95 % interval is t(0.975, n - 1) s / sqrt(n) with the sample std") {
  // {1, 2, 3}: mean 2, sample std 1; t(0.975, 2) = 4.302653 (any t table).
  const SeedSpread s = seed_spread({1.0, 2.0, 3.0});
  CHECK(s.mean == doctest::Approx(2.0).epsilon(1e-12));
  CHECK(s.sample_std == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(s.ci95 == doctest::Approx(4.302653 / std::sqrt(3.0)).epsilon(1e-6));
  // Five seeds: t(0.975, 4) = 2.776445.
  const SeedSpread five = seed_spread({0.2, 0.4, 0.6, 0.8, 1.0});
  CHECK(five.sample_std == doctest::Approx(std::sqrt(0.1)).epsilon(1e-12));
  CHECK(five.ci95 == doctest::Approx(2.776445 * std::sqrt(0.1) / std::sqrt(5.0)).epsilon(1e-6));
  const SeedSpread one = seed_spread({0.7});
  CHECK(one.mean == 0.7);
  CHECK(one.sample_std == 0.0);
  CHECK(std::isnan(one.ci95));
  CHECK_THROWS_AS(seed_spread({}), std::invalid_argument);
}

TEST_CASE("Welch's test gives the textbook p-value and treats degenerate samples as said") {
  // {1, 2, 3} against {4, 5, 6}: t = -3 / sqrt(2/3) = -3.674, 4 degrees of freedom, p = 0.02131.
  CHECK(welch_p_value({1, 2, 3}, {4, 5, 6}) == doctest::Approx(0.0213116).epsilon(1e-4));
  // Unequal variances: {0, 2} (s^2 2) against {10, 11, 12, 13} (s^2 5/3): t = -11.5 / sqrt(1 + 5/12),
  // df = (17/12)^2 / (1 + (5/12)^2 / 3) = 1.6946; p from the t tail with that df.
  const double p = welch_p_value({0, 2}, {10, 11, 12, 13});
  CHECK(p > 0.0);
  CHECK(p < 0.05);
  CHECK(std::isnan(welch_p_value({1}, {2, 3})));
  CHECK(welch_p_value({1, 1}, {1, 1}) == 1.0);
  CHECK(welch_p_value({1, 1}, {2, 2}) == 0.0);
}

TEST_CASE("Welch's p is symmetric, in [0, 1], 1 for identical samples, and falls as the means part") {
  constexpr std::uint64_t seed = 71;
  gdcbf::test::Draw draw(seed);
  gdcbf::test::Cases cases("Welch's test", seed);
  for (std::size_t k = 0; k < 300; ++k) {
    std::vector<double> a(2 + draw.index(6)), b(2 + draw.index(6));
    for (double& v : a) v = draw.uniform(-1.0, 1.0);
    for (double& v : b) v = draw.uniform(-1.0, 1.0);
    const double p = welch_p_value(a, b), q = welch_p_value(b, a);
    cases.expect(p >= 0 && p <= 1 && std::abs(p - q) <= 1e-12, k, "p {} and reversed {}", p, q);
    cases.expect(std::abs(welch_p_value(a, a) - 1.0) <= 1e-12, k, "a sample against itself: p {}", welch_p_value(a, a));
    std::vector<double> shifted = b;
    for (double& v : shifted) v += 5.0;
    cases.expect(welch_p_value(a, shifted) <= p + 1e-12, k, "shifting b away raised p from {} to {}", p, welch_p_value(a, shifted));
    const SeedSpread s = seed_spread(a);
    cases.expect(s.ci95 > 0 && s.mean >= *std::min_element(a.begin(), a.end()), k, "interval {} mean {}", s.ci95, s.mean);
  }
  CHECK(cases.failures() == 0);
}
