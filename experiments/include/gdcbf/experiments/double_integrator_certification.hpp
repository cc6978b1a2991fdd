// DoubleIntegrator as a CertificationDomain: the cells and sound successors of the exact engine's
// abstraction (tabular/double_integrator_grid.hpp), the safety policy's candidates brake, coast and push
// (-F, 0, F), and observation boxes that hold (p, v) and the moving target (p*, dp*/dt) at every phase:
// the target's phase theta = 2 pi t / T + phase_0 is split into `phases` arcs, each bounded exactly.
#pragma once

#include "gdcbf/envs/double_integrator.hpp"
#include "gdcbf/experiments/certify.hpp"
#include "gdcbf/tabular/double_integrator_grid.hpp"

namespace gdcbf::experiments {

class DoubleIntegratorDomain final : public CertificationDomain {
 public:
  // The grid spans p in +-1.2 limit and v in +-1.6 sqrt(force limit), as the learnt-vs-exact comparison.
  DoubleIntegratorDomain(const envs::DoubleIntegratorParams& params, std::uint32_t p_cells, std::uint32_t v_cells,
                         int phases = 8);

  std::size_t cells() const override { return std::size_t(spec_.p_cells) * spec_.v_cells; }
  const Eigen::MatrixXf& candidate_actions() const override { return candidates_; }
  void successors(std::size_t cell, std::size_t action, std::vector<std::uint32_t>& out, bool& leaves) const override;
  bool violates(std::size_t cell) const override;
  void observation_boxes(std::size_t cell, int split, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) const override;
  void claim_observations(std::size_t cell, Eigen::MatrixXd& observations) const override;
  void cell_box(std::size_t cell, std::vector<double>& lo, std::vector<double>& hi) const override;
  std::vector<std::string> axis_names() const override { return {"p", "v"}; }
  bool has_truth() const override { return true; }
  // The cell's centre in the continuous system's largest safe set (the closed form).
  bool exact_safe(std::size_t cell) const override;
  // Even full braking, which makes every future sampled position as small as any force sequence can,
  // passes the limit at some step from every state of the cell (and the same on the other side).
  bool certainly_doomed(std::size_t cell) const override;

  const tabular::DoubleIntegratorGridSpec& spec() const { return spec_; }
  const envs::DoubleIntegratorParams& params() const { return params_; }

 private:
  envs::DoubleIntegratorParams params_;
  tabular::DoubleIntegratorGridSpec spec_;
  tabular::DoubleIntegratorAbstraction abstraction_;
  int phases_;
  Eigen::MatrixXf candidates_;
};

}  // namespace gdcbf::experiments
