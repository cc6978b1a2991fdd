#include "gdcbf/neural/interval_bounds.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace gdcbf::neural {

namespace {

constexpr double u32 = 0x1p-24;  // float's unit roundoff
constexpr double u64 = 0x1p-53;
// float's smallest normal: below it rounding is absolute, not relative.
constexpr double tiny32 = 0x1p-126;

double gamma32(Eigen::Index n) {
  const double k = double(n) * u32;
  return k / (1 - k);
}

void check_boxes(const InputBoxes& b, Eigen::Index rows, const char* what) {
  if (b.lo.rows() != rows || b.hi.rows() != rows || b.lo.cols() != b.hi.cols())
    throw std::invalid_argument(std::string(what) + ": boxes of " + std::to_string(b.lo.rows()) + " rows, expected " +
                                std::to_string(rows));
  if (!b.lo.allFinite() || !b.hi.allFinite()) throw std::invalid_argument(std::string(what) + ": a bound is not finite");
  if ((b.lo.array() > b.hi.array()).any()) throw std::invalid_argument(std::string(what) + ": a box has lo > hi");
}

// One layer's weights in double (float values are exact in double).
struct Layer {
  Eigen::MatrixXd w, abs_w;
  Eigen::VectorXd b, abs_b;
  bool relu = false;
};

std::vector<Layer> layers_of(const Mlp<float>& net) {
  const MlpShape& shape = net.shape();
  std::vector<Layer> layers(shape.num_layers());
  for (std::size_t i = 0; i < layers.size(); ++i) {
    layers[i].w = net.weight(i).cast<double>();
    layers[i].b = net.bias(i).cast<double>();
    layers[i].abs_w = layers[i].w.cwiseAbs();
    layers[i].abs_b = layers[i].b.cwiseAbs();
    layers[i].relu = (i + 1 == layers.size() ? shape.output_activation : shape.hidden_activation) == Activation::relu;
  }
  return layers;
}

// Interval propagation of one box batch: every layer's pre-activation bounds (holding the real and the
// float32 values alike), and the envelope `error` of |float32 - real| of each layer's activations.
struct IntervalPass {
  std::vector<Eigen::MatrixXd> z_lo, z_hi, error;
};

IntervalPass interval_pass(const std::vector<Layer>& layers, const InputBoxes& boxes) {
  IntervalPass pass;
  Eigen::MatrixXd lo = boxes.lo, hi = boxes.hi;
  Eigen::MatrixXd error = Eigen::MatrixXd::Zero(lo.rows(), lo.cols());
  for (const Layer& layer : layers) {
    const Eigen::MatrixXd centre = (lo + hi) * 0.5;
    // Radius large enough that [centre - radius, centre + radius] holds [lo, hi] despite rounding.
    const Eigen::MatrixXd radius = (hi - centre).cwiseMax(centre - lo) * (1 + 4 * u64);
    const Eigen::MatrixXd magnitude = lo.cwiseAbs().cwiseMax(hi.cwiseAbs());
    Eigen::MatrixXd z_centre = layer.w * centre;
    z_centre.colwise() += layer.b;
    const Eigen::MatrixXd z_radius = layer.abs_w * radius;
    // float32 evaluation of this layer, then (far smaller) the double arithmetic above: centre and
    // radius sum to the magnitude max(|lo|, |hi|), so 8 (n + 2) u64 (|W| magnitude + |b|) covers the
    // products and sums of both, and the radius's rounding, many times over.
    const Eigen::Index n = layer.w.cols();
    Eigen::MatrixXd rounding = layer.abs_w * magnitude;
    rounding.colwise() += layer.abs_b;
    const Eigen::MatrixXd slack = rounding * (gamma32(n + 1) + 8 * double(n + 2) * u64);
    // The float32 activations differ from the real ones by what came in, times |W|, plus this layer's
    // own rounding (ReLU is 1-Lipschitz and exact).
    error = layer.abs_w * error + rounding * gamma32(n + 1);
    Eigen::MatrixXd z_lo = z_centre - z_radius - slack, z_hi = z_centre + z_radius + slack;
    // The slack's own rounding: one more relative step outward, and float's absolute floor.
    z_lo.array() -= (z_lo.cwiseAbs().array() * 4 * u64 + tiny32);
    z_hi.array() += (z_hi.cwiseAbs().array() * 4 * u64 + tiny32);
    pass.z_lo.push_back(z_lo);
    pass.z_hi.push_back(z_hi);
    pass.error.push_back(error);
    if (layer.relu) {
      lo = z_lo.cwiseMax(0.0);
      hi = z_hi.cwiseMax(0.0);
    } else {
      lo = std::move(z_lo);
      hi = std::move(z_hi);
    }
  }
  return pass;
}

// ReLU's linear envelopes over [l, u]: slope and intercept of the lower and the upper line. Stable
// neurons are exact; an unstable one gets the chord above and the better of 0 and z below.
struct Relaxation {
  Eigen::VectorXd lower_slope, lower_icpt, upper_slope, upper_icpt;
};

Relaxation relax(const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
  const Eigen::Index n = l.size();
  Relaxation r{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    if (u(i) <= 0) continue;
    if (l(i) >= 0) {
      r.lower_slope(i) = r.upper_slope(i) = 1;
      continue;
    }
    const double s = u(i) / (u(i) - l(i));
    r.upper_slope(i) = s;
    r.upper_icpt(i) = -s * l(i);
    r.lower_slope(i) = u(i) >= -l(i) ? 1 : 0;
  }
  return r;
}

// Linear bounds of the pre-activations `rows` of layer k for one box (centre c, radius r), by
// substituting the relaxations of layers k-1 .. 0 back to the input. Returns (lower, upper) per row.
void back_substitute(const std::vector<Layer>& layers, const std::vector<Relaxation>& relaxations, std::size_t k,
                     const std::vector<Eigen::Index>& rows, const Eigen::VectorXd& c, const Eigen::VectorXd& r,
                     Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  for (int side = 0; side < 2; ++side) {
    const bool is_lower = side == 0;
    Eigen::MatrixXd lambda = layers[k].w(rows, Eigen::all);
    Eigen::VectorXd constant = layers[k].b(rows);
    for (std::size_t j = k; j-- > 0;) {
      const Relaxation& x = relaxations[j];
      const Eigen::MatrixXd pos = lambda.cwiseMax(0.0), neg = lambda.cwiseMin(0.0);
      // For a lower bound, positive coefficients take the lower envelope and negative ones the upper.
      const Eigen::VectorXd& s_pos = is_lower ? x.lower_slope : x.upper_slope;
      const Eigen::VectorXd& i_pos = is_lower ? x.lower_icpt : x.upper_icpt;
      const Eigen::VectorXd& s_neg = is_lower ? x.upper_slope : x.lower_slope;
      const Eigen::VectorXd& i_neg = is_lower ? x.upper_icpt : x.lower_icpt;
      constant += pos * i_pos + neg * i_neg;
      const Eigen::MatrixXd on_z = pos * s_pos.asDiagonal() + neg * s_neg.asDiagonal();
      constant += on_z * layers[j].b;
      lambda = on_z * layers[j].w;
    }
    const Eigen::VectorXd centre_value = lambda * c + constant, spread = lambda.cwiseAbs() * r;
    if (is_lower) lower = centre_value - spread;
    else upper = centre_value + spread;
  }
}

// One box's centre and radius, the radius large enough that [c - r, c + r] holds the box despite rounding.
void centre_radius(const InputBoxes& boxes, Eigen::Index box, Eigen::VectorXd& c, Eigen::VectorXd& r) {
  c = (boxes.lo.col(box) + boxes.hi.col(box)) * 0.5;
  r = (boxes.hi.col(box) - c).cwiseMax(c - boxes.lo.col(box)) * (1 + 4 * u64);
}

// The linear relaxations of every hidden layer's ReLUs over one box, their pre-activation bounds
// tightened by back-substitution layer by layer and intersected with the interval pass's; `scale` is
// the size of what was summed, for the margin of the double arithmetic.
struct BoxRelaxations {
  std::vector<Relaxation> layers;
  double scale = 0;
};

BoxRelaxations hidden_relaxations(const std::vector<Layer>& layers, const IntervalPass& pass, Eigen::Index box, const Eigen::VectorXd& c,
                                  const Eigen::VectorXd& r) {
  BoxRelaxations out;
  out.layers.resize(layers.size() - 1);
  Eigen::VectorXd lower, upper;
  for (std::size_t k = 0; k + 1 < layers.size(); ++k) {
    Eigen::VectorXd l = pass.z_lo[k].col(box), u = pass.z_hi[k].col(box);
    if (k > 0) {
      // Only the neurons the intervals leave unstable need tighter bounds: a stable ReLU's
      // relaxation is exact whatever its bounds.
      std::vector<Eigen::Index> rows;
      for (Eigen::Index i = 0; i < l.size(); ++i)
        if (l(i) < 0 && u(i) > 0) rows.push_back(i);
      if (!rows.empty()) {
        back_substitute(layers, out.layers, k, rows, c, r, lower, upper);
        // The linear bounds are of real arithmetic; widened by a margin for the double arithmetic
        // (1e-9 relative to everything involved, far above its rounding), and never looser than the
        // intervals, which hold the real values as well.
        const double margin = 1e-9 * (1 + out.scale + lower.cwiseAbs().maxCoeff() + upper.cwiseAbs().maxCoeff());
        for (std::size_t i = 0; i < rows.size(); ++i) {
          l(rows[i]) = std::max(l(rows[i]), lower(Eigen::Index(i)) - margin);
          u(rows[i]) = std::min(u(rows[i]), upper(Eigen::Index(i)) + margin);
        }
      }
    }
    out.scale = std::max({out.scale, l.cwiseAbs().maxCoeff(), u.cwiseAbs().maxCoeff()});
    out.layers[k] = relax(l, u);
  }
  return out;
}

// Linear (CROWN) bounds of the real-arithmetic output of `layers` over each box, intermediate bounds
// tightened layer by layer and intersected with the interval pass's. No float32 rounding included.
void linear_pass(const std::vector<Layer>& layers, const InputBoxes& boxes, const IntervalPass& pass, Eigen::VectorXd& out_lo,
                 Eigen::VectorXd& out_hi) {
  const Eigen::Index n = boxes.lo.cols();
  out_lo.resize(n);
  out_hi.resize(n);
  const std::size_t k = layers.size() - 1;
  const std::vector<Eigen::Index> output_row{0};
  Eigen::VectorXd c, r, lower, upper;
  for (Eigen::Index box = 0; box < n; ++box) {
    centre_radius(boxes, box, c, r);
    const BoxRelaxations hidden = hidden_relaxations(layers, pass, box, c, r);
    double l = pass.z_lo[k](0, box), u = pass.z_hi[k](0, box);
    if (k > 0) {
      back_substitute(layers, hidden.layers, k, output_row, c, r, lower, upper);
      const double margin = 1e-9 * (1 + hidden.scale + std::abs(lower(0)) + std::abs(upper(0)));
      l = std::max(l, lower(0) - margin);
      u = std::min(u, upper(0) + margin);
    }
    out_lo(box) = layers.back().relu ? std::max(0.0, l) : l;
    out_hi(box) = layers.back().relu ? std::max(0.0, u) : u;
  }
}

// The linear bounds of net_a(s) - net_b(s) over one box, from each network's own hidden relaxations
// (the twin network's in real arithmetic: the two copies' hidden layers do not mix, so the block
// diagonal's back-substitution is each copy's), the output rows joined where they meet the shared
// input. Layers are the folded ones (the action in the first bias), both of the same depth and with a
// linear output.
void joint_output_bounds(const std::vector<Layer>& a, const BoxRelaxations& ra, const std::vector<Layer>& b, const BoxRelaxations& rb,
                         const Eigen::VectorXd& c, const Eigen::VectorXd& r, double& lower, double& upper) {
  const std::size_t k = a.size() - 1;
  for (int side = 0; side < 2; ++side) {
    const bool is_lower = side == 0;
    Eigen::RowVectorXd lambda_a = a[k].w.row(0), lambda_b = -b[k].w.row(0);
    double constant = a[k].b(0) - b[k].b(0);
    for (std::size_t j = k; j-- > 0;) {
      for (int copy = 0; copy < 2; ++copy) {
        Eigen::RowVectorXd& lambda = copy == 0 ? lambda_a : lambda_b;
        const Relaxation& x = (copy == 0 ? ra : rb).layers[j];
        const Layer& layer = (copy == 0 ? a : b)[j];
        const Eigen::RowVectorXd pos = lambda.cwiseMax(0.0), neg = lambda.cwiseMin(0.0);
        const Eigen::VectorXd& s_pos = is_lower ? x.lower_slope : x.upper_slope;
        const Eigen::VectorXd& i_pos = is_lower ? x.lower_icpt : x.upper_icpt;
        const Eigen::VectorXd& s_neg = is_lower ? x.upper_slope : x.lower_slope;
        const Eigen::VectorXd& i_neg = is_lower ? x.upper_icpt : x.lower_icpt;
        constant += pos.dot(i_pos) + neg.dot(i_neg);
        const Eigen::RowVectorXd on_z = pos.cwiseProduct(s_pos.transpose()) + neg.cwiseProduct(s_neg.transpose());
        constant += on_z.dot(layer.b);
        lambda = on_z * layer.w;
      }
    }
    const Eigen::RowVectorXd lambda = lambda_a + lambda_b;
    const double centre_value = lambda.dot(c) + constant, spread = lambda.cwiseAbs().dot(r);
    if (is_lower) lower = centre_value - spread;
    else upper = centre_value + spread;
  }
  const double margin = 1e-9 * (1 + std::max(ra.scale, rb.scale) + std::abs(lower) + std::abs(upper));
  lower -= margin;
  upper += margin;
}

void check_network(const Mlp<float>& net) {
  const MlpShape& shape = net.shape();
  if (shape.outputs != 1) throw std::invalid_argument("interval bounds: the network must have one output");
  if (shape.hidden_activation == Activation::tanh || shape.output_activation == Activation::tanh)
    throw std::invalid_argument("interval bounds: only ReLU and identity layers are supported (tanh rounds)");
}

}  // namespace

