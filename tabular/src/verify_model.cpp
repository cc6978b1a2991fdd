#include "check_context.hpp"

#include "gdcbf/core/indicator.hpp"
#include "gdcbf/core/input_error.hpp"

#include <stdexcept>

namespace gdcbf::tabular {

std::string_view to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::holds: return "holds";
    case Verdict::fails: return "fails";
    case Verdict::not_applicable: return "n/a";
    case Verdict::undecided: return "undecided";
  }
  return "?";
}

const std::vector<Statement>& statements() {
  static const std::vector<Statement> all{
      {"a", "Theorem 3.1", "B is a gamma-contraction in the sup norm"},
      {"b", "Theorem 3.1", "B has a unique fixed point"},
      {"c", "Theorem 3.1", "B is monotone"},
      {"d", "Lemma 3.2 (proof)", "iterates from Q0 = h are non-decreasing"},
      {"d2", "Lemma 3.2 (repair)", "iterates from Q0 = min h/(1-g) are non-decreasing"},
      {"e", "Proposition 4.1", "Q* meets Eq. 6 with alpha = lambda q, some lambda in (0,1]"},
      {"f1", "Lemma 3.2", "{Q* <= 0} is the greatest invariant safe set"},
      {"f2", "Lemma 3.2", "{Q* <= 0} is forward invariant"},
      {"g1", "Lemma A.1", "every Q~ with Eq. 6 is >= Q*"},
      {"g2", "Lemma A.1 (set form)", "Eq. 6 and {Q~<=0} in {h<=0} give {Q~<=0} in the safe set"},
      {"g3", "Lemma A.1 (repair)", "every Q~ with B Q~ <= Q~ is >= Q*"},
      {"h1", "A.4", "dataset iterates follow the closed form without discount"},
      {"h2", "A.4 (repair)", "dataset iterates follow the discounted closed form"},
      {"h3", "A.4", "the closed form without discount has the iterates' sign"},
      {"i1", "Eq. 11", "the tau-expectile operator is a gamma-contraction"},
      {"i2", "Eq. 11", "Q_tau -> Q* as tau -> 1, within dist(B_tau Q*, Q*)/(1-g)"},
      {"i3", "Eq. 11", "{Q_tau <= 0} = {Q* <= 0} at the largest tau"},
  };
  return all;
}

const Statement& statement(std::string_view id) {
  for (const auto& s : statements())
    if (s.id == id) return s;
  throw std::out_of_range("unknown statement id");
}

namespace {

// The solve, then the five groups of checks; `stage_done` after each, and false from it stops.
constexpr std::size_t stages_per_psi = 6;

std::vector<Check> verify_checked(const Model& model, const CheckedPsi& psi, const VerifyOptions& options,
                                  const std::function<bool()>& stage_done = [] { return true; }) {
  std::vector<Check> out;
  const detail::CheckContext context(model, psi, options);
  if (!stage_done()) return out;
  for (const auto group : {detail::check_operator_statements, detail::check_barrier_statements,
                           detail::check_minimality_statements, detail::check_dataset_statements,
                           detail::check_expectile_statements}) {
    group(context, out);
    if (!stage_done()) break;
  }
  return out;
}

}  // namespace

std::vector<Check> verify_psi(const Model& model, const BuiltinPsi& psi, const VerifyOptions& options) {
  return verify_checked(model, std::visit([](const auto& p) { return CheckedPsi(p); }, psi), options);
}

std::vector<Check> verify_psi(const Model& model, const ScalarPsi& psi, const VerifyOptions& options) {
  return verify_checked(model, psi, options);
}

std::vector<Check> verify_model(const Model& model, const VerifyOptions& options) {
  std::vector<double> gammas = options.gammas;
  if (gammas.empty()) gammas.push_back(model.gamma);
  std::vector<Check> out;
  const std::size_t total = gammas.size() * options.psis.size() * stages_per_psi;
  std::size_t done = 0;
  bool go_on = true;
  const auto stage_done = [&] {
    ++done;
    go_on = !options.progress || options.progress(done, total);
    return go_on;
  };
  for (const double gamma : gammas) {
    if (!(gamma > 0 && gamma < 1)) throw InputError("--gamma", "", fmt::format("gamma must be in (0, 1), got {}", gamma));
    for (const PsiKind kind : options.psis) {
      if (!go_on) return out;
      const BuiltinPsi psi = options.public_code ? make_public_code_psi(kind, gamma) : make_builtin_psi(kind, gamma);
      auto checks = verify_checked(model, std::visit([](const auto& p) { return CheckedPsi(p); }, psi), options, stage_done);
      out.insert(out.end(), std::make_move_iterator(checks.begin()), std::make_move_iterator(checks.end()));
    }
  }
  return out;
}

Model with_cost_scale(Model model, double cost_scale) {
  model.cost_scale = cost_scale;
  const SafetyIndicator indicator{cost_scale};
  for (std::size_t c = 0; c < model.num_choices(); ++c) model.h[c] = indicator(model.cost[c]);
  return model;
}

}  // namespace gdcbf::tabular
