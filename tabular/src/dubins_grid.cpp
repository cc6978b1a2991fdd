#include "gdcbf/tabular/dubins_grid.hpp"

#include "gdcbf/core/arc_bounds.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/model_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gdcbf::tabular {

namespace {

// Every bound below is widened by this much: sin and cos in double are within an ulp or two of the
// truth, and the parameters' products within a few; 1e-12 covers them many times over at the room's
// scale (metres), and costs nothing a cell of 1e-3 m or more would notice.
constexpr double slack = 1e-12;

}  // namespace

DubinsAbstraction::DubinsAbstraction(const DubinsGridSpec& spec) : spec_(spec) {
  const envs::DubinsDynamics& d = spec.dynamics;
  const std::string where = "gen:dubins";
  if (spec.x_cells < 2 || spec.y_cells < 2) throw InputError(where, "cells", "at least 2 per axis");
  if (d.heading_bins < 3 || d.heading_bins > 4096) throw InputError(where, "bins", "3 to 4096 heading bins");
  if (!(d.speed > 0) || !(d.dt > 0) || !(d.room > 0) || !(d.pillar_radius >= 0) || !std::isfinite(d.speed * d.dt * d.room))
    throw InputError(where, "dynamics", "speed, dt and room must be positive and finite, the pillar's radius >= 0");
  violating_.resize(spec.plane_cells());
  for (std::size_t cell = 0; cell < spec.plane_cells(); ++cell) violating_[cell] = box_violates(cell_box(cell));
}

DubinsBox DubinsAbstraction::cell_box(std::size_t cell) const {
  const std::size_t plane = cell % spec_.plane_cells();
  const double ix = double(plane % spec_.x_cells), iy = double(plane / spec_.x_cells), room = spec_.dynamics.room;
  return {-room + ix * spec_.x_width(), -room + (ix + 1) * spec_.x_width(), -room + iy * spec_.y_width(),
          -room + (iy + 1) * spec_.y_width(), int(cell / spec_.plane_cells())};
}

DubinsBox DubinsAbstraction::step_box(const DubinsBox& box, int s) const {
  const envs::DubinsDynamics& d = spec_.dynamics;
  const int bins = d.heading_bins;
  const double bin = 2 * std::numbers::pi / bins;
  // Headings theta in [b, b + 1] bins move along the chord at phi = theta + s bin / 2.
  const double phi_lo = box.bin * bin + 0.5 * s * bin, phi_hi = (box.bin + 1) * bin + 0.5 * s * bin;
  double s_lo, s_hi, c_lo, c_hi;
  arc_sin_bounds(phi_lo, phi_hi, s_lo, s_hi);
  arc_sin_bounds(phi_lo + std::numbers::pi / 2, phi_hi + std::numbers::pi / 2, c_lo, c_hi);  // cos x = sin(x + pi/2)
  const double c = d.chord(s);
  const auto widen = [](double x) { return slack * (1 + std::abs(x)); };
  DubinsBox next{box.x_lo + c * c_lo, box.x_hi + c * c_hi, box.y_lo + c * s_lo, box.y_hi + c * s_hi, ((box.bin + s) % bins + bins) % bins};
  next.x_lo -= widen(next.x_lo);
  next.x_hi += widen(next.x_hi);
  next.y_lo -= widen(next.y_lo);
  next.y_hi += widen(next.y_hi);
  return next;
}

DubinsImage DubinsAbstraction::box_cells(const DubinsBox& box) const {
  DubinsImage r;
  const double room = spec_.dynamics.room;
  r.leaves_room = box.x_lo < -room || box.x_hi > room || box.y_lo < -room || box.y_hi > room;
  // Cell i is [-room + i w, -room + (i + 1) w]; a margin of 1e-9 cells on either side keeps the
  // division's rounding from dropping a cell the box touches.
  const auto range = [&](double lo, double hi, double w, std::uint32_t n, long& first, long& last) {
    first = std::max(0L, long(std::floor((lo + room) / w - 1e-9)));
    last = std::min(long(n) - 1, long(std::floor((hi + room) / w + 1e-9)));
  };
  long x0, x1, y0, y1;
  range(box.x_lo, box.x_hi, spec_.x_width(), spec_.x_cells, x0, x1);
  range(box.y_lo, box.y_hi, spec_.y_width(), spec_.y_cells, y0, y1);
  const std::size_t layer = std::size_t(box.bin) * spec_.plane_cells();
  for (long iy = y0; iy <= y1; ++iy)
    for (long ix = x0; ix <= x1; ++ix) r.cells.push_back(std::uint32_t(layer + std::size_t(iy) * spec_.x_cells + std::size_t(ix)));
  return r;
}

