// TRPO-Lagrangian with a PID Lagrange multiplier: the online safe-RL learner that DSRL trained its
// data-collecting experts with (FSRL's TRPOLagrangian as DSRL's train_trpol_expert.py configures it;
// the facts are in docs/dsrl-generator.md). TRPO rather than PPO because the data's character comes
// from the expert's path: a trust region of KL 1e-3 moves the policy by small, even steps while the
// cost limit ramps, which is what spreads DSRL's episodes over the reward-cost plane; PPO's clipped
// minibatch epochs move it in larger, less even steps.
//
// The policy is a Gaussian with mean tanh(MLP(s)) in [-1, 1] and a state-independent log standard
// deviation; two critics V_r(s) and V_c(s) have their own torsos. One update takes a batch of whole
// episodes: GAE(lambda) advantages for reward and cost (bootstrapped at time-outs, not at terminals),
// normalised per batch; the multiplier from the batch's mean episode cost; then `repeats` times a
// natural-gradient step on L = [-E(rho A_r) + lambda E(rho A_c)] / (1 + lambda), scaled so that the
// quadratic KL estimate is the target and backtracked until the KL is below it and L improved,
// followed by `critic_iterations` full-batch Adam steps on each critic's squared error.
#pragma once

#include "gdcbf/neural/adam.hpp"
#include "gdcbf/neural/checkpoint.hpp"
#include "gdcbf/neural/mlp.hpp"

#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace gdcbf::neural {

// Stooke, Achiam and Abbeel (2020)'s PID multiplier, updated once per batch from its mean episode cost J:
// e = J - d, I <- max(0, I + e), D = max(0, e - e_prev), lambda = max(0, Kp e + Ki I + Kd D).
struct PidLagrangian {
  double kp = 0.05, ki = 0.005, kd = 0.1;  // DSRL's expert gains (FSRL's default Ki is 0.0005)
  double integral = 0, previous_error = 0, multiplier = 0;

  double update(double mean_episode_cost, double limit);
};

// GAE(lambda) of one stream of whole episodes, in order: delta_t = x_t + gamma (1 - terminal_t) V(s'_t)
// - V(s_t), A_t = delta_t + gamma lambda A_{t+1}, the recursion cut at every episode end (terminal or
// time-out), so a time-out bootstraps from V(s') and a terminal does not.
Vector<double> generalized_advantages(const Vector<float>& signal, const Vector<float>& values, const Vector<float>& next_values,
                                      const std::vector<std::uint8_t>& terminals, const std::vector<std::uint8_t>& ends,
                                      double gamma, double lambda);

// Transitions of whole episodes, one per column, in order.
struct OnPolicyBatch {
  Matrix<float> observations, next_observations;
  Matrix<float> actions;  // the Gaussian's samples, before the environment's clipping
  Vector<float> rewards, costs;
  std::vector<std::uint8_t> terminals, ends;  // ends: the episode's last step (terminal or time-out)
  std::vector<double> episode_costs;          // undiscounted, one per episode
  Eigen::Index size() const { return rewards.size(); }
};

struct TrpoLagrangianOptions {
  std::vector<int> hidden{128, 128};
  double gamma = 0.99, gae_lambda = 0.95;
  double target_kl = 1e-3;
  int repeats = 4, critic_iterations = 20;
  int conjugate_gradient_iterations = 10, backtracks = 10;
  double damping = 0.1, backtrack_coefficient = 0.8;
  double learning_rate = 5e-4;  // Adam, on the critics
  double initial_log_std = -0.5;
  // A floor under the log std, applied inside the line search (-infinity: none, FSRL's effective
  // behaviour). DSRL's script asks for a clamp of [-1, 2] (at release) or [-3, 2] (today) that never
  // acts on a state-independent sigma; without one the sigma of a deterministic task collapses.
  double log_std_min = -std::numeric_limits<double>::infinity();
  double last_layer_scale = 1.0;  // on the mean head's initial weights (0.01 for DSRL's Walker2d)
  bool normalise_advantages = true;
  PidLagrangian pid;
};

struct TrpoUpdateStatistics {
  double multiplier = 0, mean_episode_cost = 0;
  double kl = 0;               // KL(old || new) after the last accepted step
  int accepted_steps = 0;      // of `repeats`
  double reward_critic_loss = 0, cost_critic_loss = 0;  // after the last critic step
  double mean_log_std = 0;
};

class TrpoLagrangian {
 public:
  // `max_batch`: the most transitions an update will see. Deterministic from the seed.
  TrpoLagrangian(int observations, int actions, TrpoLagrangianOptions options, int max_batch, std::uint64_t seed);

  // The Gaussian's mean for a batch of observations (actions x n); safe to call from several threads.
  Matrix<float> mean_action(const Eigen::Ref<const Matrix<float>>& observations) const;
  const Vector<float>& log_std() const { return log_std_; }

  // One update from a batch collected by the current policy, against `cost_limit` (episode units).
  TrpoUpdateStatistics update(const OnPolicyBatch& batch, double cost_limit);

  const TrpoLagrangianOptions& options() const { return options_; }
  const PidLagrangian& pid() const { return options_.pid; }
  int observation_size() const { return actor_.shape().inputs; }
  int action_size() const { return actor_.shape().outputs; }

  // Everything an interrupted run needs to go on with the same numbers, under names starting `prefix`.
  void save(Checkpoint& checkpoint, const std::string& prefix) const;
  void load(const Checkpoint& checkpoint, const std::string& prefix);  // throws InputError on a mismatch
  // The policy alone (mean network and log std), what a snapshot keeps.
  void save_policy(Checkpoint& checkpoint, const std::string& prefix) const;
  void load_policy(const Checkpoint& checkpoint, const std::string& prefix);

  // The policy network, for tests.
  Mlp<float>& actor() { return actor_; }

 private:
  // Gauss-Newton product of the mean KL's Hessian at the last actor forward: F v + damping v.
  Vector<double> fisher_product(const Vector<double>& v, const Vector<float>& inverse_variance, Eigen::Index n);
  double surrogate(const Matrix<float>& mean, const Vector<float>& log_std, const OnPolicyBatch& batch,
                   const Vector<double>& old_log_prob, const Vector<double>& weight) const;
  void fit_critic(Mlp<float>& critic, AdamState<float>& adam, const Matrix<float>& observations, const Vector<float>& targets,
                  double& loss);

  TrpoLagrangianOptions options_;
  Mlp<float> actor_, reward_critic_, cost_critic_;
  Vector<float> log_std_;
  AdamState<float> reward_adam_, cost_adam_;
  std::int64_t updates_ = 0;
};

// Orthogonal weights (gain 1, as torch.nn.init.orthogonal_) and zero biases, the last layer's weights
// scaled by `last_layer_scale`.
void orthogonal_initialize(Mlp<float>& network, std::mt19937_64& rng, double last_layer_scale = 1.0);

}  // namespace gdcbf::neural
