#include "gdcbf/neural/agent.hpp"

#include "gdcbf/core/indicator.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/losses.hpp"
#include "gdcbf/neural/batch_targets.hpp"
#include "task_plan.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace gdcbf::neural {

Minibatch::Minibatch(int observations, int actions, int batch)
    : s(observations, batch),
      a(actions, batch),
      sa(observations + actions, batch),
      s_next(observations, batch),
      r(batch),
      h(batch),
      not_done(batch),
      size(batch) {}

TrainedNetwork::TrainedNetwork(const MlpShape& shape, int batch)
    : net(shape, batch), gradient(FloatVector::Zero(Eigen::Index(shape.num_parameters()))), output(batch), residual(batch),
      d_out(1, batch) {
  adam.reset(gradient.size());
}

namespace {

// BC-Safe's data: the transitions of the episodes whose cost return is within the dataset's cost limit.
Dataset safe_episodes(const Dataset& data) {
  const auto limit = data.attributes.find("cost_limit");
  if (limit == data.attributes.end())
    throw InputError(data.source, "cost_limit", "safe_episodes_only needs the dataset's cost_limit attribute");
  double cost_limit = 0;
  try {
    cost_limit = std::stod(limit->second);
  } catch (const std::exception&) {
    throw InputError(data.source, "cost_limit", "'" + limit->second + "' is not a number");
  }
  std::vector<Eigen::Index> keep;
  for (const Episode& e : dataset_statistics(data).episodes)
    if (e.cost_return <= cost_limit)
      for (std::size_t i = e.begin; i < e.end; ++i) keep.push_back(Eigen::Index(i));
  if (keep.empty()) throw InputError(data.source, "", fmt::format("no episode within the cost limit {}", cost_limit));
  Dataset d;
  d.source = data.source;
  d.attributes = data.attributes;
  d.observations = data.observations(Eigen::all, keep);
  d.next_observations = data.next_observations(Eigen::all, keep);
  d.actions = data.actions(Eigen::all, keep);
  d.rewards = data.rewards(keep);
  d.costs = data.costs(keep);
  if (data.constraints.size() > 0) d.constraints = data.constraints(keep);
  for (Eigen::Index i : keep) {
    d.terminals.push_back(data.terminals[std::size_t(i)]);
    d.timeouts.push_back(data.timeouts[std::size_t(i)]);
  }
  return d;
}

}  // namespace

TrainingData prepare_training_data(const Dataset& all, const AgentConfig& config) {
  const Dataset filtered = config.safe_episodes_only ? safe_episodes(all) : Dataset{};
  const Dataset& data = config.safe_episodes_only ? filtered : all;
  TrainingData t;
  t.s = data.observations;
  t.s_next = data.next_observations;
  t.a = data.actions;
  t.r = data.rewards.array();
  if (config.safety_signal == SafetySignal::cost) {
    t.h = SafetyIndicator{config.cost_scale}(data.costs.array());
  } else {
    if (data.constraints.size() == 0)
      throw InputError(data.source, "constraints",
                       "safety_signal constraint needs the dataset's constraint values (gdcbf collect writes them "
                       "for tasks that have them)");
    t.h = ConstraintIndicator{config.cost_scale}(data.constraints.array());
  }
  if (config.scale_rewards) {
    const DatasetStatistics stats = dataset_statistics(data);
    const double spread = stats.return_max - stats.return_min;
    if (spread > 0) t.r *= float(config.max_episode_steps / spread);
  }
  t.not_done.resize(t.r.size());
  for (Eigen::Index i = 0; i < t.r.size(); ++i) {
    const bool done = data.terminals[std::size_t(i)] || (config.timeouts_end_episodes && data.timeouts[std::size_t(i)]);
    t.not_done(i) = done ? 0.0f : 1.0f;
  }
  if (config.normalize_observations) {
    t.normalizer = fit_normalizer(data);
    t.normalizer.apply(t.s);
    t.normalizer.apply(t.s_next);
  }
  t.r_min = std::isnan(config.r_min) ? double(t.r.minCoeff()) : config.r_min;
  return t;
}

