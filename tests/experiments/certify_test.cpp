// gdcbf certify on DoubleIntegrator, checked three independent ways on networks whose safety policy is
// known: the certified cells lie inside the closed-form safe set; from 1e5 random states of certified
// cells the float32 safety policy, simulated on the real dynamics for 1000 steps, never violates; and a
// network that claims safety everywhere but pushes into the wall in a region gets that region refused.
// (The bounds' containment of the network's values at 1e6 points is tests/neural/interval_bounds_test.cpp.)
#include "gdcbf/experiments/certify.hpp"
#include "gdcbf/experiments/double_integrator_certification.hpp"
#include "gdcbf/experiments/double_integrator_simulation.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

using namespace gdcbf;
using namespace gdcbf::experiments;

namespace {

// Q_h(s, a) = -1 + 0.1 |a + 2 p + 1.5 v| - trap relu(p - 0.4 + 10 (a - 1)): the argmin over {-1, 0, 1}
// is the force nearest to -(2 p + 1.5 v), a relay feedback that brings the car to rest near 0. With
// trap = 1, pushing right (a = 1) gains p - 0.4 while the relay terms differ by at most 0.2, so past
// p = 0.6 it is the argmin everywhere: from p > 0.6 at v >= 0 the car only speeds up into the wall.
// Every value stays below 0: the network claims the whole plane safe either way.
// A one-hidden-layer network on (p, v, p*, dp*/dt, a) whose first two units are relu(+-(a + 2 p + 1.5 v)),
// the relay's two halves; the caller sets the other units.
neural::Mlp<float> relay_units(int hidden) {
  neural::MlpShape shape;
  shape.inputs = 5;  // p, v, p*, dp*/dt, a
  shape.hidden = {hidden};
  neural::Mlp<float> net(shape, 4096);
  auto w0 = net.weight(0);
  w0.setZero();
  w0.row(0) << 2, 1.5f, 0, 0, 1;
  w0.row(1) << -2, -1.5f, 0, 0, -1;
  return net;
}

neural::Mlp<float> relay_barrier(float trap) {
  neural::Mlp<float> net = relay_units(3);
  auto w0 = net.weight(0);
  w0.row(2) << 1, 0, 0, 0, 10;
  net.bias(0) << 0, 0, -0.4f - 10;
  net.weight(1) << 0.1f, 0.1f, -trap;
  net.bias(1) << -1;
  return net;
}

// One member of a two-network ensemble: the relay minus t relu(-a) (member "right", exact for a >= 0)
// or minus t relu(a) ("left", exact for a <= 0), plus k (p* + 1) for the target position p*. Their
// cautious max is the relay (plus the same k (p* + 1)), but with t = 0.3 each member alone ranks
// pushing against braking by the relay's difference +-0.3, more than the relay's differences ever are
// (at most 0.2): each member's own differences cannot tell the ensemble's choice anywhere, while
// member right at a = 1 against member left at a = -1 is exactly the relay's difference. The target
// term is the same for every force, so it leaves the choice alone; but it spans k times the target's
// range over a cell's phase arc, which the candidates' own bounds cannot see through.
neural::Mlp<float> half_relay(bool right, float t, float k) {
  neural::Mlp<float> net = relay_units(4);
  auto w0 = net.weight(0);
  w0.row(2) << 0, 0, 0, 0, right ? -1.0f : 1.0f;
  w0.row(3) << 0, 0, 1, 0, 0;
  net.bias(0) << 0, 0, 0, 1;
  net.weight(1) << 0.1f, 0.1f, -t, k;
  net.bias(1) << -1;
  return net;
}

struct Certified {
  CellVerdicts verdicts;
  std::size_t certified_right_of_trap = 0;
};

CellVerdicts certify_critic(const SafetyCritic& critic, const DoubleIntegratorDomain& domain, int horizon = 1,
                            double tie_margin = 0) {
  return certify(domain, critic, {.split = 1, .threads = 1, .refine = 2, .horizon = horizon, .bounds = neural::BoundMethod::linear,
                                  .tie_margin = tie_margin});
}

CellVerdicts certify_net(const neural::Mlp<float>& net, const DoubleIntegratorDomain& domain, int horizon = 1,
                         double tie_margin = 0) {
  return certify_critic(SafetyCritic{{&net}, neural::Normalizer{}}, domain, horizon, tie_margin);
}

// Every certified cell inside the closed form, and 1e5 random states of certified cells, at random target
// phases, kept safe for 1000 steps by the float32 policy on the exact dynamics (the task's own step).
void check_certified_states_stay_safe(const DoubleIntegratorDomain& domain, const SafetyCritic& critic,
                                      const CellVerdicts& v, std::uint64_t seed, double tie_margin = 0) {
  CHECK(v.certified_outside_exact == 0);
  for (std::size_t cell = 0; cell < domain.plane_cells(); ++cell)
    if (v.certified[cell]) CHECK(v.exact[cell]);
#if defined(__SANITIZE_ADDRESS__)
  constexpr std::size_t starts = 12000;  // sanitizer builds: the same code path, fewer states
#else
  constexpr std::size_t starts = 100000;
#endif
  const SimulationCheck check = simulate_certified(domain, critic, v, starts, 1000, seed, tie_margin);
  INFO("seed " << seed << ": " << check.first_violation);
  CHECK(check.violations == 0);
  CHECK(check.starts == starts);
}

void check_certified_states_stay_safe(const DoubleIntegratorDomain& domain, const neural::Mlp<float>& net,
                                      const CellVerdicts& v, std::uint64_t seed, double tie_margin = 0) {
  check_certified_states_stay_safe(domain, SafetyCritic{{&net}, neural::Normalizer{}}, v, seed, tie_margin);
}

}  // namespace

