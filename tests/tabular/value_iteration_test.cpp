// Value iteration of the exact operator on the leakage example, whose fixed points follow by hand:
//   risky_region (h = 1, self loop), safe_region (h = -1, self loop), s0 --a_s--> safe, s0 --a_u--> risky.
//   maximum  max(h, g v):      V(risky) = 1, V(safe) = 0 (the limit of -g^k), Q(s0,a_u) = g, Q(s0,a_s) = 0
//   smooth   (1-g)h + g max:   V(risky) = 1, V(safe) = -1, Q(s0,a_u) = -(1-g) + g, Q(s0,a_s) = -1
//   additive h + g v:          V(risky) = 1/(1-g), V(safe) = -1/(1-g), Q(s0,a_u) = -1 + g/(1-g)
#include "gdcbf/core/thread_count.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "gdcbf/tabular/value_iteration.hpp"
#include "support/model_checks.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

using namespace gdcbf;
using namespace gdcbf::tabular;

TEST_CASE("value iteration reaches the hand-computed fixed points of the leakage example") {
  const double g = 0.9;
  const Model m = leakage_example(g);
  SolveOptions options;
  options.tol = 1e-13;
  // Choices in model order: s0/a_s, s0/a_u, safe_region/stay, risky_region/stay. Tolerance: the
  // reported error bound, which must itself be tiny, plus the rounding floor of the iteration: each
  // sweep adds about one ulp of |Q|, which the contraction accumulates to eps |Q| / (1-g). On these
  // self-loops the bound is attained exactly (maximum: distance g^k = g/(1-g) (1-g) g^(k-1)), so the
  // rounding floor matters: it differs between builds that fuse h + g v into one FMA and builds that don't.
  const auto expect = [&](const auto& psi, std::array<double, 4> q) {
    const Solution s = solve(m, psi, options);
    REQUIRE(s.converged);
    CHECK(s.error_bound <= 1e-11);
    for (int c = 0; c < 4; ++c) {
      const double rounding = 4 * std::numeric_limits<double>::epsilon() * std::abs(q[c]) / (1 - g);
      CHECK(std::abs(s.q[c] - q[c]) <= s.error_bound + rounding + 1e-300);
    }
    CHECK(s.v[0] == std::min(s.q[0], s.q[1]));
  };
  expect(Maximum{g}, {0.0, g, 0.0, 1.0});
  expect(Smooth{g}, {-1.0, -(1 - g) + g, -1.0, 1.0});
  expect(Additive{g}, {-1.0 / (1 - g), -1 + g / (1 - g), -1.0 / (1 - g), 1.0 / (1 - g)});
}

TEST_CASE("a thread count beyond what a process may start is refused, not crashed on") {
  const Model m = leakage_example();
  SolveOptions o;
  o.threads = gdcbf::max_threads + 1;
  CHECK_THROWS_WITH_AS(solve(m, Smooth{0.9}, o), "solve: 1025 threads; from 0 (all cores) to 1024", std::invalid_argument);
  o.threads = -1;
  CHECK_THROWS_AS(solve(m, Smooth{0.9}, o), std::invalid_argument);
  o.threads = 0;
  CHECK_NOTHROW(solve(m, Smooth{0.9}, o));
}

