// What a terminal transition means, once for both engines: after it nothing follows, so the pair's
// safety target is its own h (the value of a one-step trajectory, for every mixing function) and the
// reward target is r alone (the successor's value counts 0). The exact engine applies it to a choice
// without successors (a terminal pair of a dataset-restricted model), the trainer to a transition
// flagged terminal.
//
// Why h and not Psi(h, h): Psi(h, h) is what the trainer once used, and it is a different number:
// max(-1, -g) = -g for the maximum, (1 + g) h for the additive. The Bellman operator of a finite
// trajectory s_0 .. s_T stops at s_T with Q = h(s_T, a_T); B Q = Psi(h, V(s')) only holds where an s'
// follows. Every fixed point of proofs/ that involves terminals (A.4's dataset iterates) uses this rule.
#pragma once

#include "gdcbf/core/elementwise.hpp"

namespace gdcbf {

// The safety value of a pair after which nothing follows.
template <class H>
const H& terminal_safety_value(const H& h) {
  return h;
}

// Safety target of a pair: Psi(h, v_next) where the episode goes on, h where it ends. `continues` is a
// bool for scalars, a boolean array expression (e.g. `not_done > 0.5f`) for batches; v_next is not
// read where the episode ends, so it may hold anything there (a network's extrapolation, NaN).
template <class P, class H, class V, class C>
auto safety_target(const P& psi, const H& h, const V& v_next, const C& continues) {
  return ew::select(continues, psi(h, v_next), terminal_safety_value(h));
}

// The successor's reward value as a reward target sees it: v_next where the episode goes on, 0 where
// it ends (so r + g * value is r). A choice without successors in the exact engine sums no successor
// value, which is the same 0.
template <class V, class C>
auto continuation_value(const V& v_next, const C& continues) {
  return ew::select(continues, v_next, ew::scalar_t<V>(0));
}

}  // namespace gdcbf