void sample_minibatch(const TrainingData& data, std::mt19937_64& rng, Minibatch& batch) {
  std::uniform_int_distribution<Eigen::Index> pick(0, Eigen::Index(data.size()) - 1);
  const Eigen::Index obs = data.s.rows();
  for (int b = 0; b < batch.size; ++b) {
    const Eigen::Index i = pick(rng);
    batch.s.col(b) = data.s.col(i);
    batch.a.col(b) = data.a.col(i);
    batch.sa.col(b).head(obs) = data.s.col(i);
    batch.sa.col(b).tail(data.a.rows()) = data.a.col(i);
    batch.s_next.col(b) = data.s_next.col(i);
    batch.r(b) = data.r(i);
    batch.h(b) = data.h(i);
    batch.not_done(b) = data.not_done(i);
  }
}

Agent::Agent(const AgentConfig& config, int observations, int actions, double r_min)
    : config_(config), observations_(observations), actions_(actions), r_min_(r_min) {
  if (config.critic_ensemble < 1) throw std::invalid_argument("the critic ensemble needs at least one member");
  if (!(config.gamma > 0 && config.gamma < 1)) throw std::invalid_argument("gamma must be in (0, 1)");
  const int batch = config.batch_size;
  const MlpShape critic{observations + actions, config.hidden, 1, config.activation, Activation::identity};
  const MlpShape value{observations, config.hidden, 1, config.activation, Activation::identity};
  for (int k = 0; k < config.critic_ensemble; ++k) {
    qh_.emplace_back(critic, batch);
    qr_.emplace_back(critic, batch);
    qh_target_.emplace_back(critic, batch);
    qr_target_.emplace_back(critic, batch);
    qh_target_out_.emplace_back(batch);
    qr_target_out_.emplace_back(batch);
  }
  vh_ = TrainedNetwork(value, batch);
  vr_ = TrainedNetwork(value, batch);
  actor_ = GaussianActor<float>(observations, actions, config.hidden, config.activation, batch);
  actor_gradient_.setZero(actor_.network().parameters().size());
  log_std_gradient_.setZero(actions);
  actor_adam_.reset(actor_gradient_.size());
  log_std_adam_.reset(actions);
  psi_ = config.public_code_psi ? make_public_code_psi(config.psi, config.gamma) : make_builtin_psi(config.psi, config.gamma);
  adam_ = {config.learning_rate, 0.9, 0.999, 1e-8, config.weight_decay, config.max_gradient_norm};
  for (FloatArray* a : {&v_h_next_, &v_r_next_, &y_h_, &y_r_, &qh_max_, &qr_min_, &qh_target_max_, &qr_target_min_,
                        &v_r_mask_, &actor_weight_})
    a->resize(batch);
}

void Agent::initialize() {
  std::mt19937_64 rng(config_.seed);
  for (std::size_t k = 0; k < qh_.size(); ++k) {
    qh_[k].net.initialize(rng);
    qh_target_[k].parameters() = qh_[k].net.parameters();
  }
  for (std::size_t k = 0; k < qr_.size(); ++k) {
    qr_[k].net.initialize(rng);
    qr_target_[k].parameters() = qr_[k].net.parameters();
  }
  vh_.net.initialize(rng);
  vr_.net.initialize(rng);
  actor_.initialize(rng);
  steps_ = 0;
}

