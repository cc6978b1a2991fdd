// Minimality (Lemma A.1): candidate barriers Q~ drawn from several families and filtered by what each
// form of the statement assumes.
//   g1  as stated: Q~ satisfies Eq. 6 (for some lambda in (0, 1]; lambda = 1 is the weakest, i.e.
//       every pair with Q~ <= 0 has successors that keep some Q~ <= 0)  =>  Q~ >= Q*
//   g2  set form: Eq. 6 and {Q~ <= 0} in {h <= 0}  =>  {Q~ <= 0} inside the exact safe set (and inside
//       {Q* <= 0})
//   g3  super-solutions: B Q~ <= Q~  =>  Q~ >= Q*
#include "check_context.hpp"

#include <algorithm>
#include <cmath>

namespace gdcbf::tabular::detail {
namespace {

struct Candidate {
  std::vector<double> q;
  std::string family;
};

std::vector<Candidate> draw_candidates(const CheckContext& ctx) {
  auto rng = ctx.generator("g");
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t n = ctx.model.num_choices();
  const double s = ctx.scale;
  std::vector<Candidate> out;
  std::vector<double> image(n);
  const auto iterate_from = [&](std::vector<double> q, std::size_t k) {
    for (std::size_t i = 0; i < k; ++i) {
      ctx.apply(q, image);
      q.swap(image);
    }
    return q;
  };
  for (std::size_t k = 0; k < ctx.options.candidates; ++k) {
    // Perturbation sizes from 1e-6 to 1 times the value scale; every other draw touches few choices.
    const double size = s * std::pow(10.0, -6.0 * unit(rng));
    const bool sparse = k % 2 == 1;
    Candidate up{ctx.star.q, "Q* + d"}, down{ctx.star.q, "Q* - d"};
    for (Index c = 0; c < n; ++c) {
      if (sparse && unit(rng) > 0.2) continue;
      up.q[c] += size * unit(rng);
      down.q[c] -= size * unit(rng);
    }
    out.push_back(std::move(up));
    out.push_back(std::move(down));
    out.push_back({ctx.uniform(rng, -s, s), "uniform"});
    Candidate pattern{std::vector<double>(n), "-u on the exact safe set, +u off it"};
    for (Index c = 0; c < n; ++c) pattern.q[c] = (ctx.exact.safe_choice[c] ? -1.0 : 1.0) * s * (0.001 + unit(rng));
    out.push_back(std::move(pattern));
    // Iterates of B from the super-solution 2 scale stay super-solutions; so do their minima with Q* + c.
    auto from_above = iterate_from(std::vector<double>(n, 2 * s), std::size_t(60 * unit(rng)));
    Candidate lowered{from_above, "min(B^k(2 scale), Q* + c)"};
    const double c_shift = ctx.star.residual / (1.0 - std::min(ctx.modulus, 1.0 - 1e-9)) + ctx.band + s * unit(rng);
    for (Index c = 0; c < n; ++c) lowered.q[c] = std::min(lowered.q[c], ctx.star.q[c] + c_shift);
    out.push_back({std::move(from_above), "B^k(2 scale)"});
    out.push_back(std::move(lowered));
  }
  return out;
}

// Eq. 6 with lambda = 1: every pair with Q~ <= 0 has only successors where some action keeps Q~ <= 0.
bool satisfies_eq6(const Model& m, std::span<const double> q, std::span<const double> v) {
  for (Index c = 0; c < q.size(); ++c) {
    if (q[c] > 0) continue;
    for (Index t = m.first_transition(c); t < m.end_transition(c); ++t)
      if (v[m.successor[t]] > 0) return false;
  }
  return true;
}

}  // namespace

void check_minimality_statements(const CheckContext& ctx, std::vector<Check>& out) {
  const Model& m = ctx.model;
  const std::size_t n = m.num_choices();
  Check literal = ctx.check("g1"), set_form = ctx.check("g2"), super_form = ctx.check("g3");
  std::size_t n_eq6 = 0, below_eq6 = 0, n_set = 0, outside_set = 0, n_super = 0, below_super = 0;
  std::vector<double> v(m.num_states()), image(n);
  for (const Candidate& cand : draw_candidates(ctx)) {
    state_values(m, cand.q, v);
    // The first choice where Q~ < Q* for certain (Q* is known to within the band).
    Index below = Index(n);
    for (Index c = 0; c < n && below == n; ++c)
      if (cand.q[c] < ctx.star.q[c] - ctx.band) below = c;
    if (satisfies_eq6(m, cand.q, v)) {
      ++n_eq6;
      if (below < n && below_eq6++ == 0)
        literal.witness = format_values("{}: satisfies Eq. 6 but Q~{} = {:.6g} < Q* = {:.6g} (by {:.3g})", cand.family,
                                        ctx.pair(below), cand.q[below], ctx.star.q[below], ctx.star.q[below] - cand.q[below]);
      bool inside_h = true;
      for (Index c = 0; c < n; ++c) inside_h = inside_h && (cand.q[c] > 0 || m.h[c] <= 0);
      if (inside_h) {
        ++n_set;
        for (Index c = 0; c < n; ++c) {
          if (cand.q[c] > 0 || (ctx.exact.safe_choice[c] && !ctx.certainly_positive(c))) continue;
          if (outside_set++ == 0)
            set_form.witness = format_values("{}: Q~{} = {:.6g} <= 0 but the pair is {}", cand.family, ctx.pair(c), cand.q[c],
                                             ctx.exact.safe_choice[c] ? "outside {Q* <= 0}" : "doomed");
          break;
        }
      }
    }
    ctx.apply(cand.q, image);
    bool super = true;
    for (Index c = 0; c < n; ++c) super = super && image[c] <= cand.q[c] + ctx.rounding;
    if (super) {
      ++n_super;
      if (below < n && below_super++ == 0)
        super_form.witness = format_values("{}: B Q~ <= Q~ but Q~{} = {:.6g} < Q* = {:.6g}", cand.family, ctx.pair(below),
                                           cand.q[below], ctx.star.q[below]);
    }
  }
  const auto finish = [](Check& check, std::size_t kept, std::size_t bad, const char* what) {
    check.value = double(bad);
    check.verdict = kept == 0 ? Verdict::not_applicable : bad > 0 ? Verdict::fails : Verdict::holds;
    check.measure = format_values("{} of {} candidates {}", bad, kept, what);
  };
  finish(literal, n_eq6, below_eq6, "with Eq. 6 lie below Q*");
  finish(set_form, n_set, outside_set, "with Eq. 6 and Q~ <= 0 => h <= 0 leave the safe sets");
  finish(super_form, n_super, below_super, "with B Q~ <= Q~ lie below Q*");
  out.push_back(std::move(literal));
  out.push_back(std::move(set_form));
  out.push_back(std::move(super_form));
}

}  // namespace gdcbf::tabular::detail
