// DubinsCar as a CertificationDomain: the cells and sound successors of the exact engine's abstraction
// (tabular/dubins_grid.hpp), the safety policy's candidates right, straight and left (a = -1, 0, 1),
// and observation boxes that hold (x, y, cos theta, sin theta). Verdicts are per cell of the whole
// state (x, y, heading bin: three axes, no layers), since where the car may go depends on where it
// points. The known truth is the exact engine's own greatest invariant set on the same grid, which
// holds every certified cell by construction: the certificate's share of it is the part of what the
// grid can prove at all that the learnt policy keeps.
#pragma once

#include "gdcbf/envs/dubins_car.hpp"
#include "gdcbf/experiments/certify.hpp"
#include "gdcbf/experiments/double_integrator_simulation.hpp"
#include "gdcbf/tabular/dubins_grid.hpp"

namespace gdcbf::experiments {

class DubinsDomain final : public CertificationDomain {
 public:
  // `arcs`: each heading bin's arc split this many ways for the bounds.
  DubinsDomain(const envs::DubinsCarParams& params, std::uint32_t x_cells, std::uint32_t y_cells, int arcs = 2);

  std::size_t cells() const override { return spec_.cells(); }
  int heading_bins() const { return spec_.dynamics.heading_bins; }
  const Eigen::MatrixXf& candidate_actions() const override { return candidates_; }
  void successors(std::size_t cell, std::size_t action, std::vector<std::uint32_t>& out, bool& leaves) const override;
  bool violates(std::size_t cell) const override { return abstraction_.violates(cell); }
  StateBox cell_state_box(std::size_t cell) const override;
  void box_observations(const StateBox& box, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) const override;
  void claim_observations(std::size_t cell, Eigen::MatrixXd& observations) const override;
  void sample_observations(const StateBox& box, int count, std::mt19937_64& rng, Eigen::MatrixXd& observations) const override;
  bool steps_boxes() const override { return true; }
  StateBox step_box(const StateBox& box, std::size_t action) const override;
  bool box_may_violate(const StateBox& box) const override;
  void box_cells(const StateBox& box, std::vector<std::uint32_t>& out, bool& leaves) const override;
  void cell_box(std::size_t plane_cell, std::vector<double>& lo, std::vector<double>& hi) const override;
  std::vector<std::string> axis_names() const override { return {"x", "y", "theta"}; }
  bool has_truth() const override { return true; }
  bool truth_depends_on_grid() const override { return true; }
  // The cell in the exact engine's greatest invariant set.
  bool exact_safe(std::size_t cell) const override { return exact_[cell] != 0; }
  Subdivision subdivided() const override;

  const envs::DubinsCarParams& params() const { return params_; }

 private:
  envs::DubinsCarParams params_;
  tabular::DubinsGridSpec spec_;
  tabular::DubinsAbstraction abstraction_;
  int arcs_;
  Eigen::MatrixXf candidates_;
  std::vector<std::uint8_t> exact_;
};

// The certificate's check on the real dynamics: random states of the certified cells (and pieces),
// run under the float32 safety policy with the task's own step.
SimulationCheck simulate_dubins_certified(const DubinsDomain& domain, const SafetyCritic& critic, const CellVerdicts& verdicts,
                                          std::size_t starts, std::size_t steps, std::uint64_t seed, double tie_margin = 0);

}  // namespace gdcbf::experiments
