#include "gdcbf/tabular/value_iteration.hpp"

#include "gdcbf/core/thread_count.hpp"
#include "gdcbf/core/input_error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gdcbf::tabular {

namespace detail {

bool successors_scattered(const Model& m) {
  const Index n = m.num_states(), samples = std::min<Index>(n, 1024);
  std::size_t far = 0, all = 0;
  for (Index k = 0; k < samples; ++k) {
    const Index s = k * (n / samples);
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c)
      for (Index t = m.first_transition(c); t < m.end_transition(c); ++t, ++all)
        far += (m.successor[t] > s ? m.successor[t] - s : s - m.successor[t]) > 4096;
  }
  return 4 * far > all;  // more than a quarter
}

}  // namespace detail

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

void check_solve_options(const Model& m, const SolveOptions& options) {
  check_thread_count(options.threads, "solve");
  // A NaN tolerance is never met, so a solve would run all max_iter sweeps without saying why.
  if (!(options.tol >= 0)) throw InputError("solve", "tol", fmt::format("{} is not a number >= 0", options.tol));
  if (options.aggregation.kind != Aggregation::Kind::max && !(options.aggregation.tau >= 0 && options.aggregation.tau <= 1))
    throw InputError("solve", "tau", fmt::format("{} is not in [0, 1]", options.aggregation.tau));
  if (options.q0) {
    check_per_choice(m, options.q0->size(), "solve", "q0");
    for (std::size_t c = 0; c < options.q0->size(); ++c)
      if (!std::isfinite((*options.q0)[c]))
        throw InputError("solve", fmt::format("q0[{}]", c), fmt::format("{} is not a finite number", (*options.q0)[c]));
  }
}

}  // namespace gdcbf::tabular
