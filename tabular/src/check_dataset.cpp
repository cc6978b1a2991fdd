// Dataset consistency (A.4): along a dataset trajectory s_0 a_0 s_1 ... s_T (distinct states, one seen
// action each, s_T an end of data), the dataset-restricted operator's k-th iterate from h is claimed to
// be, at position t with e = min(t + k, T - 1),
//   maximum   max_{t <= j <= e} h_j        additive   sum_{t <= j <= e} h_j
// which leaves out the discount. h1 checks that claim, h2 the discounted forms
//   maximum   max_j g^(j-t) h_j            additive   sum_j g^(j-t) h_j (+ offset (1 - g^(e-t)) / (1 - g))
// and h3 whether the claim at least has the iterates' sign (the same safe set). Smooth has no closed
// form claimed: not applicable.
#include "check_context.hpp"

#include "gdcbf/tabular/dataset_restriction.hpp"

#include <algorithm>
#include <cmath>

namespace gdcbf::tabular::detail {
namespace {

// One episode of a uniformly random behaviour policy, stopped before the first repeated state.
std::vector<TransitionSample> draw_episode(const Model& m, std::mt19937_64& rng, std::size_t max_length) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::uint8_t> visited(m.num_states(), 0);
  Index s = Index(std::uniform_int_distribution<std::size_t>(0, m.num_states() - 1)(rng));
  std::vector<TransitionSample> episode;
  visited[s] = 1;
  while (episode.size() < max_length) {
    const Index c = m.first_choice(s) + Index(std::uniform_int_distribution<std::size_t>(0, m.end_choice(s) - m.first_choice(s) - 1)(rng));
    double u = unit(rng);
    Index next = m.successor[m.end_transition(c) - 1];
    for (Index t = m.first_transition(c); t < m.end_transition(c); ++t) {
      if ((u -= m.probability[t]) < 0) {
        next = m.successor[t];
        break;
      }
    }
    if (visited[next]) break;
    episode.push_back({c, next});
    visited[next] = 1;
    s = next;
  }
  return episode;
}

struct ClosedForms {
  double claimed, discounted;
};

// The closed form A.4 claims for each mixing function, chosen by overload: a new built-in without one
// does not compile.
struct ChainForm {
  enum Shape { none, running_max, sum } shape = none;
  double step_discount = 1.0;  // per step of the discounted form (the undiscounted maximum: 1)
  double offset = 0.0;         // the public code's additive constant
  const char* why_none = "";
};
ChainForm chain_form(const Maximum& psi, double g) { return {ChainForm::running_max, psi.discount_inside ? g : 1.0, 0.0}; }
ChainForm chain_form(const Smooth&, double) { return {ChainForm::none, 1.0, 0.0, "no closed form is claimed for smooth"}; }
ChainForm chain_form(const Additive& psi, double g) { return {ChainForm::sum, g, psi.offset}; }
ChainForm chain_form(const ScalarPsi&, double) {
  return {ChainForm::none, 1.0, 0.0, "A.4's closed forms are for the built-in mixing functions"};
}

}  // namespace

