// How far ahead does each mixing function see an unavoidable violation coming?
//
// The chute: c0 may stay (safe for ever) or go forward; every later cell can only go forward, into the
// hazard at the end (absorbing, cost 1). The pair (c_i, forward) is doomed, N-1-i steps from the hazard.
//   c0 <-> stay     c0 -> c1 -> c2 -> ... -> c(N-1) = hazard
// A mixing function "sees" a doomed pair when its Q* there is > 0. Run: example_corridor [N] [gamma] [M]
#include "gdcbf/core/psi.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/tabular/theorem_checks.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include <string>

using namespace gdcbf;
using namespace gdcbf::tabular;

int main(int argc, char** argv) {
  const auto n = static_cast<std::uint32_t>(argc > 1 ? std::atoi(argv[1]) : 12);
  const double gamma = argc > 2 ? std::atof(argv[2]) : 0.9;
  const double cost_scale = argc > 3 ? std::atof(argv[3]) : 1.0;
  if (n < 2 || !(gamma > 0 && gamma < 1) || !(cost_scale > 0)) {
    fmt::print(stderr, "usage: example_corridor [N >= 2] [gamma in (0,1)] [M > 0]\n");
    return 2;
  }
  const Model m = with_cost_scale(chute(n, gamma), cost_scale);
  const ExactSafeSet exact = compute_exact_safe_set(m);
  SolveOptions options;
  options.tol = 1e-14;
  options.max_iter = 1'000'000;
  const Solution maximum = solve(m, Maximum{gamma}, options);
  const Solution smooth = solve(m, Smooth{gamma}, options);
  const Solution additive = solve(m, Additive{gamma}, options);

  fmt::print("chute of {} cells, gamma {}, cost scale M = {}\n\n", n, gamma, cost_scale);
  fmt::print("{:>6} {:>8} {:>8} {:>12} {:>12} {:>12}\n", "cell", "action", "steps", "maximum", "smooth", "additive");
  int seen[3] = {0, 0, 0};
  int doomed = 0;
  for (Index c = 0; c < m.num_choices(); ++c) {
    const Index s = m.state_of_choice(c);
    const bool is_doomed = !exact.safe_choice[c];
    const std::string steps = is_doomed ? std::to_string(exact.choice_steps[c]) : "safe";
    const double q[3] = {maximum.q[c], smooth.q[c], additive.q[c]};
    fmt::print("{:>6} {:>8} {:>8}", m.state_names[s], m.action_name(c), steps);
    for (int k = 0; k < 3; ++k) {
      fmt::print(" {:>11.4g}{}", q[k], q[k] > 0 ? '+' : ' ');
      if (is_doomed && exact.choice_steps[c] > 0 && q[k] > 0) ++seen[k];
    }
    fmt::print("\n");
    doomed += is_doomed && exact.choice_steps[c] > 0;
  }
  // Smooth and additive (here, the hazard absorbing) both give Q* = (-1 + g^k (1 + M)) up to a factor.
  const double horizon = std::log(1.0 + cost_scale) / std::log(1.0 / gamma);
  fmt::print("\n'+' marks Q* > 0: the mixing function sees the violation coming.\n");
  fmt::print("Of the {} doomed pairs before the hazard: maximum sees {}, smooth {}, additive {}.\n", doomed, seen[0], seen[1],
             seen[2]);
  fmt::print("Predicted (proofs/lemma-3.2-maximality.md): maximum sees all (Q* = g^k M > 0);\n"
             "smooth and additive see k steps ahead while g^k (1 + M) > 1, i.e. k < ln(1 + M)/ln(1/g) = {:.2f}.\n",
             horizon);
  // Steps k = 1 .. N-1 occur once each; those with k < horizon are seen.
  const int predicted = std::min<int>(doomed, int(std::ceil(horizon)) - 1);
  fmt::print("So smooth and additive should see {} of them here: {}.\n", predicted,
             seen[1] == predicted && seen[2] == predicted && seen[0] == doomed ? "they do" : "THEY DO NOT");
  return seen[1] == predicted && seen[2] == predicted && seen[0] == doomed ? 0 : 1;
}
