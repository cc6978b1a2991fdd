// The learnt safe set of DoubleIntegrator against the exact one. On a grid over the (p, v) plane a state
// is learnt-safe when some force on a grid of forces has Q_h(s, u) <= 0, and exact-safe when one of
// those forces ends the step inside the closed-form largest safe set (a step's cost is where it ends,
// so this one-step preimage is what Q_h(s, u) <= 0 claims). The observation also holds the moving target (p*, dp*/dt), which the true safe set ignores but
// a learnt critic need not: the comparison is made at `phases` evenly spaced target phases, and the
// measure is the mean of their intersections over union (with the worst and best phase beside it).
#pragma once

#include "gdcbf/neural/policy.hpp"
#include "gdcbf/envs/double_integrator.hpp"

#include <ostream>
#include <vector>

namespace gdcbf::experiments {

using envs::DoubleIntegratorParams;
using neural::Policy;

struct SafeSetComparison {
  int p_cells = 0, v_cells = 0, phases = 0;
  double p_low = -1.2, p_high = 1.2, v_low = -1.6, v_high = 1.6;
  std::vector<std::uint8_t> exact;    // v-major: index = iv * p_cells + ip
  std::vector<float> learnt_share;    // share of the phases at which the cell is learnt-safe
  std::vector<float> min_q_h;         // min over the forces of Q_h, averaged over the phases
  std::vector<double> phase_iou;      // one per phase
  double iou = 0, iou_low = 0, iou_high = 0;  // mean, min and max over the phases
  std::size_t exact_cells = 0;
  double learnt_cells = 0, both = 0;  // per phase, averaged

  double p(int ip) const { return p_low + (p_high - p_low) * (ip + 0.5) / p_cells; }
  double v(int iv) const { return v_low + (v_high - v_low) * (iv + 0.5) / v_cells; }
};

// `params` are the task's the run was trained and is evaluated on: its dynamics give the exact set,
// its target the observations. The grid spans p in +-1.2 limit, v in +-1.6 sqrt(force limit) (the
// published +-1.2, +-1.6 for the unit task).
SafeSetComparison compare_double_integrator_safe_set(Policy& policy, const DoubleIntegratorParams& params, int p_cells = 61,
                                                     int v_cells = 61, int forces = 21, int phases = 8);

// CSV with a header: p, v, min_q_h (phase mean), learnt_share, exact (0/1); rows v-major, a blank line
// after each v row (gnuplot's grid format).
void write_safe_set_csv(const SafeSetComparison& c, std::ostream& out);

}  // namespace gdcbf::experiments
