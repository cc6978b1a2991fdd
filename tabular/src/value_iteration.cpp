#include "gdcbf/tabular/value_iteration.hpp"

#include "gdcbf/tabular/input_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gdcbf::tabular {

double sweep_rounding(const Model& m, const Aggregation& aggregation, std::span<const double> q, double residual) {
  double h_max = 0, q_max = 0;
  for (double h : m.h) h_max = std::max(h_max, std::abs(h));
  for (double x : q) q_max = std::max(q_max, std::abs(x));
  std::size_t terms = 1;
  if (aggregation.kind != Aggregation::Kind::max)
    for (Index c = 0; c < m.num_choices(); ++c) terms = std::max<std::size_t>(terms, m.end_transition(c) - m.first_transition(c));
  // The sweep read Q_{k-1}, which is within the residual of the Q it wrote.
  return application_rounding(h_max, q_max + (std::isfinite(residual) ? residual : 0.0), terms);
}

void check_start_values(const Model& m, const std::optional<std::vector<double>>& q0) {
  if (q0 && q0->size() != m.num_choices())
    throw InputError("solve", "q0",
                     fmt::format("has {} values, the model {} choices (one value per choice)", q0->size(), m.num_choices()));
}

}  // namespace gdcbf::tabular
