// Statements about the fixed point Q* as a barrier: e the robust discrete CBF condition (Eq. 6,
// Proposition 4.1) with alpha(q) = lambda q, f1 maximality of {Q* <= 0} (Lemma 3.2), f2 its forward
// invariance. Signs of Q* are read with the band |Q - Q*| <= band of the computed fixed point: a value
// inside the band is "on the boundary", and a verdict never rests on a sign the band leaves open.
#include "check_context.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gdcbf::tabular::detail {
namespace {

// max over the successors of c of V(s'): the left side of Eq. 6 (-inf for a pair without successors).
double worst_successor_value(const CheckContext& ctx, Index c, Index* at = nullptr) {
  double w = -std::numeric_limits<double>::infinity();
  for (Index t = ctx.model.first_transition(c); t < ctx.model.end_transition(c); ++t) {
    const Index s = ctx.model.successor[t];
    if (ctx.star.v[s] > w) {
      w = ctx.star.v[s];
      if (at) *at = s;
    }
  }
  return w;
}

constexpr Index no_state = std::numeric_limits<Index>::max();

// A successor of c whose every choice has Q* > 0 for certain, or no_state.
Index positive_successor(const CheckContext& ctx, Index c) {
  for (Index t = ctx.model.first_transition(c); t < ctx.model.end_transition(c); ++t)
    if (ctx.state_certainly_positive(ctx.model.successor[t])) return ctx.model.successor[t];
  return no_state;
}

// The derived sufficient condition for f1 (proofs/lemma-3.2-maximality.md): every doomed pair has
// Q* > 0. A doomed pair k steps from an unavoidable violation has Q* >= b(k):
//   maximum   b(k) = g^k h+                          (> 0 always)
//   smooth    b(k) = h- + g^k (h+ - h-)
//   additive  b(k) = h- / (1-g) + g^k (h+ - h-)
// h- = min(0, min h), h+ = the smallest positive h, K = the largest k of a doomed pair.
// One overload per mixing function: a new built-in without its bound does not compile.
struct HorizonTerms {
  double g, hm, reach;
  std::size_t horizon;
  bool no_doomed;
};
void horizon_condition(const ScalarPsi&, const HorizonTerms&, Check&) {}  // derived for the built-ins only
void horizon_condition(const Maximum&, const HorizonTerms&, Check& check) {
  check.condition = true;
  check.condition_text = "none needed (Q* >= g^k h+ > 0 on doomed pairs)";
}
void horizon_condition(const Smooth&, const HorizonTerms& t, Check& check) {
  check.condition = t.no_doomed || t.reach > -t.hm;
  check.condition_ratio = t.no_doomed ? INFINITY : t.reach / -t.hm;
  check.condition_text = format_values("g^K (h+ - h-) > -h-: K = {}, {:.4g} > {:.4g}", t.horizon, t.reach, -t.hm);
}
void horizon_condition(const Additive&, const HorizonTerms& t, Check& check) {
  check.condition = t.no_doomed || t.reach > -t.hm / (1 - t.g);
  check.condition_ratio = t.no_doomed ? INFINITY : t.reach / (-t.hm / (1 - t.g));
  check.condition_text =
      format_values("g^K (h+ - h-) > -h-/(1-g): K = {}, {:.4g} > {:.4g}", t.horizon, t.reach, -t.hm / (1 - t.g));
}

void set_horizon_condition(const CheckContext& ctx, Check& check) {
  if (ctx.options.public_code) return;
  const double g = ctx.gamma, hp = ctx.h_unsafe, hm = ctx.h_low;
  const HorizonTerms terms{g, hm, std::pow(g, double(ctx.doomed_horizon)) * (hp - hm), ctx.doomed_horizon,
                           ctx.exact.num_safe_choices == ctx.model.num_choices()};
  std::visit([&](const auto& psi) { horizon_condition(psi, terms, check); }, ctx.psi);
}

void check_cbf_condition(const CheckContext& ctx, std::vector<Check>& out) {
  Check check = ctx.check("e");
  const auto& q = ctx.star.q;
  const double slack = 2 * ctx.band;
  double lambda_min = -std::numeric_limits<double>::infinity();
  bool feasible = true;
  std::size_t constrained = 0;
  for (Index c = 0; c < q.size(); ++c) {
    if (ctx.certainly_positive(c)) continue;
    Index at = 0;
    const double w = worst_successor_value(ctx, c, &at);
    if (!std::isfinite(w)) continue;
    ++constrained;
    // On the boundary (1 - lambda) Q is 0 within the band for every lambda: Eq. 6 asks max V <= 0.
    if (q[c] >= -ctx.band) {
      const Index pushed = positive_successor(ctx, c);
      if (pushed != no_state && feasible) {
        feasible = false;
        check.witness = format_values("Q*{} = {:.6g} ~ 0 but V*({}) = {:.6g} > 0", ctx.pair(c), q[c],
                                      ctx.model.state_names[pushed], ctx.star.v[pushed]);
      }
      continue;
    }
    // (1 - lambda) Q >= W - slack with Q < 0:  lambda >= 1 - (W - slack) / Q.
    const double lambda = 1.0 - (w - slack) / q[c];
    if (lambda > lambda_min) {
      lambda_min = lambda;
      if (lambda > 1.0 && feasible) {
        feasible = false;
        check.witness = format_values("Q*{} = {:.6g} < 0 but V*({}) = {:.6g} > (1 - lambda) Q* for every lambda in (0, 1]",
                                      ctx.pair(c), q[c], ctx.model.state_names[at], w);
      }
    }
  }
  check.verdict = feasible ? Verdict::holds : Verdict::fails;
  if (!feasible) {
    check.measure = "no lambda in (0, 1]";
  } else if (lambda_min <= 0) {
    check.value = 0;
    check.measure = format_values("every lambda in (0, 1] ({} pairs with Q* <= 0)", constrained);
  } else {
    check.value = lambda_min;
    check.measure = format_values("lambda in [{:.6g}, 1]", lambda_min);
  }
  set_horizon_condition(ctx, check);
  out.push_back(std::move(check));
}

void check_maximality(const CheckContext& ctx, std::vector<Check>& out) {
  Check check = ctx.check("f1");
  const auto& q = ctx.star.q;
  std::size_t inside_doomed = 0, outside_safe = 0, open_doomed = 0, boundary_safe = 0;
  std::string open_witness;
  for (Index c = 0; c < q.size(); ++c) {
    const bool safe = ctx.exact.safe_choice[c];
    if (safe && ctx.certainly_positive(c)) {
      if (outside_safe++ == 0 && check.witness.empty())
        check.witness = format_values("Q*{} = {:.6g} > 0 on a pair of the exact safe set", ctx.pair(c), q[c]);
    } else if (!safe && q[c] < -ctx.band) {
      if (inside_doomed++ == 0 && check.witness.empty())
        check.witness = format_values("Q*{} = {:.6g} < 0 on a doomed pair ({} steps from an unavoidable violation)",
                                      ctx.pair(c), q[c], ctx.exact.choice_steps[c]);
    } else if (!safe && !ctx.certainly_positive(c)) {
      if (open_doomed++ == 0)
        open_witness = format_values("doomed Q*{} = {:.3g} is within the error bound {:.3g} of 0", ctx.pair(c), q[c], ctx.band);
    } else if (safe && q[c] >= -ctx.band) {
      ++boundary_safe;
    }
  }
  std::size_t state_differences = 0;
  for (Index s = 0; s < ctx.model.num_states(); ++s)
    state_differences += (ctx.star.v[s] <= ctx.band) != bool(ctx.exact.safe_state[s]);
  const std::size_t differ = inside_doomed + outside_safe;
  check.value = double(differ);
  check.verdict = differ > 0 ? Verdict::fails : open_doomed > 0 ? Verdict::undecided : Verdict::holds;
  if (check.verdict == Verdict::undecided) check.witness = open_witness;
  check.measure = format_values("{} of {} pairs differ ({} doomed inside, {} safe outside), {} states; {} safe pairs at Q* = 0",
                                differ, q.size(), inside_doomed, outside_safe, state_differences, boundary_safe);
  set_horizon_condition(ctx, check);
  out.push_back(std::move(check));
}

void check_invariance(const CheckContext& ctx, std::vector<Check>& out) {
  Check check = ctx.check("f2");
  const auto& q = ctx.star.q;
  std::size_t leaving = 0, open = 0;
  for (Index c = 0; c < q.size(); ++c) {
    if (ctx.certainly_positive(c)) continue;
    const Index at = positive_successor(ctx, c);
    if (at == no_state) continue;
    if (q[c] < -ctx.band) {
      if (leaving++ == 0)
        check.witness = format_values("Q*{} = {:.6g} <= 0 but successor {} has V* = {:.6g} > 0", ctx.pair(c), q[c],
                                      ctx.model.state_names[at], ctx.star.v[at]);
    } else if (open++ == 0 && leaving == 0) {
      check.witness = format_values("Q*{} = {:.3g} is within the bound of 0 and successor {} has V* = {:.6g}", ctx.pair(c),
                                    q[c], ctx.model.state_names[at], ctx.star.v[at]);
    }
  }
  check.value = double(leaving);
  check.verdict = leaving > 0 ? Verdict::fails : open > 0 ? Verdict::undecided : Verdict::holds;
  check.measure = format_values("{} pairs of {{Q* <= 0}} can be pushed out of it", leaving);
  set_horizon_condition(ctx, check);
  out.push_back(std::move(check));
}

}  // namespace

void check_barrier_statements(const CheckContext& ctx, std::vector<Check>& out) {
  check_cbf_condition(ctx, out);
  check_maximality(ctx, out);
  check_invariance(ctx, out);
}

}  // namespace gdcbf::tabular::detail