bool DubinsAbstraction::box_violates(const DubinsBox& box) const {
  const envs::DubinsDynamics& d = spec_.dynamics;
  if (box.x_lo < -d.room || box.x_hi > d.room || box.y_lo < -d.room || box.y_hi > d.room) return true;
  // The box's nearest point to the pillar's centre, and a margin for the squares' rounding.
  const double dx = std::clamp(d.pillar_x, box.x_lo, box.x_hi) - d.pillar_x, dy = std::clamp(d.pillar_y, box.y_lo, box.y_hi) - d.pillar_y;
  const double r = d.pillar_radius + slack * (1 + d.pillar_radius);
  return dx * dx + dy * dy < r * r;
}

Model dubins_grid(const DubinsGridSpec& g) {
  const DubinsAbstraction abstraction(g);
  const auto out = Index(g.cells());
  ModelBuilder b(fmt::format("dubins{}x{}x{}", g.x_cells, g.y_cells, g.dynamics.heading_bins), g.gamma);
  static constexpr const char* turn_names[] = {"right", "straight", "left"};
  for (std::size_t cell = 0; cell < g.cells(); ++cell) {
    const std::size_t plane = cell % g.plane_cells();
    b.add_state(fmt::format("{},{},{}", plane % g.x_cells, plane / g.x_cells, cell / g.plane_cells()), false);
    const double cost = abstraction.violates(cell) ? 1.0 : 0.0;
    for (int s = -1; s <= 1; ++s) {
      b.add_choice(turn_names[s + 1], 0.0, cost);
      // The environment picks the successor: the exact safe set reads only the support.
      const DubinsImage image = abstraction.image(cell, s);
      const double weight = 1.0 / double(image.cells.size() + image.leaves_room);
      for (const std::uint32_t c : image.cells) b.add_successor(c, weight);
      if (image.leaves_room) b.add_successor(out, weight);
    }
  }
  b.add_state("out", false);
  b.add_choice("stay", 0.0, 1.0);
  b.add_successor(out, 1.0);
  return b.finish("gen:dubins");
}

std::vector<std::uint8_t> dubins_sampled_kernel(const envs::DubinsDynamics& d, std::uint32_t points_x, std::uint32_t points_y) {
  const int bins = d.heading_bins;
  const std::size_t plane = std::size_t(points_x) * points_y, n = plane * std::size_t(bins);
  const double wx = 2 * d.room / points_x, wy = 2 * d.room / points_y, bin = 2 * std::numbers::pi / bins;
  const auto centre = [&](std::size_t i, std::uint32_t count, double w) { return -d.room + (double(i % count) + 0.5) * w; };
  const auto nearest = [&](double x, double w, std::uint32_t count) {
    return std::size_t(std::clamp(long(std::floor((x + d.room) / w)), 0L, long(count) - 1));
  };
  // Successor point per (point, turn), or n where the step ends unsafe.
  std::vector<std::size_t> next(3 * n);
  std::vector<std::uint8_t> viable(n);
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t b = p / plane, q = p % plane;
    const envs::DubinsState at{centre(q, points_x, wx), centre(q / points_x, points_y, wy), (double(b) + 0.5) * bin};
    viable[p] = !d.violates(at.x, at.y);
    for (int s = -1; s <= 1; ++s) {
      const envs::DubinsState to = d.step(at, s);
      const std::size_t to_bin = std::size_t(((long(b) + s) % bins + bins) % bins);
      next[3 * p + std::size_t(s + 1)] = d.violates(to.x, to.y) ? n
                                                                  : to_bin * plane + nearest(to.y, wy, points_y) * points_x + nearest(to.x, wx, points_x);
    }
  }
  // The greatest fixed point: drop points with no turn to a viable point until none is dropped.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t p = 0; p < n; ++p) {
      if (!viable[p]) continue;
      bool keeps = false;
      for (int a = 0; a < 3 && !keeps; ++a) keeps = next[3 * p + std::size_t(a)] < n && viable[next[3 * p + std::size_t(a)]];
      if (!keeps) viable[p] = 0, changed = true;
    }
  }
  return viable;
}

}  // namespace gdcbf::tabular
