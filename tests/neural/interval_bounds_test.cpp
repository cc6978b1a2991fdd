// The certifier's network bounds: interval bound propagation must contain what the float32 network
// computes at every point of a box (1e6 random points over random networks and boxes), be exact on a
// degenerate box up to its rounding margin, and refuse what it cannot bound.
#include "gdcbf/neural/interval_bounds.hpp"

#include "support/property.hpp"

#include <doctest/doctest.h>

using namespace gdcbf;
using namespace gdcbf::neural;

namespace {

Mlp<float> random_network(int inputs, std::vector<int> hidden, std::mt19937_64& rng, int max_batch) {
  MlpShape shape;
  shape.inputs = inputs;
  shape.hidden = std::move(hidden);
  Mlp<float> net(shape, max_batch);
  net.initialize(rng);
  // Larger weights than PyTorch's default: the bounds must hold whatever the scale.
  net.parameters() *= 3.0f;
  return net;
}

}  // namespace

TEST_CASE("interval and linear bounds contain the float32 network's value at 1e6 random points of their boxes (seed 41)") {
  test::Draw draw(41);
  test::Cases cases("bounds contain the value", 41);
  double interval_width = 0, linear_width = 0;
  constexpr int networks = 20, boxes_per_network = 50, points_per_box = 1000;  // 1e6 points
  std::size_t case_index = 0;
  for (int k = 0; k < networks; ++k) {
    const int inputs = 1 + int(draw.index(6));
    Mlp<float> net = random_network(inputs, {int(8 + draw.index(57)), int(8 + draw.index(57))}, draw.engine(), points_per_box);
    for (int b = 0; b < boxes_per_network; ++b, ++case_index) {
      InputBoxes box{Eigen::MatrixXd(inputs, 1), Eigen::MatrixXd(inputs, 1)};
      for (int i = 0; i < inputs; ++i) {
        const double centre = draw.uniform(-3, 3), half = draw.coin() ? draw.uniform(0, 1) : draw.uniform(0, 1e-4);
        box.lo(i, 0) = centre - half;
        box.hi(i, 0) = centre + half;
      }
      Eigen::VectorXd lo, hi, l_lo, l_hi;
      output_bounds(net, box, lo, hi, BoundMethod::interval);
      output_bounds(net, box, l_lo, l_hi, BoundMethod::linear);
      interval_width += hi(0) - lo(0);
      linear_width += l_hi(0) - l_lo(0);
      Eigen::MatrixXf x(inputs, points_per_box);
      for (int p = 0; p < points_per_box; ++p)
        for (int i = 0; i < inputs; ++i) {
          // Corners too, where the bounds are tightest; every point rounded to float inside the box.
          const double t = p < 8 ? double((p >> (i % 3)) & 1) : draw.uniform(0, 1);
          float v = float(box.lo(i, 0) + t * (box.hi(i, 0) - box.lo(i, 0)));
          v = std::clamp(v, std::nextafter(float(box.lo(i, 0)), INFINITY), std::nextafter(float(box.hi(i, 0)), -INFINITY));
          if (double(v) < box.lo(i, 0) || double(v) > box.hi(i, 0)) v = float(box.lo(i, 0) + box.hi(i, 0)) / 2;
          x(i, p) = v;
        }
      const Eigen::VectorXf out = net.forward(x).row(0).transpose();
      for (int p = 0; p < points_per_box; ++p) {
        cases.expect(out(p) >= lo(0) && out(p) <= hi(0), case_index, "network {} box {} point {}: {} outside [{}, {}]", k, b, p,
                     out(p), lo(0), hi(0));
        cases.expect(out(p) >= l_lo(0) && out(p) <= l_hi(0), case_index, "linear: network {} box {} point {}: {} outside [{}, {}]",
                     k, b, p, out(p), l_lo(0), l_hi(0));
      }
    }
  }
  CHECK(cases.failures() == 0);
  MESSAGE("mean width: interval " << interval_width / 1000 << ", linear " << linear_width / 1000);
  CHECK(linear_width < 0.8 * interval_width);  // linear relaxation is the tighter on wide boxes
}

