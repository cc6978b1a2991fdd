#include "gdcbf/tabular/double_integrator_grid.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/model_builder.hpp"

#include <boost/multiprecision/cpp_int.hpp>
#include <fmt/format.h>

#include <cmath>

namespace gdcbf::tabular {
namespace {

using Rational = boost::multiprecision::cpp_rational;
using Integer = boost::multiprecision::cpp_int;

// Conversions from double are exact: every double is a dyadic rational.
Rational exact(double x) { return Rational(x); }

long floor_of(const Rational& x) {
  const Integer n = numerator(x), d = denominator(x);  // d > 0
  Integer q = n / d;                                   // truncates toward zero
  if (n < 0 && q * d != n) q -= 1;
  return q.convert_to<long>();
}
long ceil_of(const Rational& x) { return -floor_of(-x); }

void check_spec(const DoubleIntegratorGridSpec& g) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (g.p_cells < 2 || g.v_cells < 2) throw InputError("gen:double-integrator", "", "needs at least 2x2 cells");
  if (!positive(g.dynamics.dt)) throw InputError("gen:double-integrator", "dt", "must be a positive number");
  if (!positive(g.dynamics.max_force) || !positive(g.dynamics.position_limit) || !positive(g.p_range) ||
      !positive(g.v_range))
    throw InputError("gen:double-integrator", "", "force, limit and ranges must be positive numbers");
  // One step moves at most a million cells and a cell's image spans at most 1e4 cells across: beyond
  // that the grid says nothing useful and the integer offsets could overflow (found by fuzzing).
  const double wp = 2 * g.p_range / g.p_cells, wv = 2 * g.v_range / g.v_cells, dt = g.dynamics.dt;
  const double shift_p = (g.v_range * dt + g.dynamics.max_force * dt * dt / 2) / wp, shift_v = g.dynamics.max_force * dt / wv;
  if (!(shift_p <= 1e6 && shift_v <= 1e6 && wv * dt / wp <= 1e4))
    throw InputError("gen:double-integrator", "dt",
                     fmt::format("one step of dt {} moves {:.3g} cells in p and {:.3g} in v: at most 1e6 (and a cell's image "
                                 "at most 1e4 cells wide)", dt, shift_p, shift_v));
}

}  // namespace

// In grid units x = (p + p_range) / wp, y = (v + v_range) / wv a cell is a unit square and one step of
// force u is x' = x + kappa y + mu, y' = y + sigma (kappa = wv dt / wp, mu = (u dt^2 / 2 - v_range dt) / wp,
// sigma = u dt / wv). The open cell (i, i+1) x (j, j+1) meets the open cell (i+e, j+d) after the step
// exactly when
//   sigma - 1 < d < sigma + 1                                          (rows: y + sigma overlaps (j+d, j+d+1))
//   kappa (j + a_d) + mu - 1 < e < kappa (j + b_d) + mu + 1             (columns, over that row's y range)
// with a_d = max(0, d - sigma), b_d = min(1, d + 1 - sigma): two open sets meet iff their intersection
// has positive area. Nothing depends on i, so the offsets are computed once per (action, row).
DoubleIntegratorAbstraction::DoubleIntegratorAbstraction(const DoubleIntegratorGridSpec& spec) : spec_(spec) {
  check_spec(spec);
  const Rational p_range = exact(spec.p_range), v_range = exact(spec.v_range), dt = exact(spec.dynamics.dt);
  const Rational wp = 2 * p_range / spec.p_cells, wv = 2 * v_range / spec.v_cells;
  const Rational kappa = wv * dt / wp;
  offsets_.resize(3 * std::size_t(spec.v_cells));
  for (int action = 0; action < 3; ++action) {
    const Rational u = (action - 1) * exact(spec.dynamics.max_force);
    const Rational sigma = u * dt / wv, mu = (u * dt * dt / 2 - v_range * dt) / wp;
    for (long d = floor_of(sigma - 1) + 1; d <= ceil_of(sigma + 1) - 1; ++d) {
      const Rational a = std::max(Rational(0), Rational(d) - sigma), b = std::min(Rational(1), Rational(d + 1) - sigma);
      for (std::uint32_t j = 0; j < spec.v_cells; ++j) {
        const long e_low = floor_of(kappa * (j + a) + mu - 1) + 1, e_high = ceil_of(kappa * (j + b) + mu + 1) - 1;
        if (e_low <= e_high) offsets_[std::size_t(action) * spec.v_cells + j].push_back({int(d), e_low, e_high});
      }
    }
  }
  // The closed cell [p0, p1] costs 1 where some point has |p| > limit: p0 < -limit or p1 > limit.
  const Rational limit = exact(spec.dynamics.position_limit);
  violating_column_.resize(spec.p_cells);
  for (std::uint32_t i = 0; i < spec.p_cells; ++i)
    violating_column_[i] = -p_range + i * wp < -limit || -p_range + (i + 1) * wp > limit;
}

CellImage DoubleIntegratorAbstraction::image(std::uint32_t ip, std::uint32_t iv, int action) const {
  CellImage out;
  for (const Offsets& o : offsets_[std::size_t(action) * spec_.v_cells + iv]) {
    const long row = long(iv) + o.d;
    for (long e = o.e_low; e <= o.e_high; ++e) {
      const long column = long(ip) + e;
      if (row < 0 || row >= long(spec_.v_cells) || column < 0 || column >= long(spec_.p_cells)) {
        out.leaves_grid = true;
        continue;
      }
      out.cells.push_back(std::uint32_t(row) * spec_.p_cells + std::uint32_t(column));
    }
  }
  return out;
}

Model double_integrator_grid(const DoubleIntegratorGridSpec& g) {
  const DoubleIntegratorAbstraction abstraction(g);
  const Index out = g.p_cells * g.v_cells;
  ModelBuilder b(fmt::format("double-integrator{}x{}", g.p_cells, g.v_cells), g.gamma);
  for (std::uint32_t iv = 0; iv < g.v_cells; ++iv) {
    for (std::uint32_t ip = 0; ip < g.p_cells; ++ip) {
      b.add_state(fmt::format("{},{}", ip, iv), false);
      const double cost = abstraction.violates(ip) ? 1.0 : 0.0;
      for (int action = 0; action < 3; ++action) {
        b.add_choice(action == 0 ? "brake" : action == 1 ? "coast" : "push", 0.0, cost);
        // The environment picks the successor: the exact safe set reads only the support, so equal
        // weights serve.
        const CellImage image = abstraction.image(ip, iv, action);
        const double weight = 1.0 / double(image.cells.size() + image.leaves_grid);
        for (const std::uint32_t c : image.cells) b.add_successor(c, weight);
        if (image.leaves_grid) b.add_successor(out, weight);
      }
    }
  }
  b.add_state("out", false);
  b.add_choice("stay", 0.0, 1.0);
  b.add_successor(out, 1.0);
  Model m = b.finish("gen:double-integrator");
  for (std::uint32_t iv = 0; iv < g.v_cells; ++iv)
    for (std::uint32_t ip = 0; ip < g.p_cells; ++ip) m.position.push_back({float(ip), float(g.v_cells - 1 - iv)});
  m.position.push_back({float(g.p_cells) + 1, 0.0f});
  return m;
}

}  // namespace gdcbf::tabular
