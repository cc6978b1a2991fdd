// Eq. 11, the aggregated operator B_tau Q(s,a) = E^tau_{s'}[Psi(h, V(s'))] with the tau-expectile:
//   i1  B_tau is a gamma-contraction for every tau (expectiles are monotone and shift with constants);
//   i2  its fixed point Q_tau approaches Q* as tau -> 1: the gap |Q_tau - Q*| does not grow with tau,
//       Q_tau <= Q* (an expectile never exceeds the max), and the gap stays within the a-posteriori
//       bound |B_tau Q* - Q*| / (1 - g);
//   i3  at the largest tau, {Q_tau <= 0} = {Q* <= 0}. The sufficient condition: the bound is smaller
//       than the smallest positive Q* (safe pairs cannot leave: Q_tau <= Q*).
#include "check_context.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gdcbf::tabular::detail {

void check_expectile_statements(const CheckContext& ctx, std::vector<Check>& out) {
  Check contraction = ctx.check("i1"), gap_check = ctx.check("i2"), same_set = ctx.check("i3");
  const std::size_t n = ctx.model.num_choices();
  const double g = ctx.gamma, one_minus = 1.0 - std::min(ctx.modulus, 1.0 - 1e-9);
  auto rng = ctx.generator("i");
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> b1(n), b2(n);
  double worst_ratio = 0;
  bool contraction_fails = false;
  std::vector<std::string> gaps;
  double previous_gap = std::numeric_limits<double>::infinity();
  bool gap_fails = false, undecided = false;
  for (const double tau : ctx.options.taus) {
    const Aggregation aggregation = Aggregation::expectile(tau);
    for (std::size_t k = 0; k < ctx.options.random_pairs; ++k) {
      auto q1 = ctx.uniform(rng, -ctx.scale, ctx.scale);
      auto q2 = k % 2 == 0 ? ctx.uniform(rng, -ctx.scale, ctx.scale) : q1;
      if (k % 2 == 1)
        for (double& x : q2) x += ctx.scale * 1e-4 * (2 * unit(rng) - 1);
      const double d = sup_distance(q1, q2);
      if (d == 0) continue;
      ctx.apply(q1, b1, aggregation);
      ctx.apply(q2, b2, aggregation);
      const double image = sup_distance(b1, b2);
      worst_ratio = std::max(worst_ratio, image / d);
      if (!contraction_fails && image > g * d * (1 + 1e-12) + 2 * ctx.rounding) {
        contraction_fails = true;
        contraction.witness = format_values("tau {}: |B Q1 - B Q2| = {:.6g} > gamma |Q1 - Q2| = {:.6g}", tau, image, g * d);
      }
    }
    // The fixed point from Q* (a warm start: the contraction makes the start irrelevant).
    const Iteration fixed = ctx.iterate(ctx.star.q, aggregation);
    if (!fixed.converged) undecided = true;
    ctx.apply(ctx.star.q, b1, aggregation);
    const double bound = sup_distance(b1, ctx.star.q) / one_minus + ctx.band + fixed.error_bound;
    const double gap = sup_distance(fixed.q, ctx.star.q);
    double above = 0;  // how far Q_tau rises over Q*
    for (Index c = 0; c < n; ++c) above = std::max(above, fixed.q[c] - ctx.star.q[c]);
    gaps.push_back(format_values("{}: {:.3g}", tau, gap));
    if (!gap_fails) {
      if (gap > bound) {
        gap_fails = true;
        gap_check.witness = format_values("tau {}: gap {:.6g} exceeds the bound {:.6g}", tau, gap, bound);
      } else if (gap > previous_gap + 2 * ctx.band) {
        gap_fails = true;
        gap_check.witness = format_values("tau {}: gap {:.6g} grew from {:.6g}", tau, gap, previous_gap);
      } else if (above > ctx.band + fixed.error_bound) {
        gap_fails = true;
        gap_check.witness = format_values("tau {}: Q_tau exceeds Q* by {:.6g}", tau, above);
      }
    }
    previous_gap = gap;
    gap_check.value = gap;
    if (tau != ctx.options.taus.back()) continue;
    // i3 at the largest tau: certain sign disagreements only.
    const double band_tau = ctx.band + fixed.error_bound;
    std::size_t flips = 0;
    double margin = std::numeric_limits<double>::infinity();
    for (Index c = 0; c < n; ++c) {
      if (ctx.star.q[c] > ctx.band) margin = std::min(margin, ctx.star.q[c]);
      const bool outside_star = ctx.star.q[c] > ctx.band, inside_star = ctx.star.q[c] < -ctx.band;
      const bool outside_tau = fixed.q[c] > band_tau, inside_tau = fixed.q[c] < -band_tau;
      if ((outside_star && inside_tau) || (inside_star && outside_tau)) {
        if (flips++ == 0)
          same_set.witness = format_values("tau {}: Q_tau{} = {:.6g} but Q* = {:.6g}", tau, ctx.pair(c), fixed.q[c], ctx.star.q[c]);
      }
    }
    same_set.value = double(flips);
    same_set.verdict = flips > 0 ? Verdict::fails : undecided ? Verdict::undecided : Verdict::holds;
    same_set.measure = format_values("tau {}: {} pairs change sign", tau, flips);
    same_set.condition = bound < margin;
    same_set.condition_ratio = margin / bound;
    same_set.condition_text = format_values("|B_tau Q* - Q*| / (1-g) < min positive Q*: {:.3g} < {:.3g}", bound, margin);
  }
  contraction.value = worst_ratio;
  contraction.verdict = contraction_fails ? Verdict::fails : Verdict::holds;
  contraction.measure = format_values("max ratio {:.6g} over {} taus (gamma {:.6g})", worst_ratio, ctx.options.taus.size(), g);
  gap_check.verdict = gap_fails ? Verdict::fails : undecided ? Verdict::undecided : Verdict::holds;
  gap_check.measure = "gap " + fmt::format("{}", fmt::join(gaps, ", "));
  out.push_back(std::move(contraction));
  out.push_back(std::move(gap_check));
  out.push_back(std::move(same_set));
}

}  // namespace gdcbf::tabular::detail
