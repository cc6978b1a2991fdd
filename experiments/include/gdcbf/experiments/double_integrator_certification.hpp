// DoubleIntegrator as a CertificationDomain: the cells and sound successors of the exact engine's
// abstraction (tabular/double_integrator_grid.hpp), the safety policy's candidates brake, coast and push
// (-F, 0, F), and observation boxes that hold (p, v) and the moving target (p*, dp*/dt).
// The target's phase theta = 2 pi t / T + phase_0 either is anything at every step (one phase range,
// split into `arcs` for the bounds), or is tracked: when the period is a whole number B of control
// steps, theta advances by exactly one of B equal bins per step, so cells are (p, v, bin) and a cell's
// successors lie in the next bin. Tracking knows the policy's choice per bin instead of over all phases.
#pragma once

#include "gdcbf/envs/double_integrator.hpp"
#include "gdcbf/experiments/certify.hpp"
#include "gdcbf/tabular/double_integrator_grid.hpp"

namespace gdcbf::experiments {

class DoubleIntegratorDomain final : public CertificationDomain {
 public:
  // The grid spans p in +-1.2 limit and v in +-1.6 sqrt(force limit), as the learnt-vs-exact comparison.
  // track_phase: throws std::invalid_argument unless target_period / dt is a whole number.
  DoubleIntegratorDomain(const envs::DoubleIntegratorParams& params, std::uint32_t p_cells, std::uint32_t v_cells,
                         int arcs = 8, bool track_phase = false);

  std::size_t cells() const override { return plane_cells() * std::size_t(bins_); }
  std::size_t plane_cells() const override { return std::size_t(spec_.p_cells) * spec_.v_cells; }
  std::size_t plane_cell(std::size_t cell) const override { return cell % plane_cells(); }
  int phase_bins() const override { return bins_; }
  const Eigen::MatrixXf& candidate_actions() const override { return candidates_; }
  void successors(std::size_t cell, std::size_t action, std::vector<std::uint32_t>& out, bool& leaves) const override;
  bool violates(std::size_t cell) const override;
  StateBox cell_state_box(std::size_t cell) const override;
  void box_observations(const StateBox& box, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) const override;
  void claim_observations(std::size_t cell, Eigen::MatrixXd& observations) const override;
  void sample_observations(const StateBox& box, int count, std::mt19937_64& rng, Eigen::MatrixXd& observations) const override;
  bool steps_boxes() const override { return true; }
  StateBox step_box(const StateBox& box, std::size_t action) const override;
  bool box_may_violate(const StateBox& box) const override;
  void box_cells(const StateBox& box, std::vector<std::uint32_t>& out, bool& leaves) const override;
  void cell_box(std::size_t cell, std::vector<double>& lo, std::vector<double>& hi) const override;
  std::vector<std::string> axis_names() const override { return {"p", "v"}; }
  bool has_truth() const override { return true; }
  // The plane cell's centre in the continuous system's largest safe set (the closed form).
  bool exact_safe(std::size_t cell) const override;
  // Even full braking, which makes every future sampled position as small as any force sequence can,
  // passes the limit at some step from every state of the cell (and the same on the other side).
  bool certainly_doomed(std::size_t cell) const override;
  // Twice the cells along p and v over the same ranges (the same phase tracking and arcs): the new cells'
  // edges are the old ones' where they meet, since the widths halve exactly in binary arithmetic.
  Subdivision subdivided() const override;

  const tabular::DoubleIntegratorGridSpec& spec() const { return spec_; }
  const envs::DoubleIntegratorParams& params() const { return params_; }

 private:
  envs::DoubleIntegratorParams params_;
  tabular::DoubleIntegratorGridSpec spec_;
  tabular::DoubleIntegratorAbstraction abstraction_;
  int arcs_, bins_;
  bool track_phase_;
  Eigen::MatrixXf candidates_;

  // The phase range [theta_lo, theta_hi] of a layer (phase bin).
  void phase_range(std::size_t layer, double& lo, double& hi) const;
};

}  // namespace gdcbf::experiments
