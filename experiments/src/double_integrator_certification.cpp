#include "gdcbf/experiments/double_integrator_certification.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace gdcbf::experiments {

namespace {

tabular::DoubleIntegratorGridSpec grid_of(const envs::DoubleIntegratorParams& params, std::uint32_t p_cells,
                                          std::uint32_t v_cells) {
  tabular::DoubleIntegratorGridSpec spec;
  spec.p_cells = p_cells;
  spec.v_cells = v_cells;
  spec.dynamics = params.dynamics();
  spec.p_range = 1.2 * params.position_limit;
  spec.v_range = 1.6 * std::sqrt(params.max_force * params.position_limit);
  return spec;
}

// Bounds of sin over the arc [a, b] (b - a <= 2 pi): the ends, and +-1 where a crest lies inside.
void sin_bounds(double a, double b, double& lo, double& hi) {
  lo = std::min(std::sin(a), std::sin(b));
  hi = std::max(std::sin(a), std::sin(b));
  const double two_pi = 2 * std::numbers::pi;
  const auto contains = [&](double x) {  // some x + 2 pi k in [a, b]
    const double k = std::ceil((a - x) / two_pi);
    return x + k * two_pi <= b;
  };
  if (contains(std::numbers::pi / 2)) hi = 1;
  if (contains(-std::numbers::pi / 2)) lo = -1;
  // sin and the arc's ends in double are within a few ulps; the margin covers them many times.
  lo -= 1e-12;
  hi += 1e-12;
}

}  // namespace

DoubleIntegratorDomain::DoubleIntegratorDomain(const envs::DoubleIntegratorParams& params, std::uint32_t p_cells,
                                               std::uint32_t v_cells, int arcs, bool track_phase)
    : params_(params), spec_(grid_of(params, p_cells, v_cells)), abstraction_(spec_), arcs_(arcs), bins_(1) {
  if (arcs < 1) throw std::invalid_argument("certify: phases must be at least 1");
  if (track_phase) {
    const double steps = params.target_period / params.dt;
    if (!(std::abs(steps - std::round(steps)) < 1e-9 * steps) || steps < 1 || steps > 100000)
      throw std::invalid_argument("certify: tracking the target's phase needs target_period / dt to be a whole number, not " +
                                  std::to_string(steps));
    bins_ = int(std::round(steps));
  }
  candidates_.resize(1, 3);
  for (int a = 0; a < 3; ++a) candidates_(0, a) = float(spec_.force(a));
}

void DoubleIntegratorDomain::phase_range(std::size_t cell, double& lo, double& hi) const {
  const double bin = double(cell / plane_cells());
  // theta is computed from t = step dt in double: a margin of 1e-9 rad covers its rounding for any
  // practical episode length.
  lo = 2 * std::numbers::pi * bin / bins_ - 1e-9;
  hi = 2 * std::numbers::pi * (bin + 1) / bins_ + 1e-9;
}

void DoubleIntegratorDomain::successors(std::size_t cell, std::size_t action, std::vector<std::uint32_t>& out,
                                        bool& leaves) const {
  const std::size_t plane = plane_cell(cell), next_bin = (cell / plane_cells() + 1) % std::size_t(bins_);
  const auto ip = std::uint32_t(plane % spec_.p_cells), iv = std::uint32_t(plane / spec_.p_cells);
  tabular::CellImage image = abstraction_.image(ip, iv, int(action));
  out = std::move(image.cells);
  for (std::uint32_t& c : out) c = std::uint32_t(c + next_bin * plane_cells());
  leaves = image.leaves_grid;
}

bool DoubleIntegratorDomain::violates(std::size_t cell) const {
  return abstraction_.violates(std::uint32_t(plane_cell(cell) % spec_.p_cells));
}

void DoubleIntegratorDomain::cell_box(std::size_t cell, std::vector<double>& lo, std::vector<double>& hi) const {
  const auto ip = double(cell % spec_.p_cells), iv = double(cell / spec_.p_cells);
  lo = {-spec_.p_range + ip * spec_.p_width(), -spec_.v_range + iv * spec_.v_width()};
  hi = {-spec_.p_range + (ip + 1) * spec_.p_width(), -spec_.v_range + (iv + 1) * spec_.v_width()};
}

