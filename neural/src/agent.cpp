#include "gdcbf/neural/agent.hpp"

#include "gdcbf/core/losses.hpp"
#include "gdcbf/neural/batch_targets.hpp"
#include "gdcbf/neural/interval_lipschitz.hpp"
#include "task_graph.hpp"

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
  for (Mlp<float>* net : networks()) net->set_kernel(config.matrix_kernel, config.precision);
  build_step_schedule();
}

std::vector<Mlp<float>*> Agent::networks() {
  std::vector<Mlp<float>*> all{&vh_.net, &vr_.net, &actor_.network()};
  for (auto* critics : {&qh_, &qr_})
    for (TrainedNetwork& c : *critics) all.push_back(&c.net);
  for (auto* targets : {&qh_target_, &qr_target_})
    for (Mlp<float>& t : *targets) all.push_back(&t);
  return all;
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
    case QhLoss::gumbel: return regress(GumbelLoss{c.qh_gumbel_beta}, u, n, d_out);
  }
  return 0;
}

}  // namespace

namespace {

// What a task of the step does: a forward pass over a column range of the minibatch (the numbers of
// every pass come from the parameters before the step), a target over the whole minibatch, or one
// network's regression and Adam step (a critic's target network follows its member).
enum class StepTaskKind {
  forward_qh, forward_qr, evaluate_qh_target, evaluate_qr_target, evaluate_vh_next, evaluate_vr_next, forward_vh,
  forward_vr, actor_mean,                                                                              // columns
  max_qh, min_qr, max_qh_target, min_qr_target, safety_targets, reward_targets, actor_weights,          // targets
  update_qh, update_qr, update_vh, update_vr, update_actor                                              // updates
};

struct StepTask {
  StepTaskKind kind;
  int member = 0;                        // of the critic ensembles
  Eigen::Index first = 0, count = 0;     // the columns of a forward pass
};

// out = an ensemble's element-wise max or min, folded in member order: output(0), then fold with 1, 2...
template <class Output, class Fold>
void fold_members(FloatArray& out, Eigen::Index n, int members, Output output, Fold fold) {
  out.head(n) = output(0).head(n);
  for (int m = 1; m < members; ++m) out.head(n) = fold(out.head(n), output(m).head(n));
}

const auto largest = [](const auto& a, const auto& b) { return a.max(b); };
const auto smallest = [](const auto& a, const auto& b) { return a.min(b); };

}  // namespace

struct Agent::StepSchedule {
  std::vector<StepTask> tasks;
  TaskGraph graph;
  int planned_threads = 0;
  std::vector<std::vector<int>> plan;  // per thread of a team of planned_threads
  TaskStamps stamps;
};

Agent::Agent(Agent&&) noexcept = default;
Agent& Agent::operator=(Agent&&) noexcept = default;
Agent::~Agent() = default;

