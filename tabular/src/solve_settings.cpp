#include "gdcbf/tabular/solve_settings.hpp"

#include "gdcbf/core/input_error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace gdcbf::tabular {

const std::vector<std::string>& aggregate_names() {
  static const std::vector<std::string> names{"max", "expectile", "quantile"};
  return names;
}

const std::vector<std::string>& sweep_names() {
  static const std::vector<std::string> names{"jacobi", "gauss-seidel"};
  return names;
}

SolveOptions make_solve_options(const SolveSettings& s) {
  const auto one_of = [](const std::vector<std::string>& names, const std::string& name, const char* key) {
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw InputError("solve", key, fmt::format("'{}' is not one of {}", name, fmt::join(names, ", ")));
  };
  one_of(aggregate_names(), s.aggregate, "aggregate");
  one_of(sweep_names(), s.sweep, "sweep");
  if (!(s.tau >= 0 && s.tau <= 1)) throw InputError("solve", "tau", fmt::format("{} is not in [0, 1]", s.tau));
  SolveOptions o;
  o.tol = s.tol;
  o.max_iter = s.max_iter;
  o.threads = s.threads;
  o.sweep = s.sweep == "gauss-seidel" ? Sweep::gauss_seidel : Sweep::jacobi;
  if (s.aggregate == "expectile") o.aggregation = Aggregation::expectile(s.tau);
  if (s.aggregate == "quantile") o.aggregation = Aggregation::quantile(s.tau);
  return o;
}

}  // namespace gdcbf::tabular
