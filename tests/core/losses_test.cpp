// Every loss's derivative matches a central finite difference of its value, and the batch (Eigen float)
// instantiation agrees with the scalar one.
#include "gdcbf/core/losses.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

using namespace gdcbf;

namespace {

// Central difference with step 1e-6 (1 + |u|). Tolerance 1e-6 (1 + |L'(u)|): truncation error is
// O(step^2 L''') and rounding error O(eps |L| / step), both far below it for |u| <= 50.
// `report` = false only counts failures, for showing that the check catches a wrong derivative.
template <class L>
std::size_t check_derivative(const L& loss, std::uint64_t seed, double kink_gap, bool report = true) {
  test::Draw draw(seed);
  test::Cases cases(fmt::format("{} derivative = finite difference", loss.name()), seed, report);
  for (std::size_t i = 0; i < 20000; ++i) {
    const double u = draw.coin() ? draw.uniform(-50.0, 50.0) : draw.uniform(-2.0, 2.0);
    if (std::abs(u) < kink_gap) continue;
    const double step = 1e-6 * (1.0 + std::abs(u));
    const double fd = (loss.value(u + step) - loss.value(u - step)) / (2 * step);
    const double d = loss.derivative(u);
    cases.expect(std::abs(fd - d) <= 1e-6 * (1 + std::abs(d)), i, "u={:.17g} derivative={:.17g} finite difference={:.17g}",
                 u, d, fd);
  }
  return cases.failures();
}

template <class L>
void check_batch_agrees(const L& loss) {
  Eigen::ArrayXf u = Eigen::ArrayXf::LinSpaced(101, -10.0f, 10.0f);
  const Eigen::ArrayXf value = loss.value(u);
  const Eigen::ArrayXf derivative = loss.derivative(u);
  for (int i = 0; i < u.size(); ++i) {
    CHECK(value[i] == doctest::Approx(float(loss.value(u[i]))).epsilon(1e-5));
    CHECK(derivative[i] == doctest::Approx(float(loss.derivative(u[i]))).epsilon(1e-5));
  }
}

}  // namespace

static_assert(Loss<SquaredLoss> && Loss<AbsoluteLoss> && Loss<HuberLoss> && Loss<ExpectileLoss> &&
              Loss<PinballLoss> && Loss<GumbelLoss>);

TEST_CASE("every loss derivative matches a central finite difference") {
  // Absolute and pinball have a kink at 0: points within 1e-3 of it are skipped. The others are C1.
  CHECK(check_derivative(SquaredLoss{}, 1, 0.0) == 0);
  CHECK(check_derivative(AbsoluteLoss{}, 2, 1e-3) == 0);
  for (double delta : {0.1, 1.0, 5.0}) CHECK(check_derivative(HuberLoss{delta}, 3, 0.0) == 0);
  for (double tau : {0.1, 0.5, 0.6, 0.9, 0.99}) {
    CHECK(check_derivative(ExpectileLoss{tau}, 4, 0.0) == 0);
    CHECK(check_derivative(PinballLoss{tau}, 5, 1e-3) == 0);
  }
  // Beta large enough that exp(u / beta) stays representable without the clip.
  for (double beta : {5.0, 20.0}) CHECK(check_derivative(GumbelLoss{beta, std::numeric_limits<double>::infinity()}, 6, 0.0) == 0);
  for (double beta : {0.5, 1.0, 2.0}) CHECK(check_derivative(GumbelLoss{beta, 7.0}, 7, 0.0) == 0);
}

// The same check_derivative as above, on derivatives that are off by 5 % and by a constant: it must
// flag (nearly) every draw, so a passing run above means something.
TEST_CASE("the finite-difference check catches a wrong derivative") {
  struct ScaledSquared : SquaredLoss {
    double derivative(double u) const { return 2.1 * u; }
  };
  struct ShiftedExpectile : ExpectileLoss {
    double derivative(double u) const { return ExpectileLoss::derivative(u) + 1e-4; }
  };
  // Of 20000 draws a handful near u = 0, where a 5 % error of a tiny slope is below the tolerance, pass.
  CHECK(check_derivative(ScaledSquared{}, 1, 1e-3, false) >= 19990);
  CHECK(check_derivative(ShiftedExpectile{{0.7}}, 4, 0.0, false) == 20000);
}

TEST_CASE("losses take their textbook values") {
  CHECK(SquaredLoss{}.value(-3.0) == 9.0);
  CHECK(AbsoluteLoss{}.value(-3.0) == 3.0);
  CHECK(AbsoluteLoss{}.derivative(0.0) == 0.0);
  CHECK(HuberLoss{1.0}.value(0.5) == 0.125);
  CHECK(HuberLoss{1.0}.value(3.0) == 2.5);
  CHECK(ExpectileLoss{0.75}.value(2.0) == 3.0);
  CHECK(ExpectileLoss{0.75}.value(-2.0) == 1.0);
  CHECK(PinballLoss{0.75}.value(2.0) == 1.5);
  CHECK(PinballLoss{0.75}.value(-2.0) == 0.5);
  CHECK(GumbelLoss{1.0}.value(0.0) == 0.0);
  // Beyond the clip the loss continues along its tangent: value and slope are continuous at z = clip.
  const GumbelLoss g{1.0, 2.0};
  CHECK(g.value(2.0 + 1e-9) == doctest::Approx(g.value(2.0)).epsilon(1e-8));
  CHECK(g.derivative(2.0 + 1e-9) == doctest::Approx(g.derivative(2.0)).epsilon(1e-8));
  CHECK(g.derivative(3.0) == doctest::Approx(std::exp(2.0) - 1.0).epsilon(1e-15));
}

TEST_CASE("losses on Eigen float arrays agree with the scalar instantiation") {
  check_batch_agrees(SquaredLoss{});
  check_batch_agrees(AbsoluteLoss{});
  check_batch_agrees(HuberLoss{1.5});
  check_batch_agrees(ExpectileLoss{0.7});
  check_batch_agrees(PinballLoss{0.6});
  check_batch_agrees(GumbelLoss{2.0, 3.0});
}