namespace {

// Mean loss of residuals u = target - prediction and d(mean loss)/d(prediction) = -L'(u)/n.
// (The minibatch fills the buffers: whole arrays, so the core/ losses see plain Eigen arrays.)
template <class L>
double regress(const L& loss, const FloatArray& u, Eigen::Index n, FloatMatrix& d_out) {
  d_out.leftCols(n) = (loss.derivative(u) * (-1.0f / float(n))).matrix().transpose();
  return double(loss.value(u).mean());
}

// The same over the pairs where mask is 1 (the mean over them; no gradient where there are none).
template <class L>
double regress_where(const L& loss, const FloatArray& u, const FloatArray& mask, Eigen::Index n, FloatMatrix& d_out) {
  const float count = mask.head(n).sum();
  if (count == 0) {
    d_out.leftCols(n).setZero();
    return 0;
  }
  d_out.leftCols(n) = (mask * loss.derivative(u) * (-1.0f / count)).matrix().transpose();
  return double((mask * loss.value(u)).sum() / count);
}

double regress_qh(const AgentConfig& c, const FloatArray& u, Eigen::Index n, FloatMatrix& d_out) {
  switch (c.qh_loss) {
    case QhLoss::absolute: return regress(AbsoluteLoss{}, u, n, d_out);
    case QhLoss::huber: return regress(HuberLoss{c.huber_delta}, u, n, d_out);
    case QhLoss::pinball: return regress(PinballLoss{c.qh_tau}, u, n, d_out);
    case QhLoss::expectile: return regress(ExpectileLoss{c.qh_tau}, u, n, d_out);
  }
  return 0;
}

}  // namespace

// Phase 1: every forward pass the targets need, from the parameters before the step.
void Agent::evaluate_task(int task, const Minibatch& b) {
  const int e = int(qh_.size());
  const Eigen::Index n = b.size;
  if (task < e) {
    qh_[task].output.head(n) = qh_[task].net.forward(b.sa.leftCols(n)).row(0).transpose().array();
  } else if (task < 2 * e) {
    qr_[task - e].output.head(n) = qr_[task - e].net.forward(b.sa.leftCols(n)).row(0).transpose().array();
  } else if (task < 3 * e) {
    qh_target_out_[task - 2 * e].head(n) = qh_target_[task - 2 * e].evaluate(b.sa.leftCols(n)).row(0).transpose().array();
  } else if (task < 4 * e) {
    qr_target_out_[task - 3 * e].head(n) = qr_target_[task - 3 * e].evaluate(b.sa.leftCols(n)).row(0).transpose().array();
  } else if (task == 4 * e) {
    // V_h(s) waits for V_h's own update (phase 2): nothing between the phases needs it.
    v_h_next_.head(n) = vh_.net.evaluate(b.s_next.leftCols(n)).row(0).transpose().array();
  } else if (task == 4 * e + 1) {
    // V_r(s') keeps nothing; V_r(s) (the actor's advantages need it) is the pass its update differentiates.
    v_r_next_.head(n) = vr_.net.evaluate(b.s_next.leftCols(n)).row(0).transpose().array();
    vr_.output.head(n) = vr_.net.forward(b.s.leftCols(n)).row(0).transpose().array();
  } else {
    actor_.mean(b.s.leftCols(n));  // the actor's own update (phase 2) goes on from this forward pass
  }
}

