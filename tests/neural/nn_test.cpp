// Networks against finite differences in double: every activation, the input gradient, every loss
// through a network, the Gaussian actor's AWR loss (network and log std), Adam against its formula,
// soft updates, the initialisation's bounds, and a tiny regression that must be learnt.
#include "support/property.hpp"

#include "gdcbf/core/losses.hpp"
#include "gdcbf/neural/adam.hpp"
#include "gdcbf/neural/gaussian_actor.hpp"
#include "gdcbf/neural/mlp.hpp"

#include <doctest/doctest.h>

#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <numeric>
#include <thread>

using namespace gdcbf;
using namespace gdcbf::neural;

namespace {

using MatrixD = Matrix<double>;
using VectorD = Vector<double>;

// Central differences of f over every parameter; the largest error relative to 1 + |analytic|.
double worst_gradient_error(VectorD& theta, const VectorD& analytic, const std::function<double()>& f) {
  double worst = 0;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    const double saved = theta(i), h = 1e-6 * (1 + std::abs(saved));
    theta(i) = saved + h;
    const double up = f();
    theta(i) = saved - h;
    const double down = f();
    theta(i) = saved;
    worst = std::max(worst, std::abs((up - down) / (2 * h) - analytic(i)) / (1 + std::abs(analytic(i))));
  }
  return worst;
}

MatrixD random_matrix(std::mt19937_64& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixD m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
  return m;
}

// What runs a float network's products: each kernel in float32, and oneDNN's with bfloat16 operands.
struct ProductKind {
  MatrixKernel kernel;
  Precision precision;
  std::string name() const { return fmt::format("{}/{}", to_string(kernel), to_string(precision)); }
};
const ProductKind product_kinds[] = {
    {MatrixKernel::eigen, Precision::f32}, {MatrixKernel::onednn, Precision::f32}, {MatrixKernel::onednn, Precision::bf16}};
constexpr std::size_t product_kind_count = std::size(product_kinds);

// L = sum_ij target_ij * out_ij + 0.5 out_ij^2: a loss whose gradient d_out = target + out is known.
double probe_loss(Mlp<double>& net, const MatrixD& x, const MatrixD& target) {
  const MatrixD out = net.forward(x);
  return (target.array() * out.array() + 0.5 * out.array().square()).sum();
}

}  // namespace

TEST_CASE("MLP gradients match central differences for every activation, in double, tolerance 1e-6") {
  std::mt19937_64 rng(7);
  for (const Activation hidden : {Activation::relu, Activation::tanh, Activation::identity}) {
    for (const Activation output : {Activation::identity, Activation::tanh}) {
      Mlp<double> net(MlpShape{5, {7, 6}, 3, hidden, output}, 9);
      net.initialize(rng);
      const MatrixD x = random_matrix(rng, 5, 9), target = random_matrix(rng, 3, 9);
      const MatrixD out = net.forward(x);
      VectorD gradient = VectorD::Zero(net.parameters().size());
      MatrixD d_input(5, 9);
      net.backward(target + out, gradient, &d_input);
      INFO("hidden " << to_string(hidden) << ", output " << to_string(output));
      CHECK(worst_gradient_error(net.parameters(), gradient, [&] { return probe_loss(net, x, target); }) < 1e-6);
      // The input gradient the same way.
      MatrixD xs = x;
      VectorD flat = Eigen::Map<VectorD>(xs.data(), xs.size());
      const VectorD analytic = Eigen::Map<const VectorD>(d_input.data(), d_input.size());
      const double err = worst_gradient_error(flat, analytic, [&] {
        Eigen::Map<VectorD>(xs.data(), xs.size()) = flat;
        return probe_loss(net, xs, target);
      });
      CHECK(err < 1e-6);
    }
  }
}

TEST_CASE("backward adds to the gradient, so ensembles and repeated passes accumulate") {
  std::mt19937_64 rng(3);
  Mlp<double> net(MlpShape{3, {4}, 1}, 5);
  net.initialize(rng);
  const MatrixD x = random_matrix(rng, 3, 5), d = random_matrix(rng, 1, 5);
  VectorD once = VectorD::Zero(net.parameters().size()), twice = once;
  net.forward(x);
  net.backward(d, once);
  net.backward(d, twice);
  net.backward(d, twice);
  CHECK((twice - 2 * once).norm() <= 1e-12 * (1 + once.norm()));
}

