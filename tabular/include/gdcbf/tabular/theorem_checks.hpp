// Computational checks of the paper's statements on one finite model (`gdcbf verify`): each statement
// is measured on the model, not argued, and gets a verdict, the measured quantity and, where it fails,
// a witness. proofs/ holds the statements, the conditions derived here and the counterexamples.
//   a  contraction (Theorem 3.1)        b  unique fixed point (Theorem 3.1)   c  monotonicity of B
//   d  iterates from Q0 = h non-decreasing (proof of Lemma 3.2), d2 the same from Q0 = min h/(1-g)
//   e  robust discrete CBF condition Eq. 6 at Q* (Proposition 4.1): the lambda in (0,1] that satisfy it
//   f1 {Q* <= 0} = the exact greatest invariant safe set (Lemma 3.2), f2 {Q* <= 0} forward invariant
//   g1 Eq. 6 implies Q~ >= Q* (Lemma A.1 as stated), g2 Eq. 6 and {Q~ <= 0} in {h <= 0} imply
//      {Q~ <= 0} in the exact safe set, g3 B Q~ <= Q~ implies Q~ >= Q*
//   h1 A.4's closed form of the dataset-restricted iterates (no discount), h2 the discounted form,
//      h3 the closed form's sign agrees with the iterates'
//   i1 the tau-expectile operator (Eq. 11) is a gamma-contraction, i2 its fixed point approaches Q* as
//      tau -> 1 within the a-posteriori bound, i3 it has the same safe set as Q* at tau = 0.999
#pragma once

#include "gdcbf/core/psi.hpp"
#include "gdcbf/tabular/model.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace gdcbf::tabular {

enum class Verdict { holds, fails, not_applicable, undecided };
std::string_view to_string(Verdict verdict);

// The statements in report order, with the paper's name for each.
struct Statement {
  std::string_view id, paper, text;
};
const std::vector<Statement>& statements();
const Statement& statement(std::string_view id);

struct Check {
  std::string id;   // a statement id of statements()
  std::string psi;  // the mixing function's name
  double gamma = 0;
  Verdict verdict = Verdict::not_applicable;
  double value = std::numeric_limits<double>::quiet_NaN();  // the measured quantity
  std::string measure;                                      // the same, with what it is compared to
  std::string witness;                                      // for fails / undecided: where and the values
  // The sufficient condition derived for this statement (proofs/), evaluated on this model; empty where
  // the statement needs none.
  std::optional<bool> condition;
  std::string condition_text;
  double condition_ratio = std::numeric_limits<double>::quiet_NaN();  // its left side over its right (> 1: met)
};

struct VerifyOptions {
  std::vector<PsiKind> psis{builtin_psi_kinds.begin(), builtin_psi_kinds.end()};
  bool public_code = false;   // the public code's mixing functions (psi.hpp: make_public_code_psi) instead of the paper's
  std::vector<double> gammas;  // empty: the model's gamma
  std::uint64_t seed = 1;
  std::size_t random_pairs = 64;     // (a), (c), (i1): random pairs per family
  std::size_t random_starts = 4;     // (b)
  std::size_t candidates = 48;       // (g): candidate barriers per family
  std::size_t trajectories = 6;      // (h): dataset episodes
  std::vector<double> taus{0.5, 0.9, 0.99, 0.999};  // (i)
  double relative_tol = 1e-13;       // value iteration stops at this times the value scale
  std::size_t max_iter = 1'000'000;
  // verify_model calls it after each of its stages (per mixing function and gamma: the solve, then five
  // groups of checks) with (stages done, stages); returning false stops it, and the checks of the
  // finished groups are returned.
  std::function<bool(std::size_t done, std::size_t total)> progress = nullptr;
};

// A mixing function known only by its values on doubles (a user's, from Python say), with the
// Lipschitz constant in v its author claims (1: none claimed, so no error bound is finite).
struct ScalarPsi {
  std::string label = "user";
  double discount = 0.99;
  double modulus = 1.0;
  std::function<double(double, double)> f;

  std::string_view name() const { return label; }
  double gamma() const { return discount; }
  double contraction_modulus() const { return modulus; }
  double operator()(double h, double v) const { return f(h, v); }
};
// What the checks run on: a built-in, or one's own.
using CheckedPsi = BuiltinPsiOr<ScalarPsi>;

// Runs every statement for each mixing function and gamma; checks come in statements() order per
// (psi, gamma). Deterministic for a given seed.
std::vector<Check> verify_model(const Model& model, const VerifyOptions& options = {});

// The same for one mixing function and the model's own gamma (the audit's unit of work).
std::vector<Check> verify_psi(const Model& model, const BuiltinPsi& psi, const VerifyOptions& options);
// The same for a mixing function of one's own: every statement is measured (is it a gamma-contraction,
// monotone, does its fixed point give the exact safe set, ...); the sufficient conditions derived for
// the built-ins are not evaluated, and A.4's closed forms (h1-h3) do not apply.
std::vector<Check> verify_psi(const Model& model, const ScalarPsi& psi, const VerifyOptions& options);

// The model with h recomputed from its costs for cost scale M (explicit h values are replaced).
Model with_cost_scale(Model model, double cost_scale);

}  // namespace gdcbf::tabular
