// Every mixing function, built-in or the user's, must be non-decreasing in v and a gamma-contraction in
// v (Section 4.1 of the paper, Eqs. 8 to 10). One property check runs for all of them (typed tests), on 1e5 random
// (h, v1, v2) per function and gamma, including 0, tiny and huge magnitudes and h of both signs.
#include "gdcbf/core/psi.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <variant>
#include <vector>

using namespace gdcbf;

namespace {

// A user's own mixing function: a smooth maximum of h and g v with sharpness k. Its slope in v lies in
// (0, g), so it is increasing and a g-contraction.
struct SoftMaximum {
  double discount = 0.99;
  double sharpness = 4.0;
  std::string_view name() const { return "soft-maximum"; }
  double gamma() const { return discount; }
  double operator()(double h, double v) const {
    const double a = h, b = discount * v;
    const double hi = std::max(a, b), gap = std::abs(a - b);
    return hi + std::log1p(std::exp(-sharpness * gap)) / sharpness;
  }
};
static_assert(MixingFunction<SoftMaximum>);
static_assert(MixingFunction<Maximum> && MixingFunction<Smooth> && MixingFunction<Additive>);

constexpr std::array gammas{1e-3, 0.5, 0.9, 0.99, 0.999999};
constexpr std::size_t cases_per_gamma = 100000;

// Psi evaluates with a few roundings of quantities no larger than |h|, |v| and |Psi|; the differences
// below are taken in long double. Contraction is checked up to 8 ulps of those magnitudes.
double rounding_allowance(double h, double v1, double v2, double p1, double p2) {
  return 8 * std::numeric_limits<double>::epsilon() *
             (std::abs(h) + std::abs(v1) + std::abs(v2) + std::abs(p1) + std::abs(p2)) +
         std::numeric_limits<double>::denorm_min();
}

struct PsiReport {
  std::size_t monotone_failures = 0, contraction_failures = 0;
};

// The built-ins are exactly non-decreasing even after rounding (rounding is monotone and they compose
// only max, products with positive constants and sums). A user's function through log/exp is not, so
// it is checked with the rounding allowance: `exact_monotone` = false.
template <class P>
PsiReport check_mixing_function(const P& psi, std::uint64_t seed, bool report = true, bool exact_monotone = true) {
  test::Draw draw(seed);
  test::Cases monotone(fmt::format("{} (g={}) non-decreasing in v", psi.name(), psi.gamma()), seed, report);
  test::Cases contraction(fmt::format("{} (g={}) g-contraction in v", psi.name(), psi.gamma()), seed, report);
  const double g = psi.gamma();
  for (std::size_t i = 0; i < cases_per_gamma; ++i) {
    const double h = draw.value();
    double v1 = draw.value(), v2 = draw.coin() ? draw.value() : v1 + draw.value() * 1e-6;
    if (v2 < v1) std::swap(v1, v2);
    const double p1 = psi(h, v1), p2 = psi(h, v2);
    const double allowance = rounding_allowance(h, v1, v2, p1, p2);
    monotone.expect(p1 <= p2 + (exact_monotone ? 0.0 : allowance), i, "h={:.17g} v1={:.17g} v2={:.17g} psi1={:.17g} psi2={:.17g}", h, v1, v2, p1, p2);
    const long double change = std::abs(static_cast<long double>(p2) - p1);
    const long double allowed = static_cast<long double>(g) * (static_cast<long double>(v2) - v1) + allowance;
    contraction.expect(change <= allowed, i, "h={:.17g} v1={:.17g} v2={:.17g} |dpsi|={:.6Lg} > g|dv|={:.6Lg}", h, v1, v2,
                       change, allowed);
  }
  return {monotone.failures(), contraction.failures()};
}

}  // namespace

TEST_CASE_TEMPLATE("each mixing function is non-decreasing in v and a gamma-contraction in v", P, Maximum, Smooth,
                   Additive, SoftMaximum) {
  std::uint64_t seed = 20261212;
  for (double g : gammas) {
    P psi{};
    psi.discount = g;
    const PsiReport r = check_mixing_function(psi, seed++, true, !std::is_same_v<P, SoftMaximum>);
    CHECK(r.monotone_failures == 0);
    CHECK(r.contraction_failures == 0);
  }
}

TEST_CASE("a mixing function made from a lambda satisfies the concept and passes the same checks") {
  for (double g : gammas) {
    // Leaky maximum: a convex combination of the maximum and additive forms, slope in v between g/2 and g.
    const auto leaky = make_psi("leaky-maximum", g, [g](auto h, auto v) { return 0.5 * (std::max(h, g * v) + (h + g * v)); });
    static_assert(MixingFunction<decltype(leaky)>);
    CHECK(leaky.name() == "leaky-maximum");
    const PsiReport r = check_mixing_function(leaky, 7);
    CHECK(r.monotone_failures == 0);
    CHECK(r.contraction_failures == 0);
  }
}

