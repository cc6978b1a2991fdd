#include "gdcbf/neural/trpo_lagrangian.hpp"

#include "gdcbf/core/input_error.hpp"

#include <Eigen/QR>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gdcbf::neural {

double PidLagrangian::update(double mean_episode_cost, double limit) {
  const double error = mean_episode_cost - limit;
  integral = std::max(0.0, integral + error);
  const double derivative = std::max(0.0, error - previous_error);
  previous_error = error;
  multiplier = std::max(0.0, kp * error + ki * integral + kd * derivative);
  return multiplier;
}

Vector<double> generalized_advantages(const Vector<float>& signal, const Vector<float>& values, const Vector<float>& next_values,
                                      const std::vector<std::uint8_t>& terminals, const std::vector<std::uint8_t>& ends,
                                      double gamma, double lambda) {
  const Eigen::Index n = signal.size();
  if (values.size() != n || next_values.size() != n || Eigen::Index(terminals.size()) != n || Eigen::Index(ends.size()) != n)
    throw std::invalid_argument("generalized_advantages: the signal, values, next values, terminals and ends differ in length");
  Vector<double> advantage(n);
  double running = 0;
  for (Eigen::Index t = n; t-- > 0;) {
    if (ends[std::size_t(t)]) running = 0;
    const double bootstrap = terminals[std::size_t(t)] ? 0.0 : gamma * double(next_values(t));
    const double delta = double(signal(t)) + bootstrap - double(values(t));
    running = delta + gamma * lambda * running;
    advantage(t) = running;
  }
  return advantage;
}

void orthogonal_initialize(Mlp<float>& network, std::mt19937_64& rng, double last_layer_scale) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::size_t layers = network.shape().num_layers();
  for (std::size_t l = 0; l < layers; ++l) {
    auto w = network.weight(l);
    const Eigen::Index rows = std::max(w.rows(), w.cols()), cols = std::min(w.rows(), w.cols());
    Eigen::MatrixXd g(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) g(i, j) = normal(rng);
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
    Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(rows, cols);
    // The signs of R's diagonal make Q uniformly distributed (Mezzadri 2007), as PyTorch does.
    const Eigen::MatrixXd r = qr.matrixQR().topRows(cols).template triangularView<Eigen::Upper>();
    for (Eigen::Index j = 0; j < cols; ++j)
      if (r(j, j) < 0) q.col(j) *= -1.0;
    const double scale = l + 1 == layers ? last_layer_scale : 1.0;
    if (w.rows() >= w.cols()) w = (scale * q).cast<float>();
    else w = (scale * q.transpose()).cast<float>();
    network.bias(l).setZero();
  }
}

namespace {

constexpr double half_log_two_pi = 0.9189385332046727;

// log N(a; mean, exp(log_std)) per column.
Vector<double> log_probability(const Matrix<float>& actions, const Matrix<float>& mean, const Vector<float>& log_std) {
  Vector<double> out(actions.cols());
  const Eigen::ArrayXd ls = log_std.cast<double>().array(), inv_var = (-2.0 * ls).exp();
  const double constant = -ls.sum() - double(ls.size()) * half_log_two_pi;
  for (Eigen::Index i = 0; i < actions.cols(); ++i) {
    const Eigen::ArrayXd d = (actions.col(i) - mean.col(i)).cast<double>().array();
    out(i) = constant - 0.5 * (d * d * inv_var).sum();
  }
  return out;
}

// Mean over columns of KL(N(m0, s0) || N(m1, s1)) for diagonal Gaussians with shared log stds.
double mean_kl(const Matrix<float>& m0, const Vector<float>& ls0, const Matrix<float>& m1, const Vector<float>& ls1) {
  const Eigen::ArrayXd l0 = ls0.cast<double>().array(), l1 = ls1.cast<double>().array();
  const Eigen::ArrayXd var0 = (2.0 * l0).exp(), inv_var1 = (-2.0 * l1).exp();
  const double per_sample = (l1 - l0 + 0.5 * var0 * inv_var1 - 0.5).sum();
  double squares = 0;
  for (Eigen::Index i = 0; i < m0.cols(); ++i) {
    const Eigen::ArrayXd d = (m0.col(i) - m1.col(i)).cast<double>().array();
    squares += 0.5 * (d * d * inv_var1).sum();
  }
  return per_sample + squares / double(m0.cols());
}

void standardise(Vector<double>& x) {
  const double mean = x.mean();
  x.array() -= mean;
  const double sd = x.size() > 1 ? std::sqrt(x.squaredNorm() / double(x.size() - 1)) : 0.0;
  x /= sd + 1e-8;
}

}  // namespace

