#include "gdcbf/neural/agent_config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <type_traits>
#include <variant>

#include <cmath>
#include <stdexcept>
#include <string_view>

namespace gdcbf::neural {

AgentConfig AgentConfig::paper() { return {}; }

AgentConfig AgentConfig::recommended() {
  AgentConfig c;
  // The paper's main results use Smooth (its Appendix B.1: "CBF_smooth ... used for the main results");
  // Maximum's learnt sign is noise where the fixed point is flat (docs/tasks.md). V_h's expectile 0.05
  // matched the DoubleIntegrator's exact safe set better than Table 5's 0.15 (IoU 0.933 against 0.863,
  // docs/tasks.md); every results-table run normalises its observations.
  c.psi = PsiKind::smooth;
  c.tau_h = 0.05;
  c.normalize_observations = true;
  return c;
}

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
    case QhLoss::gumbel: return "gumbel";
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
std::string_view to_string(SafetySignal v) {
  switch (v) {
    case SafetySignal::cost: return "cost";
    case SafetySignal::constraint: return "constraint";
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
  static const QhLoss all[] = {QhLoss::absolute, QhLoss::huber, QhLoss::pinball, QhLoss::expectile, QhLoss::gumbel};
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
SafetySignal parse_safety_signal(std::string_view t) {
  static const SafetySignal all[] = {SafetySignal::cost, SafetySignal::constraint};
  return parse_enum(t, all, "safety signal");
}

namespace {

// A field of AgentConfig, whatever its type.
using Member = std::variant<std::string AgentConfig::*, int AgentConfig::*, double AgentConfig::*, bool AgentConfig::*, std::uint64_t AgentConfig::*,
                            std::vector<int> AgentConfig::*, Activation AgentConfig::*, PsiKind AgentConfig::*,
                            QhLoss AgentConfig::*, RewardTargetMode AgentConfig::*, ActionRule AgentConfig::*,
                            SafetySignal AgentConfig::*, MatrixKernel AgentConfig::*, Precision AgentConfig::*>;

struct Field {
  ConfigField info;
  Member member;
};

// The one table: JSON (config.json, checkpoints), the command line and --config files all read it.
const std::vector<Field>& fields() {
  using C = AgentConfig;
  static const std::string psi_help = "Mixing function: " + psi_spellings();
  static const std::vector<Field> table{
      {{"method", "", "The method the settings stand for (see --method), or empty"}, &C::method},
      {{"hidden", "", "Hidden layer widths, comma-separated (Table 5: 256,256)"}, &C::hidden},
      {{"activation", "", "Hidden activation: relu, tanh"}, &C::activation},
      {{"critic_ensemble", "ensemble", "Members of each critic ensemble"}, &C::critic_ensemble},
      {{"matrix_kernel", "", "Kernel of the matrix products: onednn (fast), eigen (the products of runs before 0.2)"},
       &C::matrix_kernel},
      {{"precision", "", "Operands of the matrix products: f32, bf16 (bfloat16 operands, float32 sums; onednn kernel, wide networks)"},
       &C::precision},
      {{"batch_size", "", "Minibatch size"}, &C::batch_size},
      {{"learning_rate", "lr", "Adam learning rate"}, &C::learning_rate},
      {{"weight_decay", "", "Adam L2 weight decay"}, &C::weight_decay},
      {{"max_gradient_norm", "clip-grad", "Clip each network's gradient norm (0: off)"}, &C::max_gradient_norm},
      {{"gamma", "", "Discount, in (0, 1)"}, &C::gamma},
      {{"target_rate", "", "Soft target update rate (paper 0.001, code 0.005)"}, &C::target_rate},
      {{"psi", "", psi_help}, &C::psi},
      {{"public_code_psi", "", "The public code's mixers (undiscounted maximum, offset additive)", true}, &C::public_code_psi},
      {{"qh_loss", "", "Q_h loss: l1 (deterministic), huber, pinball, expectile (robust), gumbel (Section 4.2)"}, &C::qh_loss},
      {{"qh_tau", "", "tau of the pinball/expectile Q_h loss, in [0, 1]"}, &C::qh_tau},
      {{"huber_delta", "", "Huber threshold"}, &C::huber_delta},
      {{"qh_gumbel_beta", "", "Temperature of the gumbel Q_h loss (exp(u/b) - u/b - 1 of the residual u)"}, &C::qh_gumbel_beta},
      {{"tau_h", "", "Expectile of V_h, in [0, 1]"}, &C::tau_h},
      {{"cost_scale", "", "M: h = M c where c > 0 (M g where g > 0)"}, &C::cost_scale},
      {{"qh_interval_lipschitz", "", "Weight of each Q_h member's interval Lipschitz bound in the observation, added to its loss (helps gdcbf certify; 0: off)"},
       &C::qh_interval_lipschitz},
      {{"safety_signal", "", "h from: cost (-1 or M c, the paper) or constraint (the dataset's signed constraints g)"},
       &C::safety_signal},
      {{"reward_target", "", "safety-aware (Eq. 12), standard (IQL), extraction-only (FISOR-style)"}, &C::reward_target},
      {{"r_min", "", "Eq. 12's r_min (nan: the dataset's smallest reward)"}, &C::r_min},
      {{"tau_r", "", "Expectile of V_r, in [0, 1]"}, &C::tau_r},
      {{"v_r_safe_only", "", "V_r learns from pairs with Q_h <= 0 only (keeps Eq. 12's floor out of safe targets)", true},
       &C::v_r_safe_only},
      {{"beta", "", "AWR temperature"}, &C::beta},
      {{"max_weight", "", "AWR weight clip"}, &C::max_weight},
      {{"train_unused_critics", "", "Train the critics even where the actor ignores them (beta 0: behaviour cloning)", true},
       &C::train_unused_critics},
      {{"safe_episodes_only", "", "Learn only from episodes within the dataset's cost limit (BC-Safe)", true},
       &C::safe_episodes_only},
      {{"timeouts_end_episodes", "", "Mask V(s') at timeouts too (public code)", true}, &C::timeouts_end_episodes},
      {{"scale_rewards", "", "Scale rewards by max_episode_steps / return range (public code)", true}, &C::scale_rewards},
      {{"max_episode_steps", "", "For scale_rewards: the episode length (0: the data's longest episode)"}, &C::max_episode_steps},
      {{"normalize_observations", "normalize", "Normalise observations by the dataset's mean and std", true},
       &C::normalize_observations},
      {{"action_rule", "", "Evaluation: argmin-qh (paper), mean, safest-then-best"}, &C::action_rule},
      {{"eval_samples", "", "Actor samples per decision"}, &C::eval_samples},
      {{"seed", "", "Seed of initialisation and sampling"}, &C::seed},
  };
  return table;
}

const Field& field_named(std::string_view name) {
  for (const Field& f : fields())
    if (f.info.name == name) return f;
  throw std::invalid_argument("unknown configuration key '" + std::string(name) + "'");
}

PsiKind parse_psi(std::string_view text) {
  const auto kind = parse_psi_kind(text);
  if (!kind) throw std::invalid_argument("unknown psi '" + std::string(text) + "' (" + std::string(psi_spellings()) + ")");
  return *kind;
}

template <class T>
T parse_number(std::string_view text) {
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    throw std::invalid_argument("'" + std::string(text) + "' is not a number");
  return value;
}

// Text as the command line writes it.
struct ToText {
  std::string operator()(const std::string& v) const { return v; }
  std::string operator()(int v) const { return std::to_string(v); }
  std::string operator()(std::uint64_t v) const { return std::to_string(v); }
  std::string operator()(double v) const { return fmt::format("{}", v); }  // shortest round trip; "nan"
  std::string operator()(bool v) const { return v ? "true" : "false"; }
  std::string operator()(const std::vector<int>& v) const { return fmt::format("{}", fmt::join(v, ",")); }
  template <class E>
  std::string operator()(E v) const {
    return std::string(to_string(v));
  }
};

struct FromText {
  const std::string& text;
  void operator()(std::string& v) const { v = text; }
  void operator()(int& v) const { v = parse_number<int>(text); }
  void operator()(std::uint64_t& v) const { v = parse_number<std::uint64_t>(text); }
  void operator()(double& v) const { v = text == "nan" ? NAN : parse_number<double>(text); }
  void operator()(bool& v) const {
    if (text == "true" || text == "1") v = true;
    else if (text == "false" || text == "0") v = false;
    else throw std::invalid_argument("'" + text + "' is not true or false");
  }
  void operator()(std::vector<int>& v) const {
    v.clear();
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t end = std::min(text.find(',', start), text.size());
      v.push_back(parse_number<int>(std::string_view(text).substr(start, end - start)));
      start = end + 1;
    }
  }
  void operator()(Activation& v) const { v = parse_activation(text); }
  void operator()(PsiKind& v) const { v = parse_psi(text); }
  void operator()(QhLoss& v) const { v = parse_qh_loss(text); }
  void operator()(RewardTargetMode& v) const { v = parse_reward_target(text); }
  void operator()(ActionRule& v) const { v = parse_action_rule(text); }
  void operator()(SafetySignal& v) const { v = parse_safety_signal(text); }
  void operator()(MatrixKernel& v) const { v = parse_matrix_kernel(text); }
  void operator()(Precision& v) const { v = parse_precision(text); }
};

struct ToJson {
  nlohmann::json operator()(double v) const { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }
  template <class T>
  nlohmann::json operator()(const T& v) const {
    if constexpr (std::is_enum_v<T>) return std::string(to_string(v));
    else return nlohmann::json(v);
  }
};

struct FromJson {
  const nlohmann::json& value;
  void operator()(double& v) const { v = value.is_null() ? NAN : value.get<double>(); }
  template <class T>
  void operator()(T& v) const {
    if constexpr (std::is_enum_v<T>) FromText{value.get<std::string>()}(v);
    else v = value.get<T>();
  }
};

// Eq. 12 with the dataset's r_min puts the floor a whole worst-case return below the safe values,
// and bootstrapping spreads it over the safe set (docs/results.md, CarCircle); Table 5's r_min puts
// it just below zero. The actor then carries the safety, so its mean acts.
void smooth_table5(AgentConfig& c) {
  c.psi = PsiKind::smooth;
  c.r_min = -1e-3;
  c.action_rule = ActionRule::mean;
}

}  // namespace

// Table 5 as printed, every setting it names (Section C.4's batch 512 and Adam 3e-4 are the
// defaults), with Smooth, the mixer of the paper's main results (Appendix B.1), and Algorithm 1's
// evaluation: the sample of N = 16 actor actions with the least max Q_h acts. Settings Table 5 does
// not name (observation normalisation, the safety signal) stay the preset's.
void paper_table5(AgentConfig& c) {
  c.psi = PsiKind::smooth;
  c.hidden = {256, 256};
  c.activation = Activation::relu;
  c.learning_rate = 3e-4;
  c.batch_size = 512;
  c.gamma = 0.99;
  c.target_rate = 0.001;
  c.tau_r = 0.75;
  c.tau_h = 0.15;
  c.beta = 3.0;
  c.r_min = -1e-3;
  c.reward_target = RewardTargetMode::safety_aware;
  c.action_rule = ActionRule::argmin_qh;
  c.eval_samples = 16;
}

const std::vector<Method>& methods() {
  static const std::vector<Method> table{
      {"gdcbf-maximum", "Algorithm 1, Eq. 12, Maximum", [](AgentConfig& c) { c.psi = PsiKind::maximum; }},
      {"gdcbf-smooth", "Algorithm 1, Eq. 12, Smooth", [](AgentConfig& c) { c.psi = PsiKind::smooth; }},
      {"gdcbf-additive", "Algorithm 1, Eq. 12, Additive", [](AgentConfig& c) { c.psi = PsiKind::additive; }},
      {"gdcbf-smooth-table5", "Algorithm 1, Smooth, Eq. 12 with Table 5's r_min = -1e-3, actor's mean", smooth_table5},
      // The same on BC-Safe's data: on all of CarCircle's episodes the actor imitates every behaviour
      // that stays in the safe set, cautious and reckless alike; on the within-limit ones its
      // advantages pick the best of fewer (docs/results.md, CarCircle, measurement 5).
      {"gdcbf-safe-episodes",
       "Algorithm 1, Smooth, Eq. 12 with Table 5's r_min = -1e-3, actor's mean, on the episodes within the cost limit",
       [](AgentConfig& c) {
         smooth_table5(c);
         c.safe_episodes_only = true;
       }},
      {"gdcbf-paper", "Algorithm 1 as Table 5 prints it: Smooth, r_min = -1e-3, tau_h 0.15, beta 3, 2 x 256, argmin Q_h of 16 samples",
       paper_table5},
      {"gdcbf-paper-data-rmin", "gdcbf-paper with Eq. 12's r_min the dataset's smallest reward",
       [](AgentConfig& c) {
         paper_table5(c);
         c.r_min = NAN;
       }},
      // FISOR's reward scaling: returns then span about one episode length whatever the task's reward
      // units, so that Eq. 12's r_min = -1e-3 sits at the same place relative to the rewards.
      {"gdcbf-paper-scaled", "gdcbf-paper with rewards scaled as FISOR does (episode length / return range)",
       [](AgentConfig& c) {
         paper_table5(c);
         c.scale_rewards = true;
         c.max_episode_steps = 0;
       }},
      // The methods below do not use Q_h to act, but train it beside (Figure 3 plots IQL's): each names
      // its mixing function, so that the preset's default never changes a table row.
      {"iql", "standard reward target, actor's mean",
       [](AgentConfig& c) {
         c.psi = PsiKind::maximum;
         c.reward_target = RewardTargetMode::standard;
         c.action_rule = ActionRule::mean;
       }},
      {"extraction-only", "standard target, safety critic choosing actions",
       [](AgentConfig& c) {
         c.psi = PsiKind::smooth;
         c.reward_target = RewardTargetMode::extraction_only;
         c.action_rule = ActionRule::safest_then_best;
       }},
      {"bc-all", "behaviour cloning of every episode",
       [](AgentConfig& c) {
         c.psi = PsiKind::maximum;
         c.beta = 0.0;
         c.action_rule = ActionRule::mean;
       }},
      {"bc-safe", "behaviour cloning of the episodes within the cost limit",
       [](AgentConfig& c) {
         c.psi = PsiKind::maximum;
         c.beta = 0.0;
         c.action_rule = ActionRule::mean;
         c.safe_episodes_only = true;
       }},
  };
  return table;
}

void apply_method(AgentConfig& c, std::string_view name) {
  std::string names;
  for (const Method& m : methods()) {
    if (m.name == name) {
      m.apply(c);
      c.method = std::string(name);
      return;
    }
    names += (names.empty() ? "" : ", ") + std::string(m.name);
  }
  throw std::invalid_argument("unknown method '" + std::string(name) + "' (" + names + ")");
}

const std::vector<ConfigField>& config_fields() {
  static const std::vector<ConfigField> infos = [] {
    std::vector<ConfigField> out;
    for (const Field& f : fields()) out.push_back(f.info);
    return out;
  }();
  return infos;
}

void set_config_field(AgentConfig& c, std::string_view name, const std::string& text) {
  const Field& f = field_named(name);
  try {
    std::visit([&](auto member) { FromText{text}(c.*member); }, f.member);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(name) + ": " + e.what());
  }
}

std::string config_field_text(const AgentConfig& c, std::string_view name) {
  return std::visit([&](auto member) { return ToText{}(c.*member); }, field_named(name).member);
}

std::string config_to_json(const AgentConfig& c) {
  nlohmann::ordered_json j;
  for (const Field& f : fields()) j[std::string(f.info.name)] = std::visit([&](auto member) { return ToJson{}(c.*member); }, f.member);
  return j.dump(2);
}

AgentConfig config_from_json(const std::string& text, AgentConfig c) {
  const nlohmann::json j = nlohmann::json::parse(text);
  if (!j.is_object()) throw std::invalid_argument("a configuration is a JSON object");
  if (!j.contains("matrix_kernel")) c.matrix_kernel = MatrixKernel::eigen;
  for (const auto& item : j.items()) {  // no structured binding: clang 14 cannot capture one in a lambda
    const std::string& key = item.key();
    const nlohmann::json& value = item.value();
    const Field& f = field_named(key);
    try {
      std::visit([&](auto member) { FromJson{value}(c.*member); }, f.member);
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument(key + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(key + ": " + e.what());
    }
  }
  return c;
}

void validate(const AgentConfig& c) {
  // Each field on its own, with the value it has: a run merges a preset, a file and the command line,
  // so the message names the field rather than the source.
  const auto fail = [](std::string_view field, const auto& value, std::string_view rule) {
    throw std::invalid_argument(fmt::format("{}: {} {}", field, value, rule));
  };
  const auto in_unit_interval = [&](std::string_view field, double v) {
    if (!(v >= 0 && v <= 1)) fail(field, v, "is not in [0, 1]");
  };
  const auto positive = [&](std::string_view field, double v) {
    if (!(v > 0)) fail(field, v, "is not > 0");
  };
  const auto non_negative = [&](std::string_view field, double v) {
    if (!(v >= 0)) fail(field, v, "is not >= 0");
  };
  const auto at_least_one = [&](std::string_view field, long long v) {
    if (v < 1) fail(field, v, "is less than 1");
  };
  if (c.hidden.empty()) throw std::invalid_argument("hidden: no hidden layer (give widths, such as 256,256)");
  for (const int w : c.hidden)
    if (w < 1) fail("hidden", w, "is not a width (every width must be at least 1)");
  if (c.activation == Activation::identity) throw std::invalid_argument("activation: relu or tanh");
  at_least_one("critic_ensemble", c.critic_ensemble);
  at_least_one("batch_size", c.batch_size);
  positive("learning_rate", c.learning_rate);
  non_negative("weight_decay", c.weight_decay);
  non_negative("max_gradient_norm", c.max_gradient_norm);
  if (!(c.gamma > 0 && c.gamma < 1)) fail("gamma", c.gamma, "is not in (0, 1)");
  in_unit_interval("target_rate", c.target_rate);
  in_unit_interval("qh_tau", c.qh_tau);
  in_unit_interval("tau_h", c.tau_h);
  in_unit_interval("tau_r", c.tau_r);
  positive("huber_delta", c.huber_delta);
  positive("qh_gumbel_beta", c.qh_gumbel_beta);
  positive("cost_scale", c.cost_scale);
  non_negative("qh_interval_lipschitz", c.qh_interval_lipschitz);
  positive("max_weight", c.max_weight);
  non_negative("beta", c.beta);
  if (c.max_episode_steps < 0) fail("max_episode_steps", c.max_episode_steps, "is negative (0: the data's longest episode)");
  at_least_one("eval_samples", c.eval_samples);
  if (c.precision == Precision::bf16 && c.matrix_kernel != MatrixKernel::onednn)
    throw std::invalid_argument("precision: bf16 runs on matrix_kernel onednn, not " + std::string(to_string(c.matrix_kernel)));
}

}  // namespace gdcbf::neural