// The scratch that evaluate and backward share between every network of a thread must be invisible:
// each network's numbers are those it gives alone, whatever ran on the thread between its passes.
TEST_CASE("evaluate gives forward's outputs bit for bit, keeps nothing, and networks sharing a thread do not disturb each other") {
  constexpr std::uint64_t seed = 41;
  test::Draw draw(seed);
  test::Cases cases("scratch shared by the networks of a thread", seed);
  const auto random_shape = [&] {
    MlpShape shape{int(1 + draw.index(12)), {}, int(1 + draw.index(3))};
    for (std::size_t l = 0, layers = 1 + draw.index(3); l < layers; ++l) shape.hidden.push_back(int(1 + draw.index(70)));
    shape.hidden_activation = draw.coin() ? Activation::relu : Activation::tanh;
    return shape;
  };
  const auto random_float = [&](Eigen::Index rows, Eigen::Index cols) {
    return Matrix<float>(random_matrix(draw.engine(), rows, cols).cast<float>());
  };
  for (std::size_t k = 0; k < 120; ++k) {
    const ProductKind kind = product_kinds[k % product_kind_count];
    const MlpShape shape_a = random_shape(), shape_b = random_shape();
    const int n = int(1 + draw.index(80));
    Mlp<float> a(shape_a, n), b(shape_b, n);
    a.set_kernel(kind.kernel, kind.precision);
    b.set_kernel(kind.kernel, kind.precision);
    a.initialize(draw.engine());
    b.initialize(draw.engine());
    Mlp<float> alone = a;
    // a's input as the top rows of a taller matrix: evaluate reads it in place, at that stride.
    const Matrix<float> tall = random_float(shape_a.inputs + 3, n), x_b = random_float(shape_b.inputs, n);
    const Matrix<float> x_a = tall.topRows(shape_a.inputs), d_a = random_float(shape_a.outputs, n),
                        d_b = random_float(shape_b.outputs, n);

    const Matrix<float> expected_out = alone.forward(x_a);
    Vector<float> expected_gradient = Vector<float>::Zero(alone.parameters().size());
    alone.backward(d_a, expected_gradient);

    const Matrix<float> out = a.forward(x_a);
    const Matrix<float> evaluated = a.evaluate(tall.topRows(shape_a.inputs));
    b.forward(x_b);
    Vector<float> gradient_b = Vector<float>::Zero(b.parameters().size());
    b.backward(d_b, gradient_b);
    const Matrix<float> evaluated_b = b.evaluate(x_b);
    a.evaluate(random_float(shape_a.inputs, n));  // another input: a's cache must still hold x_a's pass
    Vector<float> gradient = Vector<float>::Zero(a.parameters().size());
    a.backward(d_a, gradient);  // differentiates a's last forward, after all of b's passes
    Matrix<float> on_other_thread;
    std::thread([&] { on_other_thread = a.evaluate(x_a); }).join();

    cases.expect(out == expected_out && evaluated == expected_out && on_other_thread == expected_out, k,
                 "{}: {} -> {} -> {}, batch {}: outputs differ", kind.name(), shape_a.inputs, fmt::join(shape_a.hidden, ","),
                 shape_a.outputs, n);
    cases.expect(gradient == expected_gradient, k, "{}: {} -> {} -> {}, batch {}: the gradient differs after another network's passes",
                 kind.name(), shape_a.inputs, fmt::join(shape_a.hidden, ","), shape_a.outputs, n);
    cases.expect(evaluated_b.rows() == shape_b.outputs && evaluated_b.cols() == n, k, "evaluate's view is {} x {}",
                 evaluated_b.rows(), evaluated_b.cols());
  }
  CHECK(cases.failures() == 0);
}