void output_bounds(const Mlp<float>& net, const InputBoxes& boxes, Eigen::VectorXd& out_lo, Eigen::VectorXd& out_hi,
                   BoundMethod method) {
  check_network(net);
  check_boxes(boxes, net.shape().inputs, "interval bounds");
  const std::vector<Layer> layers = layers_of(net);
  const IntervalPass pass = interval_pass(layers, boxes);
  out_lo = pass.z_lo.back().row(0).transpose();
  out_hi = pass.z_hi.back().row(0).transpose();
  if (method == BoundMethod::linear) {
    Eigen::VectorXd lo, hi;
    linear_pass(layers, boxes, pass, lo, hi);
    // The float32 network's output lies within its rounding envelope of the real output.
    const Eigen::VectorXd e = pass.error.back().row(0).transpose();
    out_lo = out_lo.cwiseMax(lo - e);
    out_hi = out_hi.cwiseMin(hi + e);
  }
  if (!out_lo.allFinite() || !out_hi.allFinite()) throw std::invalid_argument("interval bounds: a bound overflowed");
}

namespace {

void check_pair(const std::vector<Layer>& layers_a, const std::vector<Layer>& layers_b, Eigen::Index obs, Eigen::Index act,
                Eigen::Index act_b, Eigen::Index inputs_a, Eigen::Index inputs_b) {
  if (act_b != act || obs + act != inputs_a || obs + act != inputs_b)
    throw std::invalid_argument("difference bounds: observations and actions do not fill the networks' inputs");
  if (layers_a.size() != layers_b.size())
    throw std::invalid_argument("difference bounds: the two networks have different depths");
  for (std::size_t k = 0; k < layers_a.size(); ++k)
    if (layers_a[k].relu != layers_b[k].relu)
      throw std::invalid_argument("difference bounds: the two networks have different activations");
  if (layers_a.back().relu || layers_b.back().relu) throw std::invalid_argument("difference bounds: the output layer must be linear");
}

// The first layer of a network of (observation, action) at a fixed action: a layer of the observation
// alone, the action's part folded into the bias.
Layer folded_first_layer(const Layer& first, const Eigen::VectorXd& action, Eigen::Index obs) {
  Layer f;
  f.relu = first.relu;
  f.w = first.w.leftCols(obs);
  f.b = first.b + first.w.rightCols(action.size()) * action;
  f.abs_w = f.w.cwiseAbs();
  f.abs_b = f.b.cwiseAbs();
  return f;
}

// Both networks side by side on the shared observation: the actions go into the first layer's bias,
// the hidden layers are block-diagonal, the output layer is [w_a, -w_b]. Its linear bounds keep what
// the two copies have in common.
std::vector<Layer> twin_layers(const std::vector<Layer>& layers_a, const Eigen::VectorXd& action_a, const std::vector<Layer>& layers_b,
                               const Eigen::VectorXd& action_b, Eigen::Index obs) {
  std::vector<Layer> twin(layers_a.size());
  for (std::size_t k = 0; k < layers_a.size(); ++k) {
    const Layer &la = layers_a[k], &lb = layers_b[k];
    Layer& t = twin[k];
    t.relu = la.relu;
    const Eigen::Index ra = la.w.rows(), rb = lb.w.rows();
    if (k == 0) {
      const Layer fa = folded_first_layer(la, action_a, obs), fb = folded_first_layer(lb, action_b, obs);
      t.w.resize(ra + rb, obs);
      t.w << fa.w, fb.w;
      t.b.resize(ra + rb);
      t.b << fa.b, fb.b;
    } else if (k + 1 < layers_a.size()) {
      t.w = Eigen::MatrixXd::Zero(ra + rb, la.w.cols() + lb.w.cols());
      t.w.topLeftCorner(ra, la.w.cols()) = la.w;
      t.w.bottomRightCorner(rb, lb.w.cols()) = lb.w;
      t.b.resize(ra + rb);
      t.b << la.b, lb.b;
    } else {
      t.w.resize(1, la.w.cols() + lb.w.cols());
      t.w << la.w, -lb.w;
      t.b = la.b - lb.b;
      t.relu = false;
    }
    t.abs_w = t.w.cwiseAbs();
    t.abs_b = t.b.cwiseAbs();
  }
  return twin;
}

// The difference's bounds from each network's own interval pass (at its action) and, for linear
// bounds, the twin network's.
void difference_from(const IntervalPass& pass_a, const IntervalPass& pass_b, const std::vector<Layer>& twin,
                     const InputBoxes& observations, BoundMethod method, Eigen::VectorXd& out_lo, Eigen::VectorXd& out_hi) {
  out_lo = pass_a.z_lo.back().row(0).transpose() - pass_b.z_hi.back().row(0).transpose();
  out_hi = pass_a.z_hi.back().row(0).transpose() - pass_b.z_lo.back().row(0).transpose();
  if (method == BoundMethod::linear) {
    const IntervalPass twin_pass = interval_pass(twin, observations);
    Eigen::VectorXd lo, hi;
    linear_pass(twin, observations, twin_pass, lo, hi);
    const Eigen::VectorXd e = pass_a.error.back().row(0).transpose() + pass_b.error.back().row(0).transpose();
    out_lo = out_lo.cwiseMax(lo - e);
    out_hi = out_hi.cwiseMin(hi + e);
  }
  if (!out_lo.allFinite() || !out_hi.allFinite()) throw std::invalid_argument("difference bounds: a bound overflowed");
}

}  // namespace