TrpoLagrangian::TrpoLagrangian(int observations, int actions, TrpoLagrangianOptions options, int max_batch, std::uint64_t seed)
    : options_(std::move(options)) {
  if (observations < 1 || actions < 1 || max_batch < 1)
    throw std::invalid_argument(fmt::format("TrpoLagrangian: {} observations, {} actions and batches of {}; each must be at least 1",
                                            observations, actions, max_batch));
  MlpShape shape{observations, options_.hidden, actions, Activation::relu, Activation::tanh};
  actor_ = Mlp<float>(shape, max_batch);
  shape.outputs = 1;
  shape.output_activation = Activation::identity;
  reward_critic_ = Mlp<float>(shape, max_batch);
  cost_critic_ = Mlp<float>(shape, max_batch);
  std::mt19937_64 rng(seed);
  orthogonal_initialize(actor_, rng, options_.last_layer_scale);
  orthogonal_initialize(reward_critic_, rng);
  orthogonal_initialize(cost_critic_, rng);
  log_std_ = Vector<float>::Constant(actions, float(options_.initial_log_std));
  reward_adam_.reset(reward_critic_.parameters().size());
  cost_adam_.reset(cost_critic_.parameters().size());
}

Matrix<float> TrpoLagrangian::mean_action(const Eigen::Ref<const Matrix<float>>& observations) const {
  return actor_.evaluate(observations);
}

Vector<double> TrpoLagrangian::fisher_product(const Vector<double>& v, const Vector<float>& inverse_variance, Eigen::Index n) {
  const Eigen::Index p = actor_.parameters().size(), a = log_std_.size();
  Matrix<float> u = actor_.tangent(v.head(p).cast<float>());
  u.array().colwise() *= inverse_variance.array() / float(n);
  Vector<float> back = Vector<float>::Zero(p);
  actor_.backward(u, back);
  Vector<double> out(p + a);
  out.head(p) = back.cast<double>();
  out.tail(a) = 2.0 * v.tail(a);  // the KL's curvature in each log std is 2
  return out + options_.damping * v;
}

double TrpoLagrangian::surrogate(const Matrix<float>& mean, const Vector<float>& log_std, const OnPolicyBatch& batch,
                                 const Vector<double>& old_log_prob, const Vector<double>& weight) const {
  const Vector<double> ratio = (log_probability(batch.actions, mean, log_std) - old_log_prob).array().exp();
  return ratio.dot(weight) / double(weight.size());
}

void TrpoLagrangian::fit_critic(Mlp<float>& critic, AdamState<float>& adam, const Matrix<float>& observations,
                                const Vector<float>& targets, double& loss) {
  AdamOptions o;
  o.learning_rate = options_.learning_rate;
  const Eigen::Index n = targets.size();
  Vector<float> gradient(critic.parameters().size());
  for (int k = 0; k < options_.critic_iterations; ++k) {
    const Matrix<float> residual = critic.forward(observations).row(0).transpose() - targets;
    loss = double(residual.squaredNorm()) / double(n);
    gradient.setZero();
    critic.backward((2.0f / float(n)) * residual.transpose(), gradient);
    adam_step(o, adam, critic.parameters(), gradient);
  }
}