// The trainer fills each forward pass in two column ranges, on whichever threads its plan says; the
// numbers must not depend on that. (Eigen's products take columns 4 and 8 at a time from a product's
// first column, so ranges that start at multiples of 8 see every column in the same kernel path;
// oneDNN's run over k in one order for any number of columns but one, which it takes as a
// matrix-vector product.)
TEST_CASE("a forward pass filled in column ranges gives the whole pass's outputs and gradients bit for bit") {
  constexpr std::uint64_t seed = 43;
  test::Draw draw(seed);
  test::Cases cases("forward in column ranges", seed);
  for (std::size_t k = 0; k < 240; ++k) {
    const ProductKind kind = product_kinds[k % product_kind_count];
    MlpShape shape{int(1 + draw.index(40)), {}, int(1 + draw.index(3))};
    for (std::size_t l = 0, layers = 1 + draw.index(3); l < layers; ++l) shape.hidden.push_back(int(1 + draw.index(70)));
    shape.hidden_activation = draw.coin() ? Activation::relu : Activation::tanh;
    const Eigen::Index n = Eigen::Index(1 + draw.index(140));
    // Range starts: multiples of 8 below n - 1 (every range at least two columns), one to three ranges,
    // in a random order of filling.
    std::vector<Eigen::Index> starts{0};
    for (std::size_t r = draw.index(3); r > 0 && n > 9; --r) starts.push_back(8 * Eigen::Index(1 + draw.index(std::size_t((n - 2) / 8))));
    std::sort(starts.begin(), starts.end());
    starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
    Mlp<float> whole(shape, int(n));
    whole.set_kernel(kind.kernel, kind.precision);
    whole.initialize(draw.engine());
    Mlp<float> parts = whole;
    const Matrix<float> x = random_matrix(draw.engine(), shape.inputs, n).cast<float>();
    const Matrix<float> d_out = random_matrix(draw.engine(), shape.outputs, n).cast<float>();
    const Matrix<float> expected = whole.forward(x);
    Vector<float> expected_gradient = Vector<float>::Zero(whole.parameters().size());
    Matrix<float> expected_d_input(shape.inputs, n), d_input(shape.inputs, n);
    whole.backward(d_out, expected_gradient, &expected_d_input);

    parts.begin_forward(n);
    Matrix<float> out(shape.outputs, n);
    std::vector<std::size_t> fill(starts.size());
    std::iota(fill.begin(), fill.end(), 0);
    std::shuffle(fill.begin(), fill.end(), draw.engine());
    for (std::size_t r : fill) {
      const Eigen::Index first = starts[r], count = (r + 1 < starts.size() ? starts[r + 1] : n) - first;
      out.middleCols(first, count) = parts.forward_columns(x.middleCols(first, count), first);
    }
    Vector<float> gradient = Vector<float>::Zero(parts.parameters().size());
    parts.backward(d_out, gradient, &d_input);
    cases.expect(out == expected, k, "{}: {} -> {} -> {}, batch {}, ranges from {}: outputs differ", kind.name(),
                 shape.inputs, fmt::join(shape.hidden, ","), shape.outputs, n, fmt::join(starts, ","));
    cases.expect(gradient == expected_gradient && d_input == expected_d_input, k,
                 "{}: {} -> {} -> {}, batch {}, ranges from {}: gradients differ", kind.name(), shape.inputs,
                 fmt::join(shape.hidden, ","), shape.outputs, n, fmt::join(starts, ","));
  }
  CHECK(cases.failures() == 0);
  Mlp<float> net(MlpShape{3, {4}, 2}, 16);
  CHECK_THROWS_WITH_AS(net.begin_forward(17), "Mlp::begin_forward: 17 columns; the network takes 1 to 16", std::invalid_argument);
  net.begin_forward(10);
  CHECK_THROWS_WITH_AS(net.forward_columns(Matrix<float>::Zero(3, 4), 8),
                       "Mlp::forward_columns: columns 8 to 12 of 3 rows; the pass begun has 10 columns of 3", std::invalid_argument);
}

