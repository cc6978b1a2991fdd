// What every theorem check of one (model, mixing function) shares: the operator, the fixed point Q*
// computed from h with its error bound, the exact safe set, the tolerances and the seeded generator.
// Private to the library; theorem_checks.hpp is the interface.
#pragma once

#include "gdcbf/tabular/exact_operator.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/theorem_checks.hpp"

#include <fmt/format.h>

#include <random>
#include <span>
#include <string>
#include <vector>

namespace gdcbf::tabular::detail {

// Jacobi iterates Q_{n+1} = B Q_n from a start, with the most negative step seen (for statement d).
struct Iteration {
  std::vector<double> q, v;
  std::size_t iterations = 0;
  double residual = 0, error_bound = 0;
  bool converged = false;
  double most_negative_step = 0;  // min over sweeps and choices of Q_{n+1} - Q_n (0 if never negative)
  std::size_t step_sweep = 0;     // the sweep (1-based) and choice where it happened
  Index step_choice = 0;
  double step_from = 0, step_to = 0;
};

class CheckContext {
 public:
  CheckContext(const Model& model, const CheckedPsi& psi, const VerifyOptions& options);

  const Model& model;
  CheckedPsi psi;
  const VerifyOptions& options;
  std::string psi_name;
  double gamma;     // the discount of Psi
  double modulus;   // its Lipschitz modulus in v (1 for the public code's maximum)
  double scale;     // max(1, max|h|) / (1 - gamma): bounds |Q| of every fixed point and iterate we start
  double rounding;  // what one application of B may be off by in floating point (core/error_bound.hpp)
  ExactSafeSet exact;
  Iteration star;   // Q* = lim B^n h
  double band;      // |Q - Q*| <= band for the computed Q*: its error bound, rounding included
  double h_low;     // min(0, min h): the most a safe step can lower a value
  double h_unsafe;  // the smallest positive h (+inf if none)
  std::uint32_t doomed_horizon;  // the most steps to violation of a doomed pair (0 if none)

  void apply(std::span<const double> q, std::span<double> out, const Aggregation& aggregation) const;
  void apply(std::span<const double> q, std::span<double> out) const { apply(q, out, Aggregation::max()); }
  // Iterates until the change is <= the tolerance, and for at least `min_sweeps` sweeps.
  Iteration iterate(std::vector<double> q0, const Aggregation& aggregation, std::size_t min_sweeps = 0) const;

  // Q*(c) > 0 for certain: beyond the band, or, where the iterates from h never decreased (so each is a
  // lower bound of Q*), a computed value above its own rounding. For the maximum the computed value is
  // max(h, g W) with only the product rounded, so any positive value is certain.
  bool certainly_positive(Index c) const;
  bool state_certainly_positive(Index s) const;  // every choice of s
  bool rises_from_below = false;  // the iterates from h were non-decreasing, exactly

  // A fresh generator for one check, so that each check's draws do not depend on the others.
  std::mt19937_64 generator(std::string_view check_id) const;
  std::vector<double> uniform(std::mt19937_64& rng, double lo, double hi) const;

  std::string pair(Index c) const;  // "(state, action)"
  Check check(std::string_view id) const;  // a Check with id, psi and gamma filled in
};

double sup_distance(std::span<const double> a, std::span<const double> b);

template <class... Args>
std::string format_values(fmt::format_string<Args...> text, Args&&... args) {
  return fmt::format(text, std::forward<Args>(args)...);
}

// The checks, one group per file.
void check_operator_statements(const CheckContext& context, std::vector<Check>& out);     // a, b, c, d, d2
void check_barrier_statements(const CheckContext& context, std::vector<Check>& out);      // e, f1, f2
void check_minimality_statements(const CheckContext& context, std::vector<Check>& out);   // g1, g2, g3
void check_dataset_statements(const CheckContext& context, std::vector<Check>& out);      // h1, h2, h3
void check_expectile_statements(const CheckContext& context, std::vector<Check>& out);    // i1, i2, i3

}  // namespace gdcbf::tabular::detail
