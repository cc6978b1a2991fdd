// The online learner's parts against their definitions: the PID multiplier by hand, GAE against a
// direct sum, the network's forward-mode derivative against central differences, orthogonal
// initialisation, and one TRPO-Lagrangian update (its KL under the target, its surrogate improved, its
// state restored bit for bit from a checkpoint).
#include "support/property.hpp"

#include "gdcbf/neural/trpo_lagrangian.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace gdcbf;
using namespace gdcbf::neural;

TEST_CASE("PID multiplier: the error, the clipped integral and the rising-error derivative, by hand") {
  PidLagrangian pid;  // Kp 0.05, Ki 0.005, Kd 0.1
  // J 30 vs d 10: e 20, I 20, D 20 -> 1 + 0.1 + 2.
  CHECK(pid.update(30, 10) == doctest::Approx(3.1).epsilon(1e-12));
  // J 15: e 5, I 25, D max(0, 5 - 20) = 0 -> 0.25 + 0.125.
  CHECK(pid.update(15, 10) == doctest::Approx(0.375).epsilon(1e-12));
  // J 0: e -10, I 15, D 0 -> max(0, -0.5 + 0.075) = 0.
  CHECK(pid.update(0, 10) == 0.0);
  CHECK(pid.integral == doctest::Approx(15).epsilon(1e-12));
  // Far below the limit for long: the integral stops at 0, never below.
  for (int k = 0; k < 10; ++k) pid.update(0, 10);
  CHECK(pid.integral == 0.0);
  CHECK(pid.multiplier == 0.0);
}

TEST_CASE("GAE equals the direct sum of discounted TD errors, cut at episode ends, bootstrapped only at time-outs") {
  test::Cases cases("gae", 41);
  test::Draw draw(41);
  for (int c = 0; c < 200; ++c) {
    const int n = 1 + int(draw.index(30));
    Vector<float> x(n), v(n), v_next(n);
    std::vector<std::uint8_t> terminal(n, 0), end(n, 0);
    for (int t = 0; t < n; ++t) {
      x(t) = float(draw.uniform(-1, 1)), v(t) = float(draw.uniform(-2, 2)), v_next(t) = float(draw.uniform(-2, 2));
      if (draw.index(6) == 0 || t + 1 == n) end[std::size_t(t)] = 1, terminal[std::size_t(t)] = draw.coin();
    }
    const double gamma = draw.uniform(0.5, 1.0), lambda = draw.uniform(0.0, 1.0);
    const Vector<double> a = generalized_advantages(x, v, v_next, terminal, end, gamma, lambda);
    for (int t = 0; t < n; ++t) {
      double expected = 0, weight = 1;
      for (int u = t; u < n; ++u) {
        const double delta = x(u) + (terminal[std::size_t(u)] ? 0.0 : gamma * v_next(u)) - v(u);
        expected += weight * delta;
        weight *= gamma * lambda;
        if (end[std::size_t(u)]) break;
      }
      cases.expect(std::abs(a(t) - expected) <= 1e-9 * (1 + std::abs(expected)), std::size_t(c), "step {}: {} vs {}", t, a(t), expected);
    }
  }
}

TEST_CASE("The network's tangent equals central differences along random parameter directions (double, tolerance 1e-6)") {
  test::Cases cases("tangent", 42);
  test::Draw draw(42);
  for (int c = 0; c < 30; ++c) {
    const Activation hidden = draw.coin() ? Activation::relu : Activation::tanh;
    const Activation out = draw.coin() ? Activation::tanh : Activation::identity;
    const int inputs = 1 + int(draw.index(5)), outputs = 1 + int(draw.index(3)), batch = 1 + int(draw.index(9));
    Mlp<double> net(MlpShape{inputs, {1 + int(draw.index(7)), 1 + int(draw.index(7))}, outputs, hidden, out}, batch);
    net.initialize(draw.engine());
    Matrix<double> x(inputs, batch);
    for (Eigen::Index j = 0; j < x.size(); ++j) x.data()[j] = draw.uniform(-2, 2);
    Vector<double> direction(net.parameters().size());
    for (Eigen::Index j = 0; j < direction.size(); ++j) direction(j) = draw.uniform(-1, 1);
    net.forward(x);
    const Matrix<double> analytic = net.tangent(direction);
    const Vector<double> theta = net.parameters();
    const double h = 1e-6;
    net.parameters() = theta + h * direction;
    const Matrix<double> up = net.forward(x);
    net.parameters() = theta - h * direction;
    const Matrix<double> down = net.forward(x);
    const double error = ((up - down) / (2 * h) - analytic).cwiseAbs().maxCoeff();
    cases.expect(error <= 1e-6 * (1 + analytic.cwiseAbs().maxCoeff()), std::size_t(c), "error {}", error);
  }
}

