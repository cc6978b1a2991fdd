// Algorithm 1 of the paper on Eigen float32: the safety critic Q_h (an ensemble, with targets)
// and V_h, the reward critic Q_r (an ensemble, with targets) and V_r, and the Gaussian actor trained
// by AWR. One gradient step first evaluates every target from the parameters before the step, then
// updates each network from them; the networks are independent in the second phase and run on all
// cores, each single-threaded, so results do not depend on the thread count.
#pragma once

#include "gdcbf/core/psi.hpp"
#include "gdcbf/neural/adam.hpp"
#include "gdcbf/neural/agent_config.hpp"
#include "gdcbf/neural/dataset.hpp"
#include "gdcbf/neural/gaussian_actor.hpp"
#include "gdcbf/neural/mlp.hpp"

#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace gdcbf::neural {

using FloatArray = Eigen::ArrayXf;

// One minibatch, one transition per column, buffers sized once.
struct Minibatch {
  FloatMatrix s, a, sa, s_next;  // sa = [s; a]
  FloatArray r, h, not_done;  // h: the safety indicator (AgentConfig::safety_signal)
  int size = 0;

  Minibatch() = default;
  Minibatch(int observations, int actions, int batch);
};

// What the trainer learns from: observations normalised (if asked), rewards scaled (if asked), and the
// mask of transitions after which the episode goes on.
struct TrainingData {
  FloatMatrix s, a, s_next;
  FloatArray r, h, not_done;
  double r_min = 0;  // of the rewards as trained on
  Normalizer normalizer;

  std::size_t size() const { return std::size_t(r.size()); }
};
TrainingData prepare_training_data(const Dataset& data, const AgentConfig& config);

// Fills a minibatch with uniformly drawn transitions.
void sample_minibatch(const TrainingData& data, std::mt19937_64& rng, Minibatch& batch);

struct StepMetrics {
  double loss_qh = 0, loss_vh = 0, loss_qr = 0, loss_vr = 0, loss_actor = 0;
  double mean_qh = 0, share_qh_positive = 0;
  double mean_qr_safe = 0, mean_qr_unsafe = 0;  // Q_r on pairs with Q_h <= 0 and > 0 (NaN if none)
  double grad_qh = 0, grad_vh = 0, grad_qr = 0, grad_vr = 0, grad_actor = 0;  // norms before clipping
};

// A network with its gradient, optimiser state and the scratch of its own update (each update runs on
// its own thread).
struct TrainedNetwork {
  Mlp<float> net;
  FloatVector gradient;
  AdamState<float> adam;
  FloatArray output, residual;  // its last outputs, the regression residual
  FloatMatrix d_out;            // 1 x batch
  double loss = 0, gradient_norm = 0;

  TrainedNetwork() = default;
  TrainedNetwork(const MlpShape& shape, int batch);
};

class Agent {
 public:
  Agent(const AgentConfig& config, int observations, int actions, double r_min);
  Agent(Agent&&) noexcept;
  Agent& operator=(Agent&&) noexcept;
  ~Agent();

  // Seeds every network from config.seed (PyTorch's initialisation); targets start as copies.
  void initialize();
  StepMetrics train_step(const Minibatch& batch, bool with_metrics = true);

  // Evaluation on n <= batch_size columns: Q_h = the ensemble's max (cautious), Q_r = its min.
  void safety_value(const Eigen::Ref<const FloatMatrix>& sa, Eigen::Ref<FloatVector> q_h);
  void reward_value(const Eigen::Ref<const FloatMatrix>& sa, Eigen::Ref<FloatVector> q_r);
  // V_h and V_r of n <= batch_size observations (diagnostics: what the targets bootstrap from).
  void state_values(const Eigen::Ref<const FloatMatrix>& s, Eigen::Ref<FloatVector> v_h, Eigen::Ref<FloatVector> v_r);
  GaussianActor<float>& actor() { return actor_; }
  // The safety critic's ensemble members (safety_value takes their max): what gdcbf certify bounds.
  std::vector<const Mlp<float>*> safety_members() const;

  const AgentConfig& config() const { return config_; }
  int observation_size() const { return observations_; }
  int action_size() const { return actions_; }
  double r_min() const { return r_min_; }
  std::int64_t steps() const { return steps_; }

  // Every parameter, optimiser moment and counter, by name (checkpoints; float values are exact in double).
  std::map<std::string, Eigen::VectorXd> state() const;
  void set_state(const std::map<std::string, Eigen::VectorXd>& state);  // throws std::invalid_argument on a mismatch

  // FLOPs of one train_step (2 per multiply-add, forward and backward passes).
  double flops_per_step() const;

  // Whether a step trains the actor alone: with AWR's beta 0 (behaviour cloning) every weight is
  // exp(0) = 1, clipped at max_weight, so no critic's value reaches the actor's loss and none is
  // trained (unless config.train_unused_critics). The actor gets the numbers it gets beside trained
  // critics; the critics stay as initialised and their metrics are NaN.
  bool trains_actor_only() const { return config_.beta == 0 && !config_.train_unused_critics; }

 private:
  std::vector<Mlp<float>*> networks();  // every network the agent holds, targets included

  AgentConfig config_;
  int observations_, actions_;
  double r_min_;
  BuiltinPsi psi_;
  AdamOptions adam_;
  std::vector<TrainedNetwork> qh_, qr_;
  std::vector<Mlp<float>> qh_target_, qr_target_;
  TrainedNetwork vh_, vr_;
  GaussianActor<float> actor_;
  FloatVector actor_gradient_, log_std_gradient_;
  AdamState<float> actor_adam_, log_std_adam_;
  std::int64_t steps_ = 0;

  // Per-step buffers, batch long.
  std::vector<FloatArray> qh_target_out_, qr_target_out_;
  FloatArray v_h_next_, v_r_next_, y_h_, y_r_, qh_max_, qr_min_, qh_target_max_, qr_target_min_;
  FloatArray v_r_mask_;  // 1 where V_r learns (every pair, or those with Q_h <= 0)
  FloatArray actor_weight_;
  double actor_loss_ = 0, actor_norm_ = 0;

  // Calls f(name, vector) and f(name, adam_state) for every part of the state, in a fixed order.
  template <class Self, class F>
  static void visit_state(Self& self, F&& f);
  StepMetrics metrics(Eigen::Index n) const;

  // A training step as a graph of tasks, the threads' plan and the stamps they wait on (agent.cpp).
  struct StepSchedule;
  std::unique_ptr<StepSchedule> schedule_;
  void build_step_schedule();
  void run_task(int task, const Minibatch& batch);
};

}  // namespace gdcbf::neural
