// Every constant of Algorithm 1 with the paper's Table 5 as defaults, and the public
// code's departures (the authors' released code) as a preset, so that both can be reproduced.
#pragma once

#include "gdcbf/core/psi.hpp"
#include "gdcbf/core/targets.hpp"
#include "gdcbf/neural/mlp.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::neural {

// Q_h's regression loss: L1 (deterministic variant), Huber, pinball or expectile with tau (robust), or
// Gumbel regression with a temperature (the third asymmetric loss the paper's Section 4.2 names).
enum class QhLoss { absolute, huber, pinball, expectile, gumbel };
// The reward critic's target: RewardTargetMode (core/targets.hpp).
// How an action is chosen at evaluation: argmin Q_h over N actor samples (the paper), the actor's
// deterministic mean, or argmax Q_r among samples with Q_h <= 0, else argmin Q_h.
enum class ActionRule { argmin_qh, mean, safest_then_best };
// Where the safety indicator h comes from: the cost, as the paper's Section 2.2 maps it (h = -1 where
// c = 0, else M c), or the dataset's signed constraint values g (h = g where g <= 0, else M g), whose
// gradient inside the safe set lets Q_h rank actions that are all safe.
enum class SafetySignal { cost, constraint };

struct AgentConfig {
  // The method the run stands for, a row of a results table (apply_method); empty: settings of one's own.
  std::string method;

  // Networks (Table 5: 2 x 256 ReLU; ensembles of 2 as the public code).
  std::vector<int> hidden{256, 256};
  Activation activation = Activation::relu;
  int critic_ensemble = 2;
  // The kernel of the float products (matrix_kernel.hpp). A record without this key is older than
  // the choice and ran on Eigen's, so config_from_json reads it as eigen.
  MatrixKernel matrix_kernel = MatrixKernel::onednn;
  // bf16: every product of the networks on bfloat16 operands with float32 sums (the parameters, Adam,
  // the targets and the losses stay float32); on the onednn kernel. docs/performance.md measures it
  // and docs/cli.md says where it must not be used.
  Precision precision = Precision::f32;

  // Optimisation (Table 5).
  int batch_size = 512;
  double learning_rate = 3e-4;
  double weight_decay = 0.0;
  double max_gradient_norm = 0.0;  // 0: no clipping
  double gamma = 0.99;
  double target_rate = 0.001;  // soft target update (the paper's alpha); the public code uses 0.005

  // Safety critic.
  PsiKind psi = PsiKind::maximum;
  bool public_code_psi = false;  // undiscounted maximum, offset additive (psi.hpp)
  QhLoss qh_loss = QhLoss::absolute;
  double qh_tau = 0.6;        // pinball / expectile level of the robust variant
  double huber_delta = 1.0;
  double qh_gumbel_beta = 1.0;  // temperature of the Gumbel Q_h loss: smaller leans further to the maximum
  double tau_h = 0.15;        // V_h: expectile of the ensemble's max Q_h (a low expectile ~ min over actions)
  double cost_scale = 1.0;    // M: h = -1 where cost 0, else M cost (or M g where g > 0)
  // Our certification remedy, not the paper's: lambda of lambda * P added to each Q_h member's loss,
  // with P its interval Lipschitz bound in the observation (interval_lipschitz.hpp). 0: off.
  double qh_interval_lipschitz = 0.0;
  SafetySignal safety_signal = SafetySignal::cost;

  // Reward critic and actor.
  RewardTargetMode reward_target = RewardTargetMode::safety_aware;
  double r_min = NAN;         // Eq. 12's r_min; NaN: the dataset's smallest reward
  double tau_r = 0.75;        // V_r: expectile of the ensemble's min Q_r
  bool v_r_safe_only = false; // V_r learns from the pairs with Q_h <= 0 only: the value of the best safe action
  double beta = 3.0;          // AWR temperature
  double max_weight = 100.0;  // AWR weight clip
  // With beta 0 (behaviour cloning) no critic reaches the actor, so none is trained unless asked
  // (to look at a cloning run's Q_h, say): Agent::trains_actor_only.
  bool train_unused_critics = false;

