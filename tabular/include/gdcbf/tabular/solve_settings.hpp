// The value iteration's settings as the command line and the Python module spell them (aggregation
// max / expectile / quantile with its tau, Eq. 7 and Eq. 11; the sweep jacobi / gauss-seidel; the
// stopping rule; threads), parsed in one place for gdcbf solve and gdcbf.solve.
#pragma once

#include "gdcbf/tabular/value_iteration.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::tabular {

struct SolveSettings {
  std::string aggregate = "max";  // max, expectile or quantile
  double tau = 0.9;               // the expectile's or quantile's level, in [0, 1]
  double tol = 1e-10;             // stop when the sup-norm change is <= tol
  std::size_t max_iter = 100000;  // 0: no sweep
  std::string sweep = "jacobi";   // jacobi or gauss-seidel
  int threads = 0;                // 0: all cores
};

const std::vector<std::string>& aggregate_names();  // max, expectile, quantile
const std::vector<std::string>& sweep_names();      // jacobi, gauss-seidel

// Throws InputError("solve", KEY, problem) for a name that is none of the above or tau outside [0, 1];
// the engine itself refuses a tolerance and a team it cannot run with (solve in value_iteration.hpp).
SolveOptions make_solve_options(const SolveSettings& settings);

}  // namespace gdcbf::tabular
