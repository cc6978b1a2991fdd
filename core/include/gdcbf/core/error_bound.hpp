// How far a computed iterate of a contraction can be from the fixed point, and when the sign of a value
// is therefore known: one rule for value iteration, the reward critic and the theorem checks.
//
// With Q_k = B~ Q_{k-1} computed, ||B~ Q - B Q|| <= delta (the rounding of one application) and B a
// g-contraction (g < 1):
//   ||Q_k - Q*|| <= ||B~ Q_{k-1} - B Q_{k-1}|| + ||B Q_{k-1} - B Q*|| <= delta + g (r + ||Q_k - Q*||),
// with r = ||Q_k - Q_{k-1}|| the last sweep's change, so ||Q_k - Q*|| <= (g r + delta) / (1 - g).
// Before any sweep nothing is known about Q*, and without a contraction (g >= 1) there may be no
// unique Q* to be near: the bound is infinite then, and no verdict is certain.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

namespace gdcbf {

// An upper bound of ||Q_k - Q*||_inf after `sweeps` >= 1 applications of an operator with Lipschitz
// modulus `modulus` in the sup norm, the last of which changed the values by `residual`, each
// application exact to within `rounding`.
inline double fixed_point_error_bound(double modulus, double residual, std::size_t sweeps, double rounding = 0.0) {
  if (sweeps == 0 || !(modulus < 1.0) || !std::isfinite(residual)) return std::numeric_limits<double>::infinity();
  return (modulus * residual + rounding) / (1.0 - modulus);
}

// The distance to the limit of the iteration itself, which for a contraction is Q* (the bound above).
// Without a contraction only a sweep that changed nothing says anything: the computed operator then
// holds Q fixed, and Q is its own limit up to the rounding of that sweep. The theorem checks need this
// to show that the public code's undiscounted maximum has more than one fixed point.
inline double iteration_limit_error_bound(double modulus, double residual, std::size_t sweeps, double rounding = 0.0) {
  if (modulus < 1.0 || sweeps == 0 || residual != 0.0) return fixed_point_error_bound(modulus, residual, sweeps, rounding);
  return rounding;
}

// The rounding of one application of B: a few ulps of the largest magnitude it combines. A built-in
// Psi(h, v) rounds at most three times, on terms no larger than |h| + |v|; an aggregated operator
// (expectile, quantile) adds a weighted sum over the `terms` successors of a choice, whose rounding
// grows with their number. The factor 8 leaves room for the statistic's own solve.
inline double application_rounding(double max_abs_h, double max_abs_value, std::size_t terms = 1) {
  return 8.0 * double(3 + terms) * std::numeric_limits<double>::epsilon() * (max_abs_h + max_abs_value);
}

// The largest magnitude of a set of values: the scale application_rounding needs.
inline double max_magnitude(std::span<const double> values) {
  // Four running maxima, not one: each max waits on the one before it, 4 cycles a value on one chain
  // (5.6 ms for the two passes over a 1.46e6-choice model's h and Q). The maximum is the same
  // whatever the grouping; a NaN is skipped on every chain, as std::max(most, NaN) skips it.
  double most[4] = {0, 0, 0, 0};
  const std::size_t n = values.size(), whole = n - n % 4;
  for (std::size_t i = 0; i < whole; i += 4)
    for (std::size_t k = 0; k < 4; ++k) most[k] = std::max(most[k], std::abs(values[i + k]));
  for (std::size_t i = whole; i < n; ++i) most[0] = std::max(most[0], std::abs(values[i]));
  return std::max(std::max(most[0], most[1]), std::max(most[2], most[3]));
}

// The sign of a computed Q is the sign of Q* when |Q| exceeds the bound (which includes rounding).
inline bool verdict_certain(double q, double error_bound) { return std::abs(q) > error_bound; }

}  // namespace gdcbf