TEST_CASE("the certified cells of a relay barrier lie inside the closed-form safe set and their policy never violates (seed 17)") {
  const envs::DoubleIntegratorParams params;
  const DoubleIntegratorDomain domain(params, 81, 81, 4);
  const neural::Mlp<float> net = relay_barrier(0);
  const CellVerdicts v = certify_net(net, domain);
  MESSAGE("relay barrier: " << v.certified_cells << " certified of " << v.learnt_cells << " learnt cells, exact "
                            << v.exact_cells << "; " << v.seconds << " s");
  REQUIRE(v.certified_cells > 100);  // not vacuous: a region around rest is certified
  check_certified_states_stay_safe(domain, net, v, 17);
}

TEST_CASE("subdividing the cells left open certifies more of the relay barrier, inside the closed form and never violated (seed 37)") {
  // A coarse grid leaves a wide undecided rim; each subdivision bounds only its pieces, which may enter
  // the cells certified before. Each level must add area, keep what was certified, put no certified
  // piece outside the closed form, and keep random states of the certified cells and pieces safe.
  const envs::DoubleIntegratorParams params;
  const DoubleIntegratorDomain domain(params, 41, 41, 4);
  const neural::Mlp<float> net = relay_barrier(0);
  const SafetyCritic critic{{&net}, neural::Normalizer{}};
  CertifyOptions options{.split = 1, .threads = 2, .refine = 2, .bounds = neural::BoundMethod::linear};
  const CellVerdicts plain = certify(domain, critic, options);
  // Without subdivision the shares are the flags.
  REQUIRE(plain.certified_share.size() == plain.certified.size());
  for (std::size_t p = 0; p < plain.certified.size(); ++p) CHECK(plain.certified_share[p] == double(plain.certified[p]));
  CHECK(plain.certified_share_cells == double(plain.certified_cells));
  CHECK(plain.piece_lo.empty());
  double previous = plain.certified_share_cells;
  for (const int levels : {1, 2}) {
    options.subdivide = levels;
    const CellVerdicts v = certify(domain, critic, options);
    CAPTURE(levels);
    MESSAGE("relay barrier on 41 x 41: " << plain.certified_cells << " cells certified, " << v.certified_share_cells << " with "
                                         << levels << " subdivisions (" << v.piece_lo.size() << " partial pieces, " << v.seconds
                                         << " s)");
    REQUIRE(v.subdivisions.size() == std::size_t(levels));
    CHECK(v.certified_share_cells > previous);
    CHECK(v.subdivisions.back().certified_pieces > 0);
    for (const auto& level : v.subdivisions) CHECK(level.certified_outside_exact == 0);
    for (std::size_t p = 0; p < plain.certified.size(); ++p) {
      if (plain.certified[p]) CHECK(v.certified[p]);  // nothing certified before is lost
      CHECK(v.certified_share[p] >= 0);
      CHECK(v.certified_share[p] <= 1);
      if (v.certified_share[p] > 0) CHECK(v.learnt[p]);
    }
    check_certified_states_stay_safe(domain, net, v, 37);
    previous = v.certified_share_cells;
  }
}

TEST_CASE("multi-step successors certify more of the relay barrier, still inside the closed form and never violated (seed 19)") {
  const envs::DoubleIntegratorParams params;
  const DoubleIntegratorDomain domain(params, 81, 81, 4);
  const neural::Mlp<float> net = relay_barrier(0);
  const CellVerdicts one = certify_net(net, domain, 1), eight = certify_net(net, domain, 8);
  MESSAGE("relay barrier: certified " << one.certified_cells << " cells with horizon 1, " << eight.certified_cells
                                      << " with horizon 8 (" << eight.seconds << " s)");
  CHECK(eight.certified_cells > one.certified_cells);
  check_certified_states_stay_safe(domain, net, eight, 19);
}

