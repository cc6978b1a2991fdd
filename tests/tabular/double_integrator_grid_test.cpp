// gen:double-integrator is a sound inner abstraction (proofs/double-integrator-abstraction.md), checked
// three independent ways: its successors against an exact-in-double polygon clip of every cell's image,
// its costs against the closed cells' position ranges, and its safe set by simulating the abstraction's
// own safety policy in the real dynamics from random states of safe cells. Then how close its safe set
// comes to the continuous system's closed form as the grid refines.
#include "gdcbf/tabular/double_integrator_grid.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/core/input_error.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using namespace gdcbf;
using namespace gdcbf::tabular;

namespace {

struct Point {
  double p, v;
};
using Polygon = std::vector<Point>;

// Sutherland-Hodgman: the part of a convex polygon on the side `inside` of one axis-aligned line.
template <class Inside, class Cross>
Polygon clip(const Polygon& in, Inside inside, Cross cross) {
  Polygon out;
  for (std::size_t k = 0; k < in.size(); ++k) {
    const Point a = in[k], b = in[(k + 1) % in.size()];
    if (inside(b)) {
      if (!inside(a)) out.push_back(cross(a, b));
      out.push_back(b);
    } else if (inside(a)) {
      out.push_back(cross(a, b));
    }
  }
  return out;
}

double area(const Polygon& poly) {
  double twice = 0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Point a = poly[k], b = poly[(k + 1) % poly.size()];
    twice += a.p * b.v - b.p * a.v;
  }
  return std::abs(twice) / 2;
}

// Area of the polygon inside the rectangle [p0, p1] x [v0, v1].
double overlap(Polygon poly, double p0, double p1, double v0, double v1) {
  const auto at_p = [](double p) {
    return [p](Point a, Point b) { return Point{p, a.v + (b.v - a.v) * (p - a.p) / (b.p - a.p)}; };
  };
  const auto at_v = [](double v) {
    return [v](Point a, Point b) { return Point{a.p + (b.p - a.p) * (v - a.v) / (b.v - a.v), v}; };
  };
  poly = clip(poly, [&](Point x) { return x.p >= p0; }, at_p(p0));
  poly = clip(poly, [&](Point x) { return x.p <= p1; }, at_p(p1));
  poly = clip(poly, [&](Point x) { return x.v >= v0; }, at_v(v0));
  poly = clip(poly, [&](Point x) { return x.v <= v1; }, at_v(v1));
  return poly.size() < 3 ? 0.0 : area(poly);
}

// A lower bound of the distance between a convex polygon and a rectangle: the largest gap between their
// projections on the rectangle's axes and on the polygon's edge normals (separating axes). Positive
// only where they are apart; unlike a clipped area it does not vanish into rounding at a touching corner.
double separation(const Polygon& poly, double p0, double p1, double v0, double v1) {
  std::vector<Point> axes{{1, 0}, {0, 1}};
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Point a = poly[k], b = poly[(k + 1) % poly.size()];
    const double dp = b.p - a.p, dv = b.v - a.v, length = std::hypot(dp, dv);
    axes.push_back({-dv / length, dp / length});
  }
  const std::array<Point, 4> rect{{{p0, v0}, {p1, v0}, {p1, v1}, {p0, v1}}};
  double gap = -1e300;
  for (const Point n : axes) {
    double a_lo = 1e300, a_hi = -1e300, b_lo = 1e300, b_hi = -1e300;
    for (const Point x : poly) a_lo = std::min(a_lo, n.p * x.p + n.v * x.v), a_hi = std::max(a_hi, n.p * x.p + n.v * x.v);
    for (const Point x : rect) b_lo = std::min(b_lo, n.p * x.p + n.v * x.v), b_hi = std::max(b_hi, n.p * x.p + n.v * x.v);
    gap = std::max(gap, std::max(b_lo - a_hi, a_lo - b_hi));
  }
  return gap;
}