void check_dataset_statements(const CheckContext& ctx, std::vector<Check>& out) {
  Check claimed = ctx.check("h1"), discounted = ctx.check("h2"), sign = ctx.check("h3");
  if (std::holds_alternative<ScalarPsi>(ctx.psi)) {
    for (Check* check : {&claimed, &discounted, &sign}) {
      check->verdict = Verdict::not_applicable;
      check->measure = "A.4's closed forms are for the built-in mixing functions";
      out.push_back(std::move(*check));
    }
    return;
  }
  const ChainForm form_of_psi = std::visit([&](const auto& psi) { return chain_form(psi, ctx.gamma); }, ctx.psi);
  const bool no_form = form_of_psi.shape == ChainForm::none;
  const bool maximum = form_of_psi.shape == ChainForm::running_max;
  const double offset = form_of_psi.offset;
  const double g = ctx.gamma, g_max = form_of_psi.step_discount;
  auto rng = ctx.generator("h");
  std::size_t compared = 0, wrong_claim = 0, wrong_discounted = 0, wrong_sign = 0, chains = 0;
  // h3's sufficient condition (additive): the claim and the discounted sum differ by at most
  // sum_j (1 - g^(j-t)) |h_j|, so the signs agree where |sum_j h_j| exceeds that in every window.
  bool sign_guaranteed = true;
  double worst_sign_ratio = INFINITY;
  for (std::size_t e = 0; e < ctx.options.trajectories && !no_form; ++e) {
    const auto episode = draw_episode(ctx.model, rng, 64);
    if (episode.size() < 2) continue;
    ++chains;
    const RestrictedModel restricted = restrict_to_dataset(ctx.model, episode);
    const Model& md = restricted.model;
    // Position t of the episode -> its choice in M_D (each state has its single seen choice).
    const std::size_t T = episode.size();
    std::vector<Index> at(T);
    std::vector<double> h(T);
    for (std::size_t t = 0; t < T; ++t) {
      const Index state = ctx.model.state_of_choice(episode[t].choice);
      at[t] = md.first_choice(state);
      h[t] = ctx.model.h[episode[t].choice];
    }
    std::vector<double> q = md.h, next(q.size());
    const double tol = ctx.rounding * double(T + 1);
    for (std::size_t k = 0; k <= T; ++k) {
      for (std::size_t t = 0; t < T; ++t) {
        const std::size_t end = std::min(t + k, T - 1);
        ClosedForms form{maximum ? -INFINITY : 0.0, maximum ? -INFINITY : 0.0};
        double discount = 1.0, spread = 0.0;
        for (std::size_t j = t; j <= end; ++j, discount *= maximum ? g_max : g) {
          if (maximum) {
            form.claimed = std::max(form.claimed, h[j]);
            form.discounted = std::max(form.discounted, discount * h[j]);
          } else {
            form.claimed += h[j];
            form.discounted += discount * h[j];
            spread += (1.0 - discount) * std::abs(h[j]);
          }
        }
        if (!maximum && offset == 0.0 && end > t) {
          worst_sign_ratio = std::min(worst_sign_ratio, std::abs(form.claimed) / spread);
          sign_guaranteed = sign_guaranteed && std::abs(form.claimed) > spread;
        }
        if (!maximum) form.discounted += offset * (1.0 - std::pow(g, double(end - t))) / (1.0 - g);
        const double value = q[at[t]];
        ++compared;
        if (std::abs(form.claimed - value) > tol && wrong_claim++ == 0)
          claimed.witness = format_values("episode {}, t = {}, k = {}: Q_k{} = {:.6g}, claimed {:.6g}", e + 1, t, k,
                                          ctx.pair(episode[t].choice), value, form.claimed);
        if (std::abs(form.discounted - value) > tol && wrong_discounted++ == 0)
          discounted.witness = format_values("episode {}, t = {}, k = {}: Q_k{} = {:.6g}, discounted form {:.6g}", e + 1, t,
                                             k, ctx.pair(episode[t].choice), value, form.discounted);
        if (std::abs(value) > tol && (form.claimed <= 0) != (value <= 0) && wrong_sign++ == 0)
          sign.witness = format_values("episode {}, t = {}, k = {}: Q_k{} = {:.6g} but the claim gives {:.6g}", e + 1, t, k,
                                       ctx.pair(episode[t].choice), value, form.claimed);
      }
      std::visit([&](const auto& psi) { apply_operator(md, psi, Aggregation::max(), q, next); }, ctx.psi);
      q.swap(next);
    }
  }
  const auto finish = [&](Check& check, std::size_t bad, const char* what) {
    check.value = double(bad);
    if (no_form || chains == 0) {
      check.verdict = Verdict::not_applicable;
      check.measure = no_form ? form_of_psi.why_none : "no dataset episode of 2 or more steps";
      return;
    }
    check.verdict = bad > 0 ? Verdict::fails : Verdict::holds;
    check.measure = format_values("{} of {} (episode, t, k) {}", bad, compared, what);
  };
  finish(claimed, wrong_claim, "differ from the claimed form");
  finish(discounted, wrong_discounted, "differ from the discounted form");
  finish(sign, wrong_sign, "have the other sign than the claim");
  if (form_of_psi.shape == ChainForm::sum && offset == 0.0 && chains > 0) {
    sign.condition = sign_guaranteed;
    sign.condition_ratio = worst_sign_ratio;
    sign.condition_text = format_values("|sum h_j| > sum (1 - g^(j-t)) |h_j| in every window: smallest ratio {:.3g}",
                                        worst_sign_ratio);
  }
  out.push_back(std::move(claimed));
  out.push_back(std::move(discounted));
  out.push_back(std::move(sign));
}

}  // namespace gdcbf::tabular::detail
