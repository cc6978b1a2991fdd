#include "gdcbf/neural/tasks/double_integrator_safe_set.hpp"

#include "gdcbf/neural/tasks/double_integrator.hpp"

#include <algorithm>
#include <limits>

namespace gdcbf::neural::tasks {

SafeSetComparison compare_double_integrator_safe_set(Policy& policy, int p_cells, int v_cells, int forces, double target,
                                                     double target_velocity) {
  SafeSetComparison c;
  c.p_cells = p_cells;
  c.v_cells = v_cells;
  const int obs = policy.observation_size();
  FloatMatrix sa(obs + 1, forces), s(obs, 1);
  FloatVector q(forces);
  for (int iv = 0; iv < v_cells; ++iv) {
    for (int ip = 0; ip < p_cells; ++ip) {
      const double p = c.p_low + (c.p_high - c.p_low) * (ip + 0.5) / p_cells;
      const double v = c.v_low + (c.v_high - c.v_low) * (iv + 0.5) / v_cells;
      s.col(0) << float(p), float(v), float(target), float(target_velocity);
      policy.normalizer().apply(s);
      for (int k = 0; k < forces; ++k) {
        sa.col(k).head(obs) = s.col(0);
        sa(obs, k) = float(-1.0 + 2.0 * k / std::max(1, forces - 1));
      }
      // The agent evaluates up to its batch size at once.
      float best = std::numeric_limits<float>::infinity();
      const int batch = policy.config().eval_samples;
      for (int k = 0; k < forces; k += batch) {
        const int n = std::min(batch, forces - k);
        policy.agent().safety_value(sa.middleCols(k, n), q.segment(k, n));
        best = std::min(best, q.segment(k, n).minCoeff());
      }
      const bool learnt = best <= 0, exact = DoubleIntegrator::in_safe_set(p, v);
      c.learnt.push_back(learnt);
      c.exact.push_back(exact);
      c.min_q_h.push_back(best);
      c.learnt_cells += learnt;
      c.exact_cells += exact;
      c.both += learnt && exact;
    }
  }
  const std::size_t either = c.learnt_cells + c.exact_cells - c.both;
  c.iou = either ? double(c.both) / double(either) : 1.0;
  return c;
}

}  // namespace gdcbf::neural::tasks
