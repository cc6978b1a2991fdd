#include "gdcbf/experiments/double_integrator_certification.hpp"

#include "gdcbf/core/arc_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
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

}  // namespace

DoubleIntegratorDomain::DoubleIntegratorDomain(const envs::DoubleIntegratorParams& params, std::uint32_t p_cells,
                                               std::uint32_t v_cells, int arcs, bool track_phase)
    : params_(params), spec_(grid_of(params, p_cells, v_cells)), abstraction_(spec_), arcs_(arcs), bins_(1), track_phase_(track_phase) {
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

CertificationDomain::Subdivision DoubleIntegratorDomain::subdivided() const {
  if (spec_.p_cells > (1u << 15) || spec_.v_cells > (1u << 15)) throw std::invalid_argument("certify: too many cells to subdivide");
  auto fine = std::make_unique<DoubleIntegratorDomain>(params_, 2 * spec_.p_cells, 2 * spec_.v_cells, arcs_, track_phase_);
  std::vector<std::uint32_t> parent(fine->cells());
  const std::size_t fine_plane = fine->plane_cells();
  for (std::size_t cell = 0; cell < parent.size(); ++cell) {
    const std::size_t p = cell % fine_plane, layer = cell / fine_plane;
    const std::size_t ip = p % fine->spec_.p_cells, iv = p / fine->spec_.p_cells;
    parent[cell] = std::uint32_t(ip / 2 + iv / 2 * spec_.p_cells + layer * plane_cells());
  }
  return {std::move(fine), std::move(parent)};
}

void DoubleIntegratorDomain::phase_range(std::size_t layer, double& lo, double& hi) const {
  const double bin = double(layer);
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

StateBox DoubleIntegratorDomain::cell_state_box(std::size_t cell) const {
  StateBox box;
  cell_box(plane_cell(cell), box.lo, box.hi);
  box.layer = cell / plane_cells();
  return box;
}

void DoubleIntegratorDomain::box_observations(const StateBox& box, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) const {
  double theta_lo = 0, theta_hi = 0;
  phase_range(box.layer, theta_lo, theta_hi);
  const double a = params_.target_amplitude, w = 2 * std::numbers::pi / params_.target_period;
  lo.resize(4, arcs_);
  hi.resize(4, arcs_);
  for (int ph = 0; ph < arcs_; ++ph) {
    lo(0, ph) = box.lo[0];
    hi(0, ph) = box.hi[0];
    lo(1, ph) = box.lo[1];
    hi(1, ph) = box.hi[1];
    const double t0 = ph == 0 ? theta_lo : theta_lo + (theta_hi - theta_lo) * ph / arcs_;
    const double t1 = ph + 1 == arcs_ ? theta_hi : theta_lo + (theta_hi - theta_lo) * (ph + 1) / arcs_;
    double s_lo, s_hi, c_lo, c_hi;
    arc_sin_bounds(t0, t1, s_lo, s_hi);
    arc_sin_bounds(t0 + std::numbers::pi / 2, t1 + std::numbers::pi / 2, c_lo, c_hi);  // cos x = sin(x + pi/2)
    lo(2, ph) = a * s_lo;
    hi(2, ph) = a * s_hi;
    lo(3, ph) = a * w * c_lo;
    hi(3, ph) = a * w * c_hi;
  }
}

void DoubleIntegratorDomain::claim_observations(std::size_t cell, Eigen::MatrixXd& observations) const {
  std::vector<double> c_lo, c_hi;
  cell_box(plane_cell(cell), c_lo, c_hi);
  double theta_lo = 0, theta_hi = 0;
  phase_range(cell / plane_cells(), theta_lo, theta_hi);
  const double a = params_.target_amplitude, w = 2 * std::numbers::pi / params_.target_period;
  observations.resize(4, arcs_);
  for (int ph = 0; ph < arcs_; ++ph) {
    const double theta = theta_lo + 1e-9 + (theta_hi - theta_lo - 2e-9) * (ph + 0.5) / arcs_;
    observations.col(ph) << (c_lo[0] + c_hi[0]) / 2, (c_lo[1] + c_hi[1]) / 2, a * std::sin(theta), a * w * std::cos(theta);
  }
}

void DoubleIntegratorDomain::sample_observations(const StateBox& box, int count, std::mt19937_64& rng,
                                                 Eigen::MatrixXd& observations) const {
  double theta_lo = 0, theta_hi = 0;
  phase_range(box.layer, theta_lo, theta_hi);
  const double a = params_.target_amplitude, w = 2 * std::numbers::pi / params_.target_period;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  observations.resize(4, count);
  for (int i = 0; i < count; ++i) {
    const double p = box.lo[0] + (box.hi[0] - box.lo[0]) * u(rng), v = box.lo[1] + (box.hi[1] - box.lo[1]) * u(rng);
    const double theta = theta_lo + (theta_hi - theta_lo) * u(rng);
    observations.col(i) << p, v, a * std::sin(theta), a * w * std::cos(theta);
  }
}

StateBox DoubleIntegratorDomain::step_box(const StateBox& box, std::size_t action) const {
  // The step p + v dt + u dt^2 / 2, v + u dt is increasing in p and in v, and rounding is monotone, so the
  // corners' images bound every state's image as the task computes it; the margin covers a compiler's
  // fused multiply-add, which may round the task's step differently.
  const envs::DoubleIntegratorDynamics& d = spec_.dynamics;
  const double u = spec_.force(int(action)), margin = 1e-12;
  const envs::DoubleIntegratorState low = d.step({box.lo[0], box.lo[1]}, u), high = d.step({box.hi[0], box.hi[1]}, u);
  return {{low.p - margin, low.v - margin}, {high.p + margin, high.v + margin}, (box.layer + 1) % std::size_t(bins_)};
}

bool DoubleIntegratorDomain::box_may_violate(const StateBox& box) const {
  const double limit = spec_.dynamics.position_limit;
  return box.lo[0] < -limit || box.hi[0] > limit || box.lo[1] < -spec_.v_range || box.hi[1] > spec_.v_range;
}

void DoubleIntegratorDomain::box_cells(const StateBox& box, std::vector<std::uint32_t>& out, bool& leaves) const {
  // Closed cells: every cell whose closed box meets the closed box (touching counts), found with an
  // outward margin so that rounding in the cell index cannot drop one.
  const auto range = [](double lo, double hi, double from, double width, std::uint32_t cells, long& first, long& last) {
    first = std::max(0L, long(std::floor((lo - from) / width - 1e-9)));
    last = std::min(long(cells) - 1, long(std::floor((hi - from) / width + 1e-9)));
  };
  long p0 = 0, p1 = 0, v0 = 0, v1 = 0;
  range(box.lo[0], box.hi[0], -spec_.p_range, spec_.p_width(), spec_.p_cells, p0, p1);
  range(box.lo[1], box.hi[1], -spec_.v_range, spec_.v_width(), spec_.v_cells, v0, v1);
  leaves = box.lo[0] < -spec_.p_range || box.hi[0] > spec_.p_range || box.lo[1] < -spec_.v_range || box.hi[1] > spec_.v_range;
  out.clear();
  const std::size_t base = box.layer * plane_cells();
  for (long iv = v0; iv <= v1; ++iv)
    for (long ip = p0; ip <= p1; ++ip) out.push_back(std::uint32_t(base + std::size_t(iv) * spec_.p_cells + std::size_t(ip)));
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
