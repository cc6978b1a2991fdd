// The one error-bound rule of the engines (core/error_bound.hpp): Banach's a-posteriori bound with
// the rounding of the last sweep, infinite where nothing is proven.
#include "gdcbf/core/error_bound.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>
#include <algorithm>

using namespace gdcbf;

TEST_CASE("the bound is infinite before any sweep and without a contraction") {
  CHECK(std::isinf(fixed_point_error_bound(0.9, 0.0, 0)));
  CHECK(std::isinf(fixed_point_error_bound(0.9, 1.0, 0)));
  CHECK(std::isinf(fixed_point_error_bound(1.0, 0.0, 5)));
  CHECK(std::isinf(fixed_point_error_bound(1.5, 1e-3, 5)));
  CHECK(std::isinf(fixed_point_error_bound(0.9, std::numeric_limits<double>::quiet_NaN(), 5)));
  CHECK(std::isinf(fixed_point_error_bound(std::numeric_limits<double>::quiet_NaN(), 0.0, 5)));
  CHECK_FALSE(verdict_certain(-1.0, fixed_point_error_bound(0.9, 0.0, 0)));
}

TEST_CASE("the bound is (g r + rounding) / (1 - g), and an exact repeat keeps the rounding") {
  CHECK(fixed_point_error_bound(0.9, 1e-3, 7) == doctest::Approx(9e-3).epsilon(1e-12));
  CHECK(fixed_point_error_bound(0.5, 0.0, 1, 1e-15) == doctest::Approx(2e-15).epsilon(1e-12));
  CHECK(fixed_point_error_bound(0.9, 0.0, 3) == 0.0);
}

TEST_CASE("the limit bound differs from the fixed-point bound only for an exact repeat without a contraction") {
  CHECK(iteration_limit_error_bound(1.0, 0.0, 4, 1e-15) == 1e-15);
  CHECK(std::isinf(iteration_limit_error_bound(1.0, 1e-9, 4, 1e-15)));
  CHECK(std::isinf(iteration_limit_error_bound(1.0, 0.0, 0, 1e-15)));
  CHECK(iteration_limit_error_bound(0.9, 1e-3, 4, 1e-15) == fixed_point_error_bound(0.9, 1e-3, 4, 1e-15));
}

TEST_CASE("verdicts are certain only strictly beyond the bound") {
  CHECK(verdict_certain(-0.5, 0.4));
  CHECK_FALSE(verdict_certain(-0.4, 0.4));
  CHECK_FALSE(verdict_certain(0.0, 0.0));
  CHECK(verdict_certain(1e-300, 0.0));
}

// The bound holds on a scalar contraction x -> g x + c whose fixed point is c / (1 - g), for random
// g, c and starts (seed 17), after 1 to 60 sweeps computed in double.
TEST_CASE("the bound contains the distance to the fixed point of random scalar contractions") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    const double g = 0.999 * unit(rng), c = 200 * unit(rng) - 100, x0 = 1e4 * unit(rng) - 5e3;
    const int sweeps = 1 + int(60 * unit(rng));
    double x = x0, previous = x0;
    for (int i = 0; i < sweeps; ++i) previous = x, x = g * x + c;
    const double fixed = c / (1 - g);
    const double bound = fixed_point_error_bound(g, std::abs(x - previous), std::size_t(sweeps),
                                                 application_rounding(std::abs(c), std::abs(x) + std::abs(x - previous)));
    INFO("seed 17, case " << k << ": g " << g << " c " << c << " x0 " << x0 << " sweeps " << sweeps);
    // The reference fixed point c / (1 - g) is itself rounded: allow its own two ulps.
    CHECK(std::abs(x - fixed) <= bound + 4 * std::numeric_limits<double>::epsilon() * std::abs(fixed));
  }
}

// max_magnitude keeps four running maxima; the result must be the one running maximum's, NaNs skipped
// as std::max skips them. Random arrays of 0 to 13 values (every remainder of four), with signed
// zeros, infinities and NaNs among them, from a fixed seed.
TEST_CASE("the largest magnitude is that of one running maximum, whatever the length") {
  const std::uint64_t seed = 20261221;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> length(0, 13), kind(0, 6);
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  for (int i = 0; i < 2000; ++i) {
    std::vector<double> values(static_cast<std::size_t>(length(rng)));
    for (double& x : values) {
      switch (kind(rng)) {
        case 0: x = -0.0; break;
        case 1: x = std::numeric_limits<double>::quiet_NaN(); break;
        case 2: x = -std::numeric_limits<double>::infinity(); break;
        default: x = uniform(rng);
      }
    }
    double expected = 0;
    for (double x : values) expected = std::max(expected, std::abs(x));
    const double got = max_magnitude(values);
    CAPTURE(seed);
    CAPTURE(i);
    CHECK((got == expected && std::signbit(got) == std::signbit(expected)));
  }
}