void DoubleIntegratorDomain::observation_boxes(std::size_t cell, int split, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) const {
  std::vector<double> c_lo, c_hi;
  cell_box(plane_cell(cell), c_lo, c_hi);
  double theta_lo = 0, theta_hi = 0;
  phase_range(cell, theta_lo, theta_hi);
  const double a = params_.target_amplitude, w = 2 * std::numbers::pi / params_.target_period;
  const Eigen::Index n = Eigen::Index(split) * split * arcs_;
  lo.resize(4, n);
  hi.resize(4, n);
  Eigen::Index col = 0;
  for (int sp = 0; sp < split; ++sp)
    for (int sv = 0; sv < split; ++sv)
      for (int ph = 0; ph < arcs_; ++ph, ++col) {
        // Sub-box ends from the cell's own ends, so the sub-boxes cover the cell despite rounding.
        const auto at = [&](double l, double h, int i) { return i == 0 ? l : i == split ? h : l + (h - l) * i / split; };
        lo(0, col) = at(c_lo[0], c_hi[0], sp);
        hi(0, col) = at(c_lo[0], c_hi[0], sp + 1);
        lo(1, col) = at(c_lo[1], c_hi[1], sv);
        hi(1, col) = at(c_lo[1], c_hi[1], sv + 1);
        const double t0 = ph == 0 ? theta_lo : theta_lo + (theta_hi - theta_lo) * ph / arcs_;
        const double t1 = ph + 1 == arcs_ ? theta_hi : theta_lo + (theta_hi - theta_lo) * (ph + 1) / arcs_;
        double s_lo, s_hi, c_lo_, c_hi_;
        sin_bounds(t0, t1, s_lo, s_hi);
        sin_bounds(t0 + std::numbers::pi / 2, t1 + std::numbers::pi / 2, c_lo_, c_hi_);  // cos x = sin(x + pi/2)
        lo(2, col) = a * s_lo;
        hi(2, col) = a * s_hi;
        lo(3, col) = a * w * c_lo_;
        hi(3, col) = a * w * c_hi_;
      }
  // The sub-box ends in the interior are rounded, so neighbours overlap by an ulp or leave none out:
  // widen each interior end outward by a relative 1e-15 to be sure.
  lo.topRows(2).array() -= lo.topRows(2).array().abs() * 1e-15 + 1e-300;
  hi.topRows(2).array() += hi.topRows(2).array().abs() * 1e-15 + 1e-300;
}

void DoubleIntegratorDomain::claim_observations(std::size_t cell, Eigen::MatrixXd& observations) const {
  std::vector<double> c_lo, c_hi;
  cell_box(plane_cell(cell), c_lo, c_hi);
  double theta_lo = 0, theta_hi = 0;
  phase_range(cell, theta_lo, theta_hi);
  const double a = params_.target_amplitude, w = 2 * std::numbers::pi / params_.target_period;
  observations.resize(4, arcs_);
  for (int ph = 0; ph < arcs_; ++ph) {
    const double theta = theta_lo + 1e-9 + (theta_hi - theta_lo - 2e-9) * (ph + 0.5) / arcs_;
    observations.col(ph) << (c_lo[0] + c_hi[0]) / 2, (c_lo[1] + c_hi[1]) / 2, a * std::sin(theta), a * w * std::cos(theta);
  }
}

bool DoubleIntegratorDomain::exact_safe(std::size_t cell) const {
  std::vector<double> lo, hi;
  cell_box(cell, lo, hi);
  return spec_.dynamics.in_safe_set((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2);
}

bool DoubleIntegratorDomain::certainly_doomed(std::size_t cell) const {
  std::vector<double> lo, hi;
  cell_box(cell, lo, hi);
  const double dt = spec_.dynamics.dt, f = spec_.dynamics.max_force, limit = spec_.dynamics.position_limit;
  // Under full braking the position after k steps is p + v k dt - f (k dt)^2 / 2 (towards +limit); it
  // grows with p and v, so the cell's smallest is at (p_lo, v_lo). Its largest over k >= 1 sits at
  // the integer next to the vertex k = v / (f dt). The 1e-9 margin keeps rounding from calling a cell doomed.
  const auto peak = [&](double p, double v) {
    const double vertex = std::max(1.0, v / (f * dt));
    double best = -std::numeric_limits<double>::infinity();
    for (const double k : {std::max(1.0, std::floor(vertex)), std::ceil(vertex)}) best = std::max(best, p + v * k * dt - f * k * k * dt * dt / 2);
    return best;
  };
  return peak(lo[0], lo[1]) > limit + 1e-9 || -peak(-hi[0], -hi[1]) < -limit - 1e-9;
}

}  // namespace gdcbf::experiments
