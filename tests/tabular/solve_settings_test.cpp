// The solve settings' one parser (tabular/solve_settings.hpp), which gdcbf solve and gdcbf.solve share:
// names become the engine's options, and each bad value is refused naming its key.
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/solve_settings.hpp"

#include <doctest/doctest.h>

using namespace gdcbf::tabular;
using gdcbf::InputError;

TEST_CASE("solve settings become the engine's options") {
  SolveSettings s;
  s.aggregate = "expectile";
  s.tau = 0.7;
  s.sweep = "gauss-seidel";
  s.tol = 1e-8;
  s.max_iter = 12;
  s.threads = 2;
  const SolveOptions o = make_solve_options(s);
  CHECK(o.aggregation.kind == Aggregation::Kind::expectile);
  CHECK(o.aggregation.tau == 0.7);
  CHECK(o.sweep == Sweep::gauss_seidel);
  CHECK(o.tol == 1e-8);
  CHECK(o.max_iter == 12);
  CHECK(o.threads == 2);
  CHECK(make_solve_options({}).aggregation.kind == Aggregation::Kind::max);
  s.aggregate = "quantile";
  CHECK(make_solve_options(s).aggregation.kind == Aggregation::Kind::quantile);
}

TEST_CASE("a bad solve setting is refused naming its key and the choices") {
  const auto refusal = [](SolveSettings s) {
    try {
      make_solve_options(s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(refusal({.aggregate = "mean"}) == "solve: aggregate: 'mean' is not one of max, expectile, quantile");
  CHECK(refusal({.sweep = "sor"}) == "solve: sweep: 'sor' is not one of jacobi, gauss-seidel");
  CHECK(refusal({.tau = 1.5}) == "solve: tau: 1.5 is not in [0, 1]");
}
