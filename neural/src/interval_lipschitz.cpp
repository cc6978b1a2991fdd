#include "gdcbf/neural/interval_lipschitz.hpp"

#include <stdexcept>

namespace gdcbf::neural {

namespace {

template <class S>
void check(const Mlp<S>& net, int first, int count) {
  if (net.shape().outputs != 1) throw std::invalid_argument("interval Lipschitz bound: the network has more than one output");
  if (first < 0 || count < 1 || first + count > net.shape().inputs)
    throw std::invalid_argument("interval Lipschitz bound: inputs [" + std::to_string(first) + ", " +
                                std::to_string(first + count) + ") are not among the network's " +
                                std::to_string(net.shape().inputs));
}

// f_l for l = 0 .. L in double (the sums of absolute values lose nothing to cancellation, but a few
// thousand float terms would still round differently on other kernels).
template <class S>
std::vector<Eigen::VectorXd> forward_sums(const Mlp<S>& net, int first, int count) {
  const std::size_t layers = net.shape().num_layers();
  std::vector<Eigen::VectorXd> f(layers + 1);
  f[0] = Eigen::VectorXd::Ones(count);
  f[1] = net.weight(0).middleCols(first, count).template cast<double>().cwiseAbs() * f[0];
  for (std::size_t l = 1; l < layers; ++l) f[l + 1] = net.weight(l).template cast<double>().cwiseAbs() * f[l];
  return f;
}

}  // namespace

template <class S>
double interval_lipschitz_bound(const Mlp<S>& net, int first, int count) {
  check(net, first, count);
  return forward_sums(net, first, count).back()(0);
}

template <class S>
double add_interval_lipschitz_gradient(const Mlp<S>& net, int first, int count, S scale, Vector<S>& gradient) {
  check(net, first, count);
  if (gradient.size() != net.parameters().size()) throw std::invalid_argument("interval Lipschitz gradient: wrong size");
  const std::vector<Eigen::VectorXd> f = forward_sums(net, first, count);
  const std::size_t layers = net.shape().num_layers();
  Eigen::VectorXd g = Eigen::VectorXd::Ones(1);  // g_L
  for (std::size_t l = layers; l-- > 0;) {
    const auto w = net.weight(l);
    const std::ptrdiff_t offset = w.data() - net.parameters().data();
    Eigen::Map<Matrix<S>> dw(gradient.data() + offset, w.rows(), w.cols());
    const Eigen::MatrixXd outer = g * f[l].transpose();
    const auto sign = w.array().sign();
    if (l == 0) dw.middleCols(first, count).array() += sign.middleCols(first, count) * (double(scale) * outer).template cast<S>().array();
    else dw.array() += sign * (double(scale) * outer).template cast<S>().array();
    if (l > 0) g = w.template cast<double>().cwiseAbs().transpose() * g;
  }
  return f.back()(0);
}

template double interval_lipschitz_bound(const Mlp<float>&, int, int);
template double interval_lipschitz_bound(const Mlp<double>&, int, int);
template double add_interval_lipschitz_gradient(const Mlp<float>&, int, int, float, Vector<float>&);
template double add_interval_lipschitz_gradient(const Mlp<double>&, int, int, double, Vector<double>&);

}  // namespace gdcbf::neural