// Costs in multiply-adds. A backward pass computes every layer's weight gradient and every layer's
// input gradient but the first's, and took 1.1 times as long per multiply-add as a forward pass (2 x 256,
// measured); Adam and the element-wise targets count 16 per value (a few operations on values that
// stream from the cache).
void Agent::build_step_schedule() {
  auto sched = std::make_unique<StepSchedule>();
  const int e = int(qh_.size());
  const Eigen::Index n = config_.batch_size;
  // Two column ranges per pass, whatever the team: the same ranges on every team keep the numbers
  // the same, and two halves are what lets two threads end a step together (docs/performance.md).
  std::vector<std::pair<Eigen::Index, Eigen::Index>> ranges{{0, n}};
  const Eigen::Index half = n / 2 / Mlp<float>::column_alignment * Mlp<float>::column_alignment;
  if (half > 0) ranges = {{0, half}, {half, n - half}};
  const auto forward_cost = [](const Mlp<float>& net) { return double(net.shape().multiply_adds()); };
  const auto update_cost = [&](const Mlp<float>& net) {
    const double backward = 2 * forward_cost(net) - double(net.shape().width(0)) * double(net.shape().inputs);
    return 1.1 * backward * double(n) + 16.0 * double(net.parameters().size());
  };
  const auto add = [&](StepTask task, double cost, std::vector<int> after) {
    sched->tasks.push_back(task);
    return sched->graph.add(cost, std::move(after));
  };
  const auto columns = [&](StepTaskKind kind, int member, const Mlp<float>& net) {
    std::vector<int> ids;
    for (const auto& [first, count] : ranges) ids.push_back(add({kind, member, first, count}, forward_cost(net) * double(count), {}));
    return ids;
  };
  const auto joined = [](std::vector<std::vector<int>> lists) {
    std::vector<int> all;
    for (const auto& l : lists) all.insert(all.end(), l.begin(), l.end());
    return all;
  };
  const double per_value = 16.0 * double(n);
  if (trains_actor_only()) {
    const std::vector<int> mean = columns(StepTaskKind::actor_mean, 0, actor_.network());
    const int weights = add({StepTaskKind::actor_weights}, per_value, {});
    add({StepTaskKind::update_actor}, update_cost(actor_.network()), joined({mean, {weights}}));
    sched->stamps = TaskStamps(sched->graph.size());
    schedule_ = std::move(sched);
    return;
  }
  std::vector<std::vector<int>> fqh, fqr, tqh, tqr;
  for (int k = 0; k < e; ++k) fqh.push_back(columns(StepTaskKind::forward_qh, k, qh_[std::size_t(k)].net));
  for (int k = 0; k < e; ++k) fqr.push_back(columns(StepTaskKind::forward_qr, k, qr_[std::size_t(k)].net));
  for (int k = 0; k < e; ++k) tqh.push_back(columns(StepTaskKind::evaluate_qh_target, k, qh_target_[std::size_t(k)]));
  for (int k = 0; k < e; ++k) tqr.push_back(columns(StepTaskKind::evaluate_qr_target, k, qr_target_[std::size_t(k)]));
  const std::vector<int> vh_next = columns(StepTaskKind::evaluate_vh_next, 0, vh_.net);
  const std::vector<int> vr_next = columns(StepTaskKind::evaluate_vr_next, 0, vr_.net);
  const std::vector<int> vh_s = columns(StepTaskKind::forward_vh, 0, vh_.net);
  const std::vector<int> vr_s = columns(StepTaskKind::forward_vr, 0, vr_.net);
  const std::vector<int> mean = columns(StepTaskKind::actor_mean, 0, actor_.network());
  const int max_qh = add({StepTaskKind::max_qh}, per_value * (e + 1), joined(fqh));
  add({StepTaskKind::min_qr}, per_value * e, joined(fqr));
  const int max_qh_target = add({StepTaskKind::max_qh_target}, per_value * e, joined(tqh));
  const int min_qr_target = add({StepTaskKind::min_qr_target}, per_value * e, joined(tqr));
  const int y_h = add({StepTaskKind::safety_targets}, per_value * 4, vh_next);
  const int y_r = add({StepTaskKind::reward_targets}, per_value * 5, joined({vr_next, {max_qh}}));
  const int weights = add({StepTaskKind::actor_weights}, per_value * 3, joined({vr_s, {min_qr_target}}));
  // An update waits for the passes that read its parameters before it changes them, and its thread is
  // their home. A pass that keeps its activations runs there: elsewhere it writes them into the other
  // core's cache lines, and the update reads them back across (timers around every task, two threads:
  // such a pass took 1.36 times as long at 2 x 256 and twice as long at 2 x 64, and its update about
  // 1.15 times). A pass that keeps nothing only reads parameters that the update's core wrote, 1.1
  // times as long elsewhere at 2 x 256: these passes balance the threads.
  const auto homed = [&](int update, const std::vector<int>& kept, const std::vector<int>& read) {
    for (int t : kept) sched->graph.set_home(t, update, std::numeric_limits<double>::infinity());
    for (int t : read) sched->graph.set_home(t, update, 1.1 * sched->graph.cost[std::size_t(t)]);
  };
  for (int k = 0; k < e; ++k) {
    const auto m = std::size_t(k);
    homed(add({StepTaskKind::update_qh, k}, update_cost(qh_[m].net), joined({fqh[m], tqh[m], {y_h}})), fqh[m], tqh[m]);
  }
  for (int k = 0; k < e; ++k) {
    const auto m = std::size_t(k);
    homed(add({StepTaskKind::update_qr, k}, update_cost(qr_[m].net), joined({fqr[m], tqr[m], {y_r}})), fqr[m], tqr[m]);
  }
  homed(add({StepTaskKind::update_vh}, update_cost(vh_.net), joined({vh_s, vh_next, {max_qh_target}})), vh_s, vh_next);
  homed(add({StepTaskKind::update_vr}, update_cost(vr_.net), joined({vr_s, vr_next, {min_qr_target, max_qh}})), vr_s, vr_next);
  homed(add({StepTaskKind::update_actor}, update_cost(actor_.network()), joined({mean, {weights}})), mean, {});
  sched->stamps = TaskStamps(sched->graph.size());
  schedule_ = std::move(sched);
}

