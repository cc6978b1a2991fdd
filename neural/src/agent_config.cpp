#include "gdcbf/neural/agent_config.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace gdcbf::neural {

AgentConfig AgentConfig::paper() { return {}; }

AgentConfig AgentConfig::public_code() {
  AgentConfig c;
  c.target_rate = 0.005;
  c.public_code_psi = true;
  c.timeouts_end_episodes = true;
  c.scale_rewards = true;
  c.action_rule = ActionRule::mean;
  return c;
}

std::string_view to_string(QhLoss v) {
  switch (v) {
    case QhLoss::absolute: return "l1";
    case QhLoss::huber: return "huber";
    case QhLoss::pinball: return "pinball";
    case QhLoss::expectile: return "expectile";
  }
  return "?";
}
std::string_view to_string(RewardTargetMode v) {
  switch (v) {
    case RewardTargetMode::safety_aware: return "safety-aware";
    case RewardTargetMode::standard: return "standard";
    case RewardTargetMode::extraction_only: return "extraction-only";
  }
  return "?";
}
std::string_view to_string(ActionRule v) {
  switch (v) {
    case ActionRule::argmin_qh: return "argmin-qh";
    case ActionRule::mean: return "mean";
    case ActionRule::safest_then_best: return "safest-then-best";
  }
  return "?";
}

namespace {
template <class E, std::size_t N>
E parse_enum(std::string_view text, const E (&values)[N], const char* what) {
  std::string choices;
  for (E v : values) {
    if (to_string(v) == text) return v;
    choices += (choices.empty() ? "" : ", ") + std::string(to_string(v));
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(text) + "' (" + choices + ")");
}
}  // namespace

QhLoss parse_qh_loss(std::string_view t) {
  static const QhLoss all[] = {QhLoss::absolute, QhLoss::huber, QhLoss::pinball, QhLoss::expectile};
  return parse_enum(t, all, "Q_h loss");
}
RewardTargetMode parse_reward_target(std::string_view t) {
  static const RewardTargetMode all[] = {RewardTargetMode::safety_aware, RewardTargetMode::standard,
                                         RewardTargetMode::extraction_only};
  return parse_enum(t, all, "reward target");
}
ActionRule parse_action_rule(std::string_view t) {
  static const ActionRule all[] = {ActionRule::argmin_qh, ActionRule::mean, ActionRule::safest_then_best};
  return parse_enum(t, all, "action rule");
}

std::string config_to_json(const AgentConfig& c) {
  nlohmann::json j{{"hidden", c.hidden},
                   {"activation", to_string(c.activation)},
                   {"critic_ensemble", c.critic_ensemble},
                   {"batch_size", c.batch_size},
                   {"learning_rate", c.learning_rate},
                   {"weight_decay", c.weight_decay},
                   {"max_gradient_norm", c.max_gradient_norm},
                   {"gamma", c.gamma},
                   {"target_rate", c.target_rate},
                   {"psi", to_string(c.psi)},
                   {"public_code_psi", c.public_code_psi},
                   {"qh_loss", to_string(c.qh_loss)},
                   {"qh_tau", c.qh_tau},
                   {"huber_delta", c.huber_delta},
                   {"tau_h", c.tau_h},
                   {"cost_scale", c.cost_scale},
                   {"reward_target", to_string(c.reward_target)},
                   {"r_min", std::isnan(c.r_min) ? nlohmann::json(nullptr) : nlohmann::json(c.r_min)},
                   {"tau_r", c.tau_r},
                   {"beta", c.beta},
                   {"max_weight", c.max_weight},
                   {"timeouts_end_episodes", c.timeouts_end_episodes},
                   {"scale_rewards", c.scale_rewards},
                   {"max_episode_steps", c.max_episode_steps},
                   {"normalize_observations", c.normalize_observations},
                   {"action_rule", to_string(c.action_rule)},
                   {"eval_samples", c.eval_samples},
                   {"seed", c.seed}};
  return j.dump(2);
}

AgentConfig config_from_json(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  AgentConfig c;
  for (const auto& [key, value] : j.items()) {
    if (key == "hidden") c.hidden = value.get<std::vector<int>>();
    else if (key == "activation") c.activation = parse_activation(value.get<std::string>());
    else if (key == "critic_ensemble") c.critic_ensemble = value.get<int>();
    else if (key == "batch_size") c.batch_size = value.get<int>();
    else if (key == "learning_rate") c.learning_rate = value.get<double>();
    else if (key == "weight_decay") c.weight_decay = value.get<double>();
    else if (key == "max_gradient_norm") c.max_gradient_norm = value.get<double>();
    else if (key == "gamma") c.gamma = value.get<double>();
    else if (key == "target_rate") c.target_rate = value.get<double>();
    else if (key == "psi") {
      const auto kind = parse_psi_kind(value.get<std::string>());
      if (!kind) throw std::invalid_argument("unknown psi " + value.dump());
      c.psi = *kind;
    } else if (key == "public_code_psi") c.public_code_psi = value.get<bool>();
    else if (key == "qh_loss") c.qh_loss = parse_qh_loss(value.get<std::string>());
    else if (key == "qh_tau") c.qh_tau = value.get<double>();
    else if (key == "huber_delta") c.huber_delta = value.get<double>();
    else if (key == "tau_h") c.tau_h = value.get<double>();
    else if (key == "cost_scale") c.cost_scale = value.get<double>();
    else if (key == "reward_target") c.reward_target = parse_reward_target(value.get<std::string>());
    else if (key == "r_min") c.r_min = value.is_null() ? NAN : value.get<double>();
    else if (key == "tau_r") c.tau_r = value.get<double>();
    else if (key == "beta") c.beta = value.get<double>();
    else if (key == "max_weight") c.max_weight = value.get<double>();
    else if (key == "timeouts_end_episodes") c.timeouts_end_episodes = value.get<bool>();
    else if (key == "scale_rewards") c.scale_rewards = value.get<bool>();
    else if (key == "max_episode_steps") c.max_episode_steps = value.get<int>();
    else if (key == "normalize_observations") c.normalize_observations = value.get<bool>();
    else if (key == "action_rule") c.action_rule = parse_action_rule(value.get<std::string>());
    else if (key == "eval_samples") c.eval_samples = value.get<int>();
    else if (key == "seed") c.seed = value.get<std::uint64_t>();
    else throw std::invalid_argument("unknown configuration key '" + key + "'");
  }
  return c;
}

}  // namespace gdcbf::neural