// Phase 2: each network's regression and Adam step (and a critic's target network follows its member).
void Agent::update_task(int task, const Minibatch& b) {
  const int e = int(qh_.size());
  const Eigen::Index n = b.size;
  const auto finish = [&](TrainedNetwork& t) {
    t.gradient.setZero();
    t.net.backward(t.d_out.leftCols(n), t.gradient);
    t.gradient_norm = adam_step(adam_, t.adam, t.net.parameters(), t.gradient);
  };
  if (task < e) {  // Q_h member: regression to y_h (step 3)
    TrainedNetwork& t = qh_[task];
    t.residual.head(n) = y_h_.head(n) - t.output.head(n);
    t.loss = regress_qh(config_, t.residual, n, t.d_out);
    finish(t);
    soft_update(qh_target_[task].parameters(), t.net.parameters(), config_.target_rate);
  } else if (task < 2 * e) {  // Q_r member: MSE to y_r (step 4)
    TrainedNetwork& t = qr_[task - e];
    t.residual.head(n) = y_r_.head(n) - t.output.head(n);
    t.loss = regress(SquaredLoss{}, t.residual, n, t.d_out);
    finish(t);
    soft_update(qr_target_[task - e].parameters(), t.net.parameters(), config_.target_rate);
  } else if (task == 2 * e) {  // V_h: expectile tau_h of the targets' max Q_h (step 2)
    vh_.output.head(n) = vh_.net.forward(b.s.leftCols(n)).row(0).transpose().array();
    vh_.residual.head(n) = qh_target_max_.head(n) - vh_.output.head(n);
    vh_.loss = regress(ExpectileLoss{config_.tau_h}, vh_.residual, n, vh_.d_out);
    finish(vh_);
  } else if (task == 2 * e + 1) {  // V_r: expectile tau_r of the targets' min Q_r (step 5)
    vr_.residual.head(n) = qr_target_min_.head(n) - vr_.output.head(n);
    vr_.loss = config_.v_r_safe_only ? regress_where(ExpectileLoss{config_.tau_r}, vr_.residual, v_r_mask_, n, vr_.d_out)
                                     : regress(ExpectileLoss{config_.tau_r}, vr_.residual, n, vr_.d_out);
    finish(vr_);
  } else {  // actor: AWR (step 6)
    actor_gradient_.setZero();
    log_std_gradient_.setZero();
    actor_loss_ = actor_.awr_loss_of_last_mean(b.a.leftCols(n), actor_weight_.head(n).matrix(), actor_gradient_,
                                               log_std_gradient_);
    actor_norm_ = adam_step(adam_, actor_adam_, actor_.network().parameters(), actor_gradient_);
    adam_step(adam_, log_std_adam_, actor_.log_std_parameter(), log_std_gradient_);
  }
}

// Costs in multiply-adds per sample. A backward pass computes every layer's weight gradient and every
// layer's input gradient but the first's.
void Agent::plan_phases(int threads) {
  const int e = int(qh_.size());
  const auto forward = [](const Mlp<float>& net) { return double(net.shape().multiply_adds()); };
  const auto backward = [&](const Mlp<float>& net) {
    return 2 * forward(net) - double(net.shape().width(0)) * double(net.shape().inputs);
  };
  const Mlp<float>&critic = qh_[0].net, &value = vh_.net, &actor = actor_.network();
  std::vector<double> evaluate(std::size_t(4 * e), forward(critic)), update(std::size_t(2 * e), backward(critic));
  evaluate.push_back(forward(value));                    // V_h(s')
  evaluate.push_back(2 * forward(value));                // V_r(s'), V_r(s)
  evaluate.push_back(forward(actor));                    // the actor's mean
  update.push_back(forward(value) + backward(value));    // V_h at s, and its update
  update.push_back(backward(value));                     // V_r
  update.push_back(backward(actor));                     // the actor
  evaluate_plan_ = plan_tasks(evaluate, threads);
  update_plan_ = plan_tasks(update, threads);
  planned_threads_ = threads;
}

StepMetrics Agent::train_step(const Minibatch& b, bool with_metrics) {
  const Eigen::Index n = b.size;
  if (n != config_.batch_size) throw std::invalid_argument("the minibatch must have the configured batch size");
  // One team for both phases: the plans are made once per team size, and the threads meet at barriers
  // rather than at a second fork.
#pragma omp parallel
  {
#pragma omp single
    if (planned_threads_ != omp_get_num_threads()) plan_phases(omp_get_num_threads());
    for (int task : evaluate_plan_[std::size_t(omp_get_thread_num())]) evaluate_task(task, b);
#pragma omp barrier
#pragma omp single
    compute_targets(b);
    for (int task : update_plan_[std::size_t(omp_get_thread_num())]) update_task(task, b);
  }
  ++steps_;
  return with_metrics ? metrics(n) : StepMetrics{};
}