TrpoUpdateStatistics TrpoLagrangian::update(const OnPolicyBatch& batch, double cost_limit) {
  const Eigen::Index n = batch.size(), a = log_std_.size();
  if (n < 1 || n > actor_.max_batch() || batch.observations.cols() != n || batch.next_observations.cols() != n ||
      batch.actions.cols() != n || batch.actions.rows() != a || batch.observations.rows() != observation_size() ||
      batch.costs.size() != n || batch.episode_costs.empty())
    throw std::invalid_argument(fmt::format("TrpoLagrangian::update: a batch of {} transitions ({} x {} observations, {} x {} actions, "
                                            "{} episodes); the learner takes {} x 1..{} and {} actions",
                                            n, batch.observations.rows(), batch.observations.cols(), batch.actions.rows(),
                                            batch.actions.cols(), batch.episode_costs.size(), observation_size(), actor_.max_batch(), a));
  TrpoUpdateStatistics stats;
  const auto values = [&](const Mlp<float>& critic, const Matrix<float>& s) -> Vector<float> {
    return critic.evaluate(s).row(0).transpose();
  };
  const Vector<float> v_r = values(reward_critic_, batch.observations), v_r_next = values(reward_critic_, batch.next_observations);
  const Vector<float> v_c = values(cost_critic_, batch.observations), v_c_next = values(cost_critic_, batch.next_observations);
  Vector<double> adv_r = generalized_advantages(batch.rewards, v_r, v_r_next, batch.terminals, batch.ends, options_.gamma, options_.gae_lambda);
  Vector<double> adv_c = generalized_advantages(batch.costs, v_c, v_c_next, batch.terminals, batch.ends, options_.gamma, options_.gae_lambda);
  const Vector<float> target_r = (adv_r + v_r.cast<double>()).cast<float>(), target_c = (adv_c + v_c.cast<double>()).cast<float>();
  if (options_.normalise_advantages) standardise(adv_r), standardise(adv_c);

  double mean_cost = 0;
  for (double c : batch.episode_costs) mean_cost += c;
  mean_cost /= double(batch.episode_costs.size());
  const double lambda = options_.pid.update(mean_cost, cost_limit);
  stats.multiplier = lambda;
  stats.mean_episode_cost = mean_cost;
  // L = mean(rho w): minimising it raises the reward advantage and lowers the cost one.
  const Vector<double> weight = (-adv_r + lambda * adv_c) / (1.0 + lambda);

  const Matrix<float> first_mean = actor_.evaluate(batch.observations);
  const Vector<double> old_log_prob = log_probability(batch.actions, first_mean, log_std_);
  const Eigen::Index p = actor_.parameters().size();
  for (int repeat = 0; repeat < options_.repeats; ++repeat) {
    const Matrix<float> mean = actor_.forward(batch.observations);
    const Vector<float> log_std = log_std_;
    const Vector<float> inverse_variance = (-2.0f * log_std.array()).exp();
    const double loss = surrogate(mean, log_std, batch, old_log_prob, weight);

    // The surrogate's gradient: d rho / d mean = rho (a - mean) / var, d rho / d log std = rho ((a - mean)^2 / var - 1).
    const Vector<double> ratio = (log_probability(batch.actions, mean, log_std) - old_log_prob).array().exp();
    Matrix<float> d_mean(a, n);
    Vector<double> gradient(p + a);
    gradient.tail(a).setZero();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double scale = ratio(i) * weight(i) / double(n);
      const Eigen::ArrayXd diff = (batch.actions.col(i) - mean.col(i)).cast<double>().array();
      const Eigen::ArrayXd scaled = diff * inverse_variance.cast<double>().array();
      d_mean.col(i) = (scale * scaled).cast<float>().matrix();
      gradient.tail(a).array() += scale * (diff * scaled - 1.0);
    }
    Vector<float> network_gradient = Vector<float>::Zero(p);
    actor_.backward(d_mean, network_gradient);
    gradient.head(p) = network_gradient.cast<double>();

    // Conjugate gradients on F x = -g (Hestenes-Stiefel, from x = 0).
    Vector<double> x = Vector<double>::Zero(p + a), r = -gradient, d = r;
    double rr = r.squaredNorm();
    for (int k = 0; k < options_.conjugate_gradient_iterations && rr > 1e-10; ++k) {
      const Vector<double> fd = fisher_product(d, inverse_variance, n);
      const double alpha = rr / d.dot(fd);
      x += alpha * d;
      r -= alpha * fd;
      const double rr_next = r.squaredNorm();
      d = r + (rr_next / rr) * d;
      rr = rr_next;
    }
    const double curvature = x.dot(fisher_product(x, inverse_variance, n));
    if (!(curvature > 0) || !std::isfinite(curvature)) continue;
    double step = std::sqrt(2.0 * options_.target_kl / curvature);
    const Vector<float> start = actor_.parameters();
    bool accepted = false;
    for (int tries = 0; tries < options_.backtracks && !accepted; ++tries) {
      actor_.parameters() = (start.cast<double>() + step * x.head(p)).cast<float>();
      log_std_ = (log_std.cast<double>() + step * x.tail(a)).cwiseMax(options_.log_std_min).cast<float>();
      const Matrix<float> trial = actor_.evaluate(batch.observations);
      const double kl = mean_kl(mean, log_std, trial, log_std_);
      if (kl < options_.target_kl && surrogate(trial, log_std_, batch, old_log_prob, weight) < loss) {
        accepted = true;
        stats.kl = kl;
      } else
        step *= options_.backtrack_coefficient;
    }
    if (accepted) ++stats.accepted_steps;
    else actor_.parameters() = start, log_std_ = log_std;

    fit_critic(reward_critic_, reward_adam_, batch.observations, target_r, stats.reward_critic_loss);
    fit_critic(cost_critic_, cost_adam_, batch.observations, target_c, stats.cost_critic_loss);
  }
  ++updates_;
  stats.mean_log_std = double(log_std_.mean());
  return stats;
}