void difference_bounds(const Mlp<float>& net_a, const Eigen::VectorXd& action_a, const Mlp<float>& net_b,
                       const Eigen::VectorXd& action_b, const InputBoxes& observations, Eigen::VectorXd& out_lo,
                       Eigen::VectorXd& out_hi, BoundMethod method) {
  check_network(net_a);
  check_network(net_b);
  const Eigen::Index obs = observations.lo.rows();
  const std::vector<Layer> layers_a = layers_of(net_a), layers_b = layers_of(net_b);
  check_pair(layers_a, layers_b, obs, action_a.size(), action_b.size(), net_a.shape().inputs, net_b.shape().inputs);
  check_boxes(observations, obs, "difference bounds");
  // Each network on its own: intervals and rounding envelopes, as the float32 evaluation computes them.
  const IntervalPass pass_a = interval_pass(layers_a, with_action(observations, action_a)),
                     pass_b = interval_pass(layers_b, with_action(observations, action_b));
  const std::vector<Layer> twin = method == BoundMethod::linear ? twin_layers(layers_a, action_a, layers_b, action_b, obs) : std::vector<Layer>{};
  difference_from(pass_a, pass_b, twin, observations, method, out_lo, out_hi);
}

struct EnsembleCandidateBounds::Impl {
  std::vector<std::vector<Layer>> members;  // each member's layers in double
  Eigen::MatrixXd actions;                  // act x candidates
  Eigen::Index inputs = 0;
  std::map<std::array<std::size_t, 4>, std::vector<Layer>> twins;  // (p, j, q, l), built when first asked for
  // Per (member, candidate), index p * candidates + j: the member with the candidate folded into its
  // first bias (a network of the observation alone, as each half of a twin).
  std::vector<std::vector<Layer>> folded;
  InputBoxes observations;
  // Per (member, candidate) of the batch: the interval pass at the action as an input, the folded
  // network's interval pass, and (once asked for) each box's hidden relaxations of the folded network.
  std::vector<IntervalPass> passes, folded_passes;
  std::vector<std::vector<BoxRelaxations>> relaxations;
  std::vector<Eigen::VectorXd> centres, radii;  // per box
};