// Targets (steps 1, 2, 4, 5, 6), on the values before this step.
void Agent::compute_targets(const Minibatch& b) {
  const int e = int(qh_.size());
  const Eigen::Index n = b.size;
  qh_max_.head(n) = qh_[0].output.head(n);
  qr_min_.head(n) = qr_[0].output.head(n);
  qh_target_max_.head(n) = qh_target_out_[0].head(n);
  qr_target_min_.head(n) = qr_target_out_[0].head(n);
  for (int k = 1; k < e; ++k) {
    qh_max_.head(n) = qh_max_.head(n).max(qh_[k].output.head(n));
    qr_min_.head(n) = qr_min_.head(n).min(qr_[k].output.head(n));
    qh_target_max_.head(n) = qh_target_max_.head(n).max(qh_target_out_[k].head(n));
    qr_target_min_.head(n) = qr_target_min_.head(n).min(qr_target_out_[k].head(n));
  }
  // safety_targets and reward_targets work on whole arrays: n equals the buffers' size in training.
  safety_targets(psi_, b.h, v_h_next_, b.not_done, y_h_);
  reward_targets(config_.reward_target, RewardTargets{config_.gamma, r_min_}, b.r, v_r_next_, b.not_done, qh_max_, y_r_);
  // Eq. 12's floor r_min/(1-g) - Q_h is of the size of a whole return: through V_r's expectile even a
  // small share of unsafe pairs drags the safe targets towards it (docs/results.md, CarCircle).
  if (config_.v_r_safe_only) v_r_mask_.head(n) = (qh_max_.head(n) <= 0.0f).cast<float>();
  actor_weight_.head(n) = (float(config_.beta) * (qr_target_min_.head(n) - vr_.output.head(n))).exp().min(float(config_.max_weight));
}

StepMetrics Agent::metrics(Eigen::Index n) const {
  const int e = int(qh_.size());
  StepMetrics m;
  for (int k = 0; k < e; ++k) {
    m.loss_qh += qh_[k].loss / e;
    m.loss_qr += qr_[k].loss / e;
    m.grad_qh += qh_[k].gradient_norm / e;
    m.grad_qr += qr_[k].gradient_norm / e;
  }
  m.loss_vh = vh_.loss;
  m.loss_vr = vr_.loss;
  m.loss_actor = actor_loss_;
  m.grad_vh = vh_.gradient_norm;
  m.grad_vr = vr_.gradient_norm;
  m.grad_actor = actor_norm_;
  m.mean_qh = double(qh_max_.head(n).mean());
  double safe_sum = 0, unsafe_sum = 0;
  std::size_t safe = 0, unsafe = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (qh_max_(i) > 0) unsafe_sum += qr_min_(i), ++unsafe;
    else safe_sum += qr_min_(i), ++safe;
  }
  m.share_qh_positive = double(unsafe) / double(n);
  m.mean_qr_safe = safe ? safe_sum / double(safe) : std::numeric_limits<double>::quiet_NaN();
  m.mean_qr_unsafe = unsafe ? unsafe_sum / double(unsafe) : std::numeric_limits<double>::quiet_NaN();
  return m;
}

void Agent::safety_value(const Eigen::Ref<const FloatMatrix>& sa, Eigen::Ref<FloatVector> q_h) {
  for (std::size_t k = 0; k < qh_.size(); ++k) {
    const auto out = qh_[k].net.forward(sa).row(0).transpose();
    q_h = k == 0 ? FloatVector(out) : FloatVector(q_h.cwiseMax(out));
  }
}

void Agent::reward_value(const Eigen::Ref<const FloatMatrix>& sa, Eigen::Ref<FloatVector> q_r) {
  for (std::size_t k = 0; k < qr_.size(); ++k) {
    const auto out = qr_[k].net.forward(sa).row(0).transpose();
    q_r = k == 0 ? FloatVector(out) : FloatVector(q_r.cwiseMin(out));
  }
}

std::vector<const Mlp<float>*> Agent::safety_members() const {
  std::vector<const Mlp<float>*> members;
  for (const TrainedNetwork& t : qh_) members.push_back(&t.net);
  return members;
}

void Agent::state_values(const Eigen::Ref<const FloatMatrix>& s, Eigen::Ref<FloatVector> v_h,
                         Eigen::Ref<FloatVector> v_r) {
  v_h = vh_.net.forward(s).row(0).transpose();
  v_r = vr_.net.forward(s).row(0).transpose();
}

