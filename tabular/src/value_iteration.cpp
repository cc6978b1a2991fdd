#include "gdcbf/tabular/value_iteration.hpp"

#include "gdcbf/tabular/input_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gdcbf::tabular {

double sweep_rounding(const Model& m, const Aggregation& aggregation, std::span<const double> q, double residual) {
  const std::size_t terms = aggregation.kind == Aggregation::Kind::max ? 1 : m.max_successors();
  // The sweep read Q_{k-1}, which is within the residual of the Q it wrote.
  return application_rounding(max_magnitude(m.h), max_magnitude(q) + (std::isfinite(residual) ? residual : 0.0), terms);
}

void check_per_choice(const Model& m, std::size_t values, const std::string& source, const std::string& position) {
  if (values != m.num_choices())
    throw InputError(source, position,
                     fmt::format("has {} values, the model {} choices (one value per choice)", values, m.num_choices()));
}

}  // namespace gdcbf::tabular