// The certifier compares the actions' values: Q_a(s, u) - Q_b(s, w) over a box of s, for one network
// (a = b) and for two members of an ensemble. The twin's linear bounds must contain the float32
// difference everywhere, and on one network be tighter than subtracting two output bounds.
TEST_CASE("difference bounds of one network and of two contain the float32 difference at 4e5 random points (seed 43)") {
  test::Draw draw(43);
  test::Cases cases("difference bounds contain the difference", 43);
  double subtracted_width = 0, twin_width = 0;
  constexpr int pairs = 20, boxes_per_pair = 20, points_per_box = 1000;  // 4e5 points, two differences each
  std::size_t case_index = 0;
  for (int k = 0; k < pairs; ++k) {
    const int obs = 1 + int(draw.index(5)), act = 1 + int(draw.index(2));
    const std::vector<int> hidden{int(8 + draw.index(41)), int(8 + draw.index(41))};
    Mlp<float> net_a = random_network(obs + act, hidden, draw.engine(), points_per_box);
    Mlp<float> net_b = random_network(obs + act, hidden, draw.engine(), points_per_box);
    for (int b = 0; b < boxes_per_pair; ++b, ++case_index) {
      InputBoxes box{Eigen::MatrixXd(obs, 1), Eigen::MatrixXd(obs, 1)};
      for (int i = 0; i < obs; ++i) {
        const double centre = draw.uniform(-3, 3), half = draw.uniform(0, 0.5);
        box.lo(i, 0) = centre - half;
        box.hi(i, 0) = centre + half;
      }
      Eigen::VectorXd u(act), w(act);
      for (int i = 0; i < act; ++i) u(i) = double(float(draw.uniform(-1, 1))), w(i) = double(float(draw.uniform(-1, 1)));
      Eigen::VectorXd same_lo, same_hi, cross_lo, cross_hi, a_lo, a_hi, b_lo, b_hi;
      difference_bounds(net_a, box, u, w, same_lo, same_hi, BoundMethod::linear);
      difference_bounds(net_a, u, net_b, w, box, cross_lo, cross_hi, BoundMethod::linear);
      output_bounds(net_a, with_action(box, u), a_lo, a_hi, BoundMethod::linear);
      output_bounds(net_a, with_action(box, w), b_lo, b_hi, BoundMethod::linear);
      subtracted_width += (a_hi(0) - b_lo(0)) - (a_lo(0) - b_hi(0));
      twin_width += same_hi(0) - same_lo(0);
      Eigen::MatrixXf xu(obs + act, points_per_box), xw(obs + act, points_per_box);
      for (int p = 0; p < points_per_box; ++p) {
        for (int i = 0; i < obs; ++i) {
          const double t = p < 8 ? double((p >> (i % 3)) & 1) : draw.uniform(0, 1);
          float v = float(box.lo(i, 0) + t * (box.hi(i, 0) - box.lo(i, 0)));
          if (double(v) < box.lo(i, 0) || double(v) > box.hi(i, 0)) v = float(box.lo(i, 0) + box.hi(i, 0)) / 2;
          xu(i, p) = xw(i, p) = v;
        }
        for (int i = 0; i < act; ++i) xu(obs + i, p) = float(u(i)), xw(obs + i, p) = float(w(i));
      }
      const Eigen::VectorXf qa_u = net_a.forward(xu).row(0).transpose(), qa_w = net_a.forward(xw).row(0).transpose(),
                            qb_w = net_b.forward(xw).row(0).transpose();
      for (int p = 0; p < points_per_box; ++p) {
        const float same = qa_u(p) - qa_w(p), cross = qa_u(p) - qb_w(p);
        cases.expect(same >= same_lo(0) && same <= same_hi(0), case_index, "pair {} box {} point {}: one network's {} outside [{}, {}]",
                     k, b, p, same, same_lo(0), same_hi(0));
        cases.expect(cross >= cross_lo(0) && cross <= cross_hi(0), case_index,
                     "pair {} box {} point {}: two networks' {} outside [{}, {}]", k, b, p, cross, cross_lo(0), cross_hi(0));
      }
    }
  }
  CHECK(cases.failures() == 0);
  MESSAGE("mean width of Q(s,u) - Q(s,w): subtracted bounds " << subtracted_width / 400 << ", twin " << twin_width / 400);
  CHECK(twin_width < subtracted_width);
}

