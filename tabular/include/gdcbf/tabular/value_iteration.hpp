// Value iteration of the safety operator B (exact or aggregated) from Q0 = h or a given Q0, with Jacobi
// or block Gauss-Seidel sweeps on all cores. Stops when the sup-norm change is <= tol and reports the
// bound (g r + rounding) / (1 - g) on the distance to the fixed point (core/error_bound.hpp; B is a
// g-contraction in the sup norm for the built-in mixing functions, and so is the Gauss-Seidel sweep).
// No sweep, or a mixing function that is no contraction, leaves the bound infinite.
//
// Determinism: states are cut into fixed blocks of `block_size`, independent of the thread count.
// A Jacobi sweep reads only the previous values; a Gauss-Seidel sweep reads the new values of its own
// block and the previous values of all other blocks. Either way the numbers do not depend on how many
// threads run the blocks.
#pragma once

#include "gdcbf/core/error_bound.hpp"
#include "gdcbf/tabular/exact_operator.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace gdcbf::tabular {

enum class Sweep { jacobi, gauss_seidel };

struct SolveOptions {
  Aggregation aggregation = Aggregation::max();
  Sweep sweep = Sweep::jacobi;
  double tol = 1e-10;
  std::size_t max_iter = 100000;
  std::optional<std::vector<double>> q0;  // one value per choice; h when absent
  int threads = 0;                        // 0: all cores
  Index block_size = 4096;
  // Called after every sweep with (iteration, residual); returning false stops early (interrupt).
  std::function<bool(std::size_t, double)> on_sweep;
};

struct Solution {
  std::vector<double> q;  // per choice
  std::vector<double> v;  // per state, min_a Q(s,a)
  std::size_t iterations = 0;
  double residual = 0.0;     // sup-norm change of the last sweep
  // |Q - Q*| <= error_bound for every choice, rounding included; infinite after no sweep or without a
  // contraction. A verdict is certain where |Q| exceeds it (verdict_certain).
  double error_bound = std::numeric_limits<double>::infinity();
  bool converged = false;
  bool interrupted = false;
};

namespace detail {

// The exact operator's sweep over states [lo, hi): the hot loop of value iteration, on raw arrays.
// Gauss-Seidel reads the new values of the states of this block already swept (s < current), the
// previous values of all others; Jacobi reads only previous values. The successors' values are the
// only scattered reads: with Prefetch, each transition asks for the value of the one
// `prefetch_distance` ahead, so that on a model without locality the loads overlap rather than wait one
// after another (where successors are near their states the hardware's own prefetch does better).
inline constexpr Index prefetch_distance = 24;

// Whether the successors of a sample of states lie mostly far from them (more than 4096 states, 32 KiB of
// values, away): then the sweep prefetches.
bool successors_scattered(const Model& m);

template <bool GaussSeidel, bool Prefetch, MixingFunction P>
double sweep_block_max(const Model& m, const P& psi, Index lo, Index hi, double* q, double* v, const double* v_previous) {
  const Index* choice_begin = m.choice_begin.data();
  const Index* transition_begin = m.transition_begin.data();
  const Index* successor = m.successor.data();
  const double* h = m.h.data();
  const Index last_prefetched = m.successor.size() > prefetch_distance ? m.successor.size() - prefetch_distance : 0;
  double residual = 0.0;
  for (Index s = lo; s < hi; ++s) {
    double best = std::numeric_limits<double>::infinity();
    for (Index c = choice_begin[s]; c < choice_begin[s + 1]; ++c) {
      const Index t0 = transition_begin[c], t1 = transition_begin[c + 1];
      double updated = terminal_safety_value(h[c]);
      if (t0 != t1) {
        double worst = -std::numeric_limits<double>::infinity();
        const auto take = [&](Index t) {
          if (Prefetch && t < last_prefetched) __builtin_prefetch(v_previous + successor[t + prefetch_distance]);
          const Index next = successor[t];
          const double value = GaussSeidel && next >= lo && next < s ? v[next] : v_previous[next];
          worst = value > worst ? value : worst;
        };
        // Four successors a step, still in order (which of equal values, -0 or +0, is kept depends on
        // it): a loop step per successor had cost more than its load and compare, and this took the
        // gridworld's sweep from 9.5 to 7.9 ms and the random model's from 28 to 18 (bench_tabular).
        Index t = t0;
        for (; t + 4 <= t1; t += 4) {
          take(t);
          take(t + 1);
          take(t + 2);
          take(t + 3);
        }
        for (; t < t1; ++t) take(t);
        updated = psi(h[c], worst);
      }
      const double change = std::abs(updated - q[c]);
      residual = change > residual ? change : residual;
      q[c] = updated;
      best = updated < best ? updated : best;
    }
    v[s] = best;
  }
  return residual;
}

}  // namespace detail

