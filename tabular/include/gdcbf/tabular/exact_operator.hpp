// The operators on Q of a finite model, for any mixing function Psi:
//   exact (Eq. 7)       B Q(s,a) = Psi(h(s,a), max_{s' in supp T(.|s,a)} V(s')),  V(s) = min_a Q(s,a)
//   aggregated (Eq. 11) B Q(s,a) = E^tau_{s' ~ T(.|s,a)} [Psi(h(s,a), V(s'))], E^tau the tau-expectile or
//                       the lower tau-quantile of the successor distribution.
// B Q depends on Q only through V, so one application reads V and writes the new Q of each choice.
#pragma once

#include "gdcbf/core/psi.hpp"
#include "gdcbf/core/statistics.hpp"
#include "gdcbf/core/terminal.hpp"
#include "gdcbf/tabular/model.hpp"

#include <algorithm>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace gdcbf::tabular {

struct Aggregation {
  enum class Kind { max, expectile, quantile };
  Kind kind = Kind::max;
  double tau = 1.0;

  static Aggregation max() { return {}; }
  static Aggregation expectile(double tau) { return {Kind::expectile, tau}; }
  static Aggregation quantile(double tau) { return {Kind::quantile, tau}; }
};

std::string to_string(Aggregation::Kind kind);

// Per-thread scratch for the aggregated operator (successor values and weights of one choice).
struct AggregationScratch {
  std::vector<double> values, weights;
  std::vector<std::size_t> order;
};

// V(s) = min over the choices of s of Q (+inf for a state without choices, which only the
// dataset-restricted model has, and only where no transition leads).
inline void state_values(const Model& m, std::span<const double> q, std::span<double> v) {
  for (Index s = 0; s < m.num_states(); ++s) {
    double best = std::numeric_limits<double>::infinity();
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) best = std::min(best, q[c]);
    v[s] = best;
  }
}

// (B Q)(c) for one choice, reading state values through `value_of(s')`, so that Jacobi and
// Gauss-Seidel sweeps share it.
template <MixingFunction P, class ValueOf>
double apply_to_choice(const Model& m, const P& psi, const Aggregation& aggregation, Index c, ValueOf&& value_of,
                       AggregationScratch& scratch) {
  const Index t0 = m.first_transition(c), t1 = m.end_transition(c);
  const double h = m.h[c];
  if (t0 == t1) return terminal_safety_value(h);  // a terminal pair (dataset-restricted models)
  if (aggregation.kind == Aggregation::Kind::max) {
    double worst = -std::numeric_limits<double>::infinity();
    for (Index t = t0; t < t1; ++t) worst = std::max(worst, value_of(m.successor[t]));
    return psi(h, worst);
  }
  const std::size_t k = t1 - t0;
  scratch.values.resize(k);
  scratch.weights.resize(k);
  scratch.order.resize(k);
  for (Index t = t0; t < t1; ++t) {
    scratch.values[t - t0] = psi(h, value_of(m.successor[t]));
    scratch.weights[t - t0] = m.probability[t];
  }
  if (aggregation.kind == Aggregation::Kind::expectile)
    return weighted_expectile(scratch.values, scratch.weights, aggregation.tau, scratch.order);
  return weighted_lower_quantile(scratch.values, scratch.weights, aggregation.tau, scratch.order);
}

// out = B q (one Jacobi application), sequential; the reference that solvers and checks build on.
template <MixingFunction P>
void apply_operator(const Model& m, const P& psi, const Aggregation& aggregation, std::span<const double> q,
                    std::span<double> out) {
  std::vector<double> v(m.num_states());
  state_values(m, q, v);
  AggregationScratch scratch;
  for (Index c = 0; c < m.num_choices(); ++c)
    out[c] = apply_to_choice(m, psi, aggregation, c, [&](Index s) { return v[s]; }, scratch);
}

}  // namespace gdcbf::tabular