TEST_CASE("the ensemble bounder: output_bounds' and difference_bounds' numbers bit for bit on its twin path; its fast path "
          "within 1e-6 of them and containing the float32 differences at 200 points per box (seed 43)") {
  // The certifier's path: precomputed layers, interval passes shared between the bounds, and (fast)
  // hidden relaxations shared between the pairs.
  test::Draw draw(43);
  test::Cases cases("ensemble bounder against the one-off calls", 43);
  std::size_t case_index = 0;
  double fast_width = 0, twin_width = 0;
  constexpr int points = 200;
  for (int e = 0; e < 12; ++e) {
    const int obs = 1 + int(draw.index(5)), act = 1 + int(draw.index(2)), members = 1 + int(draw.index(3)), k = 2 + int(draw.index(3));
    std::vector<int> hidden{int(4 + draw.index(45))};
    for (int depth = int(draw.index(3)); depth-- > 0;) hidden.push_back(int(4 + draw.index(45)));
    std::vector<Mlp<float>> nets;
    for (int m = 0; m < members; ++m) nets.push_back(random_network(obs + act, hidden, draw.engine(), points));
    std::vector<const Mlp<float>*> pointers;
    for (const auto& n : nets) pointers.push_back(&n);
    Eigen::MatrixXd actions(act, k);
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < act; ++i) actions(i, j) = double(float(draw.uniform(-1, 1)));
    EnsembleCandidateBounds bounder(pointers, actions);
    for (int batch = 0; batch < 3; ++batch, ++case_index) {
      const int columns = 1 + int(draw.index(5));
      InputBoxes boxes{Eigen::MatrixXd(obs, columns), Eigen::MatrixXd(obs, columns)};
      for (int c = 0; c < columns; ++c)
        for (int i = 0; i < obs; ++i) {
          const double centre = draw.uniform(-3, 3), half = draw.coin() ? draw.uniform(0, 0.5) : draw.uniform(0, 1e-3);
          boxes.lo(i, c) = centre - half;
          boxes.hi(i, c) = centre + half;
        }
      bounder.set_boxes(boxes);
      // Each member's float32 value at each candidate, at `points` points of every box.
      std::vector<Eigen::MatrixXf> values(std::size_t(members * k), Eigen::MatrixXf(columns, points));
      for (int c = 0; c < columns; ++c) {
        Eigen::MatrixXf x(obs + act, points);
        for (int q = 0; q < points; ++q)
          for (int i = 0; i < obs; ++i) {
            float v = float(boxes.lo(i, c) + draw.uniform(0, 1) * (boxes.hi(i, c) - boxes.lo(i, c)));
            if (double(v) < boxes.lo(i, c) || double(v) > boxes.hi(i, c)) v = float(boxes.lo(i, c) + boxes.hi(i, c)) / 2;
            x(i, q) = v;
          }
        for (int p = 0; p < members; ++p)
          for (int j = 0; j < k; ++j) {
            x.bottomRows(act) = actions.col(j).cast<float>().replicate(1, points);
            values[std::size_t(p * k + j)].row(c) = nets[std::size_t(p)].forward(x).row(0);
          }
      }
      Eigen::VectorXd lo, hi, want_lo, want_hi;
      for (int p = 0; p < members; ++p)
        for (int j = 0; j < k; ++j) {
          bounder.output(std::size_t(p), std::size_t(j), lo, hi);
          output_bounds(nets[std::size_t(p)], with_action(boxes, actions.col(j)), want_lo, want_hi, BoundMethod::interval);
          cases.expect(lo == want_lo && hi == want_hi, case_index, "ensemble {} batch {}: member {} candidate {} output bounds differ", e, batch, p, j);
          for (int q = 0; q < members; ++q)
            for (int l = 0; l < k; ++l)
              for (const BoundMethod method : {BoundMethod::interval, BoundMethod::linear}) {
                const char* name = method == BoundMethod::linear ? "linear" : "interval";
                difference_bounds(nets[std::size_t(p)], actions.col(j), nets[std::size_t(q)], actions.col(l), boxes, want_lo, want_hi,
                                  method);
                bounder.difference_twin(std::size_t(p), std::size_t(j), std::size_t(q), std::size_t(l), lo, hi, method);
                cases.expect(lo == want_lo && hi == want_hi, case_index, "ensemble {} batch {}: ({}, {}) - ({}, {}) {} twin bounds differ", e,
                             batch, p, j, q, l, name);
                bounder.difference(std::size_t(p), std::size_t(j), std::size_t(q), std::size_t(l), lo, hi, method);
                const double tolerance = 1e-6 * (1 + want_lo.cwiseAbs().maxCoeff() + want_hi.cwiseAbs().maxCoeff());
                cases.expect((lo - want_lo).cwiseAbs().maxCoeff() <= tolerance && (hi - want_hi).cwiseAbs().maxCoeff() <= tolerance, case_index,
                             "ensemble {} batch {}: ({}, {}) - ({}, {}) {} fast bounds [{}, {}] beyond 1e-6 of the twin's [{}, {}]", e, batch, p, j,
                             q, l, name, lo(0), hi(0), want_lo(0), want_hi(0));
                if (method == BoundMethod::linear) fast_width += (hi - lo).sum(), twin_width += (want_hi - want_lo).sum();
                for (int c = 0; c < columns; ++c)
                  for (int point = 0; point < points; ++point) {
                    const float d = values[std::size_t(p * k + j)](c, point) - values[std::size_t(q * k + l)](c, point);
                    cases.expect(d >= lo(c) && d <= hi(c), case_index, "ensemble {} batch {} box {} point {}: ({}, {}) - ({}, {}) = {} outside {} [{}, {}]",
                                 e, batch, c, point, p, j, q, l, d, name, lo(c), hi(c));
                  }
              }
        }
    }
  }
  MESSAGE("summed width of the linear difference bounds: fast " << fast_width << ", twin " << twin_width);
  CHECK(cases.failures() == 0);
  Mlp<float> one = random_network(3, {8, 8}, draw.engine(), 8);
  EnsembleCandidateBounds bounder({&one}, Eigen::MatrixXd::Zero(1, 2));
  Eigen::VectorXd lo, hi;
  CHECK_THROWS_WITH_AS(bounder.output(0, 0, lo, hi), doctest::Contains("no boxes set"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(bounder.set_boxes(InputBoxes{Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(3, 1)}),
                       doctest::Contains("3 rows, expected 2"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(EnsembleCandidateBounds({&one}, Eigen::MatrixXd::Zero(3, 2)), doctest::Contains("do not fill"), std::invalid_argument);
}

TEST_CASE("a degenerate box bounds the value within its rounding margin; a wider one contains it") {
  std::mt19937_64 rng(7);
  Mlp<float> net = random_network(3, {32, 32}, rng, 1);
  Eigen::MatrixXf x(3, 1);
  x << 0.25f, -1.5f, 2.0f;
  const float value = net.forward(x)(0, 0);
  InputBoxes point{x.cast<double>(), x.cast<double>()};
  Eigen::VectorXd lo, hi;
  output_bounds(net, point, lo, hi);
  INFO("value " << value << " in [" << lo(0) << ", " << hi(0) << "]");
  CHECK(lo(0) <= value);
  CHECK(hi(0) >= value);
  CHECK(hi(0) - lo(0) < 1e-4 * (1 + std::abs(value)));  // tolerance: float32 rounding of 2 x 32 layers
  output_bounds(net, point, lo, hi, BoundMethod::linear);
  CHECK(lo(0) <= value);
  CHECK(hi(0) >= value);
}

TEST_CASE("bounds refuse NaN, inverted boxes, wrong heights and tanh networks") {
  std::mt19937_64 rng(3);
  Mlp<float> net = random_network(2, {4}, rng, 1);
  Eigen::VectorXd lo, hi;
  InputBoxes nan_box{Eigen::MatrixXd::Constant(2, 1, NAN), Eigen::MatrixXd::Zero(2, 1)};
  CHECK_THROWS_WITH_AS(output_bounds(net, nan_box, lo, hi), doctest::Contains("not finite"), std::invalid_argument);
  InputBoxes inverted{Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Zero(2, 1)};
  CHECK_THROWS_WITH_AS(output_bounds(net, inverted, lo, hi), doctest::Contains("lo > hi"), std::invalid_argument);
  InputBoxes tall{Eigen::MatrixXd::Zero(3, 1), Eigen::MatrixXd::Zero(3, 1)};
  CHECK_THROWS_WITH_AS(output_bounds(net, tall, lo, hi), doctest::Contains("3 rows, expected 2"), std::invalid_argument);
  MlpShape shape;
  shape.inputs = 2;
  shape.hidden = {4};
  shape.hidden_activation = Activation::tanh;
  Mlp<float> tanh_net(shape, 1);
  CHECK_THROWS_WITH_AS(output_bounds(tanh_net, InputBoxes{Eigen::MatrixXd::Zero(2, 1), Eigen::MatrixXd::Zero(2, 1)}, lo, hi),
                       doctest::Contains("ReLU"), std::invalid_argument);
}

TEST_CASE("normalised observation boxes contain the trainer's float32 normalisation of every observation (seed 5)") {
  test::Draw draw(5);
  test::Cases cases("normalisation inside its box", 5);
  Normalizer z;
  z.mean = FloatVector(3);
  z.std = FloatVector(3);
  z.mean << 0.3f, -2.0f, 10.0f;
  z.std << 0.001f, 1.7f, 30.0f;
  for (std::size_t c = 0; c < 100000; ++c) {
    InputBoxes raw{Eigen::MatrixXd(3, 1), Eigen::MatrixXd(3, 1)};
    FloatMatrix s(3, 1);
    for (int i = 0; i < 3; ++i) {
      const double a = draw.uniform(-20, 20), b = a + (draw.coin() ? draw.uniform(0, 1) : 0.0);
      raw.lo(i, 0) = a;
      raw.hi(i, 0) = b;
      s(i, 0) = float(a + draw.uniform(0, 1) * (b - a));  // as Policy turns a double observation into float
    }
    const InputBoxes box = normalized_observation_boxes(z, raw);
    z.apply(s);
    for (int i = 0; i < 3; ++i)
      cases.expect(s(i, 0) >= box.lo(i, 0) && s(i, 0) <= box.hi(i, 0), c, "feature {}: {} outside [{}, {}]", i, s(i, 0),
                   box.lo(i, 0), box.hi(i, 0));
  }
  CHECK(cases.failures() == 0);
}