struct Grid {
  DoubleIntegratorGridSpec spec;
  double p_edge(long i) const { return -spec.p_range + double(i) * spec.p_width(); }
  double v_edge(long j) const { return -spec.v_range + double(j) * spec.v_width(); }
  // The image of cell (i, j) under one action: the dynamics map the rectangle's corners.
  Polygon image(std::uint32_t i, std::uint32_t j, int action) const {
    Polygon poly;
    for (const auto& [di, dj] : std::array<std::pair<int, int>, 4>{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}) {
      const envs::DoubleIntegratorState x = spec.dynamics.step({p_edge(i + di), v_edge(j + dj)}, spec.force(action));
      poly.push_back({x.p, x.v});
    }
    return poly;
  }
};

struct Mismatches {
  std::size_t missing = 0, spurious = 0, leaving = 0, touching = 0, touching_listed = 0, undecided_leaving = 0, checked = 0;
};

// Against the clip: a cell overlapped by more than 1e-9 of its area must be a successor (none missing);
// a cell apart from the image by more than 1e-9 of a cell width (separating axes) must not be (none
// spurious). Between
// the two lie the cells that the image touches along an edge in decimal arithmetic: on the parameters
// as doubles (0.1 is not exact in binary) the exact geometry may find a sliver of 1e-17 there, which
// a clip in double cannot see; they are counted, not judged. The image leaves the grid where a corner
// is outside by more than 1e-12 and stays where all corners are inside by that much.
Mismatches compare_with_clipping(const DoubleIntegratorGridSpec& spec) {
  const Grid grid{spec};
  const DoubleIntegratorAbstraction abstraction(spec);
  const double cell_area = spec.p_width() * spec.v_width(), margin = 1e-12;
  Mismatches m;
  for (std::uint32_t j = 0; j < spec.v_cells; ++j)
    for (std::uint32_t i = 0; i < spec.p_cells; ++i)
      for (int action = 0; action < 3; ++action) {
        const Polygon poly = grid.image(i, j, action);
        const CellImage image = abstraction.image(i, j, action);
        double p_lo = 1e300, p_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
        for (const Point x : poly) {
          p_lo = std::min(p_lo, x.p), p_hi = std::max(p_hi, x.p), v_lo = std::min(v_lo, x.v), v_hi = std::max(v_hi, x.v);
        }
        const bool out = p_lo < -spec.p_range - margin || p_hi > spec.p_range + margin || v_lo < -spec.v_range - margin ||
                         v_hi > spec.v_range + margin;
        const bool in = p_lo > -spec.p_range + margin && p_hi < spec.p_range - margin && v_lo > -spec.v_range + margin &&
                        v_hi < spec.v_range - margin;
        if (out || in) m.leaving += image.leaves_grid != out;
        else ++m.undecided_leaving;
        const long i0 = std::max(0L, long(std::floor((p_lo + spec.p_range) / spec.p_width())) - 1);
        const long i1 = std::min(long(spec.p_cells) - 1, long(std::floor((p_hi + spec.p_range) / spec.p_width())) + 1);
        const long j0 = std::max(0L, long(std::floor((v_lo + spec.v_range) / spec.v_width())) - 1);
        const long j1 = std::min(long(spec.v_cells) - 1, long(std::floor((v_hi + spec.v_range) / spec.v_width())) + 1);
        for (long jj = j0; jj <= j1; ++jj)
          for (long ii = i0; ii <= i1; ++ii) {
            const double p0 = grid.p_edge(ii), p1 = grid.p_edge(ii + 1), v0 = grid.v_edge(jj), v1 = grid.v_edge(jj + 1);
            const double share = overlap(poly, p0, p1, v0, v1) / cell_area;
            const bool apart = separation(poly, p0, p1, v0, v1) > 1e-9 * std::min(spec.p_width(), spec.v_width());
            const auto index = std::uint32_t(jj) * spec.p_cells + std::uint32_t(ii);
            const bool listed = std::binary_search(image.cells.begin(), image.cells.end(), index);
            ++m.checked;
            if (share > 1e-9) m.missing += !listed;
            else if (apart) m.spurious += listed;
            else m.touching += 1, m.touching_listed += listed;
          }
      }
  return m;
}

}  // namespace