// Backward runs a one-unit layer's input gradient as an outer product, with the derivative of the layer
// below applied column by column. A two-unit copy whose second unit has zero weights and a zero d_out
// runs the matrix-product path instead, and its sums of one nonzero term are the same products: the
// layers below and the input must get the same numbers.
TEST_CASE("a one-unit layer's backward pass gives the layers below what the matrix-product path gives") {
  constexpr std::uint64_t seed = 47;
  test::Draw draw(seed);
  test::Cases cases("one-unit layer's backward", seed);
  for (std::size_t k = 0; k < 120; ++k) {
    // bf16 rounds the two-unit layer's operands, while a one-unit layer's products stay float32.
    const ProductKind kind = product_kinds[k % 2];
    MlpShape shape{int(1 + draw.index(40)), {}, 1};
    for (std::size_t l = 0, layers = draw.index(3); l < layers; ++l) shape.hidden.push_back(int(1 + draw.index(70)));
    shape.hidden_activation = draw.coin() ? Activation::relu : Activation::tanh;
    const Eigen::Index n = Eigen::Index(1 + draw.index(140));
    Mlp<float> one(shape, int(n));
    one.initialize(draw.engine());
    MlpShape wider = shape;
    wider.outputs = 2;
    Mlp<float> two(wider, int(n));
    one.set_kernel(kind.kernel, kind.precision);
    two.set_kernel(kind.kernel, kind.precision);
    const std::size_t top = shape.num_layers() - 1;
    two.parameters().setZero();
    for (std::size_t l = 0; l < top; ++l) two.weight(l) = one.weight(l), two.bias(l) = one.bias(l);
    two.weight(top).row(0) = one.weight(top);
    two.bias(top)(0) = one.bias(top)(0);
    const Matrix<float> x = random_matrix(draw.engine(), shape.inputs, n).cast<float>();
    Matrix<float> d_out = Matrix<float>::Zero(2, n);
    d_out.row(0) = random_matrix(draw.engine(), 1, n).cast<float>();
    one.forward(x);
    two.forward(x);
    Vector<float> g_one = Vector<float>::Zero(one.parameters().size()), g_two = Vector<float>::Zero(two.parameters().size());
    Matrix<float> in_one(shape.inputs, n), in_two(shape.inputs, n);
    one.backward(d_out.topRows(1), g_one, &in_one);
    two.backward(d_out, g_two, &in_two);
    const Eigen::Index below = g_one.size() - Eigen::Index(shape.fan_in(top) + 1);  // every layer's but the top's
    cases.expect(in_one == in_two && g_one.head(below) == g_two.head(below), k, "{}: {} -> {} -> 1 ({}), batch {}: the paths differ",
                 kind.name(), shape.inputs, fmt::join(shape.hidden, ","), to_string(shape.hidden_activation), n);
  }
  CHECK(cases.failures() == 0);
}

// Both kernels compute the same sums in float: against the same network in double, each is within
// float rounding of the exact products (tolerance 1e-4 of the values' scale, for sums of up to 600
// terms), outputs, parameter gradients and input gradients alike.
TEST_CASE("the eigen and onednn kernels give a float network the double network's values within 1e-4") {
  constexpr std::uint64_t seed = 53;
  test::Draw draw(seed);
  test::Cases cases("kernels against double", seed);
  for (std::size_t k = 0; k < 40; ++k) {
    MlpShape shape{int(1 + draw.index(72)), {}, int(1 + draw.index(3))};
    for (std::size_t l = 0, layers = 1 + draw.index(3); l < layers; ++l) shape.hidden.push_back(int(1 + draw.index(300)));
    shape.hidden_activation = draw.coin() ? Activation::relu : Activation::tanh;
    const Eigen::Index n = Eigen::Index(1 + draw.index(600));
    Mlp<double> exact(shape, int(n));
    exact.initialize(draw.engine());
    const MatrixD x = random_matrix(draw.engine(), shape.inputs, n), d_out = random_matrix(draw.engine(), shape.outputs, n);
    const MatrixD out = exact.forward(x);
    VectorD gradient = VectorD::Zero(exact.parameters().size());
    MatrixD d_input(shape.inputs, n);
    exact.backward(d_out, gradient, &d_input);
    const auto scaled_error = [](const auto& approximate, const auto& reference) {
      return (approximate.template cast<double>() - reference).cwiseAbs().maxCoeff() / (1 + reference.cwiseAbs().maxCoeff());
    };
    for (MatrixKernel kernel : matrix_kernels) {
      Mlp<float> net(shape, int(n));
      net.set_kernel(kernel);
      net.parameters() = exact.parameters().cast<float>();
      const Matrix<float> out_f = net.forward(x.cast<float>());
      Vector<float> gradient_f = Vector<float>::Zero(net.parameters().size());
      Matrix<float> d_input_f(shape.inputs, n);
      net.backward(d_out.cast<float>(), gradient_f, &d_input_f);
      const double worst = std::max({scaled_error(out_f, out), scaled_error(gradient_f, gradient), scaled_error(d_input_f, d_input)});
      cases.expect(worst <= 1e-4, k, "{}: {} -> {} -> {}, batch {}: error {:.3g} of the values' scale", to_string(kernel),
                   shape.inputs, fmt::join(shape.hidden, ","), shape.outputs, n, worst);
    }
  }
  CHECK(cases.failures() == 0);
  CHECK(parse_matrix_kernel("onednn") == MatrixKernel::onednn);
  CHECK_THROWS_WITH_AS(parse_matrix_kernel("mkl"), "unknown matrix kernel 'mkl' (eigen, onednn)", std::invalid_argument);
}

