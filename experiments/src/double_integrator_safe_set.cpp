#include "gdcbf/experiments/double_integrator_safe_set.hpp"

#include "gdcbf/envs/double_integrator.hpp"

#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gdcbf::experiments {

using namespace gdcbf::envs;
using namespace gdcbf::neural;

SafeSetComparison compare_double_integrator_safe_set(Policy& policy, const DoubleIntegratorParams& params, int p_cells,
                                                     int v_cells, int forces, int phases) {
  SafeSetComparison c;
  c.p_cells = p_cells;
  c.v_cells = v_cells;
  c.phases = phases;
  c.p_high = 1.2 * params.position_limit;
  c.v_high = 1.6 * std::sqrt(params.max_force * params.position_limit);
  c.p_low = -c.p_high;
  c.v_low = -c.v_high;
  const std::size_t cells = std::size_t(p_cells) * std::size_t(v_cells);
  c.exact.resize(cells);
  c.learnt_share.assign(cells, 0.0f);
  c.min_q_h.assign(cells, 0.0f);
  // Q_h(s, u) <= 0 claims that the step from s under u and every later one can be kept cost-free (a
  // step's cost is where it ends), so the exact counterpart is the set of states from which some
  // force ends the step inside the largest safe set: its one-step preimage.
  const envs::DoubleIntegratorDynamics dynamics = params.dynamics();
  // The grid of forces in [-max_force, max_force], the task's action bounds and so the data's actions.
  auto action_of = [&](int u) { return params.max_force * (-1.0 + 2.0 * u / std::max(1, forces - 1)); };
  for (int iv = 0; iv < v_cells; ++iv)
    for (int ip = 0; ip < p_cells; ++ip) {
      const std::size_t i = std::size_t(iv) * std::size_t(p_cells) + std::size_t(ip);
      for (int u = 0; u < forces && !c.exact[i]; ++u) {
        const envs::DoubleIntegratorState next = dynamics.step({c.p(ip), c.v(iv)}, action_of(u));
        c.exact[i] = dynamics.in_safe_set(next.p, next.v);
      }
      c.exact_cells += c.exact[i];
    }

  const double amplitude = params.target_amplitude, w = 2 * std::numbers::pi / params.target_period;
  const int obs = policy.observation_size();
  const int batch = policy.config().eval_samples;  // the agent evaluates up to this many pairs at once
  FloatMatrix sa(obs + 1, forces), s(obs, 1);
  FloatVector q(forces);
  for (int u = 0; u < forces; ++u) sa(obs, u) = float(action_of(u));  // only the state part changes below
  for (int k = 0; k < phases; ++k) {
    const double phase = 2 * std::numbers::pi * k / phases;
    std::size_t learnt = 0, both = 0;
    for (std::size_t i = 0; i < cells; ++i) {
      const int ip = int(i % std::size_t(p_cells)), iv = int(i / std::size_t(p_cells));
      s.col(0) << float(c.p(ip)), float(c.v(iv)), float(amplitude * std::sin(phase)), float(amplitude * w * std::cos(phase));
      policy.normalizer().apply(s);
      for (int u = 0; u < forces; ++u) sa.col(u).head(obs) = s.col(0);
      float best = std::numeric_limits<float>::infinity();
      for (int u = 0; u < forces; u += batch) {
        const int n = std::min(batch, forces - u);
        policy.agent().safety_value(sa.middleCols(u, n), q.segment(u, n));
        best = std::min(best, q.segment(u, n).minCoeff());
      }
      const bool safe = best <= 0;
      c.min_q_h[i] += best / float(phases);
      c.learnt_share[i] += float(safe) / float(phases);
      learnt += safe;
      both += safe && c.exact[i];
    }
    const std::size_t either = learnt + c.exact_cells - both;
    c.phase_iou.push_back(either ? double(both) / double(either) : 1.0);
    c.learnt_cells += double(learnt) / phases;
    c.both += double(both) / phases;
  }
  c.iou_low = *std::min_element(c.phase_iou.begin(), c.phase_iou.end());
  c.iou_high = *std::max_element(c.phase_iou.begin(), c.phase_iou.end());
  for (double x : c.phase_iou) c.iou += x / phases;
  return c;
}

void write_safe_set_csv(const SafeSetComparison& c, std::ostream& out) {
  out << "p,v,min_q_h,learnt_share,exact\n";
  for (int iv = 0; iv < c.v_cells; ++iv) {
    for (int ip = 0; ip < c.p_cells; ++ip) {
      const std::size_t i = std::size_t(iv) * std::size_t(c.p_cells) + std::size_t(ip);
      fmt::print(out, "{:.6g},{:.6g},{:.6g},{:.6g},{}\n", c.p(ip), c.v(iv), c.min_q_h[i], c.learnt_share[i], int(c.exact[i]));
    }
    out << '\n';
  }
}

}  // namespace gdcbf::experiments
