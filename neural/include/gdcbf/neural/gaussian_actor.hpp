// The Gaussian actor of Algorithm 1: mean tanh(MLP(s)), a state-independent log standard deviation
// clipped to [-20, 2], trained by advantage-weighted regression (step 6): the loss
//   -1/n sum_b w_b log pi(a_b | s_b),   w_b = min(exp(beta (Q_r - V_r)), max_weight).
#pragma once

#include "gdcbf/neural/mlp.hpp"

#include <random>

namespace gdcbf::neural {

template <class S>
class GaussianActor {
 public:
  static constexpr double log_std_min = -20.0, log_std_max = 2.0;

  GaussianActor() = default;
  GaussianActor(int observations, int actions, const std::vector<int>& hidden, Activation activation, int max_batch);

  void initialize(std::mt19937_64& rng);  // the network as PyTorch initialises it, log std 0

  // The mean tanh(MLP(s)) of a batch (actions x n), a view valid until the next call.
  const Matrix<S>& mean(const Eigen::Ref<const Matrix<S>>& s);
  // The same in column ranges, as Mlp::begin_forward and forward_columns: begin_mean(n), then each range.
  void begin_mean(Eigen::Index n) { net_.begin_forward(n); }
  void mean_columns(const Eigen::Ref<const Matrix<S>>& s, Eigen::Index first);
  // The clipped log standard deviation.
  Vector<S> log_std() const;

  // The AWR loss of (s, a) with weights w; adds its gradient to the network's and the log std's
  // gradient vectors. Returns the loss.
  double awr_loss(const Eigen::Ref<const Matrix<S>>& s, const Eigen::Ref<const Matrix<S>>& a,
                  const Eigen::Ref<const Vector<S>>& w, Vector<S>& network_gradient, Vector<S>& log_std_gradient);
  // The same for the states of the last mean(s) (the trainer evaluates it before the weights are known).
  double awr_loss_of_last_mean(const Eigen::Ref<const Matrix<S>>& a, const Eigen::Ref<const Vector<S>>& w,
                               Vector<S>& network_gradient, Vector<S>& log_std_gradient);

  // log pi(a | s) per sample (n values), for checks.
  Vector<S> log_prob(const Eigen::Ref<const Matrix<S>>& s, const Eigen::Ref<const Matrix<S>>& a);

  Mlp<S>& network() { return net_; }
  const Mlp<S>& network() const { return net_; }
  Vector<S>& log_std_parameter() { return log_std_; }
  const Vector<S>& log_std_parameter() const { return log_std_; }

 private:
  Mlp<S> net_;
  Vector<S> log_std_;
  Matrix<S> mean_, d_out_;
  Vector<S> clipped_, inv_var_, d_log_std_;  // per step, sized once
};

extern template class GaussianActor<float>;
extern template class GaussianActor<double>;

}  // namespace gdcbf::neural
