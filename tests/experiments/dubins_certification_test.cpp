// DubinsCar's certification domain: its observation boxes hold the observations of random states of
// their cells, its successors and violations are the exact engine's abstraction's, its pieces lie in
// their parents, its truth is the engine's safe set, and a certificate never leaves that set.
#include "gdcbf/experiments/certify.hpp"
#include "gdcbf/experiments/dubins_certification.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace gdcbf;
using namespace gdcbf::experiments;

TEST_CASE("the observation boxes of a cell hold the observations of its random states (seed 53, 5000 cases)") {
  const DubinsDomain domain(envs::DubinsCarParams{}, 24, 24, 3);
  std::mt19937_64 rng(53);
  std::uniform_int_distribution<std::size_t> pick(0, domain.cells() - 1);
  Eigen::MatrixXd lo, hi, samples;
  for (int c = 0; c < 5000; ++c) {
    const std::size_t cell = pick(rng);
    const StateBox box = domain.cell_state_box(cell);
    domain.box_observations(box, lo, hi);
    domain.sample_observations(box, 4, rng, samples);
    for (Eigen::Index i = 0; i < samples.cols(); ++i) {
      bool held = false;  // by one of the arcs' boxes
      for (Eigen::Index k = 0; k < lo.cols() && !held; ++k)
        held = (samples.col(i).array() >= lo.col(k).array()).all() && (samples.col(i).array() <= hi.col(k).array()).all();
      INFO("seed 53, case " << c << ", cell " << cell << ", sample " << samples.col(i).transpose());
      CHECK(held);
    }
  }
}

TEST_CASE("the domain's successors, violations and truth are the exact engine's abstraction's") {
  const envs::DubinsCarParams params;
  const DubinsDomain domain(params, 32, 32);
  tabular::DubinsGridSpec spec;
  spec.x_cells = spec.y_cells = 32;
  spec.dynamics = params.dynamics;
  const tabular::DubinsAbstraction abstraction(spec);
  const tabular::ExactSafeSet exact = tabular::compute_exact_safe_set(tabular::dubins_grid(spec));
  REQUIRE(domain.cells() == spec.cells());
  std::vector<std::uint32_t> out;
  bool leaves = false;
  for (std::size_t cell = 0; cell < domain.cells(); cell += 7) {
    CHECK(domain.violates(cell) == abstraction.violates(cell));
    CHECK(domain.exact_safe(cell) == bool(exact.safe_state[cell]));
    for (std::size_t a = 0; a < 3; ++a) {
      domain.successors(cell, a, out, leaves);
      const tabular::DubinsImage image = abstraction.image(cell, int(a) - 1);
      CHECK(out == image.cells);
      CHECK(leaves == image.leaves_room);
    }
  }
  // Every piece of a subdivision lies in its parent.
  const CertificationDomain::Subdivision sub = domain.subdivided();
  REQUIRE(sub.domain->cells() == 4 * domain.cells());
  std::vector<double> lo, hi, plo, phi;
  for (std::size_t cell = 0; cell < sub.domain->cells(); cell += 5) {
    sub.domain->cell_box(cell, lo, hi);
    domain.cell_box(sub.parent[cell], plo, phi);
    for (std::size_t d = 0; d < lo.size(); ++d) {
      CHECK(lo[d] >= plo[d]);
      CHECK(hi[d] <= phi[d]);
    }
  }
}

TEST_CASE("the simulation check reports violations from cells falsely marked certified (seed 59)") {
  // Cells just outside the pillar, heading straight at it, marked certified by hand: whatever the
  // policy turns, a step or two later the car is inside, so nearly every start must violate.
  const DubinsDomain domain(envs::DubinsCarParams{}, 40, 40);
  neural::MlpShape shape;
  shape.inputs = 5;
  shape.hidden = {4};
  neural::Mlp<float> net(shape, 4096);
  net.parameters().setZero();  // Q_h = 0 for every turn: the policy goes straight (least effort)
  const SafetyCritic critic{{&net}, neural::Normalizer{}};
  CellVerdicts v;
  v.certified.assign(domain.cells(), 0);
  std::vector<double> lo, hi;
  std::size_t marked = 0;
  for (std::size_t cell = 0; cell < domain.cells(); ++cell) {
    domain.cell_box(cell, lo, hi);
    const double x = (lo[0] + hi[0]) / 2, y = (lo[1] + hi[1]) / 2, theta = (lo[2] + hi[2]) / 2, rho = std::hypot(x, y);
    const double towards = std::cos(theta - std::atan2(-y, -x));  // 1: heading at the pillar's centre
    if (rho > 0.75 && rho < 0.85 && towards > 0.99) v.certified[cell] = 1, ++marked;
  }
  REQUIRE(marked > 0);
  const SimulationCheck check = simulate_dubins_certified(domain, critic, v, 500, 20, 59);
  MESSAGE(marked << " cells marked; " << check.violations << " of 500 starts violate; first: " << check.first_violation);
  CHECK(check.violations > 450);
}

TEST_CASE("with subdivision, DubinsCar's truth is read on the finest grid: a cell is exact where all its pieces are") {
  // The engine's safe set is an inner approximation that a finer grid enlarges, so cells certified
  // through pieces are judged against the finer grid's set.
  const DubinsDomain domain(envs::DubinsCarParams{}, 24, 24);
  REQUIRE(domain.truth_depends_on_grid());
  neural::MlpShape shape;
  shape.inputs = 5;
  shape.hidden = {4};
  neural::Mlp<float> net(shape, 4096);
  net.parameters().setZero();
  net.bias(1)(0) = -1;  // claims every cell
  const SafetyCritic critic{{&net}, neural::Normalizer{}};
  const CellVerdicts v = certify(domain, critic, {.threads = 2, .subdivide = 1});
  const CertificationDomain::Subdivision sub = domain.subdivided();
  REQUIRE(v.finest_exact.size() == domain.cells());
  std::vector<std::uint8_t> all(domain.cells(), 1);
  for (std::size_t cell = 0; cell < sub.domain->cells(); ++cell) all[sub.parent[cell]] &= std::uint8_t(sub.domain->exact_safe(cell));
  std::size_t finer = 0;
  for (std::size_t cell = 0; cell < domain.cells(); ++cell) {
    CHECK(v.exact[cell] == all[cell]);
    finer += all[cell] && !domain.exact_safe(cell);
  }
  MESSAGE(finer << " cells exact on the finer grid only");
  CHECK(finer > 0);  // the finer grid proves more than the coarse one
}
