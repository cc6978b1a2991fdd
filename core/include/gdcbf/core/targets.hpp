// Reward critic targets, side by side: the standard target r + g V_r(s'), which lets reward flow
// through unsafe transitions, and the safety-aware target of Eq. 12, which replaces it where
// Q_h(s,a) > 0 by r_min / (1-g) - Q_h(s,a), below every achievable safe value.
// Terminal transitions: pass V_r(s') already multiplied by (1 - terminal).
#pragma once

#include "gdcbf/core/elementwise.hpp"

#include <string_view>

namespace gdcbf {

// Which target the reward critic learns: Eq. 12 (safety_aware); the standard r + g V_r(s'), which lets
// reward flow through unsafe transitions (IQL); or the standard one with the safety critic used only to
// choose actions (extraction_only, FISOR-style). The critic's target is Eq. 12 only for the first.
enum class RewardTargetMode { safety_aware, standard, extraction_only };

inline std::string_view to_string(RewardTargetMode v) {
  switch (v) {
    case RewardTargetMode::safety_aware: return "safety-aware";
    case RewardTargetMode::standard: return "standard";
    case RewardTargetMode::extraction_only: return "extraction-only";
  }
  return "?";
}

struct RewardTargets {
  double gamma = 0.99;
  double r_min = 0.0;  // the smallest reward in the whole dataset

  // The value of receiving r_min forever: a lower bound of every value when rewards are >= r_min.
  double value_floor() const { return r_min / (1.0 - gamma); }

  template <class R, class V>
  auto standard(const R& r, const V& v_r_next) const {
    using S = ew::scalar_t<V>;
    return r + S(gamma) * v_r_next;
  }

  // Eq. 12.
  template <class R, class V, class Q>
  auto safety_aware(const R& r, const V& v_r_next, const Q& q_h) const {
    using S = ew::scalar_t<Q>;
    return ew::select(q_h <= S(0), r + S(gamma) * v_r_next, S(value_floor()) - q_h);
  }
};

}  // namespace gdcbf
