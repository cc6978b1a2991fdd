// Mixing functions Psi(h, v) of the generalized Bellman operator (Eq. 7):
//   B Q(s,a) = Psi(h(s,a), max_{s'} min_{a'} Q(s',a')).
// Each built-in one is non-decreasing in v and a gamma-contraction in v (proofs/theorem-3.1-contraction.md); the
// variants of the authors' released code are options and break that where noted.
#pragma once

#include "gdcbf/core/elementwise.hpp"

#include <concepts>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace gdcbf {

// A mixing function: a name, its discount, and Psi(h, v) on values of type T (double by default; the
// neural trainer also asks for Eigen float arrays).
template <class P, class T = double>
concept MixingFunction = std::copy_constructible<P> && requires(const P& psi, const T& h, const T& v) {
  { psi.name() } -> std::convertible_to<std::string_view>;
  { psi.gamma() } -> std::convertible_to<double>;
  psi(h, v);
};

// Reachability / RCRL: max(h, g v). `discount_inside = false` gives the public code's max(h, v),
// which is only non-expansive (modulus 1), not a contraction.
struct Maximum {
  double discount = 0.99;
  bool discount_inside = true;

  std::string_view name() const { return "maximum"; }
  double gamma() const { return discount; }
  template <class H, class V>
  auto operator()(const H& h, const V& v) const {
    using S = ew::scalar_t<V>;
    return ew::max(h, S(discount_inside ? discount : 1.0) * v);
  }
};

// FISOR: (1-g) h + g max(h, v).
struct Smooth {
  double discount = 0.99;

  std::string_view name() const { return "smooth"; }
  double gamma() const { return discount; }
  template <class H, class V>
  auto operator()(const H& h, const V& v) const {
    using S = ew::scalar_t<V>;
    return S(1.0 - discount) * h + S(discount) * ew::max(h, v);
  }
};

// Value function as barrier: h + g v. The public code adds the constant `offset` = -0.6 (1-g).
struct Additive {
  double discount = 0.99;
  double offset = 0.0;

  std::string_view name() const { return "additive"; }
  double gamma() const { return discount; }
  template <class H, class V>
  auto operator()(const H& h, const V& v) const {
    using S = ew::scalar_t<V>;
    return h + S(discount) * v + S(offset);
  }
};

// A user's own mixing function from any callable f(h, v); `f` must accept every value type it is used
// with (a generic lambda serves scalars and arrays alike).
template <class F>
struct CustomPsi {
  std::string label;
  double discount;
  F f;

  std::string_view name() const { return label; }
  double gamma() const { return discount; }
  template <class H, class V>
  auto operator()(const H& h, const V& v) const {
    return f(h, v);
  }
};

template <class F>
CustomPsi<std::decay_t<F>> make_psi(std::string name, double gamma, F&& f) {
  return {std::move(name), gamma, std::forward<F>(f)};
}

// The Lipschitz modulus of Psi in v: the discount, but 1 for the public code's undiscounted maximum.
// Error bounds of value iteration use it; a user type may provide `contraction_modulus()` itself.
template <class P>
double contraction_modulus(const P& psi) {
  if constexpr (requires { psi.contraction_modulus(); }) {
    return psi.contraction_modulus();
  } else {
    return psi.gamma();
  }
}
inline double contraction_modulus(const Maximum& psi) { return psi.discount_inside ? psi.discount : 1.0; }

// ---- run-time choice among the built-ins (for the command line) ----
enum class PsiKind { maximum, smooth, additive };

inline std::string_view to_string(PsiKind kind) {
  switch (kind) {
    case PsiKind::maximum: return "maximum";
    case PsiKind::smooth: return "smooth";
    case PsiKind::additive: return "additive";
  }
  return "?";
}

inline std::optional<PsiKind> parse_psi_kind(std::string_view text) {
  if (text == "maximum" || text == "max") return PsiKind::maximum;
  if (text == "smooth") return PsiKind::smooth;
  if (text == "additive" || text == "add") return PsiKind::additive;
  return std::nullopt;
}

// The spellings parse_psi_kind accepts, for messages and option help.
constexpr std::string_view psi_spellings() { return "maximum (max), smooth, additive (add)"; }

using BuiltinPsi = std::variant<Maximum, Smooth, Additive>;

// The paper's form of each built-in (Section 4.1: Eq. 8 Maximum, Eq. 9 Smooth, Eq. 10 Additive).
inline BuiltinPsi make_builtin_psi(PsiKind kind, double gamma) {
  switch (kind) {
    case PsiKind::maximum: return Maximum{gamma};
    case PsiKind::smooth: return Smooth{gamma};
    case PsiKind::additive: return Additive{gamma};
  }
  return Maximum{gamma};
}

// The form of the authors' released code: undiscounted maximum, offset additive.
inline BuiltinPsi make_public_code_psi(PsiKind kind, double gamma) {
  switch (kind) {
    case PsiKind::maximum: return Maximum{gamma, false};
    case PsiKind::smooth: return Smooth{gamma};
    case PsiKind::additive: return Additive{gamma, -0.6 * (1.0 - gamma)};
  }
  return Maximum{gamma};
}

}  // namespace gdcbf