namespace {

// x rounded to the nearest bfloat16 (ties to even), as a float: the top 16 bits of its pattern.
float bfloat16_rounded(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits = (bits + 0x7fffu + ((bits >> 16) & 1u)) & 0xffff0000u;
  float rounded;
  std::memcpy(&rounded, &bits, sizeof rounded);
  return rounded;
}

MatrixD bfloat16_rounded(const Matrix<float>& m) {
  return m.unaryExpr([](float v) { return bfloat16_rounded(v); }).cast<double>();
}

}  // namespace

// The mixed-precision mode's meaning, exactly: a layer's three products are those of its operands
// rounded to bfloat16, summed in float32. One linear layer, so that every operand is an input of the
// test; against the same sums in double, within 1e-5 of the values' scale (float32 sums of up to
// 300 terms). Deeper networks then stay within 2^-4 of the float32 network's scale: each rounded
// operand pair adds up to 2^-8 of relative error, a pass through four layers and back chains up to
// eight such products, and 2 is the margin (the cases measure 0.012 to 0.025).
TEST_CASE("bf16 products are the products of the operands rounded to bfloat16, with float32 sums") {
  constexpr std::uint64_t seed = 59;
  test::Draw draw(seed);
  test::Cases cases("bfloat16 products", seed);
  const auto random_float = [&](Eigen::Index rows, Eigen::Index cols) {
    return Matrix<float>(random_matrix(draw.engine(), rows, cols).cast<float>());
  };
  const auto scaled_error = [](const auto& approximate, const auto& reference) {
    return (approximate.template cast<double>() - reference).cwiseAbs().maxCoeff() / (1 + reference.cwiseAbs().maxCoeff());
  };
  for (std::size_t k = 0; k < 60; ++k) {
    const MlpShape shape{int(1 + draw.index(300)), {}, int(2 + draw.index(300))};
    const Eigen::Index n = Eigen::Index(2 + draw.index(300));
    Mlp<float> net(shape, int(n));
    net.set_kernel(MatrixKernel::onednn, Precision::bf16);
    net.initialize(draw.engine());
    const Matrix<float> x = random_float(shape.inputs, n), d_out = random_float(shape.outputs, n);
    const Matrix<float> out = net.forward(x);
    Vector<float> gradient = Vector<float>::Zero(net.parameters().size());
    Matrix<float> d_input(shape.inputs, n);
    net.backward(d_out, gradient, &d_input);

    const MatrixD w = bfloat16_rounded(Matrix<float>(net.weight(0))), xr = bfloat16_rounded(x), dr = bfloat16_rounded(d_out);
    const MatrixD expected_out = (w * xr).colwise() + net.bias(0).cast<double>();
    const MatrixD expected_grad_w = dr * xr.transpose(), expected_d_input = w.transpose() * dr;
    const Eigen::Map<const Matrix<float>> grad_w(gradient.data(), shape.outputs, shape.inputs);
    const double worst = std::max({scaled_error(out, expected_out), scaled_error(Matrix<float>(grad_w), expected_grad_w),
                                   scaled_error(d_input, expected_d_input)});
    cases.expect(worst <= 1e-5, k, "{} -> {}, batch {}: error {:.3g} of the values' scale", shape.inputs, shape.outputs, n, worst);
  }
  for (std::size_t k = 0; k < 30; ++k) {
    MlpShape shape{int(1 + draw.index(72)), {}, int(1 + draw.index(3))};
    for (std::size_t l = 0, layers = 1 + draw.index(3); l < layers; ++l) shape.hidden.push_back(int(2 + draw.index(300)));
    shape.hidden_activation = draw.coin() ? Activation::relu : Activation::tanh;
    const Eigen::Index n = Eigen::Index(2 + draw.index(600));
    Mlp<float> reference(shape, int(n));
    reference.initialize(draw.engine());
    Mlp<float> mixed = reference;
    reference.set_kernel(MatrixKernel::onednn, Precision::f32);
    mixed.set_kernel(MatrixKernel::onednn, Precision::bf16);
    const Matrix<float> x = random_float(shape.inputs, n), d_out = random_float(shape.outputs, n);
    const MatrixD out = reference.forward(x).cast<double>();
    Vector<float> gradient = Vector<float>::Zero(reference.parameters().size());
    reference.backward(d_out, gradient);
    const Matrix<float> out_mixed = mixed.forward(x);
    Vector<float> gradient_mixed = Vector<float>::Zero(mixed.parameters().size());
    mixed.backward(d_out, gradient_mixed);
    const double worst = std::max(scaled_error(out_mixed, out), scaled_error(gradient_mixed, VectorD(gradient.cast<double>())));
    cases.expect(worst <= 0.0625, k, "{} -> {} -> {}, batch {}: error {:.3g} of the float32 network's scale", shape.inputs,
                 fmt::join(shape.hidden, ","), shape.outputs, n, worst);
  }
  CHECK(cases.failures() == 0);
  CHECK(parse_precision("bf16") == Precision::bf16);
  CHECK_THROWS_WITH_AS(parse_precision("fp16"), "unknown precision 'fp16' (f32, bf16)", std::invalid_argument);
  Mlp<float> net(MlpShape{3, {4}, 2}, 8);
  CHECK_THROWS_WITH_AS(net.set_kernel(MatrixKernel::eigen, Precision::bf16), "bf16 products run on the onednn kernel, not on eigen",
                       std::invalid_argument);
  Mlp<double> exact(MlpShape{3, {4}, 2}, 8);
  CHECK_THROWS_WITH_AS(exact.set_kernel(MatrixKernel::onednn, Precision::bf16), "bf16 products are for float networks",
                       std::invalid_argument);
}

