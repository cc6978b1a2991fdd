// The neural trainer's batch targets come from the same core/ templates as the tabular engine: on a
// batch they must equal the scalar (double) instantiation within float rounding.
#include "gdcbf/neural/batch_targets.hpp"

#include "gdcbf/core/indicator.hpp"

#include <doctest/doctest.h>

#include <limits>
#include <random>

using namespace gdcbf;
using neural::Batch;

TEST_CASE("batch safety targets equal the scalar Psi(h(c), V_h(s')), and h itself at terminals") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-5, 5);
  const int n = 257;
  Batch cost(n), v(n), not_done(n), y;
  for (int i = 0; i < n; ++i) {
    cost[i] = i % 3 == 0 ? 0.0f : std::abs(u(rng)) / 5;
    v[i] = u(rng);
    not_done[i] = i % 7 == 0 ? 0.0f : 1.0f;
    // A value network's output at a terminal successor is meaningless: it must not reach the target.
    if (not_done[i] == 0.0f && i % 2 == 0) v[i] = std::numeric_limits<float>::quiet_NaN();
  }
  for (PsiKind kind : {PsiKind::maximum, PsiKind::smooth, PsiKind::additive}) {
    const BuiltinPsi psi = make_builtin_psi(kind, 0.9);
    neural::safety_targets(psi, 2.0, cost, v, not_done, y);
    for (int i = 0; i < n; ++i) {
      const double h = SafetyIndicator{2.0}(double(cost[i]));
      const double expected = not_done[i] > 0 ? std::visit([&](const auto& p) { return double(p(h, double(v[i]))); }, psi) : h;
      INFO("case " << i << ", " << to_string(kind));
      CHECK(y[i] == doctest::Approx(expected).epsilon(1e-6));
      if (not_done[i] == 0.0f) CHECK(y[i] == float(h));  // exactly h: -1 for a safe terminal, not -g
    }
  }
}

TEST_CASE("batch reward targets follow Eq. 12 and the standard target") {
  const RewardTargets targets{0.9, -1.0};
  Batch r(3), v(3), not_done(3), q(3), y;
  r << 1.0f, 1.0f, 1.0f;
  v << 5.0f, 5.0f, 5.0f;
  not_done << 1.0f, 1.0f, 0.0f;
  v[2] = std::numeric_limits<float>::quiet_NaN();  // not read at a terminal
  q << -1.0f, 2.0f, -1.0f;
  neural::reward_targets(RewardTargetMode::safety_aware, targets, r, v, not_done, q, y);
  CHECK(y[0] == doctest::Approx(5.5f));
  CHECK(y[1] == doctest::Approx(-10.0f - 2.0f));
  CHECK(y[2] == doctest::Approx(1.0f));
  neural::reward_targets(RewardTargetMode::standard, targets, r, v, not_done, q, y);
  CHECK(y[1] == doctest::Approx(5.5f));
}