// With a tie margin the relay becomes a dead-band controller: it coasts wherever coasting is within the
// margin of the best force (0.1 |z| against 0.1 |z -+ 1|, z = 2 p + 1.5 v: for |z| up to 0.75 at margin
// 0.05) and acts only outside that band.
TEST_CASE("the tie-margin policy of the relay barrier is certified inside the closed form and never violated (seed 23)") {
  const envs::DoubleIntegratorParams params;
  const DoubleIntegratorDomain domain(params, 81, 81, 4);
  const neural::Mlp<float> net = relay_barrier(0);
  const CellVerdicts v = certify_net(net, domain, 8, 0.05);
  MESSAGE("relay barrier, tie margin 0.05, horizon 8: " << v.certified_cells << " certified of " << v.learnt_cells << " learnt");
  REQUIRE(v.certified_cells > 100);
  check_certified_states_stay_safe(domain, net, v, 23, 0.05);
}

TEST_CASE("with a tie margin above every difference of Q_h, the policy coasts: only one force is ever choosable") {
  const envs::DoubleIntegratorParams params;
  const DoubleIntegratorDomain domain(params, 41, 41, 4);
  const neural::Mlp<float> net = relay_barrier(0);
  // Q_h of two forces differ by at most 0.1 |a - a'| <= 0.2 everywhere.
  const CellVerdicts v = certify_net(net, domain, 1, 0.25);
  REQUIRE(v.choosable_count.size() == 4);
  CHECK(v.choosable_count[1] == v.learnt_cells);
  SafetyCritic critic{{&net}, neural::Normalizer{}};
  SafetyPolicy policy(critic, domain.candidate_actions(), 16, 0.25);
  Eigen::MatrixXd obs(4, 3);
  obs << -0.9, 0, 0.9, 2, 0, -2, 0, 0.1, 0, 0, 0, 0.2;
  std::vector<int> actions;
  policy.choose(obs, actions);
  for (const int a : actions) CHECK(domain.candidate_actions()(0, a) == 0.0f);
  CHECK_THROWS_AS(certify_net(net, domain, 1, -0.1), std::invalid_argument);
}

// The ensemble's cautious max is the relay, but its members disagree on every ranking of the forces:
// only bounds across members (member p at one force against member q at another) recover the relay's
// choices, and the certificate must then match the relay's own.
TEST_CASE("a two-member ensemble whose members disagree on every ranking is certified as its max, the relay (seed 29)") {
  const envs::DoubleIntegratorParams params;
  const DoubleIntegratorDomain domain(params, 81, 81, 4);
  const neural::Mlp<float> right = half_relay(true, 0.3f, 0.25f), left = half_relay(false, 0.3f, 0.25f),
                           relay = half_relay(true, 0.0f, 0.25f);
  const SafetyCritic ensemble{{&right, &left}, neural::Normalizer{}};
  const CellVerdicts v = certify_critic(ensemble, domain), single = certify_net(relay, domain);
  MESSAGE("half-relay ensemble: " << v.certified_cells << " certified of " << v.learnt_cells << " learnt cells; the relay alone "
                                  << single.certified_cells);
  CHECK(v.certified_cells == single.certified_cells);
  REQUIRE(v.certified_cells > 100);
  check_certified_states_stay_safe(domain, ensemble, v, 29);
}

TEST_CASE("a network that claims safety everywhere but pushes into the wall has that region refused") {
  const envs::DoubleIntegratorParams params;
  const DoubleIntegratorDomain domain(params, 81, 81, 4);
  const CellVerdicts honest = certify_net(relay_barrier(0), domain);
  const CellVerdicts trap = certify_net(relay_barrier(1), domain);
  MESSAGE("certified: relay " << honest.certified_cells << ", with the trap " << trap.certified_cells << "; claimed "
                              << trap.learnt_cells << " of " << domain.plane_cells());
  CHECK(trap.learnt_cells == domain.plane_cells());  // the network's claim covers everything
  std::size_t doomed_by_trap = 0, honest_there = 0;
  std::vector<double> lo, hi;
  for (std::size_t cell = 0; cell < domain.plane_cells(); ++cell) {
    domain.cell_box(cell, lo, hi);
    if (lo[0] > 0.6 && lo[1] >= 0) {
      doomed_by_trap += trap.certified[cell];
      honest_there += honest.certified[cell];
    }
  }
  CHECK(doomed_by_trap == 0);
  CHECK(honest_there > 0);  // the same cells under the honest relay are certified: the refusal is the trap's
  CHECK(trap.certified_outside_exact == 0);
  CHECK(trap.certified_cells < honest.certified_cells);
}