template <class Self, class F>
void Agent::visit_state(Self& self, F&& f) {
  for (std::size_t k = 0; k < self.qh_.size(); ++k) {
    f(fmt::format("q_h{}/parameters", k), self.qh_[k].net.parameters());
    f(fmt::format("q_h{}", k), self.qh_[k].adam);
    f(fmt::format("q_h{}/target", k), self.qh_target_[k].parameters());
    f(fmt::format("q_r{}/parameters", k), self.qr_[k].net.parameters());
    f(fmt::format("q_r{}", k), self.qr_[k].adam);
    f(fmt::format("q_r{}/target", k), self.qr_target_[k].parameters());
  }
  f(std::string("v_h/parameters"), self.vh_.net.parameters());
  f(std::string("v_h"), self.vh_.adam);
  f(std::string("v_r/parameters"), self.vr_.net.parameters());
  f(std::string("v_r"), self.vr_.adam);
  f(std::string("actor/parameters"), self.actor_.network().parameters());
  f(std::string("actor"), self.actor_adam_);
  f(std::string("actor/log_std"), self.actor_.log_std_parameter());
  f(std::string("actor/log_std"), self.log_std_adam_);
}

namespace {

using State = std::map<std::string, Eigen::VectorXd>;

struct Writer {
  State& s;
  void operator()(const std::string& name, const FloatVector& v) const { s[name] = v.cast<double>(); }
  void operator()(const std::string& name, const AdamState<float>& a) const {
    (*this)(name + "/adam_m", a.m);
    (*this)(name + "/adam_v", a.v);
    s[name + "/adam_steps"] = Eigen::VectorXd::Constant(1, double(a.steps));
  }
};

struct Reader {
  const State& s;
  const Eigen::VectorXd& find(const std::string& name, Eigen::Index size) const {
    const auto it = s.find(name);
    if (it == s.end()) throw std::invalid_argument("checkpoint lacks " + name);
    if (it->second.size() != size)
      throw std::invalid_argument(fmt::format("checkpoint's {} has {} values, the network {}", name, it->second.size(), size));
    return it->second;
  }
  void operator()(const std::string& name, FloatVector& v) const { v = find(name, v.size()).cast<float>(); }
  void operator()(const std::string& name, AdamState<float>& a) const {
    (*this)(name + "/adam_m", a.m);
    (*this)(name + "/adam_v", a.v);
    a.steps = std::int64_t(find(name + "/adam_steps", 1)(0));
  }
};

}  // namespace

std::map<std::string, Eigen::VectorXd> Agent::state() const {
  State s;
  visit_state(*this, Writer{s});
  s["steps"] = Eigen::VectorXd::Constant(1, double(steps_));
  return s;
}

void Agent::set_state(const std::map<std::string, Eigen::VectorXd>& s) {
  const Reader reader{s};
  visit_state(*this, reader);
  steps_ = std::int64_t(reader.find("steps", 1)(0));
}

double Agent::flops_per_step() const {
  const double n = config_.batch_size;
  const auto forward = [&](const MlpShape& s) { return 2.0 * double(s.multiply_adds()) * n; };
  // Backward: the weight gradient of every layer and the input gradient of every layer but the first.
  const auto backward = [&](const MlpShape& s) {
    return 2.0 * double(s.multiply_adds()) * n + 2.0 * double(s.multiply_adds() - std::size_t(s.width(0)) * s.inputs) * n;
  };
  const MlpShape& critic = qh_[0].net.shape();
  const MlpShape& value = vh_.net.shape();
  const MlpShape& actor = actor_.network().shape();
  const double e = double(qh_.size());
  return 2 * e * (forward(critic) + backward(critic))  // Q_h and Q_r members
         + 2 * e * forward(critic)                     // their targets
         + 2 * (2 * forward(value) + backward(value))  // V_h and V_r at s' and s
         + forward(actor) + backward(actor);
}

}  // namespace gdcbf::neural