void Agent::run_task(int task, const Minibatch& b) {
  const StepTask& t = schedule_->tasks[std::size_t(task)];
  const int e = int(qh_.size());
  const Eigen::Index n = b.size;
  const std::size_t k = std::size_t(t.member);
  const auto part = [&](const FloatMatrix& m) { return m.middleCols(t.first, t.count); };
  const auto into = [&](FloatArray& out, const auto& values) { out.segment(t.first, t.count) = values.row(0).transpose().array(); };
  const auto finish = [&](TrainedNetwork& net, double lipschitz_weight = 0) {
    net.gradient.setZero();
    net.net.backward(net.d_out.leftCols(n), net.gradient);
    if (lipschitz_weight > 0)
      add_interval_lipschitz_gradient(net.net, 0, observations_, float(lipschitz_weight), net.gradient);
    net.gradient_norm = adam_step(adam_, net.adam, net.net.parameters(), net.gradient);
  };
  switch (t.kind) {
    case StepTaskKind::forward_qh: into(qh_[k].output, qh_[k].net.forward_columns(part(b.sa), t.first)); return;
    case StepTaskKind::forward_qr: into(qr_[k].output, qr_[k].net.forward_columns(part(b.sa), t.first)); return;
    case StepTaskKind::evaluate_qh_target: into(qh_target_out_[k], qh_target_[k].evaluate(part(b.sa))); return;
    case StepTaskKind::evaluate_qr_target: into(qr_target_out_[k], qr_target_[k].evaluate(part(b.sa))); return;
    // V_h(s) and V_r(s) are the passes their updates differentiate; V(s') keeps nothing.
    case StepTaskKind::evaluate_vh_next: into(v_h_next_, vh_.net.evaluate(part(b.s_next))); return;
    case StepTaskKind::evaluate_vr_next: into(v_r_next_, vr_.net.evaluate(part(b.s_next))); return;
    case StepTaskKind::forward_vh: into(vh_.output, vh_.net.forward_columns(part(b.s), t.first)); return;
    case StepTaskKind::forward_vr: into(vr_.output, vr_.net.forward_columns(part(b.s), t.first)); return;
    case StepTaskKind::actor_mean: actor_.mean_columns(part(b.s), t.first); return;  // the actor's update goes on from it
    // Targets (steps 1, 2, 4, 5, 6) on the values before this step.
    case StepTaskKind::max_qh:
      fold_members(qh_max_, n, e, [&](int m) -> const FloatArray& { return qh_[std::size_t(m)].output; }, largest);
      // Eq. 12's floor r_min/(1-g) - Q_h is of the size of a whole return: through V_r's expectile even a
      // small share of unsafe pairs drags the safe targets towards it (docs/results.md, CarCircle).
      if (config_.v_r_safe_only) v_r_mask_.head(n) = (qh_max_.head(n) <= 0.0f).cast<float>();
      return;
    case StepTaskKind::min_qr:
      fold_members(qr_min_, n, e, [&](int m) -> const FloatArray& { return qr_[std::size_t(m)].output; }, smallest);
      return;
    case StepTaskKind::max_qh_target:
      fold_members(qh_target_max_, n, e, [&](int m) -> const FloatArray& { return qh_target_out_[std::size_t(m)]; }, largest);
      return;
    case StepTaskKind::min_qr_target:
      fold_members(qr_target_min_, n, e, [&](int m) -> const FloatArray& { return qr_target_out_[std::size_t(m)]; }, smallest);
      return;
    // safety_targets and reward_targets work on whole arrays: n equals the buffers' size in training.
    case StepTaskKind::safety_targets: safety_targets(psi_, b.h, v_h_next_, b.not_done, y_h_); return;
    case StepTaskKind::reward_targets:
      reward_targets(config_.reward_target, RewardTargets{config_.gamma, r_min_}, b.r, v_r_next_, b.not_done, qh_max_, y_r_);
      return;
    case StepTaskKind::actor_weights:
      // exp(0 * (Q_r - V_r)) is exactly 1 for any finite critic values: the same weights without them.
      if (trains_actor_only()) {
        actor_weight_.head(n).setConstant(std::min(1.0f, float(config_.max_weight)));
        return;
      }
      actor_weight_.head(n) =
          (float(config_.beta) * (qr_target_min_.head(n) - vr_.output.head(n))).exp().min(float(config_.max_weight));
      return;
    case StepTaskKind::update_qh: {  // Q_h member: regression to y_h (step 3)
      TrainedNetwork& net = qh_[k];
      net.residual.head(n) = y_h_.head(n) - net.output.head(n);
      net.loss = regress_qh(config_, net.residual, n, net.d_out);
      finish(net, config_.qh_interval_lipschitz);
      soft_update(qh_target_[k].parameters(), net.net.parameters(), config_.target_rate);
      return;
    }
    case StepTaskKind::update_qr: {  // Q_r member: MSE to y_r (step 4)
      TrainedNetwork& net = qr_[k];
      net.residual.head(n) = y_r_.head(n) - net.output.head(n);
      net.loss = regress(SquaredLoss{}, net.residual, n, net.d_out);
      finish(net);
      soft_update(qr_target_[k].parameters(), net.net.parameters(), config_.target_rate);
      return;
    }
    case StepTaskKind::update_vh:  // V_h: expectile tau_h of the targets' max Q_h (step 2)
      vh_.residual.head(n) = qh_target_max_.head(n) - vh_.output.head(n);
      vh_.loss = regress(ExpectileLoss{config_.tau_h}, vh_.residual, n, vh_.d_out);
      finish(vh_);
      return;
    case StepTaskKind::update_vr:  // V_r: expectile tau_r of the targets' min Q_r (step 5)
      vr_.residual.head(n) = qr_target_min_.head(n) - vr_.output.head(n);
      vr_.loss = config_.v_r_safe_only ? regress_where(ExpectileLoss{config_.tau_r}, vr_.residual, v_r_mask_, n, vr_.d_out)
                                       : regress(ExpectileLoss{config_.tau_r}, vr_.residual, n, vr_.d_out);
      finish(vr_);
      return;
    case StepTaskKind::update_actor:  // actor: AWR (step 6)
      actor_gradient_.setZero();
      log_std_gradient_.setZero();
      actor_loss_ = actor_.awr_loss_of_last_mean(b.a.leftCols(n), actor_weight_.head(n).matrix(), actor_gradient_,
                                                 log_std_gradient_);
      actor_norm_ = adam_step(adam_, actor_adam_, actor_.network().parameters(), actor_gradient_);
      adam_step(adam_, log_std_adam_, actor_.log_std_parameter(), log_std_gradient_);
      return;
  }
}

