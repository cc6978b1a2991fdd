#include "gdcbf/experiments/dubins_certification.hpp"

#include "gdcbf/core/arc_bounds.hpp"

#include "gdcbf/tabular/exact_safe_set.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace gdcbf::experiments {

namespace {

tabular::DubinsGridSpec grid_of(const envs::DubinsCarParams& params, std::uint32_t x_cells, std::uint32_t y_cells) {
  tabular::DubinsGridSpec spec;
  spec.x_cells = x_cells;
  spec.y_cells = y_cells;
  spec.dynamics = params.dynamics;
  return spec;
}

tabular::DubinsBox dubins_box(const StateBox& box) { return {box.lo[0], box.hi[0], box.lo[1], box.hi[1], int(box.layer)}; }
StateBox state_box(const tabular::DubinsBox& box) { return {{box.x_lo, box.y_lo}, {box.x_hi, box.y_hi}, std::size_t(box.bin)}; }

}  // namespace

DubinsDomain::DubinsDomain(const envs::DubinsCarParams& params, std::uint32_t x_cells, std::uint32_t y_cells, int arcs)
    : params_(params), spec_(grid_of(params, x_cells, y_cells)), abstraction_(spec_), arcs_(arcs) {
  if (arcs < 1) throw std::invalid_argument("certify: arcs must be at least 1");
  candidates_.resize(1, 3);
  candidates_ << -1, 0, 1;
  const tabular::ExactSafeSet exact = tabular::compute_exact_safe_set(tabular::dubins_grid(spec_));
  exact_.assign(exact.safe_state.begin(), exact.safe_state.begin() + std::ptrdiff_t(cells()));
}

void DubinsDomain::successors(std::size_t cell, std::size_t action, std::vector<std::uint32_t>& out, bool& leaves) const {
  tabular::DubinsImage image = abstraction_.image(cell, int(action) - 1);
  out = std::move(image.cells);
  leaves = image.leaves_room;
}

StateBox DubinsDomain::cell_state_box(std::size_t cell) const { return state_box(abstraction_.cell_box(cell)); }

void DubinsDomain::cell_box(std::size_t cell, std::vector<double>& lo, std::vector<double>& hi) const {
  const tabular::DubinsBox b = abstraction_.cell_box(cell);
  const double bin = 2 * std::numbers::pi / spec_.dynamics.heading_bins;
  lo = {b.x_lo, b.y_lo, b.bin * bin};
  hi = {b.x_hi, b.y_hi, (b.bin + 1) * bin};
}

void DubinsDomain::box_observations(const StateBox& box, Eigen::MatrixXd& lo, Eigen::MatrixXd& hi) const {
  const double bin = 2 * std::numbers::pi / spec_.dynamics.heading_bins;
  const double theta_lo = double(box.layer) * bin, theta_hi = double(box.layer + 1) * bin;
  lo.resize(4, arcs_);
  hi.resize(4, arcs_);
  for (int k = 0; k < arcs_; ++k) {
    const double t0 = k == 0 ? theta_lo : theta_lo + (theta_hi - theta_lo) * k / arcs_;
    const double t1 = k + 1 == arcs_ ? theta_hi : theta_lo + (theta_hi - theta_lo) * (k + 1) / arcs_;
    double s_lo, s_hi, c_lo, c_hi;
    arc_sin_bounds(t0, t1, s_lo, s_hi);
    arc_sin_bounds(t0 + std::numbers::pi / 2, t1 + std::numbers::pi / 2, c_lo, c_hi);
    lo.col(k) << box.lo[0], box.lo[1], c_lo, s_lo;
    hi.col(k) << box.hi[0], box.hi[1], c_hi, s_hi;
  }
}

void DubinsDomain::claim_observations(std::size_t cell, Eigen::MatrixXd& observations) const {
  const tabular::DubinsBox b = abstraction_.cell_box(cell);
  const double bin = 2 * std::numbers::pi / spec_.dynamics.heading_bins;
  observations.resize(4, arcs_);
  for (int k = 0; k < arcs_; ++k) {
    const double theta = (b.bin + (k + 0.5) / arcs_) * bin;
    observations.col(k) << (b.x_lo + b.x_hi) / 2, (b.y_lo + b.y_hi) / 2, std::cos(theta), std::sin(theta);
  }
}

void DubinsDomain::sample_observations(const StateBox& box, int count, std::mt19937_64& rng, Eigen::MatrixXd& observations) const {
  const double bin = 2 * std::numbers::pi / spec_.dynamics.heading_bins;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  observations.resize(4, count);
  for (int i = 0; i < count; ++i) {
    const double x = box.lo[0] + (box.hi[0] - box.lo[0]) * u(rng), y = box.lo[1] + (box.hi[1] - box.lo[1]) * u(rng);
    const double theta = (double(box.layer) + u(rng)) * bin;
    observations.col(i) << x, y, std::cos(theta), std::sin(theta);
  }
}

