// The Dubins car of envs/dubins_dynamics.hpp as a finite MDP on a grid of cells (x, y, heading bin)
// that is a sound inner abstraction: every state of a cell in its greatest invariant safe set can be
// kept safe for ever by the real, continuous-state car (proofs/dubins-abstraction.md).
//   successors of (cell, s): every cell of heading bin b + s that meets the box bounding the cell's
//     exact image (the heading bins turn exactly, one bin per step, since omega dt = 2 pi / bins), and
//     the absorbing unsafe state `out` where that box leaves the room;
//   cost of a cell: 1 where any point of the closed cell lies inside the pillar's open disc.
// Beside it, dubins_sampled_kernel: the same system's viability kernel computed another way, on points
// with the exact point dynamics and nearest-point projection, to compare the engine's set with.
#pragma once

#include "gdcbf/envs/dubins_dynamics.hpp"
#include "gdcbf/tabular/model.hpp"

#include <cstdint>
#include <vector>

namespace gdcbf::tabular {

// Cells over the room [-room, room]^2 (x_cells x y_cells) times the dynamics' heading bins; actions
// right, straight, left (s = -1, 0, 1). Cell index ix + x_cells * (iy + y_cells * bin), then `out`.
struct DubinsGridSpec {
  std::uint32_t x_cells = 64, y_cells = 64;
  envs::DubinsDynamics dynamics{};
  double gamma = 0.99;

  double x_width() const { return 2 * dynamics.room / x_cells; }
  double y_width() const { return 2 * dynamics.room / y_cells; }
  std::size_t plane_cells() const { return std::size_t(x_cells) * y_cells; }
  std::size_t cells() const { return plane_cells() * std::size_t(dynamics.heading_bins); }
};

struct DubinsImage {
  std::vector<std::uint32_t> cells;  // ascending
  bool leaves_room = false;
};

// A box of states in one heading bin, in room coordinates.
struct DubinsBox {
  double x_lo, x_hi, y_lo, y_hi;
  int bin;
};

class DubinsAbstraction {
 public:
  explicit DubinsAbstraction(const DubinsGridSpec& spec);  // throws InputError on a bad spec

  const DubinsGridSpec& spec() const { return spec_; }
  DubinsBox cell_box(std::size_t cell) const;
  // A box holding every state one step of turn direction s takes a state of `box` to (next bin).
  DubinsBox step_box(const DubinsBox& box, int s) const;
  // The cells of the box's bin its closed box meets, and whether it reaches outside the room.
  DubinsImage box_cells(const DubinsBox& box) const;
  DubinsImage image(std::size_t cell, int s) const { return box_cells(step_box(cell_box(cell), s)); }
  // Some point of the closed box lies inside the pillar's open disc (or outside the room).
  bool box_violates(const DubinsBox& box) const;
  bool violates(std::size_t cell) const { return violating_[cell % spec_.plane_cells()] != 0; }

 private:
  DubinsGridSpec spec_;
  std::vector<std::uint8_t> violating_;  // per plane cell
};

Model dubins_grid(const DubinsGridSpec& spec);

// The viability kernel on points: (x, y) at the centres of a points_x x points_y grid over the room,
// headings at the bins' centres; a point is viable when it is safe and some turn takes it (by the
// exact step) to a point whose nearest grid point is viable. An estimate of the true safe set from an
// independent construction, not a bound in either direction. Per point, index as DubinsGridSpec's.
std::vector<std::uint8_t> dubins_sampled_kernel(const envs::DubinsDynamics& dynamics, std::uint32_t points_x,
                                                std::uint32_t points_y);

}  // namespace gdcbf::tabular
