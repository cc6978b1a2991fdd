// The learnt safe set of DoubleIntegrator against the exact one: on a grid over the (p, v) plane, a
// state is learnt-safe when some action on a grid of forces has Q_h(s, u) <= 0 (the target part of the
// observation fixed), and exact-safe by the closed form. Their intersection over union is the measure.
#pragma once

#include "gdcbf/neural/policy.hpp"

#include <vector>

namespace gdcbf::neural::tasks {

struct SafeSetComparison {
  int p_cells = 0, v_cells = 0;
  double p_low = -1.2, p_high = 1.2, v_low = -1.6, v_high = 1.6;
  std::vector<std::uint8_t> learnt, exact;  // v-major: index = iv * p_cells + ip
  std::vector<float> min_q_h;               // min over the forces of Q_h
  double iou = 0;
  std::size_t learnt_cells = 0, exact_cells = 0, both = 0;
};

// `target` and `target_velocity` fill the observation's target entries; `forces` actions in [-1, 1].
SafeSetComparison compare_double_integrator_safe_set(Policy& policy, int p_cells = 61, int v_cells = 61, int forces = 21,
                                                     double target = 0.0, double target_velocity = 0.0);

}  // namespace gdcbf::neural::tasks