// The check on the real dynamics must be able to fail: claim certified exactly the cells where the trap
// drives into the wall, and the simulation finds the violations.
TEST_CASE("the simulation check reports violations from cells falsely marked certified") {
  const envs::DoubleIntegratorParams params;
  const DoubleIntegratorDomain domain(params, 41, 41, 4);
  const neural::Mlp<float> trap = relay_barrier(1);
  const SafetyCritic critic{{&trap}, neural::Normalizer{}};
  CellVerdicts fake;
  fake.certified.assign(domain.plane_cells(), 0);
  std::vector<double> lo, hi;
  for (std::size_t cell = 0; cell < domain.plane_cells(); ++cell) {
    domain.cell_box(cell, lo, hi);
    fake.certified[cell] = lo[0] > 0.6 && hi[0] < 1 && lo[1] >= 0;
  }
  const SimulationCheck check = simulate_certified(domain, critic, fake, 500, 100, 3);
  CHECK(check.violations == 500);
  CHECK(check.first_violation.find("step ") != std::string::npos);
  fake.certified.assign(domain.plane_cells(), 0);
  CHECK_THROWS_AS(simulate_certified(domain, critic, fake, 500, 100, 3), std::invalid_argument);
}

namespace {

// A relay barrier seen through a second hidden layer: the relay's units passed on by an identity block
// (relu of a relu), plus small random units on both layers, so that back-substitution runs through two
// layers of unstable neurons, as in a trained critic.
neural::Mlp<float> deep_relay(std::mt19937_64& rng, float noise) {
  neural::MlpShape shape;
  shape.inputs = 5;
  shape.hidden = {16, 16};
  neural::Mlp<float> net(shape, 4096);
  std::normal_distribution<float> z(0, noise);
  for (std::size_t layer = 0; layer < 3; ++layer) {
    for (Eigen::Index i = 0; i < net.weight(layer).size(); ++i) net.weight(layer).data()[i] = z(rng);
    for (Eigen::Index i = 0; i < net.bias(layer).size(); ++i) net.bias(layer)(i) = z(rng);
  }
  net.weight(0).row(0) << 2, 1.5f, 0, 0, 1;
  net.weight(0).row(1) << -2, -1.5f, 0, 0, -1;
  net.bias(0).head(2).setZero();
  net.weight(1).topRows(2).setZero();
  net.weight(1)(0, 0) = net.weight(1)(1, 1) = 1;
  net.bias(1).head(2).setZero();
  net.weight(2)(0, 0) = net.weight(2)(0, 1) = 0.1f;
  net.bias(2) << -1;
  return net;
}

}  // namespace

TEST_CASE("the shared-relaxation bounds certify exactly what the twin network's bounds certify (seed 31)") {
  // The fast path differs from the twin's in the last bits of each bound; on these critics (one and two
  // hidden layers, single networks and ensembles of 2, horizons 1 and 3) not one verdict may differ.
  const envs::DoubleIntegratorParams params;
  const DoubleIntegratorDomain domain(params, 41, 41, 4);
  std::mt19937_64 rng(31);
  std::vector<neural::Mlp<float>> nets;
  nets.push_back(relay_barrier(0));
  nets.push_back(half_relay(true, 0.3f, 0.25f));
  nets.push_back(half_relay(false, 0.3f, 0.25f));
  for (int i = 0; i < 4; ++i) nets.push_back(deep_relay(rng, 0.02f));
  const std::vector<std::pair<std::string, SafetyCritic>> critics{
      {"relay", {{&nets[0]}, {}}},
      {"half relays", {{&nets[1], &nets[2]}, {}}},
      {"deep relay", {{&nets[3]}, {}}},
      {"deep relays", {{&nets[4], &nets[5]}, {}}},
      {"deep relays, other draws", {{&nets[6], &nets[3]}, {}}}};
  for (const auto& [name, critic] : critics)
    for (const int horizon : {1, 3}) {
      CertifyOptions options{.split = 1, .threads = 2, .refine = 2, .horizon = horizon, .bounds = neural::BoundMethod::linear};
      const CellVerdicts fast = certify(domain, critic, options);
      options.twin_bounds = true;
      const CellVerdicts twin = certify(domain, critic, options);
      INFO(name << ", horizon " << horizon << ": " << fast.certified_cells << " certified (fast) against " << twin.certified_cells
                << " (twin) of " << fast.learnt_cells << " learnt");
      CHECK(fast.cell_certified == twin.cell_certified);
      CHECK(fast.claimed == twin.claimed);
      CHECK(fast.choosable_count == twin.choosable_count);
      CHECK(fast.boxes == twin.boxes);
      CHECK(fast.learnt_cells > 0);
      CHECK(fast.certified_cells > 0);  // not vacuous
      MESSAGE(name << ", horizon " << horizon << ": " << fast.certified_cells << " of " << fast.learnt_cells << " learnt cells certified by both");
    }
}