EnsembleCandidateBounds::EnsembleCandidateBounds(const std::vector<const Mlp<float>*>& members, const Eigen::MatrixXd& actions)
    : impl_(std::make_unique<Impl>()) {
  if (members.empty()) throw std::invalid_argument("ensemble bounds: no members");
  impl_->actions = actions;
  impl_->inputs = members.front()->shape().inputs;
  for (const Mlp<float>* m : members) {
    check_network(*m);
    impl_->members.push_back(layers_of(*m));
  }
  const Eigen::Index obs = impl_->inputs - actions.rows();
  if (obs < 1 || actions.cols() < 1)
    throw std::invalid_argument("ensemble bounds: " + std::to_string(actions.cols()) + " actions of " + std::to_string(actions.rows()) +
                                " rows do not fill the networks' " + std::to_string(impl_->inputs) + " inputs beside an observation");
  for (std::size_t p = 0; p < members.size(); ++p)
    check_pair(impl_->members.front(), impl_->members[p], obs, actions.rows(), actions.rows(), impl_->inputs, members[p]->shape().inputs);
  for (const auto& layers : impl_->members)
    for (Eigen::Index j = 0; j < actions.cols(); ++j) {
      std::vector<Layer> f = layers;
      f[0] = folded_first_layer(layers[0], actions.col(j), obs);
      impl_->folded.push_back(std::move(f));
    }
}