StepMetrics Agent::train_step(const Minibatch& b, bool with_metrics) {
  const Eigen::Index n = b.size;
  if (n != config_.batch_size) throw std::invalid_argument("the minibatch must have the configured batch size");
  for (TrainedNetwork* t : {&vh_, &vr_}) t->net.begin_forward(n);
  for (std::size_t k = 0; k < qh_.size(); ++k) qh_[k].net.begin_forward(n), qr_[k].net.begin_forward(n);
  actor_.begin_mean(n);
  StepSchedule& sched = *schedule_;
  const std::uint32_t epoch = sched.stamps.next_epoch();
  // Each thread runs its list, waiting only for the tasks that its next task reads from: no barrier
  // between the forward passes and the updates, so a thread that ends its passes early goes on.
#pragma omp parallel
  {
#pragma omp single
    if (sched.planned_threads != omp_get_num_threads()) {
      sched.plan = plan_task_graph(sched.graph, omp_get_num_threads());
      sched.planned_threads = omp_get_num_threads();
    }
    // A thread that shares its core with the one it waits for would only delay it by spinning.
    const bool spin = omp_get_num_threads() <= omp_get_num_procs();
    for (int task : sched.plan[std::size_t(omp_get_thread_num())]) {
      for (int before : sched.graph.after[std::size_t(task)]) sched.stamps.await(before, epoch, spin);
      run_task(task, b);
      sched.stamps.finish(task, epoch);
    }
  }
  ++steps_;
  return with_metrics ? metrics(n) : StepMetrics{};
}

StepMetrics Agent::metrics(Eigen::Index n) const {
  const int e = int(qh_.size());
  StepMetrics m;
  if (trains_actor_only()) {
    constexpr double none = std::numeric_limits<double>::quiet_NaN();
    m = {none, none, none, none, actor_loss_, none, none, none, none, none, none, none, none, actor_norm_};
    return m;
  }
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
  if (trains_actor_only()) return forward(actor) + backward(actor);
  return 2 * e * (forward(critic) + backward(critic))  // Q_h and Q_r members
         + 2 * e * forward(critic)                     // their targets
         + 2 * (2 * forward(value) + backward(value))  // V_h and V_r at s' and s
         + forward(actor) + backward(actor);
}

}  // namespace gdcbf::neural
