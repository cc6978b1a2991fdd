// The exact engine and the trainer give a terminal transition the same meaning (core/terminal.hpp):
// one tiny dataset with terminals, solved exactly on its dataset-restricted model and learnt by
// full-batch training to convergence, gives the same Q_h (and standard-target Q_r) on every pair.
#include "gdcbf/neural/agent.hpp"
#include "gdcbf/tabular/dataset_restriction.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "gdcbf/tabular/reward_critic.hpp"
#include "gdcbf/tabular/value_iteration.hpp"
#include "support/one_thread_team.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <vector>

using namespace gdcbf;

namespace {

// The dataset, one transition a line: one action per state, so V(s) = Q(s, go) in both engines (a
// value network's expectile of one value is that value) and the comparison tests targets, not the
// expectile's approach to the minimum.
//   s0 -> s1 -> s2 => end (cost at s2)      a doomed chain ending in a terminal
//   s3 -> s4 => end                         a safe chain ending in a terminal
//   s5 -> s5                                a safe loop, never ending
//   s6 -> s7 -> s7 (cost at s7)             into an unsafe loop
struct Step {
  int from, to;
  double reward, cost;
  bool terminal;
};
const std::vector<Step> steps{{0, 1, 1.0, 0, false}, {1, 2, 0.5, 0, false}, {2, 8, 2.0, 1, true},
                              {3, 4, 0.2, 0, false}, {4, 8, 0.1, 0, true},  {5, 5, 0.3, 0, false},
                              {6, 7, 1.0, 0, false}, {7, 7, 1.5, 1, false}};
constexpr int states = 9;  // s8 is "end": no action of it is ever seen

// The finite model the data came from: every state has the action `go` to its successor in the data;
// `end` loops (a state of the model the dataset never acts in).
tabular::Model model_of_data(double gamma) {
  tabular::ModelBuilder b("terminals", gamma);
  for (int s = 0; s < states; ++s) {
    b.add_state(fmt::format("s{}", s), s == 0);
    int next = s;
    double reward = 0, cost = 0;
    for (const Step& x : steps)
      if (x.from == s) next = x.to, reward = x.reward, cost = x.cost;
    b.add_choice("go", reward, cost);
    b.add_successor(tabular::Index(next), 1.0);
  }
  return b.finish("terminals");
}

neural::Dataset dataset() {
  const auto n = Eigen::Index(steps.size());
  neural::Dataset d;
  d.source = "terminals";
  d.observations.setZero(states, n);
  d.next_observations.setZero(states, n);
  d.actions.setOnes(1, n);
  d.rewards.resize(n);
  d.costs.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Step& x = steps[std::size_t(i)];
    d.observations(x.from, i) = 1;
    d.next_observations(x.to, i) = 1;
    d.rewards(i) = float(x.reward);
    d.costs(i) = float(x.cost);
    d.terminals.push_back(x.terminal);
    d.timeouts.push_back(0);
  }
  neural::validate(d);
  return d;
}

struct PairValues {
  std::vector<double> q_h, q_r;  // per dataset step (its (s, go) pair)
};

PairValues exact_values(PsiKind kind, double gamma) {
  const tabular::Model m = model_of_data(gamma);
  std::vector<tabular::TransitionSample> samples;
  for (const Step& x : steps) samples.push_back({m.first_choice(tabular::Index(x.from)), tabular::Index(x.to)});
  const tabular::RestrictedModel r = tabular::restrict_to_dataset(m, samples);
  REQUIRE(r.terminal_pairs == 2);
  tabular::SolveOptions options;
  options.tol = 1e-13;
  const tabular::Solution q_h = tabular::solve(r.model, make_builtin_psi(kind, gamma), options);
  REQUIRE(q_h.converged);
  const tabular::RewardSolution q_r = tabular::solve_reward_critic(r.model, tabular::RewardTarget::standard, q_h.q, {1e-13});
  REQUIRE(q_r.converged);
  PairValues out;
  for (const Step& x : steps) {
    // Choices of the restricted model are the seen pairs in state order: one per state s0..s7.
    out.q_h.push_back(q_h.q[std::size_t(x.from)]);
    out.q_r.push_back(q_r.q[std::size_t(x.from)]);
  }
  return out;
}