EnsembleCandidateBounds::~EnsembleCandidateBounds() = default;
EnsembleCandidateBounds::EnsembleCandidateBounds(EnsembleCandidateBounds&&) noexcept = default;

void EnsembleCandidateBounds::set_boxes(const InputBoxes& observations) {
  Impl& m = *impl_;
  check_boxes(observations, m.inputs - m.actions.rows(), "ensemble bounds");
  m.observations = observations;
  m.passes.clear();
  for (const auto& layers : m.members)
    for (Eigen::Index j = 0; j < m.actions.cols(); ++j) m.passes.push_back(interval_pass(layers, with_action(observations, m.actions.col(j))));
  m.folded_passes.clear();
  m.relaxations.assign(m.folded.size(), {});
  const Eigen::Index n = observations.lo.cols();
  m.centres.resize(std::size_t(n));
  m.radii.resize(std::size_t(n));
  for (Eigen::Index box = 0; box < n; ++box) centre_radius(observations, box, m.centres[std::size_t(box)], m.radii[std::size_t(box)]);
}

namespace {
const IntervalPass& pass_of(const EnsembleCandidateBounds::Impl& m, std::size_t member, std::size_t candidate) {
  if (member >= m.members.size() || candidate >= std::size_t(m.actions.cols()) || m.passes.empty())
    throw std::invalid_argument("ensemble bounds: no such member or candidate, or no boxes set");
  return m.passes[member * std::size_t(m.actions.cols()) + candidate];
}
}  // namespace