// One sweep: q is updated in place from itself, v kept equal to min_a q (v_previous is scratch of the
// same size, left holding the values before the sweep). Returns the sup-norm change of q. `scattered`
// is detail::successors_scattered(m), which a caller sweeping many times samples once.
template <MixingFunction P>
double sweep_once(const Model& m, const P& psi, const SolveOptions& options, std::vector<double>& q,
                  std::vector<double>& v, std::vector<double>& v_previous, bool scattered) {
  const Index n = static_cast<Index>(m.num_states());
  const Index block = std::max<Index>(options.block_size, 1);
  const Index blocks = (n + block - 1) / block;
  // Every state's value is rewritten below, so the old values need no copy: swap the buffers.
  std::swap(v, v_previous);
  double residual = 0.0;
  // No more threads than blocks: a model of one block is swept by the calling thread alone. A team for
  // a sweep of microseconds cost more than the sweep, milliseconds on a virtual machine whose idle
  // cores must be woken by the host (a 6-state solve took 19 ms on two threads, 7 ms on one).
  const int threads = int(std::min<Index>(options.threads > 0 ? Index(options.threads) : Index(omp_get_max_threads()), blocks));
  const bool gauss_seidel = options.sweep == Sweep::gauss_seidel;
  const bool exact = options.aggregation.kind == Aggregation::Kind::max;
  const bool prefetch = exact && scattered;
#pragma omp parallel num_threads(threads) reduction(max : residual)
  {
    AggregationScratch scratch;
#pragma omp for schedule(static)
    for (Index b = 0; b < blocks; ++b) {
      const Index lo = b * block, hi = std::min<Index>(n, lo + block);
      if (exact) {
        const auto kernel = gauss_seidel ? (prefetch ? detail::sweep_block_max<true, true, P> : detail::sweep_block_max<true, false, P>)
                                         : (prefetch ? detail::sweep_block_max<false, true, P> : detail::sweep_block_max<false, false, P>);
        const double r = kernel(m, psi, lo, hi, q.data(), v.data(), v_previous.data());
        residual = std::max(residual, r);
        continue;
      }
      Index current = lo;
      const auto value_of = [&](Index s) { return gauss_seidel && s >= lo && s < current ? v[s] : v_previous[s]; };
      for (Index s = lo; s < hi; ++s) {
        current = s;
        double best = std::numeric_limits<double>::infinity();
        for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
          const double updated = apply_to_choice(m, psi, options.aggregation, c, value_of, scratch);
          residual = std::max(residual, std::abs(updated - q[c]));
          q[c] = updated;
          best = std::min(best, updated);
        }
        v[s] = best;
      }
    }
  }
  return residual;
}

template <MixingFunction P>
double sweep_once(const Model& m, const P& psi, const SolveOptions& options, std::vector<double>& q,
                  std::vector<double>& v, std::vector<double>& v_previous) {
  return sweep_once(m, psi, options, q, v, v_previous, detail::successors_scattered(m));
}

// The rounding of the last sweep of B on this model (core/error_bound.hpp): the largest |h| and |Q|
// it combined, and for the aggregated operators the most successors a choice has.
double sweep_rounding(const Model& m, const Aggregation& aggregation, std::span<const double> q, double residual);

// Throws unless the options make a solve: 0 to 1024 threads (std::invalid_argument), a tolerance >= 0,
// tau in [0, 1] for the aggregated operators, and q0 one finite value per choice (InputError "solve: ...").
void check_solve_options(const Model& m, const SolveOptions& options);

// Throws InputError "source: position: has N values, the model M choices" unless `values` holds one
// value per choice (a warm start, a safety critic handed to the reward critic).
void check_per_choice(const Model& m, std::size_t values, const std::string& source, const std::string& position);

template <MixingFunction P>
Solution solve(const Model& m, const P& psi, const SolveOptions& options = {}) {
  check_solve_options(m, options);
  Solution result;
  result.q = options.q0 ? *options.q0 : m.h;
  result.v.resize(m.num_states());
  state_values(m, result.q, result.v);
  std::vector<double> v_previous;  // the sweeps' scratch: none without a sweep
  if (options.max_iter > 0) v_previous.resize(m.num_states());
  const double g = contraction_modulus(psi);
  const bool scattered = options.max_iter > 0 && detail::successors_scattered(m);
  while (result.iterations < options.max_iter) {
    result.residual = sweep_once(m, psi, options, result.q, result.v, v_previous, scattered);
    ++result.iterations;
    if (result.residual <= options.tol) {
      result.converged = true;
      break;
    }
    if (options.on_sweep && !options.on_sweep(result.iterations, result.residual)) {
      result.interrupted = true;
      break;
    }
  }
  // The rounding counts only after a sweep: before one the bound is infinite whatever it is, and the
  // two passes over h and Q that measure it were 3 ms of a 1.46e6-state solve without sweeps.
  const double rounding = result.iterations > 0 ? sweep_rounding(m, options.aggregation, result.q, result.residual) : 0.0;
  result.error_bound = fixed_point_error_bound(g, result.residual, result.iterations, rounding);
  return result;
}

// The same for a built-in chosen at run time (the command line's --psi).
inline Solution solve(const Model& m, const BuiltinPsi& psi, const SolveOptions& options = {}) {
  return std::visit([&](const auto& p) { return solve(m, p, options); }, psi);
}

using gdcbf::verdict_certain;

}  // namespace gdcbf::tabular
