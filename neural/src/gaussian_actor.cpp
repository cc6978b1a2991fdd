#include "gdcbf/neural/gaussian_actor.hpp"

#include <cmath>
#include <numbers>

namespace gdcbf::neural {

template <class S>
GaussianActor<S>::GaussianActor(int observations, int actions, const std::vector<int>& hidden, Activation activation,
                                int max_batch)
    : net_(MlpShape{observations, hidden, actions, activation, Activation::identity}, max_batch),
      log_std_(Vector<S>::Zero(actions)),
      mean_(actions, max_batch),
      d_out_(actions, max_batch),
      clipped_(actions),
      inv_var_(actions),
      d_log_std_(actions) {}

template <class S>
void GaussianActor<S>::initialize(std::mt19937_64& rng) {
  net_.initialize(rng);
  log_std_.setZero();
}

template <class S>
const Matrix<S>& GaussianActor<S>::mean(const Eigen::Ref<const Matrix<S>>& s) {
  const auto out = net_.forward(s);
  mean_.leftCols(s.cols()) = out.array().tanh().matrix();
  return mean_;
}

template <class S>
void GaussianActor<S>::mean_columns(const Eigen::Ref<const Matrix<S>>& s, Eigen::Index first) {
  const auto out = net_.forward_columns(s, first);
  mean_.middleCols(first, s.cols()) = out.array().tanh().matrix();
}

template <class S>
Vector<S> GaussianActor<S>::log_std() const {
  return log_std_.array().max(S(log_std_min)).min(S(log_std_max)).matrix();
}

template <class S>
Vector<S> GaussianActor<S>::log_prob(const Eigen::Ref<const Matrix<S>>& s, const Eigen::Ref<const Matrix<S>>& a) {
  const Eigen::Index n = s.cols();
  mean(s);
  const Vector<S> ls = log_std();
  const Vector<S> inv_var = (S(-2) * ls.array()).exp().matrix();
  const S constant = ls.sum() + S(0.5 * double(ls.size()) * std::log(2 * std::numbers::pi));
  Vector<S> out(n);
  for (Eigen::Index b = 0; b < n; ++b)
    out(b) = S(-0.5) * ((a.col(b) - mean_.col(b)).array().square() * inv_var.array()).sum() - constant;
  return out;
}

template <class S>
double GaussianActor<S>::awr_loss(const Eigen::Ref<const Matrix<S>>& s, const Eigen::Ref<const Matrix<S>>& a,
                                  const Eigen::Ref<const Vector<S>>& w, Vector<S>& network_gradient,
                                  Vector<S>& log_std_gradient) {
  mean(s);
  return awr_loss_of_last_mean(a, w, network_gradient, log_std_gradient);
}

template <class S>
double GaussianActor<S>::awr_loss_of_last_mean(const Eigen::Ref<const Matrix<S>>& a, const Eigen::Ref<const Vector<S>>& w,
                                               Vector<S>& network_gradient, Vector<S>& log_std_gradient) {
  const Eigen::Index n = a.cols(), m = a.rows();
  clipped_ = log_std_.array().max(S(log_std_min)).min(S(log_std_max)).matrix();
  inv_var_ = (S(-2) * clipped_.array()).exp().matrix();
  const auto& inv_var = inv_var_;
  const S constant = clipped_.sum() + S(0.5 * double(m) * std::log(2 * std::numbers::pi));
  double loss = 0;
  auto& d_log_std = d_log_std_;
  d_log_std.setZero();
  auto d_out = d_out_.leftCols(n);
  for (Eigen::Index b = 0; b < n; ++b) {
    const auto diff = (a.col(b) - mean_.col(b)).array();
    const S scaled = (diff.square() * inv_var.array()).sum();
    loss -= double(w(b)) * double(S(-0.5) * scaled - constant);
    // d(-w log pi)/d mean = -w (a - mean) / var; d mean / d out = 1 - mean^2.
    d_out.col(b) = (-w(b) / S(n) * diff * inv_var.array() * (S(1) - mean_.col(b).array().square())).matrix();
    // d(-w log pi)/d log std = -w ((a - mean)^2 / var - 1).
    d_log_std.array() -= w(b) / S(n) * (diff.square() * inv_var.array() - S(1));
  }
  net_.backward(d_out, network_gradient);
  // The clip passes no gradient outside [log_std_min, log_std_max].
  for (Eigen::Index i = 0; i < m; ++i)
    if (log_std_(i) > S(log_std_min) && log_std_(i) < S(log_std_max)) log_std_gradient(i) += d_log_std(i);
  return loss / double(n);
}

template class GaussianActor<float>;
template class GaussianActor<double>;

}  // namespace gdcbf::neural