PairValues trained_values(PsiKind kind, double gamma) {
  const test::OneThreadTeam one_thread;
  const neural::Dataset data = dataset();
  neural::AgentConfig config;
  config.hidden = {16, 16};
  config.batch_size = int(data.size());  // full batch: every transition in every step
  config.learning_rate = 1e-3;
  config.gamma = gamma;
  config.target_rate = 0.02;
  config.psi = kind;
  config.qh_loss = neural::QhLoss::expectile;  // tau 0.5: the mean, and each pair has one target
  config.qh_tau = 0.5;
  config.reward_target = RewardTargetMode::standard;
  config.seed = 7;
  const neural::TrainingData training = neural::prepare_training_data(data, config);
  neural::Agent agent(config, data.observation_size(), data.action_size(), training.r_min);
  agent.initialize();
  neural::Minibatch batch(data.observation_size(), data.action_size(), config.batch_size);
  for (int b = 0; b < batch.size; ++b) {
    batch.s.col(b) = training.s.col(b);
    batch.a.col(b) = training.a.col(b);
    batch.sa.col(b) << training.s.col(b), training.a.col(b);
    batch.s_next.col(b) = training.s_next.col(b);
    batch.r(b) = training.r(b);
    batch.h(b) = training.h(b);
    batch.not_done(b) = training.not_done(b);
  }
  for (int i = 0; i < 12000; ++i) agent.train_step(batch, false);
  neural::FloatVector q_h(batch.size), q_r(batch.size);
  agent.safety_value(batch.sa, q_h);
  agent.reward_value(batch.sa, q_r);
  PairValues out;
  for (int b = 0; b < batch.size; ++b) {
    out.q_h.push_back(q_h(b));
    out.q_r.push_back(q_r(b));
  }
  return out;
}

// Trained float networks reach the fixed point within a share of the value's size.
bool close(double learnt, double exact) { return std::abs(learnt - exact) <= 0.02 * (1 + std::abs(exact)); }

}  // namespace

TEST_CASE("a terminal transition gives the same Q_h in the exact engine and the trainer, for every mixing function") {
  const double gamma = 0.9;
  for (PsiKind kind : {PsiKind::maximum, PsiKind::smooth, PsiKind::additive}) {
    const PairValues exact = exact_values(kind, gamma), learnt = trained_values(kind, gamma);
    double worst = 0;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      worst = std::max(worst, std::abs(learnt.q_h[i] - exact.q_h[i]) / (1 + std::abs(exact.q_h[i])));
      INFO(to_string(kind) << ", pair (s" << steps[i].from << ", go): exact Q_h " << exact.q_h[i] << ", learnt "
                           << learnt.q_h[i] << "; exact Q_r " << exact.q_r[i] << ", learnt " << learnt.q_r[i]
                           << " (tolerance 0.02 (1 + |exact|))");
      CHECK(close(learnt.q_h[i], exact.q_h[i]));
      CHECK(close(learnt.q_r[i], exact.q_r[i]));
    }
    MESSAGE(to_string(kind) << ": largest |learnt - exact| / (1 + |exact|) of Q_h " << worst);
  }
}

// The rule the trainer had before, Psi(h, h) at a terminal, gives -g instead of -1 at the safe terminal
// (maximum) and (1 + g) h for the additive: a comparison this tolerance catches.
TEST_CASE("the safe terminal pair is h itself, not Psi(h, h), and the comparison would see the difference") {
  const double gamma = 0.9;
  const PairValues maximum = exact_values(PsiKind::maximum, gamma), additive = exact_values(PsiKind::additive, gamma);
  CHECK(maximum.q_h[4] == -1.0);   // (s4, go) => end, cost 0
  CHECK(additive.q_h[4] == -1.0);
  CHECK_FALSE(close(-gamma, maximum.q_h[4]));
  CHECK_FALSE(close(-(1 + gamma), additive.q_h[4]));
}
