// The double integrator (envs/double_integrator_dynamics.hpp) as a finite MDP on a grid of cells that
// is a sound inner abstraction: every state of a cell in its greatest invariant safe set can be kept
// safe for ever by the real, continuous-state system (proofs/double-integrator-abstraction.md).
//   successors of (cell, u): every cell the exact image f_u(cell) overlaps with positive area, and the
//     absorbing unsafe state `out` where any part of the image leaves the grid;
//   cost of a cell: 1 where any point of the closed cell has |p| > position_limit.
// The geometry is decided in exact rational arithmetic on the parameters as given (doubles), so no
// rounding can drop a successor.
#pragma once

#include "gdcbf/envs/double_integrator_dynamics.hpp"
#include "gdcbf/tabular/model.hpp"

#include <cstdint>
#include <vector>

namespace gdcbf::tabular {

// Cells over p in [-p_range, p_range] and v in [-v_range, v_range]; actions u in {-F, 0, F} (brake,
// coast, push) for F = dynamics.max_force. State names are "ip,iv"; state index iv * p_cells + ip,
// then `out`.
struct DoubleIntegratorGridSpec {
  std::uint32_t p_cells = 81, v_cells = 81;
  double p_range = 1.2, v_range = 1.6;
  envs::DoubleIntegratorDynamics dynamics{};
  double gamma = 0.99;

  double p_width() const { return 2 * p_range / p_cells; }
  double v_width() const { return 2 * v_range / v_cells; }
  double force(int action) const { return (action - 1) * dynamics.max_force; }  // action 0, 1, 2
};

// Where one action takes one cell: the cells its image overlaps with positive area, and whether any part
// of the image leaves the grid.
struct CellImage {
  std::vector<std::uint32_t> cells;  // state indices iv * p_cells + ip, ascending
  bool leaves_grid = false;
};

// The abstraction's geometry, precomputed per action and velocity row (the map is a shear plus a
// shift, so every cell of a row has the same successor offsets).
class DoubleIntegratorAbstraction {
 public:
  explicit DoubleIntegratorAbstraction(const DoubleIntegratorGridSpec& spec);  // throws InputError on a bad spec

  const DoubleIntegratorGridSpec& spec() const { return spec_; }
  CellImage image(std::uint32_t ip, std::uint32_t iv, int action) const;
  bool violates(std::uint32_t ip) const { return violating_column_[ip] != 0; }  // some |p| > limit in the closed cell

 private:
  struct Offsets {
    int d;               // row offset
    long e_low, e_high;  // column offsets e_low..e_high
  };
  DoubleIntegratorGridSpec spec_;
  std::vector<std::vector<Offsets>> offsets_;  // [action * v_cells + iv]
  std::vector<std::uint8_t> violating_column_;
};

Model double_integrator_grid(const DoubleIntegratorGridSpec& spec);

}  // namespace gdcbf::tabular