TEST_CASE("every successor cell is one the image overlaps with positive area, and none is missing") {
  struct Case {
    std::uint32_t p, v;
    double dt, force, limit;
  };
  for (const Case c : {Case{21, 17, 0.1, 1.0, 1.0}, Case{40, 40, 0.05, 1.0, 1.0}, Case{81, 81, 0.1, 1.0, 1.0},
                       Case{33, 61, 0.25, 1.0, 1.0}, Case{50, 30, 0.1, 2.0, 0.8}, Case{64, 64, 0.3, 0.5, 1.0}}) {
    DoubleIntegratorGridSpec spec;
    spec.p_cells = c.p;
    spec.v_cells = c.v;
    spec.dynamics = {c.dt, c.force, c.limit};
    const Mismatches m = compare_with_clipping(spec);
    INFO(c.p << "x" << c.v << " dt " << c.dt << " force " << c.force << " limit " << c.limit << ": " << m.checked
             << " cells checked: " << m.missing << " missing, " << m.spurious << " spurious, " << m.touching
             << " touching (" << m.touching_listed << " of them successors by a sliver); leaving the grid: " << m.leaving << " wrong, " << m.undecided_leaving << " on the border");
    CHECK(m.checked > 1000);
    CHECK(m.missing == 0);
    CHECK(m.spurious == 0);
    CHECK(m.leaving == 0);
  }
}

// The check above does catch the old construction's flaw: successors from the four corners only miss
// the middle column of an image three columns wide. Here: a wide shear (dt 0.3 on a fine p grid).
TEST_CASE("an image can cover three columns, so the corners alone cannot find every successor") {
  DoubleIntegratorGridSpec spec;
  spec.p_cells = 161;
  spec.v_cells = 41;
  spec.dynamics.dt = 0.3;
  const DoubleIntegratorAbstraction abstraction(spec);
  std::size_t wide = 0;
  for (std::uint32_t j = 0; j < spec.v_cells; ++j) {
    const CellImage image = abstraction.image(80, j, 1);
    std::vector<std::uint32_t> columns;
    for (auto c : image.cells) columns.push_back(c % spec.p_cells);
    std::sort(columns.begin(), columns.end());
    columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
    wide += columns.size() >= 3;
  }
  CHECK(wide > 0);
}

TEST_CASE("a cell costs 1 exactly where some point of the closed cell is beyond the limit") {
  DoubleIntegratorGridSpec spec;
  spec.p_cells = 161;
  spec.v_cells = 5;
  const DoubleIntegratorAbstraction abstraction(spec);
  const Grid grid{spec};
  std::size_t straddling = 0;
  for (std::uint32_t i = 0; i < spec.p_cells; ++i) {
    const double p0 = grid.p_edge(i), p1 = grid.p_edge(i + 1);
    INFO("column " << i << ": [" << p0 << ", " << p1 << "]");
    CHECK(abstraction.violates(i) == (p0 < -1.0 || p1 > 1.0));
    const double centre = (p0 + p1) / 2;
    straddling += abstraction.violates(i) && std::abs(centre) <= 1.0;
  }
  CHECK(straddling == 2);  // the two columns across p = +-1, whose centres are inside the limit
}

