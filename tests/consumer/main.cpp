// Uses core, tabular and neural from an installed gdcbf: solves the leakage example with a user's own
// mixing function and checks the answer.
#include <gdcbf/core.hpp>
#include <gdcbf/neural.hpp>
#include <gdcbf/tabular.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const auto model = gdcbf::tabular::leakage_example(0.9);
  const auto psi = gdcbf::make_psi("mine", 0.9, [](double h, double v) { return h + 0.9 * v; });
  const auto solution = gdcbf::tabular::solve(model, psi);
  // Additive fixed point of the risky self-loop: 1 / (1 - 0.9) = 10.
  const bool ok = solution.converged && std::abs(solution.q[3] - 10.0) < 1e-6;
  gdcbf::neural::Batch cost(1), v(1), done(1), y;
  cost << 1.0f;
  v << 0.0f;
  done << 1.0f;
  gdcbf::neural::safety_targets(gdcbf::Smooth{0.9}, 1.0, cost, v, done, y);
  std::printf("consumer: Q(risky) = %.6f, y_h = %.3f -> %s\n", solution.q[3], double(y[0]), ok ? "ok" : "WRONG");
  return ok && std::abs(y[0] - 1.0f) < 1e-6f ? 0 : 1;
}