TEST_CASE("Orthogonal initialisation: W W^T = I for wide layers and W^T W = I for tall ones, biases 0 (tolerance 1e-5)") {
  Mlp<float> net(MlpShape{5, {16, 16}, 3, Activation::relu, Activation::tanh}, 4);
  std::mt19937_64 rng(3);
  orthogonal_initialize(net, rng, 0.01);
  for (std::size_t l = 0; l < 3; ++l) {
    const Eigen::MatrixXd w = net.weight(l).cast<double>();
    const double scale = l == 2 ? 0.01 : 1.0;
    const Eigen::MatrixXd gram = w.rows() <= w.cols() ? Eigen::MatrixXd(w * w.transpose()) : Eigen::MatrixXd(w.transpose() * w);
    CHECK((gram / (scale * scale) - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff() < 1e-5);
    CHECK(net.bias(l).cwiseAbs().maxCoeff() == 0.0f);
  }
}

namespace {

OnPolicyBatch random_batch(std::mt19937_64& rng, int obs, int act, int episodes, int length) {
  std::normal_distribution<float> normal(0.0f, 1.0f);
  OnPolicyBatch b;
  const int n = episodes * length;
  b.observations.resize(obs, n), b.next_observations.resize(obs, n), b.actions.resize(act, n);
  b.rewards.resize(n), b.costs.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < obs; ++k) b.observations(k, i) = normal(rng), b.next_observations(k, i) = normal(rng);
    for (int k = 0; k < act; ++k) b.actions(k, i) = 0.6f * normal(rng);
    // Reward for a positive first action, cost for a large second one: an advantage to follow.
    b.rewards(i) = b.actions(0, i);
    b.costs(i) = act > 1 && std::abs(b.actions(1, i)) > 0.5f ? 1.0f : 0.0f;
    b.terminals.push_back(0);
    b.ends.push_back((i + 1) % length == 0);
  }
  for (int e = 0; e < episodes; ++e) b.episode_costs.push_back(b.costs.segment(e * length, length).sum());
  return b;
}

}  // namespace

TEST_CASE("A TRPO-Lagrangian update stays inside the trust region, moves the mean toward the advantage, and resumes bit for bit") {
  std::mt19937_64 rng(5);
  const OnPolicyBatch batch = random_batch(rng, 4, 2, 10, 50);
  TrpoLagrangianOptions o;
  o.hidden = {32, 32};
  TrpoLagrangian learner(4, 2, o, 500, 9);
  const Matrix<float> before = learner.mean_action(batch.observations);
  const TrpoUpdateStatistics s = learner.update(batch, 5.0);
  CHECK(s.accepted_steps >= 1);
  CHECK(s.kl < o.target_kl);
  CHECK(s.kl > 0.0);
  CHECK(s.multiplier > 0.0);  // the batch's mean episode cost is far above 5
  const Matrix<float> after = learner.mean_action(batch.observations);
  // Reward follows the first action: its mean rises on average.
  CHECK((after.row(0) - before.row(0)).mean() > 0.0f);

  Checkpoint c;
  learner.save(c, "learner/");
  TrpoLagrangian copy(4, 2, o, 500, 1234);
  copy.load(c, "learner/");
  const OnPolicyBatch next = random_batch(rng, 4, 2, 10, 50);
  learner.update(next, 5.0);
  copy.update(next, 5.0);
  CHECK(copy.actor().parameters() == learner.actor().parameters());
  CHECK(copy.log_std() == learner.log_std());
  CHECK(copy.pid().multiplier == learner.pid().multiplier);
}