void EnsembleCandidateBounds::output(std::size_t member, std::size_t candidate, Eigen::VectorXd& lo, Eigen::VectorXd& hi) const {
  const IntervalPass& p = pass_of(*impl_, member, candidate);
  lo = p.z_lo.back().row(0).transpose();
  hi = p.z_hi.back().row(0).transpose();
  if (!lo.allFinite() || !hi.allFinite()) throw std::invalid_argument("interval bounds: a bound overflowed");
}

void EnsembleCandidateBounds::difference(std::size_t p, std::size_t j, std::size_t q, std::size_t l, Eigen::VectorXd& lo,
                                         Eigen::VectorXd& hi, BoundMethod method) {
  Impl& m = *impl_;
  const IntervalPass &pass_a = pass_of(m, p, j), &pass_b = pass_of(m, q, l);
  lo = pass_a.z_lo.back().row(0).transpose() - pass_b.z_hi.back().row(0).transpose();
  hi = pass_a.z_hi.back().row(0).transpose() - pass_b.z_lo.back().row(0).transpose();
  if (method == BoundMethod::linear) {
    const std::size_t k = std::size_t(m.actions.cols()), a = p * k + j, b = q * k + l;
    const Eigen::Index n = m.observations.lo.cols();
    if (m.folded_passes.empty())
      for (const auto& f : m.folded) m.folded_passes.push_back(interval_pass(f, m.observations));
    for (const std::size_t i : {a, b})
      if (m.relaxations[i].empty())
        for (Eigen::Index box = 0; box < n; ++box)
          m.relaxations[i].push_back(hidden_relaxations(m.folded[i], m.folded_passes[i], box, m.centres[std::size_t(box)], m.radii[std::size_t(box)]));
    // The float32 values lie within the two rounding envelopes of the real ones.
    const Eigen::VectorXd e = pass_a.error.back().row(0).transpose() + pass_b.error.back().row(0).transpose();
    for (Eigen::Index box = 0; box < n; ++box) {
      double lower = 0, upper = 0;
      joint_output_bounds(m.folded[a], m.relaxations[a][std::size_t(box)], m.folded[b], m.relaxations[b][std::size_t(box)],
                          m.centres[std::size_t(box)], m.radii[std::size_t(box)], lower, upper);
      lo(box) = std::max(lo(box), lower - e(box));
      hi(box) = std::min(hi(box), upper + e(box));
    }
  }
  if (!lo.allFinite() || !hi.allFinite()) throw std::invalid_argument("difference bounds: a bound overflowed");
}

