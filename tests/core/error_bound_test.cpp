// The one error-bound rule of the engines (core/error_bound.hpp): Banach's a-posteriori bound with
// the rounding of the last sweep, infinite where nothing is proven.
#include "gdcbf/core/error_bound.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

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
