// gen:dubins, the Dubins car's sound inner abstraction (proofs/dubins-abstraction.md), checked three
// ways: every exact step from random states of random cells lands in the cell's image; random states
// of the engine's safe cells, driven by a turn whose successors are all safe, never violate on the
// real dynamics; and the engine's set agrees with a viability kernel computed another way (points,
// exact point steps, nearest-point projection) on a finer grid.
#include "gdcbf/tabular/dubins_grid.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

using namespace gdcbf;
using namespace gdcbf::tabular;

namespace {

DubinsGridSpec grid(std::uint32_t cells) {
  DubinsGridSpec spec;
  spec.x_cells = spec.y_cells = cells;
  return spec;
}

// A uniformly random state of the closed cell (its heading in the cell's bin).
envs::DubinsState random_state(const DubinsAbstraction& abstraction, std::size_t cell, std::mt19937_64& rng) {
  const DubinsBox box = abstraction.cell_box(cell);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double bin = 2 * std::numbers::pi / abstraction.spec().dynamics.heading_bins;
  return {box.x_lo + unit(rng) * (box.x_hi - box.x_lo), box.y_lo + unit(rng) * (box.y_hi - box.y_lo), (box.bin + unit(rng)) * bin};
}

// The cell of a state (its heading wrapped to [0, 2 pi)).
std::size_t cell_of(const DubinsGridSpec& spec, const envs::DubinsState& q) {
  const double room = spec.dynamics.room, two_pi = 2 * std::numbers::pi;
  const auto ix = std::size_t(std::clamp(std::floor((q.x + room) / spec.x_width()), 0.0, double(spec.x_cells - 1)));
  const auto iy = std::size_t(std::clamp(std::floor((q.y + room) / spec.y_width()), 0.0, double(spec.y_cells - 1)));
  const double theta = q.theta - two_pi * std::floor(q.theta / two_pi);
  const auto b = std::size_t(std::min(double(spec.dynamics.heading_bins - 1), std::floor(theta / (two_pi / spec.dynamics.heading_bins))));
  return ix + spec.x_cells * (iy + spec.y_cells * b);
}

}  // namespace

TEST_CASE("every exact step from a random state of a cell lands in the cell's image (seed 41, 20000 cases)") {
  const DubinsGridSpec spec = grid(40);
  const DubinsAbstraction abstraction(spec);
  std::mt19937_64 rng(41);
  std::uniform_int_distribution<std::size_t> pick(0, spec.cells() - 1);
  int leaving = 0;
  for (int c = 0; c < 20000; ++c) {
    const std::size_t cell = pick(rng);
    const envs::DubinsState q = random_state(abstraction, cell, rng);
    for (int s = -1; s <= 1; ++s) {
      const envs::DubinsState next = spec.dynamics.step(q, s);
      const DubinsImage image = abstraction.image(cell, s);
      INFO("seed 41, case " << c << ": cell " << cell << ", turn " << s << ", from (" << q.x << ", " << q.y << ", " << q.theta
                            << ") to (" << next.x << ", " << next.y << ", " << next.theta << ")");
      const double room = spec.dynamics.room;
      if (std::abs(next.x) > room || std::abs(next.y) > room) {
        CHECK(image.leaves_room);
        ++leaving;
        continue;
      }
      const DubinsBox box = abstraction.step_box(abstraction.cell_box(cell), s);
      CHECK(next.x >= box.x_lo);
      CHECK(next.x <= box.x_hi);
      CHECK(next.y >= box.y_lo);
      CHECK(next.y <= box.y_hi);
      CHECK(std::binary_search(image.cells.begin(), image.cells.end(), std::uint32_t(cell_of(spec, next))));
    }
  }
  CHECK(leaving > 0);  // the walls were met
}

TEST_CASE("states of the engine's safe cells, turned so that every successor cell is safe, never violate (seed 43)") {
  const DubinsGridSpec spec = grid(48);
  const DubinsAbstraction abstraction(spec);
  const ExactSafeSet exact = compute_exact_safe_set(dubins_grid(spec));
  std::vector<std::size_t> safe;
  for (std::size_t cell = 0; cell < spec.cells(); ++cell)
    if (exact.safe_state[cell]) safe.push_back(cell);
  MESSAGE("gen:dubins:48x48 (32 heading bins): " << safe.size() << " of " << spec.cells() << " cells safe");
  REQUIRE(safe.size() > spec.cells() / 4);  // not vacuous
  // The pillar's cells and the cells a step from the wall heading into it are not safe.
  CHECK_FALSE(exact.safe_state[cell_of(spec, {0.0, 0.0, 0.0})]);
  CHECK_FALSE(exact.safe_state[cell_of(spec, {1.98, 0.0, 0.01})]);
  std::mt19937_64 rng(43);
  std::uniform_int_distribution<std::size_t> pick(0, safe.size() - 1);
  int violations = 0;
  for (int c = 0; c < 2000; ++c) {
    envs::DubinsState q = random_state(abstraction, safe[pick(rng)], rng);
    for (int t = 0; t < 300; ++t) {
      const std::size_t cell = cell_of(spec, q);
      REQUIRE_MESSAGE(exact.safe_state[cell], "seed 43, case " << c << ", step " << t << ": left the safe cells");
      int turn = 2;
      for (int s = -1; s <= 1 && turn == 2; ++s)  // the first turn the engine keeps safe
        if (exact.safe_choice[3 * cell + std::size_t(s + 1)]) turn = s;
      REQUIRE(turn != 2);
      q = spec.dynamics.step(q, turn);
      if (spec.dynamics.violates(q.x, q.y)) ++violations;
    }
  }
  CHECK(violations == 0);
}

TEST_CASE("the engine's safe set agrees with a viability kernel computed on points, and closer on a finer grid") {
  // The kernel (exact point steps, nearest-point projection, 4 points a cell side) is an estimate, so
  // the engine's sound set may only exceed it at the kernel's own resolution; the agreement (IoU of
  // the cells' centres) must rise as the engine's grid is refined.
  double previous_iou = 0;
  for (const std::uint32_t cells : {48u, 64u, 96u}) {
    const DubinsGridSpec spec = grid(cells);
    const ExactSafeSet exact = compute_exact_safe_set(dubins_grid(spec));
    const std::uint32_t points = 4 * cells;
    const std::vector<std::uint8_t> kernel = dubins_sampled_kernel(spec.dynamics, points, points);
    std::size_t both = 0, either = 0, engine_only = 0, engine = 0;
    for (std::size_t cell = 0; cell < spec.cells(); ++cell) {
      const std::size_t plane = cell % spec.plane_cells(), b = cell / spec.plane_cells();
      // The kernel point nearest the cell's centre (the cell spans 4 x 4 points).
      const std::size_t px = 4 * (plane % cells) + 2, py = 4 * (plane / cells) + 2;
      const bool k = kernel[b * std::size_t(points) * points + py * points + px] != 0, e = exact.safe_state[cell] != 0;
      both += k && e;
      either += k || e;
      engine_only += e && !k;
      engine += e;
    }
    const double iou = double(both) / double(either);
    MESSAGE("gen:dubins:" << cells << "x" << cells << ": " << engine << " safe cells, IoU with the point kernel (" << points
                          << " points a side) " << iou << ", safe only for the engine " << engine_only);
    CHECK(double(engine_only) <= 0.01 * double(engine));
    CHECK(iou > previous_iou);
    previous_iou = iou;
  }
  CHECK(previous_iou > 0.84);  // 0.70, 0.77, 0.85 measured (0.88 at 128, 0.91 at 192 cells a side; none safe at 32)
}
