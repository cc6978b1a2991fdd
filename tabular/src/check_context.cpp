#include "check_context.hpp"

#include "gdcbf/core/error_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gdcbf::tabular::detail {

CheckContext::CheckContext(const Model& m, const CheckedPsi& p, const VerifyOptions& o)
    : model(m), psi(p), options(o) {
  std::visit(
      [&](const auto& f) {
        psi_name = std::string(f.name());
        gamma = f.gamma();
        modulus = contraction_modulus(f);
      },
      psi);
  if (options.public_code) psi_name += " (public code)";
  double h_max = 1.0;
  h_low = 0.0;
  h_unsafe = std::numeric_limits<double>::infinity();
  for (double h : model.h) {
    h_max = std::max(h_max, std::abs(h));
    h_low = std::min(h_low, h);
    if (h > 0) h_unsafe = std::min(h_unsafe, h);
  }
  scale = h_max / (1.0 - std::min(gamma, 1.0 - 1e-9));
  rounding = application_rounding(h_max, scale, model.max_successors());
  exact = compute_exact_safe_set(model);
  doomed_horizon = 0;
  for (auto steps : exact.choice_steps)
    if (steps != ExactSafeSet::never) doomed_horizon = std::max(doomed_horizon, steps);
  // A doomed pair k steps from violation can turn positive only in sweep k + 1: never stop before.
  star = iterate(model.h, Aggregation::max(), std::size_t(doomed_horizon) + 2);
  band = star.error_bound;
  rises_from_below = star.most_negative_step >= 0;
}

void CheckContext::apply(std::span<const double> q, std::span<double> out, const Aggregation& aggregation) const {
  std::visit([&](const auto& f) { apply_operator(model, f, aggregation, q, out); }, psi);
}

bool CheckContext::certainly_positive(Index c) const {
  const double q = star.q[c];
  if (q > band) return true;
  if (!rises_from_below || !(q > 0)) return false;
  const auto* maximum = std::get_if<Maximum>(&psi);
  if (maximum && maximum->discount_inside) return true;
  return q > 8 * std::numeric_limits<double>::epsilon() * (std::abs(model.h[c]) + scale);
}

bool CheckContext::state_certainly_positive(Index s) const {
  for (Index c = model.first_choice(s); c < model.end_choice(s); ++c)
    if (!certainly_positive(c)) return false;
  return model.first_choice(s) < model.end_choice(s);
}

Iteration CheckContext::iterate(std::vector<double> q0, const Aggregation& aggregation, std::size_t min_sweeps) const {
  Iteration it;
  it.q = std::move(q0);
  std::vector<double> next(it.q.size());
  const double tol = options.relative_tol * scale;
  while (it.iterations < options.max_iter) {
    apply(it.q, next, aggregation);
    ++it.iterations;
    double residual = 0;
    for (Index c = 0; c < next.size(); ++c) {
      const double step = next[c] - it.q[c];
      residual = std::max(residual, std::abs(step));
      if (step < it.most_negative_step) {
        it.most_negative_step = step;
        it.step_sweep = it.iterations;
        it.step_choice = c;
        it.step_from = it.q[c];
        it.step_to = next[c];
      }
    }
    it.q.swap(next);
    it.residual = residual;
    if (residual <= tol && it.iterations >= min_sweeps) {
      it.converged = true;
      break;
    }
  }
  // A contraction's distance to its fixed point; for a modulus of 1 only an exact repeat says anything.
  it.error_bound = iteration_limit_error_bound(modulus, it.residual, it.iterations, rounding);
  it.v.resize(model.num_states());
  state_values(model, it.q, it.v);
  return it;
}

std::mt19937_64 CheckContext::generator(std::string_view check_id) const {
  // Mix the seed, the check, the mixing function and gamma (FNV-1a, the same on every platform), so
  // that each check draws independently of the others.
  std::uint64_t hash = 14695981039346656037ull;
  const auto mix = [&](std::string_view bytes) {
    for (unsigned char b : bytes) hash = (hash ^ b) * 1099511628211ull;
  };
  mix(check_id);
  mix(psi_name);
  mix(fmt::format("{}/{}", gamma, options.seed));
  return std::mt19937_64(hash);
}

std::vector<double> CheckContext::uniform(std::mt19937_64& rng, double lo, double hi) const {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> q(model.num_choices());
  for (double& x : q) x = u(rng);
  return q;
}

std::string CheckContext::pair(Index c) const {
  return fmt::format("({}, {})", model.state_names[model.state_of_choice(c)], model.action_name(c));
}

Check CheckContext::check(std::string_view id) const {
  Check c;
  c.id = std::string(id);
  c.psi = psi_name;
  c.gamma = gamma;
  return c;
}

double sup_distance(std::span<const double> a, std::span<const double> b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace gdcbf::tabular::detail
