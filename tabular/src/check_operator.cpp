// Statements about the operator B itself (Theorem 3.1 and the first step of Lemma 3.2's proof):
// a contraction, b unique fixed point, c monotonicity, d iterates from h non-decreasing, d2 iterates
// from the constant lower bound min h / (1 - g) non-decreasing.
#include "check_context.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gdcbf::tabular::detail {
namespace {

struct RandomPair {
  std::vector<double> q1, q2;
  const char* family;
};

// Pairs for (a) and (c): far apart, near Q*, differing in one choice, and h against Q*. `ordered` makes
// q2 >= q1 everywhere (for monotonicity).
std::vector<RandomPair> draw_pairs(const CheckContext& ctx, std::string_view id, bool ordered) {
  auto rng = ctx.generator(id);
  const std::size_t n = ctx.model.num_choices();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<RandomPair> pairs;
  const auto shift = [&](std::vector<double> q, double size, bool one) {
    if (one) {
      q[pick(rng)] += ordered ? size * unit(rng) : size * (2 * unit(rng) - 1);
      return q;
    }
    for (double& x : q) x += ordered ? size * unit(rng) : size * (2 * unit(rng) - 1);
    return q;
  };
  for (std::size_t k = 0; k < ctx.options.random_pairs; ++k) {
    auto far = ctx.uniform(rng, -ctx.scale, ctx.scale);
    pairs.push_back({far, ordered ? shift(far, ctx.scale, false) : ctx.uniform(rng, -ctx.scale, ctx.scale), "uniform"});
    const double near = ctx.scale * std::pow(10.0, -1.0 - 8.0 * unit(rng));
    pairs.push_back({ctx.star.q, shift(ctx.star.q, near, false), "near Q*"});
    pairs.push_back({far, shift(far, ctx.scale * unit(rng), true), "one choice"});
  }
  auto h = ctx.model.h;
  if (ordered) {
    pairs.push_back({h, shift(h, ctx.scale, false), "h"});
  } else {
    pairs.push_back({h, ctx.star.q, "h and Q*"});
  }
  return pairs;
}

double sup_norm(std::span<const double> q) {
  double m = 0;
  for (double x : q) m = std::max(m, std::abs(x));
  return m;
}

void check_contraction(const CheckContext& ctx, std::vector<Check>& out) {
  Check check = ctx.check("a");
  std::vector<double> b1(ctx.model.num_choices()), b2(b1.size());
  double worst = 0;
  bool fails = false;
  for (const auto& pair : draw_pairs(ctx, "a", false)) {
    const double d = sup_distance(pair.q1, pair.q2);
    if (d == 0) continue;
    ctx.apply(pair.q1, b1);
    ctx.apply(pair.q2, b2);
    const double image = sup_distance(b1, b2);
    // Each image is exact up to a few ulps of its size; that much is not a failure of the bound.
    const double slack = 4 * std::numeric_limits<double>::epsilon() * (sup_norm(b1) + sup_norm(b2));
    const double ratio = image / d;
    if (ratio > worst) worst = ratio;
    if (!fails && image > ctx.gamma * d * (1 + 1e-12) + slack) {
      fails = true;
      check.witness = format_values("{} pair: |BQ1 - BQ2| = {:.6g} > gamma |Q1 - Q2| = {:.6g}", pair.family, image,
                                    ctx.gamma * d);
    }
  }
  check.value = worst;
  check.verdict = fails ? Verdict::fails : Verdict::holds;
  check.measure = format_values("max ratio {:.6g} (gamma {:.6g})", worst, ctx.gamma);
  out.push_back(std::move(check));
}

void check_uniqueness(const CheckContext& ctx, std::vector<Check>& out) {
  Check check = ctx.check("b");
  auto rng = ctx.generator("b");
  std::vector<std::pair<std::vector<double>, std::string>> starts;
  starts.emplace_back(std::vector<double>(ctx.model.num_choices(), ctx.scale), "Q0 = +scale");
  starts.emplace_back(std::vector<double>(ctx.model.num_choices(), -ctx.scale), "Q0 = -scale");
  for (std::size_t k = 0; k < ctx.options.random_starts; ++k)
    starts.emplace_back(ctx.uniform(rng, -ctx.scale, ctx.scale), fmt::format("random Q0 #{}", k + 1));
  double worst = 0, allowed = 0;
  check.verdict = Verdict::holds;
  if (!ctx.star.converged) {
    check.verdict = Verdict::undecided;
    check.witness = format_values("iteration from h did not converge in {} sweeps", ctx.star.iterations);
  }
  for (const auto& [q0, label] : starts) {
    const Iteration run = ctx.iterate(q0, Aggregation::max());
    const double d = sup_distance(run.q, ctx.star.q);
    worst = std::max(worst, d);
    allowed = std::max(allowed, run.error_bound + ctx.band);
    if (check.verdict == Verdict::fails) continue;
    if (!run.converged) {
      check.verdict = Verdict::undecided;
      check.witness = format_values("{}: no convergence in {} sweeps", label, run.iterations);
    } else if (d > run.error_bound + ctx.band) {
      Index far = 0;
      double gap = -1;
      for (Index i = 0; i < run.q.size(); ++i)
        if (std::abs(run.q[i] - ctx.star.q[i]) > gap) gap = std::abs(run.q[i] - ctx.star.q[i]), far = i;
      check.verdict = Verdict::fails;
      check.witness = format_values("{} reaches another fixed point: Q{} = {:.6g}, from h {:.6g}", label, ctx.pair(far),
                                    run.q[far], ctx.star.q[far]);
    }
  }
  check.value = worst;
  check.measure = format_values("{} starts, largest distance {:.3g} (within the error bounds, up to {:.3g})", starts.size(),
                                worst, allowed);
  out.push_back(std::move(check));
}

void check_monotonicity(const CheckContext& ctx, std::vector<Check>& out) {
  Check check = ctx.check("c");
  std::vector<double> b1(ctx.model.num_choices()), b2(b1.size());
  std::size_t pairs = 0;
  double worst = 0;  // most negative B Q2 - B Q1
  for (const auto& pair : draw_pairs(ctx, "c", true)) {
    ++pairs;
    ctx.apply(pair.q1, b1);
    ctx.apply(pair.q2, b2);
    for (Index c = 0; c < b1.size(); ++c) {
      // Every built-in Psi is monotone after rounding too, so no tolerance.
      if (b2[c] - b1[c] < worst) {
        worst = b2[c] - b1[c];
        check.witness = format_values("{} pair: Q1 <= Q2 but BQ1{} = {:.6g} > BQ2 = {:.6g}", pair.family, ctx.pair(c),
                                      b1[c], b2[c]);
      }
    }
  }
  check.value = worst;
  check.verdict = worst < 0 ? Verdict::fails : Verdict::holds;
  check.measure = format_values("{} ordered pairs, min (BQ2 - BQ1) = {:.3g}", pairs, worst);
  out.push_back(std::move(check));
}

void report_iterates(const CheckContext& ctx, const Iteration& run, Check& check) {
  check.value = run.most_negative_step;
  const bool decreases = run.most_negative_step < -ctx.rounding;
  check.verdict = decreases ? Verdict::fails : Verdict::holds;
  check.measure = format_values("{} sweeps, most negative step {:.3g}", run.iterations, run.most_negative_step);
  if (decreases)
    check.witness = format_values("sweep {}: Q{} goes from {:.6g} to {:.6g}", run.step_sweep, ctx.pair(run.step_choice),
                                  run.step_from, run.step_to);
}

void check_iterates_from_h(const CheckContext& ctx, std::vector<Check>& out) {
  Check check = ctx.check("d");
  report_iterates(ctx, ctx.star, check);
  // B is monotone, so the iterates rise for ever exactly when the first step does: B h >= h.
  std::vector<double> bh(ctx.model.num_choices());
  ctx.apply(ctx.model.h, bh);
  bool first_step_up = true;
  for (Index c = 0; c < bh.size(); ++c) first_step_up = first_step_up && bh[c] >= ctx.model.h[c] - ctx.rounding;
  check.condition = first_step_up;
  check.condition_text = "B h >= h";
  out.push_back(std::move(check));
}

void check_iterates_from_lower_bound(const CheckContext& ctx, std::vector<Check>& out) {
  Check check = ctx.check("d2");
  double offset = 0;
  if (const auto* additive = std::get_if<Additive>(&ctx.psi)) offset = std::min(0.0, additive->offset);
  const double low = (ctx.h_low + offset) / (1.0 - std::min(ctx.gamma, 1.0 - 1e-9));
  report_iterates(ctx, ctx.iterate(std::vector<double>(ctx.model.num_choices(), low), Aggregation::max()), check);
  out.push_back(std::move(check));
}

}  // namespace

void check_operator_statements(const CheckContext& ctx, std::vector<Check>& out) {
  check_contraction(ctx, out);
  check_uniqueness(ctx, out);
  check_monotonicity(ctx, out);
  check_iterates_from_h(ctx, out);
  check_iterates_from_lower_bound(ctx, out);
}

}  // namespace gdcbf::tabular::detail
