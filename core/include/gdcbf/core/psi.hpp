// Mixing functions Psi(h, v) of the generalized Bellman operator (Eq. 7):
//   B Q(s,a) = Psi(h(s,a), max_{s'} min_{a'} Q(s',a')).
// Each built-in one is non-decreasing in v and a gamma-contraction in v (proofs/theorem-3.1-contraction.md); the
// variants of the authors' released code are options and break that where noted.
#pragma once

#include "gdcbf/core/elementwise.hpp"

#include <array>
#include <concepts>
#include <cstddef>
#include <type_traits>
#include <vector>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace gdcbf {

// Which built-in (BuiltinPsi below lists them; the values follow its alternatives).
enum class PsiKind { maximum, smooth, additive };

// What the command line and the Python module know of a built-in: its name, another spelling, the
// paper's equation and the formula (for option help).
struct PsiInfo {
  PsiKind kind;
  std::string_view name;
  std::string_view alias;  // empty: none
  std::string_view equation;
  std::string_view formula;
};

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
  static constexpr PsiInfo info{PsiKind::maximum, "maximum", "max", "Eq. 8", "max(h, g v)"};
  static Maximum paper_form(double g) { return Maximum{g}; }
  static Maximum public_code_form(double g) { return Maximum{g, false}; }

  double discount = 0.99;
  bool discount_inside = true;

  std::string_view name() const { return info.name; }
  double gamma() const { return discount; }
  template <class H, class V>
  auto operator()(const H& h, const V& v) const {
    using S = ew::scalar_t<V>;
    return ew::max(h, S(discount_inside ? discount : 1.0) * v);
  }
};

// FISOR: (1-g) h + g max(h, v).
struct Smooth {
  static constexpr PsiInfo info{PsiKind::smooth, "smooth", "", "Eq. 9", "(1-g) h + g max(h, v)"};
  static Smooth paper_form(double g) { return Smooth{g}; }
  static Smooth public_code_form(double g) { return Smooth{g}; }

  double discount = 0.99;

  std::string_view name() const { return info.name; }
  double gamma() const { return discount; }
  template <class H, class V>
  auto operator()(const H& h, const V& v) const {
    using S = ew::scalar_t<V>;
    return S(1.0 - discount) * h + S(discount) * ew::max(h, v);
  }
};

// Value function as barrier: h + g v. The public code adds the constant `offset` = -0.6 (1-g).
struct Additive {
  static constexpr PsiInfo info{PsiKind::additive, "additive", "add", "Eq. 10", "h + g v"};
  static Additive paper_form(double g) { return Additive{g}; }
  static Additive public_code_form(double g) { return Additive{g, -0.6 * (1.0 - g)}; }

  double discount = 0.99;
  double offset = 0.0;

  std::string_view name() const { return info.name; }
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

// ---- the built-ins, listed once ----
// Everything that chooses a built-in at run time (its spellings, the option help, the paper's and the
// public code's forms, the Python names, the loops of verify and audit) is derived from this variant
// and each alternative's static members. A new built-in is a struct above with `info`, `paper_form`
// and `public_code_form`, one PsiKind value and one entry here; builtin_order_matches and the visitors
// without a fallback (tabular/src/check_barrier.cpp, check_dataset.cpp) make a missing piece a
// compile error.
using BuiltinPsi = std::variant<Maximum, Smooth, Additive>;

namespace psi_detail {
template <class Variant>
struct builtin_infos;
template <class... P>
struct builtin_infos<std::variant<P...>> {
  static constexpr std::array<PsiInfo, sizeof...(P)> value{P::info...};
};

// The alternative's paper_form or public_code_form; exactly one index matches, since
// builtin_order_matches checks that kind i names the variant's alternative i.
template <bool public_code, std::size_t... I>
BuiltinPsi make_form(PsiKind kind, double gamma, std::index_sequence<I...>) {
  BuiltinPsi out;
  const auto make = [&]<std::size_t J>(std::integral_constant<std::size_t, J>) {
    using P = std::variant_alternative_t<J, BuiltinPsi>;
    if constexpr (public_code) {
      out = P::public_code_form(gamma);
    } else {
      out = P::paper_form(gamma);
    }
    return true;
  };
  ((std::size_t(kind) == I && make(std::integral_constant<std::size_t, I>{})) || ...);
  return out;
}
}  // namespace psi_detail

// Every built-in, in the variant's order.
inline constexpr auto builtin_psis = psi_detail::builtin_infos<BuiltinPsi>::value;

constexpr bool builtin_order_matches() {
  for (std::size_t i = 0; i < builtin_psis.size(); ++i)
    if (std::size_t(builtin_psis[i].kind) != i) return false;
  return true;
}
static_assert(builtin_order_matches(), "PsiKind's values must follow BuiltinPsi's alternatives");

// The same list as kinds, for loops over every built-in.
inline constexpr auto builtin_psi_kinds = [] {
  std::array<PsiKind, builtin_psis.size()> kinds{};
  for (std::size_t i = 0; i < kinds.size(); ++i) kinds[i] = builtin_psis[i].kind;
  return kinds;
}();

inline const PsiInfo& psi_info(PsiKind kind) { return builtin_psis.at(std::size_t(kind)); }

inline std::string_view to_string(PsiKind kind) { return psi_info(kind).name; }

inline std::optional<PsiKind> parse_psi_kind(std::string_view text) {
  for (const PsiInfo& info : builtin_psis)
    if (text == info.name || (!info.alias.empty() && text == info.alias)) return info.kind;
  return std::nullopt;
}

// The spellings parse_psi_kind accepts, for messages and option help: "maximum (max), smooth, ...".
inline std::string psi_spellings() {
  std::string out;
  for (const PsiInfo& info : builtin_psis) {
    if (!out.empty()) out += ", ";
    out += info.name;
    if (!info.alias.empty()) out += " (" + std::string(info.alias) + ")";
  }
  return out;
}

// The names alone, in order ("maximum, smooth, additive").
inline std::vector<std::string> builtin_psi_names() {
  std::vector<std::string> names;
  for (const PsiInfo& info : builtin_psis) names.emplace_back(info.name);
  return names;
}

// One line per built-in for option help: "smooth (Eq. 9): (1-g) h + g max(h, v)".
inline std::string psi_help() {
  std::string out;
  for (const PsiInfo& info : builtin_psis) {
    if (!out.empty()) out += "; ";
    out += std::string(info.name) + " (" + std::string(info.equation) + "): " + std::string(info.formula);
  }
  return out;
}

inline BuiltinPsi make_builtin_psi(PsiKind kind, double gamma) {
  return psi_detail::make_form<false>(kind, gamma, std::make_index_sequence<builtin_psis.size()>{});
}

inline BuiltinPsi make_public_code_psi(PsiKind kind, double gamma) {
  return psi_detail::make_form<true>(kind, gamma, std::make_index_sequence<builtin_psis.size()>{});
}

// The built-ins' variant with further alternatives after them (the checks add a user's ScalarPsi).
template <class Variant, class... More>
struct variant_with;
template <class... P, class... More>
struct variant_with<std::variant<P...>, More...> {
  using type = std::variant<P..., More...>;
};
template <class... More>
using BuiltinPsiOr = typename variant_with<BuiltinPsi, More...>::type;

}  // namespace gdcbf
