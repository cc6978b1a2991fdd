// Adam (Kingma and Ba, bias-corrected, as PyTorch's torch.optim.Adam: optional L2 weight decay added to
// the gradient) with optional clipping of the gradient's global norm, and the soft target copy of
// Algorithm 1's step 7. Work on flat parameter vectors (mlp.hpp), in place, without allocating.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace gdcbf::neural {

struct AdamOptions {
  double learning_rate = 3e-4;
  double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;
  double weight_decay = 0.0;
  double max_gradient_norm = 0.0;  // 0: no clipping
};

template <class S>
struct AdamState {
  Eigen::Matrix<S, Eigen::Dynamic, 1> m, v;
  std::int64_t steps = 0;

  void reset(Eigen::Index n) {
    m.setZero(n);
    v.setZero(n);
    steps = 0;
  }
};

// One update of `theta` from `gradient` (which may be scaled in place by the clipping). Returns the
// gradient's norm before clipping.
template <class S>
double adam_step(const AdamOptions& o, AdamState<S>& state, Eigen::Matrix<S, Eigen::Dynamic, 1>& theta,
                 Eigen::Matrix<S, Eigen::Dynamic, 1>& gradient) {
  const double norm = double(gradient.norm());
  if (o.max_gradient_norm > 0 && norm > o.max_gradient_norm) gradient *= S(o.max_gradient_norm / norm);
  if (o.weight_decay > 0) gradient += S(o.weight_decay) * theta;
  ++state.steps;
  const S b1 = S(o.beta1), b2 = S(o.beta2);
  const double c1 = 1.0 - std::pow(o.beta1, double(state.steps)), c2 = 1.0 - std::pow(o.beta2, double(state.steps));
  const S step = S(o.learning_rate / c1), root_c2 = S(std::sqrt(c2)), eps = S(o.epsilon);
  // The three updates chunk by chunk, so that m, v and the gradient are read from the L1 cache by the
  // second and third (a 2 x 256 network's state is 1 MB): each element's operations are unchanged.
  constexpr Eigen::Index chunk = 1024;
  for (Eigen::Index first = 0; first < theta.size(); first += chunk) {
    const Eigen::Index size = std::min(chunk, theta.size() - first);
    auto m = state.m.segment(first, size);
    auto v = state.v.segment(first, size);
    const auto g = gradient.segment(first, size);
    m = b1 * m + (S(1) - b1) * g;
    v = b2 * v + (S(1) - b2) * g.cwiseAbs2();
    // theta -= lr m_hat / (sqrt(v_hat) + eps), with m_hat = m / c1 and v_hat = v / c2.
    theta.segment(first, size).array() -= step * m.array() / (v.array().sqrt() / root_c2 + eps);
  }
  return norm;
}

// target <- (1 - rate) target + rate online (Polyak averaging).
template <class S>
void soft_update(Eigen::Matrix<S, Eigen::Dynamic, 1>& target, const Eigen::Matrix<S, Eigen::Dynamic, 1>& online, double rate) {
  target = S(1 - rate) * target + S(rate) * online;
}

}  // namespace gdcbf::neural