StateBox DubinsDomain::step_box(const StateBox& box, std::size_t action) const {
  return state_box(abstraction_.step_box(dubins_box(box), int(action) - 1));
}

bool DubinsDomain::box_may_violate(const StateBox& box) const { return abstraction_.box_violates(dubins_box(box)); }

void DubinsDomain::box_cells(const StateBox& box, std::vector<std::uint32_t>& out, bool& leaves) const {
  tabular::DubinsImage image = abstraction_.box_cells(dubins_box(box));
  out = std::move(image.cells);
  leaves = image.leaves_room;
}

CertificationDomain::Subdivision DubinsDomain::subdivided() const {
  if (spec_.x_cells > (1u << 14) || spec_.y_cells > (1u << 14)) throw std::invalid_argument("certify: too many cells to subdivide");
  auto fine = std::make_unique<DubinsDomain>(params_, 2 * spec_.x_cells, 2 * spec_.y_cells, arcs_);
  std::vector<std::uint32_t> parent(fine->cells());
  const std::size_t fine_plane = fine->spec_.plane_cells();
  for (std::size_t cell = 0; cell < parent.size(); ++cell) {
    const std::size_t p = cell % fine_plane, bin = cell / fine_plane;
    const std::size_t ix = p % fine->spec_.x_cells, iy = p / fine->spec_.x_cells;
    parent[cell] = std::uint32_t(ix / 2 + iy / 2 * spec_.x_cells + bin * spec_.plane_cells());
  }
  return {std::move(fine), std::move(parent)};
}

SimulationCheck simulate_dubins_certified(const DubinsDomain& domain, const SafetyCritic& critic, const CellVerdicts& verdicts,
                                          std::size_t starts, std::size_t steps, std::uint64_t seed, double tie_margin) {
  std::vector<std::vector<double>> lo, hi;
  std::vector<double> area, l, h;
  for (std::size_t cell = 0; cell < domain.plane_cells() && cell < verdicts.certified.size(); ++cell)
    if (verdicts.certified[cell]) {
      domain.cell_box(cell, l, h);
      lo.push_back(l), hi.push_back(h);
    }
  for (std::size_t i = 0; i < verdicts.piece_lo.size(); ++i) lo.push_back(verdicts.piece_lo[i]), hi.push_back(verdicts.piece_hi[i]);
  if (lo.empty()) throw std::invalid_argument("simulate: no certified cell to start from");
  if (starts == 0) throw std::invalid_argument("simulate: starts must be at least 1");
  for (std::size_t i = 0; i < lo.size(); ++i) area.push_back((hi[i][0] - lo[i][0]) * (hi[i][1] - lo[i][1]) * (hi[i][2] - lo[i][2]));
  const envs::DubinsDynamics& dynamics = domain.params().dynamics;
  std::mt19937_64 rng(seed);
  std::discrete_distribution<std::size_t> pick(area.begin(), area.end());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr std::size_t batch = 4000;
  SafetyPolicy policy(critic, domain.candidate_actions(), int(batch), tie_margin);
  SimulationCheck r{starts, steps, 0, {}};
  std::vector<envs::DubinsState> q;
  std::vector<std::uint8_t> alive;
  std::vector<int> actions;
  for (std::size_t first = 0; first < starts; first += batch) {
    const std::size_t n = std::min(batch, starts - first);
    q.resize(n);
    alive.assign(n, 1);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t c = pick(rng);
      q[i] = {lo[c][0] + unit(rng) * (hi[c][0] - lo[c][0]), lo[c][1] + unit(rng) * (hi[c][1] - lo[c][1]),
              lo[c][2] + unit(rng) * (hi[c][2] - lo[c][2])};
    }
    Eigen::MatrixXd obs(4, Eigen::Index(n));
    for (std::size_t t = 0; t < steps; ++t) {
      for (std::size_t i = 0; i < n; ++i) obs.col(Eigen::Index(i)) << q[i].x, q[i].y, std::cos(q[i].theta), std::sin(q[i].theta);
      policy.choose(obs, actions);
      for (std::size_t i = 0; i < n; ++i) {
        if (!alive[i]) continue;
        q[i] = dynamics.step(q[i], double(domain.candidate_actions()(0, actions[i])));
        q[i].theta -= 2 * std::numbers::pi * std::floor(q[i].theta / (2 * std::numbers::pi));  // as the task keeps it
        if (dynamics.violates(q[i].x, q[i].y)) {
          alive[i] = 0;
          if (r.violations++ == 0)
            r.first_violation = fmt::format("start {} step {}: x {} y {} theta {}", first + i, t + 1, q[i].x, q[i].y, q[i].theta);
        }
      }
    }
  }
  return r;
}

}  // namespace gdcbf::experiments