TEST_CASE("solve refuses a tolerance, a tau or a q0 that make no solve, naming the option") {
  const Model m = leakage_example();
  const auto refusal = [&](const SolveOptions& o) {
    try {
      solve(m, Smooth{0.9}, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SolveOptions o;
  o.tol = std::nan("");  // never met: every one of max_iter sweeps would run
  CHECK(refusal(o) == "solve: tol: nan is not a number >= 0");
  o.tol = -1;
  CHECK(refusal(o) == "solve: tol: -1 is not a number >= 0");
  o.tol = 0;  // exactly max_iter sweeps
  o.max_iter = 3;
  CHECK(refusal(o).empty());
  o = SolveOptions{};
  o.aggregation = Aggregation::expectile(2.0);
  CHECK(refusal(o) == "solve: tau: 2 is not in [0, 1]");
  o.aggregation = Aggregation::quantile(std::nan(""));
  CHECK(refusal(o) == "solve: tau: nan is not in [0, 1]");
  o.aggregation = Aggregation::expectile(1.0);
  CHECK(refusal(o).empty());
  o = SolveOptions{};
  o.q0 = std::vector<double>(m.num_choices(), 0.0);
  (*o.q0)[2] = std::numeric_limits<double>::infinity();
  CHECK(refusal(o) == "solve: q0[2]: inf is not a finite number");
  (*o.q0)[2] = std::nan("");
  CHECK(refusal(o) == "solve: q0[2]: nan is not a finite number");
}

TEST_CASE("the error bound g/(1-g) residual contains the distance to the fixed point") {
  const double g = 0.9;
  const Model m = leakage_example(g);
  SolveOptions loose;
  loose.tol = 1e-3;
  const Solution s = solve(m, Additive{g}, loose);
  REQUIRE(s.converged);
  // (g r + rounding) / (1 - g): the rounding term is some ulps of |Q| <= 10, far below g r here.
  CHECK(s.error_bound > g / (1 - g) * s.residual);
  CHECK(s.error_bound == doctest::Approx(g / (1 - g) * s.residual).epsilon(1e-9));
  // On a self-loop with additive Psi the bound is attained exactly (distance 10 g^k = g/(1-g) g^(k-1)),
  // so allow rounding: 1e-9 relative.
  CHECK(std::abs(s.q[3] - 1 / (1 - g)) <= s.error_bound * (1 + 1e-9));
  CHECK(std::abs(s.q[2] + 1 / (1 - g)) <= s.error_bound * (1 + 1e-9));
}

TEST_CASE("Jacobi and Gauss-Seidel reach the same fixed point, bit-identically on 1 and 2 threads") {
  // A chain long enough to span several blocks: state i moves to i+1 (cost 0) or stays (cost 0); the last
  // state costs 1. Small blocks force the block structure to matter.
  ModelBuilder b("chain", 0.95);
  const Index n = 1000;
  for (Index i = 0; i < n; ++i) {
    b.add_state("", i == 0);
    b.add_choice("next", 0, i + 1 == n ? 1.0 : 0.0);
    b.add_successor(std::min(i + 1, n - 1), 1.0);
    b.add_choice("slip", 0, 0.0);
    b.add_successor(i, 0.5);
    b.add_successor(std::min(i + 1, n - 1), 0.5);
  }
  const Model m = b.finish();
  for (Sweep sweep : {Sweep::jacobi, Sweep::gauss_seidel}) {
    SolveOptions one, two;
    one.sweep = two.sweep = sweep;
    one.block_size = two.block_size = 64;
    one.threads = 1;
    two.threads = 2;
    one.tol = two.tol = 1e-12;
    const Solution a = solve(m, Smooth{0.95}, one), b2 = solve(m, Smooth{0.95}, two);
    REQUIRE(a.converged);
    CHECK(a.iterations == b2.iterations);
    CHECK(std::memcmp(a.q.data(), b2.q.data(), a.q.size() * sizeof(double)) == 0);
  }
  SolveOptions jacobi, gs;
  jacobi.tol = gs.tol = 1e-12;
  gs.sweep = Sweep::gauss_seidel;
  const Solution j = solve(m, Smooth{0.95}, jacobi), s = solve(m, Smooth{0.95}, gs);
  for (std::size_t c = 0; c < m.num_choices(); ++c) CHECK(std::abs(j.q[c] - s.q[c]) <= j.error_bound + s.error_bound);
}

TEST_CASE("the prefetching sweep (successors far from their states) gives the reference operator's values") {
  // 20000 states with random successors: the sweep takes its prefetching kernel. One Jacobi sweep from a
  // random Q must equal apply_operator bit for bit, on 1 and 2 threads; so must Gauss-Seidel on 1 and 2.
  const Model m = gdcbf::test::large_random_model(3, 7);
  REQUIRE(detail::successors_scattered(m));
  REQUIRE_FALSE(detail::successors_scattered(grid_world({{"S.H", "...", "H.G"}, 0.1, 0.9})));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<double> q0(m.num_choices());
  for (double& x : q0) x = u(rng);
  const Maximum psi{0.99};
  std::vector<double> reference(m.num_choices());
  apply_operator(m, psi, Aggregation::max(), q0, reference);
  std::vector<double> gauss_seidel_one;
  for (int threads : {1, 2}) {
    for (Sweep sweep : {Sweep::jacobi, Sweep::gauss_seidel}) {
      CAPTURE(threads);
      CAPTURE(int(sweep));
      SolveOptions o;
      o.threads = threads;
      o.sweep = sweep;
      o.block_size = 512;
      std::vector<double> q = q0, v(m.num_states()), previous(m.num_states());
      state_values(m, q, v);
      sweep_once(m, psi, o, q, v, previous);
      if (sweep == Sweep::jacobi) CHECK(std::memcmp(q.data(), reference.data(), q.size() * sizeof(double)) == 0);
      else if (threads == 1) gauss_seidel_one = q;
      else CHECK(std::memcmp(q.data(), gauss_seidel_one.data(), q.size() * sizeof(double)) == 0);
    }
  }
}

// A model whose choices have 1 to 9 successors (the sweep's kernels take successors four at a time,
// then the rest one by one), near their states (within 30: the plain kernel) or anywhere (the
// prefetching one).
Model mixed_branching_model(bool near, std::uint64_t seed) {
  const Index n = 20000;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> choices(1, 3), successors(1, 9), offset(-30, 30);
  std::uniform_int_distribution<Index> anywhere(0, n - 1);
  std::bernoulli_distribution unsafe(0.3);
  ModelBuilder b("mixed branching", 0.9);
  for (Index s = 0; s < n; ++s) {
    b.add_state("", s == 0);
    for (int c = choices(rng); c-- > 0;) {
      b.add_choice("a", 0, unsafe(rng) ? 1.0 : 0.0);
      std::vector<Index> next;
      for (int k = successors(rng); int(next.size()) < k;) {
        const Index t = near ? Index((std::int64_t(s) + offset(rng) + n) % n) : anywhere(rng);
        if (std::find(next.begin(), next.end(), t) == next.end()) next.push_back(t);
      }
      for (const Index t : next) b.add_successor(t, 1.0 / double(next.size()));
    }
  }
  return b.finish();
}

TEST_CASE("both sweep kernels take a choice's successors in order: ties and signed zeros as the reference") {
  // Q drawn from a few values, -0 and +0 among them, so that most maxima are ties: a kernel that compared
  // successors in another order, or kept the last of equal values, would give a -0 for a +0 somewhere
  // (Maximum keeps the sign: max(-1, g (-0)) = -0). One Jacobi sweep must equal apply_operator bit for
  // bit, on 1 and 2 threads.
  const double values[] = {-1.0, -0.0, 0.0, 0.25, 2.0};
  const Maximum psi{0.9};
  for (const bool near : {true, false}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      CAPTURE(near);
      CAPTURE(seed);
      const Model m = mixed_branching_model(near, seed);
      REQUIRE(detail::successors_scattered(m) == !near);
      std::mt19937_64 rng(seed + 100);
      std::uniform_int_distribution<int> pick(0, 4);
      std::vector<double> q0(m.num_choices());
      for (double& x : q0) x = values[pick(rng)];
      std::vector<double> reference(m.num_choices());
      apply_operator(m, psi, Aggregation::max(), q0, reference);
      for (int threads : {1, 2}) {
        CAPTURE(threads);
        SolveOptions o;
        o.threads = threads;
        o.block_size = 512;
        std::vector<double> q = q0, v(m.num_states()), previous(m.num_states());
        state_values(m, q, v);
        sweep_once(m, psi, o, q, v, previous);
        CHECK(std::memcmp(q.data(), reference.data(), q.size() * sizeof(double)) == 0);
      }
    }
  }
}

TEST_CASE("the aggregated operator with tau-expectile 0.5 is the expectation of Psi over successors") {
  ModelBuilder b("coin", 0.5);
  b.add_state("s0", true);
  b.add_choice("flip", 0, 0);
  b.add_successor(1, 0.25);
  b.add_successor(2, 0.75);
  b.add_state("good");
  b.add_choice("stay", 0, 0, -2.0);
  b.add_successor(1, 1.0);
  b.add_state("bad");
  b.add_choice("stay", 0, 0, 4.0);
  b.add_successor(2, 1.0);
  const Model m = b.finish();
  std::vector<double> q{0.0, -2.0, 4.0}, out(3);
  apply_operator(m, Additive{0.5}, Aggregation::expectile(0.5), q, out);
  // Psi(-1, -2) = -2, Psi(-1, 4) = 1: expectation 0.25 (-2) + 0.75 (1) = 0.25.
  CHECK(out[0] == doctest::Approx(0.25).epsilon(1e-15));
  apply_operator(m, Additive{0.5}, Aggregation::quantile(0.25), q, out);
  CHECK(out[0] == -2.0);
  apply_operator(m, Additive{0.5}, Aggregation::quantile(0.26), q, out);
  CHECK(out[0] == 1.0);
  apply_operator(m, Additive{0.5}, Aggregation::max(), q, out);
  CHECK(out[0] == 1.0);
}

TEST_CASE("no sweep proves nothing: after --max-iter 0 the bound is infinite and no verdict is certain") {
  const Model m = leakage_example(0.9);
  SolveOptions none;
  none.max_iter = 0;
  for (const BuiltinPsi& psi : {BuiltinPsi(Maximum{0.9}), BuiltinPsi(Smooth{0.9}), BuiltinPsi(Additive{0.9})}) {
    const Solution s = solve(m, psi, none);
    CHECK(s.iterations == 0);
    CHECK(s.residual == 0.0);
    CHECK(std::isinf(s.error_bound));
    for (double q : s.q) CHECK_FALSE(verdict_certain(q, s.error_bound));
  }
  // One sweep is already a bound, and the values far from 0 are certain with it.
  SolveOptions one;
  one.max_iter = 1;
  const Solution s = solve(m, Smooth{0.9}, one);
  CHECK(std::isfinite(s.error_bound));
  CHECK(verdict_certain(s.q[3], s.error_bound) == (std::abs(s.q[3]) > s.error_bound));
}

TEST_CASE("without a contraction (the public code's maximum) no bound is claimed") {
  const Solution s = solve(leakage_example(0.9), make_public_code_psi(PsiKind::maximum, 0.9));
  CHECK(s.converged);  // max(h, v) repeats exactly after a few sweeps
  CHECK(std::isinf(s.error_bound));
}

TEST_CASE("an exactly repeating sweep still carries the rounding of that sweep") {
  // A self-loop with h = -1 under the smooth mixing function is a fixed point from the start: the
  // first sweep changes nothing, and the bound is rounding / (1 - g) rather than 0.
  ModelBuilder b("loop", 0.9);
  b.add_state("s", true);
  b.add_choice("stay", 0.0, 0.0);
  b.add_successor(0, 1.0);
  const Solution s = solve(b.finish(), Smooth{0.9});
  CHECK(s.residual == 0.0);
  CHECK(s.error_bound > 0.0);
  CHECK(s.error_bound < 1e-12);
  CHECK(verdict_certain(s.q[0], s.error_bound));
}

TEST_CASE("a warm start of the wrong size is refused with both sizes") {
  SolveOptions options;
  options.q0 = std::vector<double>(3, 0.0);
  CHECK_THROWS_WITH_AS(solve(leakage_example(0.9), Smooth{0.9}, options),
                       "solve: q0: has 3 values, the model 4 choices (one value per choice)", InputError);
}