namespace {

Eigen::VectorXd to_double(const Vector<float>& v) { return v.cast<double>(); }

const Eigen::VectorXd& array_of(const Checkpoint& c, const std::string& name, Eigen::Index size) {
  const auto it = c.arrays.find(name);
  if (it == c.arrays.end()) throw InputError("checkpoint", "", "it has no array '" + name + "'");
  if (size >= 0 && it->second.size() != size)
    throw InputError("checkpoint", "", fmt::format("array '{}' has {} values; this learner needs {}", name, it->second.size(), size));
  return it->second;
}

}  // namespace

void TrpoLagrangian::save_policy(Checkpoint& c, const std::string& prefix) const {
  c.arrays[prefix + "actor"] = to_double(actor_.parameters());
  c.arrays[prefix + "log_std"] = to_double(log_std_);
}

void TrpoLagrangian::load_policy(const Checkpoint& c, const std::string& prefix) {
  actor_.parameters() = array_of(c, prefix + "actor", actor_.parameters().size()).cast<float>();
  log_std_ = array_of(c, prefix + "log_std", log_std_.size()).cast<float>();
}

void TrpoLagrangian::save(Checkpoint& c, const std::string& prefix) const {
  save_policy(c, prefix);
  c.arrays[prefix + "reward_critic"] = to_double(reward_critic_.parameters());
  c.arrays[prefix + "cost_critic"] = to_double(cost_critic_.parameters());
  c.arrays[prefix + "reward_adam_m"] = to_double(reward_adam_.m);
  c.arrays[prefix + "reward_adam_v"] = to_double(reward_adam_.v);
  c.arrays[prefix + "cost_adam_m"] = to_double(cost_adam_.m);
  c.arrays[prefix + "cost_adam_v"] = to_double(cost_adam_.v);
  const PidLagrangian& pid = options_.pid;
  Eigen::VectorXd counters(6);
  counters << double(reward_adam_.steps), double(cost_adam_.steps), double(updates_), pid.integral, pid.previous_error, pid.multiplier;
  c.arrays[prefix + "counters"] = counters;
}

void TrpoLagrangian::load(const Checkpoint& c, const std::string& prefix) {
  load_policy(c, prefix);
  reward_critic_.parameters() = array_of(c, prefix + "reward_critic", reward_critic_.parameters().size()).cast<float>();
  cost_critic_.parameters() = array_of(c, prefix + "cost_critic", cost_critic_.parameters().size()).cast<float>();
  reward_adam_.m = array_of(c, prefix + "reward_adam_m", reward_adam_.m.size()).cast<float>();
  reward_adam_.v = array_of(c, prefix + "reward_adam_v", reward_adam_.v.size()).cast<float>();
  cost_adam_.m = array_of(c, prefix + "cost_adam_m", cost_adam_.m.size()).cast<float>();
  cost_adam_.v = array_of(c, prefix + "cost_adam_v", cost_adam_.v.size()).cast<float>();
  const Eigen::VectorXd& k = array_of(c, prefix + "counters", 6);
  reward_adam_.steps = std::int64_t(k(0));
  cost_adam_.steps = std::int64_t(k(1));
  updates_ = std::int64_t(k(2));
  options_.pid.integral = k(3);
  options_.pid.previous_error = k(4);
  options_.pid.multiplier = k(5);
}

}  // namespace gdcbf::neural
