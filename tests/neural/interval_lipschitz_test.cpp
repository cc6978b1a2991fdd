// The interval Lipschitz bound of a network (interval_lipschitz.hpp): it bounds the output's change
// over random pairs of inputs, its parameter gradient matches central differences, and it ignores
// the inputs it is not asked about (the action columns of a critic).
#include "support/property.hpp"

#include "gdcbf/neural/interval_lipschitz.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace gdcbf;
using namespace gdcbf::neural;

namespace {

using MatrixD = Matrix<double>;
using VectorD = Vector<double>;

Mlp<double> random_network(std::mt19937_64& rng, int inputs, std::vector<int> hidden, Activation activation) {
  Mlp<double> net(MlpShape{inputs, std::move(hidden), 1, activation, Activation::identity}, 2);
  net.initialize(rng);
  // Scale the weights up so that the bound is far from 1 and cancellations inside it matter.
  net.parameters() *= 3.0;
  return net;
}

}  // namespace

TEST_CASE("the interval Lipschitz bound holds for pairs of inputs differing in the chosen inputs only (2000 cases, seed 11)") {
  test::Draw draw(11);
  test::Cases cases("|f(x) - f(y)| <= P max |x_i - y_i| + 1e-9 (1 + |f|)", 11);
  for (std::size_t i = 0; i < 2000; ++i) {
    const int inputs = 2 + int(draw.index(5)), first = int(draw.index(std::size_t(inputs - 1)));
    const int count = 1 + int(draw.index(std::size_t(inputs - first)));
    const Activation activation = draw.coin() ? Activation::relu : Activation::tanh;
    Mlp<double> net = random_network(draw.engine(), inputs, {1 + int(draw.index(9)), 1 + int(draw.index(9))}, activation);
    const double bound = interval_lipschitz_bound(net, first, count);
    MatrixD x(inputs, 2);
    for (int r = 0; r < inputs; ++r) x(r, 0) = x(r, 1) = draw.uniform(-2, 2);
    double step = 0;
    for (int r = first; r < first + count; ++r) {
      x(r, 1) = x(r, 0) + draw.uniform(-0.5, 0.5);
      step = std::max(step, std::abs(x(r, 1) - x(r, 0)));
    }
    const MatrixD out = net.forward(x);
    const double change = std::abs(out(0, 1) - out(0, 0));
    cases.expect(change <= bound * step + 1e-9 * (1 + std::abs(out(0, 0))), i, "change {} > bound {} x step {} ({} inputs, [{}, {}))",
                 change, bound, step, inputs, first, first + count);
  }
}

TEST_CASE("the interval Lipschitz gradient matches central differences and leaves biases and other inputs' weights alone (tolerance 1e-6)") {
  std::mt19937_64 rng(5);
  for (const auto& hidden : {std::vector<int>{7}, std::vector<int>{6, 5}, std::vector<int>{4, 5, 3}}) {
    Mlp<double> net = random_network(rng, 6, hidden, Activation::relu);
    const int first = 1, count = 3;
    VectorD gradient = VectorD::Constant(net.parameters().size(), 0.25);  // it adds to what is there
    const double bound = add_interval_lipschitz_gradient(net, first, count, 2.0, gradient);
    CHECK(bound == doctest::Approx(interval_lipschitz_bound(net, first, count)).epsilon(1e-15));
    gradient.array() -= 0.25;
    double worst = 0;
    for (Eigen::Index i = 0; i < net.parameters().size(); ++i) {
      const double saved = net.parameters()(i), h = 1e-6 * (1 + std::abs(saved));
      net.parameters()(i) = saved + h;
      const double up = 2.0 * interval_lipschitz_bound(net, first, count);
      net.parameters()(i) = saved - h;
      const double down = 2.0 * interval_lipschitz_bound(net, first, count);
      net.parameters()(i) = saved;
      worst = std::max(worst, std::abs((up - down) / (2 * h) - gradient(i)) / (1 + std::abs(gradient(i))));
    }
    INFO("hidden layers " << hidden.size());
    CHECK(worst < 1e-6);
    for (std::size_t l = 0; l < net.shape().num_layers(); ++l) {
      const std::ptrdiff_t bias = net.bias(l).data() - net.parameters().data();
      CHECK(gradient.segment(bias, net.bias(l).size()).cwiseAbs().maxCoeff() == 0.0);
    }
    const auto w0 = Eigen::Map<const MatrixD>(gradient.data(), net.weight(0).rows(), net.weight(0).cols());
    CHECK(w0.leftCols(first).cwiseAbs().maxCoeff() == 0.0);
    CHECK(w0.rightCols(6 - first - count).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("the interval Lipschitz bound refuses inputs outside the network and networks of several outputs") {
  std::mt19937_64 rng(2);
  Mlp<double> net = random_network(rng, 4, {3}, Activation::relu);
  CHECK_THROWS_WITH(interval_lipschitz_bound(net, 2, 3), "interval Lipschitz bound: inputs [2, 5) are not among the network's 4");
  Mlp<double> wide(MlpShape{4, {3}, 2}, 1);
  CHECK_THROWS_WITH(interval_lipschitz_bound(wide, 0, 4), "interval Lipschitz bound: the network has more than one output");
}
