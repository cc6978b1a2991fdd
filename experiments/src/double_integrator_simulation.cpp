#include "gdcbf/experiments/double_integrator_simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace gdcbf::experiments {

SimulationCheck simulate_certified(const DoubleIntegratorDomain& domain, const SafetyCritic& critic, const CellVerdicts& verdicts,
                                   std::size_t starts, std::size_t steps, std::uint64_t seed, double tie_margin) {
  std::vector<std::size_t> certified;
  for (std::size_t cell = 0; cell < domain.plane_cells() && cell < verdicts.certified.size(); ++cell)
    if (verdicts.certified[cell]) certified.push_back(cell);
  if (certified.empty() && verdicts.piece_lo.empty()) throw std::invalid_argument("simulate: no certified cell to start from");
  if (starts == 0) throw std::invalid_argument("simulate: starts must be at least 1");
  const envs::DoubleIntegratorParams& params = domain.params();
  const envs::DoubleIntegratorDynamics dynamics = params.dynamics();
  const double w = 2 * std::numbers::pi / params.target_period;
  std::mt19937_64 rng(seed);
  // Without subdivision, a certified cell uniformly; with it, a certified cell or piece by its area.
  std::vector<double> area;
  std::vector<double> lo, hi;
  for (const std::size_t cell : certified) {
    domain.cell_box(cell, lo, hi);
    area.push_back((hi[0] - lo[0]) * (hi[1] - lo[1]));
  }
  for (std::size_t i = 0; i < verdicts.piece_lo.size(); ++i)
    area.push_back((verdicts.piece_hi[i][0] - verdicts.piece_lo[i][0]) * (verdicts.piece_hi[i][1] - verdicts.piece_lo[i][1]));
  std::uniform_int_distribution<std::size_t> pick(0, certified.empty() ? 0 : certified.size() - 1);
  std::discrete_distribution<std::size_t> pick_by_area(area.begin(), area.end());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr std::size_t batch = 4000;
  SafetyPolicy policy(critic, domain.candidate_actions(), int(batch), tie_margin);
  SimulationCheck r{starts, steps, 0, {}};
  std::vector<double> phase;
  std::vector<envs::DoubleIntegratorState> x;
  std::vector<std::uint8_t> alive;
  std::vector<int> actions;
  for (std::size_t first = 0; first < starts; first += batch) {
    const std::size_t n = std::min(batch, starts - first);
    x.resize(n);
    phase.resize(n);
    alive.assign(n, 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (verdicts.piece_lo.empty()) {
        domain.cell_box(certified[pick(rng)], lo, hi);
      } else if (const std::size_t c = pick_by_area(rng); c < certified.size()) {
        domain.cell_box(certified[c], lo, hi);
      } else {
        lo = verdicts.piece_lo[c - certified.size()];
        hi = verdicts.piece_hi[c - certified.size()];
      }
      x[i] = {lo[0] + unit(rng) * (hi[0] - lo[0]), lo[1] + unit(rng) * (hi[1] - lo[1])};
      phase[i] = 2 * std::numbers::pi * unit(rng);
    }
    Eigen::MatrixXd obs(4, Eigen::Index(n));
    for (std::size_t t = 0; t < steps; ++t) {
      for (std::size_t i = 0; i < n; ++i) {
        // The task's observation at step t of an episode whose target started at this phase.
        const double theta = w * double(t) * params.dt + phase[i];
        obs.col(Eigen::Index(i)) << x[i].p, x[i].v, params.target_amplitude * std::sin(theta),
            params.target_amplitude * w * std::cos(theta);
      }
      policy.choose(obs, actions);
      for (std::size_t i = 0; i < n; ++i) {
        if (!alive[i]) continue;
        x[i] = dynamics.step(x[i], double(domain.candidate_actions()(0, actions[i])));
        if (dynamics.violates(x[i].p)) {
          alive[i] = 0;
          if (r.violations++ == 0) r.first_violation = fmt::format("start {} step {}: p {} v {}", first + i, t + 1, x[i].p, x[i].v);
        }
      }
    }
  }
  return r;
}

}  // namespace gdcbf::experiments