TEST_CASE("the check catches the public code's undiscounted maximum, which is not a contraction") {
  const Maximum undiscounted{0.9, false};
  CHECK(contraction_modulus(undiscounted) == 1.0);
  const PsiReport r = check_mixing_function(undiscounted, 11, /*report=*/false);
  CHECK(r.monotone_failures == 0);
  CHECK(r.contraction_failures > 1000);  // wherever v > h both values pass through with slope 1 > g
}

TEST_CASE("the check catches a decreasing mixing function") {
  const auto decreasing = make_psi("decreasing", 0.9, [](double h, double v) { return h - 0.5 * v; });
  const PsiReport r = check_mixing_function(decreasing, 13, /*report=*/false);
  CHECK(r.monotone_failures > 1000);
}

TEST_CASE("built-in mixing functions give their defining values") {
  // Exact in binary floating point: every operand below is a dyadic rational.
  CHECK(Maximum{0.5}(-1.0, 4.0) == 2.0);
  CHECK(Maximum{0.5}(3.0, 4.0) == 3.0);
  CHECK(Maximum{0.5, false}(3.0, 4.0) == 4.0);
  CHECK(Smooth{0.5}(-1.0, 4.0) == 0.5 * -1.0 + 0.5 * 4.0);
  CHECK(Smooth{0.75}(2.0, -4.0) == 0.25 * 2.0 + 0.75 * 2.0);
  CHECK(Additive{0.5}(-1.0, 4.0) == 1.0);
  CHECK(Additive{0.5, -0.25}(-1.0, 4.0) == 0.75);
  const BuiltinPsi code_additive = make_public_code_psi(PsiKind::additive, 0.99);
  CHECK(std::get<Additive>(code_additive).offset == doctest::Approx(-0.6 * 0.01).epsilon(1e-15));
}

TEST_CASE("psi kinds parse from their names and print back") {
  for (PsiKind k : {PsiKind::maximum, PsiKind::smooth, PsiKind::additive}) CHECK(parse_psi_kind(to_string(k)) == k);
  CHECK_FALSE(parse_psi_kind("maximal").has_value());
}

TEST_CASE("mixing functions on Eigen float arrays agree with the scalar instantiation") {
  Eigen::ArrayXf h(5), v(5);
  h << -1.0f, 2.0f, 0.0f, -3.5f, 1e-3f;
  v << 4.0f, -1.0f, 0.0f, -7.0f, 1e3f;
  const auto compare = [&](const auto& psi) {
    const Eigen::ArrayXf out = psi(h, v);
    // Tolerance 1e-6 relative: the compiler may fuse a multiply-add in one path and not the other.
    for (int i = 0; i < h.size(); ++i) CHECK(out[i] == doctest::Approx(psi(h[i], v[i])).epsilon(1e-6));
  };
  compare(Maximum{0.9});
  compare(Maximum{0.9, false});
  compare(Smooth{0.9});
  compare(Additive{0.9, -0.06});
}

TEST_CASE("the built-ins are listed once: kinds, names, spellings and forms agree with the variant") {
  REQUIRE(builtin_psis.size() == std::variant_size_v<BuiltinPsi>);
  CHECK(builtin_psi_names() == std::vector<std::string>{"maximum", "smooth", "additive"});
  CHECK(psi_spellings() == "maximum (max), smooth, additive (add)");
  CHECK(psi_help() == "maximum (Eq. 8): max(h, g v); smooth (Eq. 9): (1-g) h + g max(h, v); additive (Eq. 10): h + g v");
  for (std::size_t i = 0; i < builtin_psis.size(); ++i) {
    const PsiInfo& info = builtin_psis[i];
    CAPTURE(info.name);
    CHECK(builtin_psi_kinds[i] == info.kind);
    CHECK(parse_psi_kind(info.name) == info.kind);
    if (!info.alias.empty()) CHECK(parse_psi_kind(info.alias) == info.kind);
    CHECK(to_string(info.kind) == info.name);
    const BuiltinPsi paper = make_builtin_psi(info.kind, 0.9);
    const BuiltinPsi code = make_public_code_psi(info.kind, 0.9);
    CHECK(paper.index() == i);
    CHECK(code.index() == i);
    std::visit([&](const auto& psi) { CHECK(psi.name() == info.name); CHECK(psi.gamma() == 0.9); }, paper);
  }
  CHECK_FALSE(parse_psi_kind("mean").has_value());
  // The public code's departures: undiscounted maximum, additive offset -0.6 (1 - g).
  CHECK_FALSE(std::get<Maximum>(make_public_code_psi(PsiKind::maximum, 0.9)).discount_inside);
  CHECK(std::get<Additive>(make_public_code_psi(PsiKind::additive, 0.9)).offset == doctest::Approx(-0.06).epsilon(1e-15));
  CHECK(std::get<Additive>(make_builtin_psi(PsiKind::additive, 0.9)).offset == 0.0);
}