// Shape checks are errors, not assertions: they hold in Release builds and name both shapes.
TEST_CASE("forward, evaluate and backward refuse inputs of the wrong shape, naming the shapes") {
  std::mt19937_64 rng(3);
  Mlp<double> net(MlpShape{3, {4}, 2}, 5);
  net.initialize(rng);
  VectorD gradient = VectorD::Zero(net.parameters().size());
  CHECK_THROWS_WITH_AS(net.backward(MatrixD::Zero(2, 5), gradient), "Mlp::backward: no forward pass to differentiate",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(net.forward(MatrixD::Zero(4, 5)),
                       "Mlp::forward: the input is 4 x 5; the network takes 3 rows and 1 to 5 columns", std::invalid_argument);
  CHECK_THROWS_WITH_AS(net.forward(MatrixD::Zero(3, 6)),
                       "Mlp::forward: the input is 3 x 6; the network takes 3 rows and 1 to 5 columns", std::invalid_argument);
  CHECK_THROWS_WITH_AS(net.evaluate(MatrixD::Zero(2, 5)),
                       "Mlp::evaluate: the input is 2 x 5; the network takes 3 rows and 1 to 5 columns", std::invalid_argument);
  Mlp<double> two_outputs_to_three(MlpShape{2, {4}, 3}, 5);
  const auto view = net.evaluate(MatrixD::Zero(3, 5));
  CHECK_THROWS_WITH_AS(two_outputs_to_three.evaluate(view),
                       "Mlp::evaluate: the input is the view of an earlier evaluate on this thread; copy it first", std::invalid_argument);
  CHECK_NOTHROW(two_outputs_to_three.evaluate(MatrixD(view)));
  net.forward(MatrixD::Zero(3, 4));
  CHECK_THROWS_WITH_AS(net.backward(MatrixD::Zero(1, 4), gradient),
                       "Mlp::backward: d_out is 1 x 4; the last forward pass gives 2 x 4", std::invalid_argument);
  VectorD short_gradient = VectorD::Zero(3);
  CHECK_THROWS_WITH_AS(net.backward(MatrixD::Zero(2, 4), short_gradient),
                       doctest::Contains("the gradient has 3 values, the network 26 parameters"), std::invalid_argument);
  MatrixD d_input(2, 4);
  CHECK_THROWS_WITH_AS(net.backward(MatrixD::Zero(2, 4), gradient, &d_input),
                       "Mlp::backward: d_input is 2 x 4; it needs 3 rows and at least 4 columns", std::invalid_argument);
  CHECK(gradient.isZero());  // nothing was accumulated by the refused calls
}

TEST_CASE("every regression loss through a network has the gradient of its mean") {
  std::mt19937_64 rng(11);
  Mlp<double> net(MlpShape{4, {8}, 1}, 12);
  net.initialize(rng);
  const MatrixD x = random_matrix(rng, 4, 12);
  const Eigen::ArrayXd y = random_matrix(rng, 12, 1).array();
  const auto check_loss = [&](const auto& loss) {
    const auto mean_loss = [&] {
      const Eigen::ArrayXd u = y - net.forward(x).row(0).transpose().array();
      return double(loss.value(u).mean());
    };
    const Eigen::ArrayXd u = y - net.forward(x).row(0).transpose().array();
    const MatrixD d_out = (loss.derivative(u) * (-1.0 / 12)).matrix().transpose();
    VectorD gradient = VectorD::Zero(net.parameters().size());
    net.backward(d_out, gradient);
    INFO(loss.name());
    // Kinks (absolute, pinball at u = 0) are measure-zero for these random residuals.
    CHECK(worst_gradient_error(net.parameters(), gradient, mean_loss) < 1e-6);
  };
  check_loss(SquaredLoss{});
  check_loss(AbsoluteLoss{});
  check_loss(HuberLoss{0.5});
  check_loss(ExpectileLoss{0.15});
  check_loss(PinballLoss{0.6});
  check_loss(GumbelLoss{2.0});
}

TEST_CASE("the Gaussian actor's AWR loss has the right gradient for the network and the log std") {
  std::mt19937_64 rng(5);
  GaussianActor<double> actor(6, 2, {8, 8}, Activation::relu, 10);
  actor.initialize(rng);
  actor.log_std_parameter() << -0.3, 0.4;
  const MatrixD s = random_matrix(rng, 6, 10);
  const MatrixD a = random_matrix(rng, 2, 10).array().tanh().matrix();
  const VectorD w = random_matrix(rng, 10, 1).array().exp().matrix();
  VectorD g_net = VectorD::Zero(actor.network().parameters().size()), g_std = VectorD::Zero(2);
  const double loss = actor.awr_loss(s, a, w, g_net, g_std);
  const auto f = [&] {
    VectorD dn = VectorD::Zero(actor.network().parameters().size()), ds = VectorD::Zero(2);
    return actor.awr_loss(s, a, w, dn, ds);
  };
  CHECK(loss == doctest::Approx(f()).epsilon(1e-12));
  CHECK(worst_gradient_error(actor.network().parameters(), g_net, f) < 1e-6);
  CHECK(worst_gradient_error(actor.log_std_parameter(), g_std, f) < 1e-6);
  // The loss is -mean(w log pi): check log pi against the Gaussian density directly.
  const VectorD lp = actor.log_prob(s, a);
  const MatrixD mean = actor.mean(s).leftCols(10);
  double expected = 0;
  for (int i = 0; i < 2; ++i) {
    const double sd = std::exp(actor.log_std()(i));
    expected += -0.5 * std::pow((a(i, 0) - mean(i, 0)) / sd, 2) - std::log(sd) - 0.5 * std::log(2 * M_PI);
  }
  CHECK(lp(0) == doctest::Approx(expected).epsilon(1e-12));
}

TEST_CASE("the log std is clipped to [-20, 2] and passes no gradient outside") {
  std::mt19937_64 rng(1);
  GaussianActor<double> actor(3, 2, {4}, Activation::relu, 4);
  actor.initialize(rng);
  actor.log_std_parameter() << -25.0, 3.0;
  CHECK(actor.log_std()(0) == -20.0);
  CHECK(actor.log_std()(1) == 2.0);
  VectorD g_net = VectorD::Zero(actor.network().parameters().size()), g_std = VectorD::Zero(2);
  actor.awr_loss(random_matrix(rng, 3, 4), MatrixD::Zero(2, 4), VectorD::Ones(4), g_net, g_std);
  CHECK(g_std.norm() == 0.0);
}

TEST_CASE("Adam follows its bias-corrected formula; clipping bounds the gradient norm; soft updates average") {
  AdamOptions o;
  o.learning_rate = 0.1;
  AdamState<double> state;
  state.reset(2);
  VectorD theta(2), g(2);
  theta << 1.0, -2.0;
  g << 0.5, -3.0;
  VectorD expected = theta;
  VectorD m = VectorD::Zero(2), v = VectorD::Zero(2);
  for (int t = 1; t <= 3; ++t) {
    VectorD gt = g * t;
    m = 0.9 * m + 0.1 * gt;
    v = 0.999 * v + 0.001 * gt.cwiseAbs2();
    const VectorD m_hat = m / (1 - std::pow(0.9, t)), v_hat = v / (1 - std::pow(0.999, t));
    expected.array() -= 0.1 * m_hat.array() / (v_hat.array().sqrt() + 1e-8);
    adam_step(o, state, theta, gt);
  }
  CHECK((theta - expected).norm() < 1e-12);
  o.max_gradient_norm = 1.0;
  VectorD big(2);
  big << 30.0, 40.0;
  CHECK(adam_step(o, state, theta, big) == doctest::Approx(50.0));
  CHECK(big.norm() == doctest::Approx(1.0));
  VectorD target(2), online(2);
  target << 1.0, 1.0;
  online << 3.0, -1.0;
  soft_update(target, online, 0.25);
  CHECK(target(0) == doctest::Approx(1.5));
  CHECK(target(1) == doctest::Approx(0.5));
}

// adam_step updates m, v and theta chunk by chunk; the whole-vector formula is the reference, bit for
// bit, on lengths around the chunks' size.
TEST_CASE("Adam in chunks gives the whole-vector update's bits") {
  constexpr std::uint64_t seed = 53;
  test::Draw draw(seed);
  test::Cases cases("Adam in chunks", seed);
  AdamOptions o;
  std::size_t k = 0;
  for (const Eigen::Index size : {1, 15, 1023, 1024, 1025, 4097, 66305}) {
    Vector<float> theta = random_matrix(draw.engine(), size, 1).cast<float>(), expected = theta;
    AdamState<float> state, reference;
    state.reset(size);
    reference.reset(size);
    for (int t = 1; t <= 3; ++t, ++k) {
      Vector<float> g = random_matrix(draw.engine(), size, 1).cast<float>(), g_ref = g;
      adam_step(o, state, theta, g);
      ++reference.steps;
      const float b1 = float(o.beta1), b2 = float(o.beta2);
      reference.m = b1 * reference.m + (1.0f - b1) * g_ref;
      reference.v = b2 * reference.v + (1.0f - b2) * g_ref.cwiseAbs2();
      const double c1 = 1.0 - std::pow(o.beta1, double(t)), c2 = 1.0 - std::pow(o.beta2, double(t));
      const float step = float(o.learning_rate / c1), root_c2 = float(std::sqrt(c2)), eps = float(o.epsilon);
      expected.array() -= step * reference.m.array() / (reference.v.array().sqrt() / root_c2 + eps);
      cases.expect(theta == expected && state.m == reference.m && state.v == reference.v, k, "{} values, step {}: differ", size, t);
    }
  }
  CHECK(cases.failures() == 0);
}

TEST_CASE("initialisation follows PyTorch's nn.Linear: uniform in +-1/sqrt(fan_in), seeded") {
  std::mt19937_64 a(42), b(42);
  Mlp<float> one(MlpShape{16, {64}, 1}, 1), two(MlpShape{16, {64}, 1}, 1);
  one.initialize(a);
  two.initialize(b);
  CHECK(one.parameters() == two.parameters());
  CHECK(one.weight(0).cwiseAbs().maxCoeff() <= 0.25f);
  CHECK(one.weight(0).cwiseAbs().maxCoeff() > 0.24f);
  CHECK(one.weight(1).cwiseAbs().maxCoeff() <= 0.125f);
}

TEST_CASE("a small network learns a 1-D regression (sin on [-2, 2]) to mean squared error below 1e-3") {
  std::mt19937_64 rng(9);
  Mlp<float> net(MlpShape{1, {32, 32}, 1, Activation::tanh}, 64);
  net.initialize(rng);
  Matrix<float> x(1, 64);
  for (int i = 0; i < 64; ++i) x(0, i) = -2.0f + 4.0f * float(i) / 63.0f;
  const Eigen::ArrayXf y = x.row(0).array().sin().transpose();
  AdamOptions o;
  o.learning_rate = 3e-3;
  AdamState<float> state;
  state.reset(net.parameters().size());
  Vector<float> gradient(net.parameters().size());
  double mse = 1;
  for (int step = 0; step < 3000; ++step) {
    const Eigen::ArrayXf u = y - net.forward(x).row(0).transpose().array();
    mse = double(u.square().mean());
    gradient.setZero();
    net.backward((u * (-2.0f / 64)).matrix().transpose(), gradient);
    adam_step(o, state, net.parameters(), gradient);
  }
  CHECK(mse < 1e-3);
}
