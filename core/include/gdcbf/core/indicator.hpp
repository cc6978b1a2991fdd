// The safety indicator h(c): -1 where the cost is 0, M c where it is positive
// (M = cost scale). Costs are non-negative; validating that is the reader's job, not this function's.
#pragma once

#include "gdcbf/core/elementwise.hpp"

namespace gdcbf {

struct SafetyIndicator {
  double cost_scale = 1.0;

  template <class C>
  auto operator()(const C& cost) const {
    using S = ew::scalar_t<C>;
    return ew::select(cost > S(0), S(cost_scale) * cost, S(-1));
  }
};

}  // namespace gdcbf