  // Data.
  bool safe_episodes_only = false;     // BC-Safe: learn only from episodes within the dataset's cost limit
  bool timeouts_end_episodes = false;  // the paper: terminals only; the public code: terminals or timeouts
  bool scale_rewards = false;          // the public code: r * max_episode_steps / (max return - min return)
  int max_episode_steps = 1000;        // for scale_rewards; 0: the data's longest episode
  bool normalize_observations = false;

  // Evaluation.
  ActionRule action_rule = ActionRule::argmin_qh;
  int eval_samples = 16;

  std::uint64_t seed = 0;

  static AgentConfig paper();
  // gdcbf train's default: Table 5 but for the settings the results recommend (Smooth, tau_h 0.05,
  // normalised observations; agent_config.cpp says why).
  static AgentConfig recommended();
  static AgentConfig public_code();
};

std::string_view to_string(QhLoss v);
std::string_view to_string(ActionRule v);
std::string_view to_string(SafetySignal v);
QhLoss parse_qh_loss(std::string_view text);  // these throw std::invalid_argument naming the choices
RewardTargetMode parse_reward_target(std::string_view text);
ActionRule parse_action_rule(std::string_view text);
SafetySignal parse_safety_signal(std::string_view text);

// The methods a results table compares, each a named bundle of settings on top of the preset (the
// command line and --config files still override single fields):
//   gdcbf-maximum, gdcbf-smooth, gdcbf-additive  Algorithm 1 with Eq. 12 and that mixing function
//   gdcbf-smooth-table5  Smooth with Table 5's r_min = -1e-3 instead of the dataset's smallest reward,
//                   the actor's mean acting
//   gdcbf-safe-episodes  gdcbf-smooth-table5 on the episodes within the cost limit only (BC-Safe's data)
//   gdcbf-paper     Table 5 as printed with Smooth, 2 x 256, acting by argmin Q_h over 16 actor samples
//   gdcbf-paper-data-rmin  the same with the dataset's smallest reward as r_min
//   gdcbf-paper-scaled     the same with FISOR's reward scaling (episode length / return range)
//   iql             the standard reward target (reward leaks through unsafe transitions), actor's mean
//   extraction-only the standard target, the safety critic only choosing actions (FISOR-style)
//   bc-all          behaviour cloning of every episode (AWR with beta 0: all weights 1), actor's mean
//   bc-safe         the same on the episodes within the cost limit only
struct Method {
  std::string_view name, summary;
  void (*apply)(AgentConfig&);
};
const std::vector<Method>& methods();
// Throws std::invalid_argument listing the names.
void apply_method(AgentConfig& config, std::string_view name);

// Every field of AgentConfig, once: its name (the key of config.json and of --config files; the command
// line's option is --name with '-' for '_'), an optional short alias for the command line, and its
// meaning. JSON, the command line and config files are all driven by this one table.
struct ConfigField {
  std::string_view name, alias, help;
  bool flag = false;  // a switch on the command line (no value)
};
const std::vector<ConfigField>& config_fields();
// A field from its text as the command line writes it ("256,256", "smooth", "true", "nan"); throws
// std::invalid_argument naming the field.
void set_config_field(AgentConfig& config, std::string_view name, const std::string& text);
std::string config_field_text(const AgentConfig& config, std::string_view name);

// The configuration as JSON text (config.json, checkpoints) and back onto `base` (keys not given keep
// its values); unknown keys and bad values are std::invalid_argument naming the key.
std::string config_to_json(const AgentConfig& config);
AgentConfig config_from_json(const std::string& text, AgentConfig base = {});

// Throws std::invalid_argument naming the first field out of its range.
void validate(const AgentConfig& config);

}  // namespace gdcbf::neural