void EnsembleCandidateBounds::difference_twin(std::size_t p, std::size_t j, std::size_t q, std::size_t l, Eigen::VectorXd& lo,
                                              Eigen::VectorXd& hi, BoundMethod method) {
  Impl& m = *impl_;
  const IntervalPass &pass_a = pass_of(m, p, j), &pass_b = pass_of(m, q, l);
  static const std::vector<Layer> none;
  const std::vector<Layer>* twin = &none;
  if (method == BoundMethod::linear) {
    auto [it, added] = m.twins.try_emplace({p, j, q, l});
    if (added)
      it->second = twin_layers(m.members[p], m.actions.col(Eigen::Index(j)), m.members[q], m.actions.col(Eigen::Index(l)),
                               m.inputs - m.actions.rows());
    twin = &it->second;
  }
  difference_from(pass_a, pass_b, *twin, m.observations, method, lo, hi);
}

void difference_bounds(const Mlp<float>& net, const InputBoxes& observations, const Eigen::VectorXd& action_a,
                       const Eigen::VectorXd& action_b, Eigen::VectorXd& out_lo, Eigen::VectorXd& out_hi, BoundMethod method) {
  difference_bounds(net, action_a, net, action_b, observations, out_lo, out_hi, method);
}

InputBoxes with_action(const InputBoxes& observations, const Eigen::VectorXd& action) {
  const Eigen::Index obs = observations.lo.rows(), act = action.size(), n = observations.lo.cols();
  InputBoxes sa{Eigen::MatrixXd(obs + act, n), Eigen::MatrixXd(obs + act, n)};
  sa.lo.topRows(obs) = observations.lo;
  sa.hi.topRows(obs) = observations.hi;
  sa.lo.bottomRows(act) = action.replicate(1, n);
  sa.hi.bottomRows(act) = sa.lo.bottomRows(act);
  return sa;
}

InputBoxes normalized_observation_boxes(const Normalizer& normalizer, const InputBoxes& raw) {
  if (normalizer.enabled()) check_boxes(raw, normalizer.mean.size(), "observation boxes");
  else check_boxes(raw, raw.lo.rows(), "observation boxes");
  // fl(s): relative u32 (and float's absolute floor near zero).
  InputBoxes r{(raw.lo.array() - raw.lo.array().abs() * u32 - tiny32).matrix(),
               (raw.hi.array() + raw.hi.array().abs() * u32 + tiny32).matrix()};
  if (!normalizer.enabled()) return r;
  const Eigen::VectorXd mean = normalizer.mean.cast<double>(), std = normalizer.std.cast<double>();
  InputBoxes z{r.lo, r.hi};
  for (Eigen::Index i = 0; i < r.lo.rows(); ++i) {
    // std > 0 (floored at 1e-3 by fit_normalizer), so the map is increasing; two float roundings after it.
    z.lo.row(i) = (r.lo.row(i).array() - mean(i)) / std(i);
    z.hi.row(i) = (r.hi.row(i).array() - mean(i)) / std(i);
  }
  const double widen = 2 * u32 + 8 * u64;
  z.lo.array() -= z.lo.cwiseAbs().array() * widen + tiny32;
  z.hi.array() += z.hi.cwiseAbs().array() * widen + tiny32;
  return z;
}

}  // namespace gdcbf::neural