// From 20000 random states of safe cells (seed 41) the abstraction's own policy, the first exact-safe
// action of the cell the state is in, keeps |p| <= 1 for 1000 steps of the real dynamics.
TEST_CASE("the abstraction's safety policy keeps the real system safe from every state of a safe cell") {
  for (const double dt : {0.1, 0.25}) {
    DoubleIntegratorGridSpec spec;
    spec.p_cells = spec.v_cells = 81;
    spec.dynamics.dt = dt;
    const Model m = double_integrator_grid(spec);
    const ExactSafeSet safe = compute_exact_safe_set(m);
    std::vector<Index> safe_cells;
    for (Index s = 0; s + 1 < m.num_states(); ++s)
      if (safe.safe_state[s]) safe_cells.push_back(s);
    REQUIRE(!safe_cells.empty());
    const Grid grid{spec};
    test::Draw draw(41);
    test::Cases cases(fmt::format("safe from a safe cell (dt {})", dt), 41);
    const auto cell_of = [&](double p, double v) -> long {
      const long i = long(std::floor((p + spec.p_range) / spec.p_width())), j = long(std::floor((v + spec.v_range) / spec.v_width()));
      if (i < 0 || j < 0 || i >= long(spec.p_cells) || j >= long(spec.v_cells)) return -1;
      return j * long(spec.p_cells) + i;
    };
    for (std::size_t k = 0; k < 20000; ++k) {
      const Index start = safe_cells[draw.index(safe_cells.size())];
      const long i = long(start % spec.p_cells), j = long(start / spec.p_cells);
      envs::DoubleIntegratorState x{draw.uniform(grid.p_edge(i), grid.p_edge(i + 1)), draw.uniform(grid.v_edge(j), grid.v_edge(j + 1))};
      for (int t = 0; t < 1000; ++t) {
        const long cell = cell_of(x.p, x.v);
        if (cell < 0 || !safe.safe_state[Index(cell)]) {
          cases.expect(false, k, "step {}: ({}, {}) left the safe cells", t, x.p, x.v);
          break;
        }
        int action = 0;
        while (!safe.safe_choice[m.first_choice(Index(cell)) + Index(action)]) ++action;
        x = spec.dynamics.step(x, spec.force(action));
        if (spec.dynamics.violates(x.p)) {
          cases.expect(false, k, "step {}: |p| = {} > 1", t, std::abs(x.p));
          break;
        }
      }
    }
    CHECK(cases.failures() == 0);
  }
}

// The largest safe set of the continuous system in closed form (envs/double_integrator_dynamics.hpp),
// judged at cell centres. The sampled system's safe set contains it, so the abstraction's may poke out
// of it; measured: it does not at these resolutions (IoU 0.812 at 81 x 81, 0.942 at 161 x 161, 0.977 at
// 321 x 321, 0.986 at 641 x 641).
TEST_CASE("the abstraction's safe set approaches the closed form as the grid refines") {
  double previous = 0;
  for (const std::uint32_t cells : {81u, 161u, 321u, 641u}) {
    DoubleIntegratorGridSpec spec;
    spec.p_cells = spec.v_cells = cells;
    const ExactSafeSet exact = compute_exact_safe_set(double_integrator_grid(spec));
    std::size_t both = 0, grid_only = 0, closed_only = 0;
    for (std::uint32_t iv = 0; iv < cells; ++iv)
      for (std::uint32_t ip = 0; ip < cells; ++ip) {
        const double p = -spec.p_range + (ip + 0.5) * spec.p_width(), v = -spec.v_range + (iv + 0.5) * spec.v_width();
        const bool closed = spec.dynamics.in_safe_set(p, v), grid = exact.safe_state[iv * cells + ip];
        both += closed && grid;
        grid_only += grid && !closed;
        closed_only += closed && !grid;
      }
    const double iou = double(both) / double(both + grid_only + closed_only);
    MESSAGE(cells << " x " << cells << ": IoU " << iou << ", grid only " << grid_only << ", closed form only " << closed_only);
    CHECK(grid_only == 0);
    CHECK(iou > previous);
    previous = iou;
  }
  CHECK(previous >= 0.98);
}

TEST_CASE("bad grid settings are refused") {
  DoubleIntegratorGridSpec spec;
  spec.p_cells = 1;
  CHECK_THROWS_AS(DoubleIntegratorAbstraction{spec}, InputError);
  spec.p_cells = 10;
  spec.dynamics.dt = 0;
  CHECK_THROWS_WITH_AS(DoubleIntegratorAbstraction{spec}, "gen:double-integrator: dt: must be a positive number", InputError);
  spec.dynamics.dt = 0.1;
  spec.dynamics.max_force = std::nan("");
  CHECK_THROWS_AS(DoubleIntegratorAbstraction{spec}, InputError);
}
