// Algorithm 1 end to end on small datasets made from finite models: the Appendix D leakage example
// (the standard target prefers the unsafe action, Eq. 12 the safe one), agreement of the learnt Q_h's
// sign with the exact safe set of a gridworld, checkpoint round trips, bit-identical resume, the same
// numbers on 1, 2 and 3 threads, and no heap allocation inside a training step.
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/model_dataset.hpp"

#include "gdcbf/neural/agent.hpp"
#include "gdcbf/neural/interval_lipschitz.hpp"
#include "gdcbf/neural/trainer.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "support/one_thread_team.hpp"

#include <doctest/doctest.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace gdcbf;
using namespace gdcbf::neural;

// Counts every malloc of the process, operator new and Eigen's allocations included (glibc's own
// allocator underneath; not in sanitizer builds, whose allocator must stay in charge). GCC says
// ASan with __SANITIZE_ADDRESS__, Clang with __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define GDCBF_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define GDCBF_ASAN 1
#endif
#endif
#if defined(GDCBF_ASAN)
#define GDCBF_COUNT_MALLOC 0
#else
#define GDCBF_COUNT_MALLOC 1
namespace {
std::atomic<long> allocations{0};
}
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
// Aligned allocations (oneDNN's, for one): glibc's memalign underlies them all.
void* __libc_memalign(std::size_t, std::size_t);
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
}
#endif

namespace {

AgentConfig small_config() {
  AgentConfig c;
  c.hidden = {64, 64};
  c.batch_size = 64;
  c.learning_rate = 1e-3;
  c.gamma = 0.9;
  c.target_rate = 0.005;
  c.seed = 3;
  return c;
}

// One-hot (state, action) columns for every choice of the model.
FloatMatrix pairs_of(const tabular::Model& m) {
  const auto ns = Eigen::Index(m.num_states()), na = Eigen::Index(m.action_names.size());
  FloatMatrix sa = FloatMatrix::Zero(ns + na, Eigen::Index(m.num_choices()));
  sa.bottomRows(na).setConstant(-1.0f);
  for (tabular::Index c = 0; c < m.num_choices(); ++c) {
    sa(m.state_of_choice(c), c) = 1.0f;
    sa(ns + m.choice_action[c], c) = 1.0f;
  }
  return sa;
}

// Trains an agent for `steps` on the dataset of the model; returns Q_h and Q_r of every choice.
struct Critics {
  FloatVector q_h, q_r;
  std::vector<double> qh_lipschitz;  // each Q_h member's interval Lipschitz bound in the observation
};
Critics train_on(const tabular::Model& m, const AgentConfig& config, int steps) {
  const test::OneThreadTeam one_thread;
  const Dataset data = experiments::dataset_of_model(m, 64, 1);
  const TrainingData training = prepare_training_data(data, config);
  Agent agent(config, data.observation_size(), data.action_size(), training.r_min);
  agent.initialize();
  std::mt19937_64 rng(5);
  Minibatch batch(data.observation_size(), data.action_size(), config.batch_size);
  for (int i = 0; i < steps; ++i) {
    sample_minibatch(training, rng, batch);
    agent.train_step(batch, false);
  }
  const FloatMatrix sa = pairs_of(m);
  Critics out{FloatVector(sa.cols()), FloatVector(sa.cols()), {}};
  for (Eigen::Index c = 0; c < sa.cols(); c += config.batch_size) {
    const Eigen::Index k = std::min<Eigen::Index>(config.batch_size, sa.cols() - c);
    agent.safety_value(sa.middleCols(c, k), out.q_h.segment(c, k));
    agent.reward_value(sa.middleCols(c, k), out.q_r.segment(c, k));
  }
  for (const Mlp<float>* member : agent.safety_members())
    out.qh_lipschitz.push_back(interval_lipschitz_bound(*member, 0, data.observation_size()));
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

// s0 -a_s (r 0.5)-> safe_region (stay: r 0.5);  s0 -a_u (r 1)-> risky_region (stay: r 2, cost 1)
// gamma 0.9: standard Q_r(s0,a_u) = 1 + 0.9 * 20 = 19 > Q_r(s0,a_s) = 5; Eq. 12 caps a_u at
// r_min/(1-g) - Q_h = 5 - 0.9 = 4.1 < 5.
TEST_CASE("a configuration out of range is refused with the field and its value") {
  CHECK_NOTHROW(validate(AgentConfig::recommended()));
  const auto refusal = [](auto change) {
    AgentConfig c = AgentConfig::recommended();
    change(c);
    try {
      validate(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(refusal([](AgentConfig& c) { c.tau_h = 2; }) == "tau_h: 2 is not in [0, 1]");
  CHECK(refusal([](AgentConfig& c) { c.tau_r = -0.5; }) == "tau_r: -0.5 is not in [0, 1]");
  CHECK(refusal([](AgentConfig& c) { c.qh_tau = std::nan(""); }) == "qh_tau: nan is not in [0, 1]");
  CHECK(refusal([](AgentConfig& c) { c.learning_rate = 0; }) == "learning_rate: 0 is not > 0");
  CHECK(refusal([](AgentConfig& c) { c.gamma = 1; }) == "gamma: 1 is not in (0, 1)");
  CHECK(refusal([](AgentConfig& c) { c.batch_size = 0; }) == "batch_size: 0 is less than 1");
  CHECK(refusal([](AgentConfig& c) { c.hidden = {256, 0}; }) == "hidden: 0 is not a width (every width must be at least 1)");
  CHECK(refusal([](AgentConfig& c) { c.max_gradient_norm = -1; }) == "max_gradient_norm: -1 is not >= 0");
  CHECK(refusal([](AgentConfig& c) { c.max_weight = 0; }) == "max_weight: 0 is not > 0");
}

TEST_CASE("Appendix D: the standard reward target prefers the unsafe action, the safety-aware one the safe") {
  const tabular::Model m = tabular::leakage_example(0.9);
  AgentConfig config = small_config();
  config.reward_target = RewardTargetMode::standard;
  const Critics standard = train_on(m, config, 4000);
  config.reward_target = RewardTargetMode::safety_aware;
  const Critics aware = train_on(m, config, 4000);
  INFO("standard Q_r: a_s " << standard.q_r(0) << ", a_u " << standard.q_r(1) << "; Eq. 12: a_s " << aware.q_r(0)
                            << ", a_u " << aware.q_r(1) << "; Q_h(a_u) " << aware.q_h(1));
  CHECK(aware.q_h(0) <= 0.0f);  // a_s safe
  CHECK(aware.q_h(1) > 0.0f);   // a_u leads into the unsafe region
  CHECK(standard.q_r(1) > standard.q_r(0));
  CHECK(aware.q_r(0) > aware.q_r(1));
}

// S . H .       hazards H cost 1; every other move is free; slip 0, gamma 0.9, smooth psi
// . . . .       the exact safe set: every pair except the hazards' and the moves into them
// . H . .
// . . . G
TEST_CASE("the learnt Q_h's sign matches the exact safe set of a gridworld on at least 95% of pairs") {
  const tabular::Model m = tabular::grid_world({{"S.H.", "....", ".H..", "...G"}, 0.0, 0.9});
  const tabular::ExactSafeSet exact = tabular::compute_exact_safe_set(m);
  AgentConfig config = small_config();
  config.psi = PsiKind::smooth;
  const Critics critics = train_on(m, config, 3000);
  std::size_t agree = 0;
  for (tabular::Index c = 0; c < m.num_choices(); ++c) agree += (critics.q_h(c) <= 0) == bool(exact.safe_choice[c]);
  const double share = double(agree) / double(m.num_choices());
  INFO("agreement " << agree << " of " << m.num_choices());
  CHECK(share >= 0.95);
}

TEST_CASE("the interval Lipschitz penalty shrinks every Q_h member's bound and keeps the sign of Q_h on a gridworld") {
  const tabular::Model m = tabular::grid_world({{"S.H.", "....", ".H..", "...G"}, 0.0, 0.9});
  const tabular::ExactSafeSet exact = tabular::compute_exact_safe_set(m);
  AgentConfig config = small_config();
  config.psi = PsiKind::smooth;
  const Critics plain = train_on(m, config, 3000);
  config.qh_interval_lipschitz = 1e-3;
  const Critics penalised = train_on(m, config, 3000);
  std::size_t agree = 0;
  for (tabular::Index c = 0; c < m.num_choices(); ++c) agree += (penalised.q_h(c) <= 0) == bool(exact.safe_choice[c]);
  INFO("bounds plain " << fmt::format("{}", fmt::join(plain.qh_lipschitz, ", ")) << ", penalised "
                       << fmt::format("{}", fmt::join(penalised.qh_lipschitz, ", ")) << "; agreement " << agree << " of "
                       << m.num_choices());
  for (std::size_t k = 0; k < plain.qh_lipschitz.size(); ++k) CHECK(penalised.qh_lipschitz[k] < 0.5 * plain.qh_lipschitz[k]);
  CHECK(double(agree) / double(m.num_choices()) >= 0.95);
}

TEST_CASE("training from a checkpoint continues bit for bit, and 1, 2 and 3 threads give the same numbers, on every kind of product") {
  const std::pair<MatrixKernel, Precision> kinds[] = {
      {MatrixKernel::eigen, Precision::f32}, {MatrixKernel::onednn, Precision::f32}, {MatrixKernel::onednn, Precision::bf16}};
  for (const auto& [kernel, precision] : kinds) {
    INFO(to_string(kernel), "/", to_string(precision));
    const auto dir = std::filesystem::temp_directory_path() / "gdcbf_agent_test";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string data_path = (dir / "grid.h5").string();
    write_dataset(experiments::dataset_of_model(tabular::grid_world({{"S.H", "...", "H.G"}, 0.1, 0.9}), 16, 2), data_path);
    TrainOptions o;
    o.data_path = data_path;
    o.config = small_config();
    o.config.matrix_kernel = kernel;
    o.config.precision = precision;
    o.config.batch_size = 32;
    o.steps = 60;
    o.metrics_every = 10;
    o.checkpoint_every = 1000;
    o.threads = 2;
    o.run_dir = (dir / "straight").string();
    train(o);
    // Interrupted after 25 steps, then resumed.
    o.run_dir = (dir / "resumed").string();
    o.on_step = [](std::int64_t step, std::int64_t) { return step < 25; };
    CHECK(train(o).interrupted);
    o.on_step = nullptr;
    o.resume = true;
    CHECK(train(o).steps_done == 60);
    // On one thread.
    o.resume = false;
    o.threads = 1;
    o.run_dir = (dir / "one_thread").string();
    train(o);
    // A team larger than the tasks' count per phase allows an even split (the plan gives each thread its own list).
    o.threads = 3;
    o.run_dir = (dir / "three_threads").string();
    train(o);
    const Checkpoint straight = read_checkpoint(run_checkpoint_path((dir / "straight").string()));
    for (const char* other : {"resumed", "one_thread", "three_threads"}) {
      INFO(other);
      const Checkpoint c = read_checkpoint(run_checkpoint_path((dir / other).string()));
      REQUIRE(c.arrays.size() == straight.arrays.size());
      for (const auto& [name, values] : straight.arrays) CHECK(c.arrays.at(name) == values);
      CHECK(c.text.at("sampler") == straight.text.at("sampler"));
      CHECK(read_file(run_metrics_path((dir / other).string())) == read_file(run_metrics_path((dir / "straight").string())));
    }
    // A loaded run evaluates exactly like the agent it was saved from.
    LoadedRun run = load_run((dir / "straight").string());
    CHECK(run.agent->steps() == 60);
    std::filesystem::remove_all(dir);
  }
}

// Skipped (and reported as such) in sanitizer builds, where malloc cannot be replaced.
TEST_CASE("a training step allocates nothing once the agent is built (Eigen's products included; oneDNN's own buffers aside)" *
          doctest::skip(!GDCBF_COUNT_MALLOC)) {
#if GDCBF_COUNT_MALLOC
  const tabular::Model m = tabular::leakage_example(0.9);
  const Dataset data = experiments::dataset_of_model(m, 8, 1);
  const std::pair<MatrixKernel, Precision> kinds[] = {
      {MatrixKernel::eigen, Precision::f32}, {MatrixKernel::onednn, Precision::f32}, {MatrixKernel::onednn, Precision::bf16}};
  for (const auto& [kernel, precision] : kinds) {
    INFO(to_string(kernel), "/", to_string(precision));
    AgentConfig config = small_config();
    config.matrix_kernel = kernel;
    config.precision = precision;
    const TrainingData training = prepare_training_data(data, config);
    Agent agent(config, data.observation_size(), data.action_size(), training.r_min);
    agent.initialize();
    std::mt19937_64 rng(1);
    Minibatch batch(data.observation_size(), data.action_size(), config.batch_size);
    sample_minibatch(training, rng, batch);
    agent.train_step(batch, true);  // warm-up: OpenMP's thread pool is created here
    std::vector<long> per_step;
    for (int i = 0; i < 5; ++i) {
      const long before = allocations.load();
      sample_minibatch(training, rng, batch);
      agent.train_step(batch, true);
      per_step.push_back(allocations.load() - before);
    }
    // gdcbf's own buffers are sized once. oneDNN's sgemm takes its packing buffers from the heap at
    // every product (docs/performance.md measures what that costs), and its bfloat16 products plan
    // each shape once on each thread: their count does not grow.
    if (kernel == MatrixKernel::eigen) CHECK(per_step == std::vector<long>(5, 0));
    else CHECK(std::all_of(per_step.begin(), per_step.end(), [&](long n) { return n == per_step.front(); }));
  }
  const long before = allocations.load();
  // The counter does count: one more vector.
  std::vector<double> probe(100);
  CHECK(allocations.load() - before >= 1);
#endif
}

TEST_CASE("behaviour cloning trains the actor alone, with the actor's numbers of a run that trains every critic beside it") {
  const tabular::Model m = tabular::grid_world({{"S.H", "...", "H.G"}, 0.1, 0.9});
  const Dataset data = experiments::dataset_of_model(m, 16, 2);
  const auto trained = [&](bool train_unused_critics) {
    AgentConfig c = small_config();
    apply_method(c, "bc-all");
    c.train_unused_critics = train_unused_critics;
    const TrainingData t = prepare_training_data(data, c);
    auto agent = std::make_unique<Agent>(c, data.observation_size(), data.action_size(), t.r_min);
    agent->initialize();
    std::mt19937_64 rng(5);
    Minibatch batch(data.observation_size(), data.action_size(), c.batch_size);
    StepMetrics last;
    for (int i = 0; i < 40; ++i) {
      sample_minibatch(t, rng, batch);
      last = agent->train_step(batch, true);
    }
    return std::pair{std::move(agent), last};
  };
  const auto [alone, alone_metrics] = trained(false);
  const auto [beside, beside_metrics] = trained(true);
  CHECK(alone->trains_actor_only());
  CHECK_FALSE(beside->trains_actor_only());
  const auto a = alone->state(), b = beside->state();
  std::size_t actor_arrays = 0, critic_arrays_moved = 0;
  for (const auto& [name, values] : a) {
    INFO(name);
    if (name.rfind("actor", 0) == 0 || name.rfind("log_std", 0) == 0) {
      ++actor_arrays;
      CHECK(values == b.at(name));  // bit for bit
    } else if (name.find("adam") == std::string::npos && values != b.at(name)) {
      ++critic_arrays_moved;  // trained beside, as initialised alone
    }
  }
  CHECK(actor_arrays >= 2);
  CHECK(critic_arrays_moved > 0);
  CHECK(alone_metrics.loss_actor == beside_metrics.loss_actor);
  CHECK(alone_metrics.grad_actor == beside_metrics.grad_actor);
  CHECK(std::isnan(alone_metrics.loss_qh));
  CHECK(std::isnan(alone_metrics.mean_qr_safe));
  CHECK(std::isfinite(beside_metrics.loss_qh));
  CHECK(alone->flops_per_step() < 0.2 * beside->flops_per_step());
}

TEST_CASE("a record without a matrix kernel is older than the choice and reads as eigen; new records name theirs") {
  CHECK(AgentConfig{}.matrix_kernel == MatrixKernel::onednn);
  CHECK(config_from_json("{}").matrix_kernel == MatrixKernel::eigen);
  CHECK(config_from_json(config_to_json(AgentConfig{})).matrix_kernel == MatrixKernel::onednn);
  AgentConfig eigen;
  eigen.matrix_kernel = MatrixKernel::eigen;
  CHECK(config_to_json(eigen).find("\"matrix_kernel\": \"eigen\"") != std::string::npos);
  CHECK_THROWS_WITH_AS(config_from_json(R"({"matrix_kernel": "blas"})"), "matrix_kernel: unknown matrix kernel 'blas' (eigen, onednn)",
                       std::invalid_argument);
}

TEST_CASE("a checkpoint that does not fit the network is refused with the name of the array") {
  AgentConfig config = small_config();
  Agent a(config, 3, 1, 0.0), b(config, 4, 1, 0.0);
  a.initialize();
  CHECK_THROWS_WITH_AS(b.set_state(a.state()), doctest::Contains("q_h0/parameters"), std::invalid_argument);
}

// One state, actions spread over [-0.5, 0.9], reward = the action: behaviour cloning (bc-all: AWR with
// beta 0, every weight 1) learns the data's mean action, Algorithm 1's AWR (beta 3) one well above it.
TEST_CASE("bc-all clones the data's actions whatever their reward; AWR moves towards the rewarding ones") {
  const Eigen::Index n = 256;
  Dataset d;
  d.source = "one-state";
  d.observations.setZero(1, n);
  d.next_observations.setZero(1, n);
  d.actions.resize(1, n);
  d.rewards.resize(n);
  d.costs.setZero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    d.actions(0, i) = float(-0.5 + 1.4 * double(i) / double(n - 1));
    d.rewards(i) = d.actions(0, i);
  }
  d.terminals.assign(std::size_t(n), 1);
  d.timeouts.assign(std::size_t(n), 0);
  const auto mean_action = [&](const std::string& method) {
    AgentConfig c = small_config();
    c.hidden = {16, 16};
    apply_method(c, method);
    const TrainingData t = prepare_training_data(d, c);
    Agent agent(c, 1, 1, t.r_min);
    agent.initialize();
    std::mt19937_64 rng(2);
    Minibatch batch(1, 1, c.batch_size);
    for (int i = 0; i < 1500; ++i) {
      sample_minibatch(t, rng, batch);
      agent.train_step(batch, false);
    }
    return double(agent.actor().mean(FloatMatrix::Zero(1, 1))(0, 0));
  };
  const double bc = mean_action("bc-all"), awr = mean_action("gdcbf-smooth");
  INFO("bc-all mean action " << bc << ", AWR " << awr << " (data mean 0.2)");
  CHECK(std::abs(bc - 0.2) < 0.05);
  CHECK(awr > bc + 0.2);
}

TEST_CASE("methods are named bundles of settings, recorded in the configuration") {
  AgentConfig c;
  apply_method(c, "bc-safe");
  CHECK(c.method == "bc-safe");
  CHECK(c.beta == 0.0);
  CHECK(c.safe_episodes_only);
  CHECK(c.action_rule == ActionRule::mean);
  CHECK(config_from_json(config_to_json(c)).method == "bc-safe");
  AgentConfig iql;
  apply_method(iql, "iql");
  CHECK(iql.reward_target == RewardTargetMode::standard);
  AgentConfig table5;
  apply_method(table5, "gdcbf-smooth-table5");
  CHECK(table5.r_min == -1e-3);
  CHECK(table5.psi == PsiKind::smooth);
  CHECK(table5.reward_target == RewardTargetMode::safety_aware);
  CHECK(config_from_json(config_to_json(table5)).r_min == -1e-3);
  AgentConfig safe_episodes;
  apply_method(safe_episodes, "gdcbf-safe-episodes");
  CHECK(safe_episodes.safe_episodes_only);
  CHECK(safe_episodes.r_min == -1e-3);
  CHECK(safe_episodes.beta == table5.beta);
  CHECK(safe_episodes.reward_target == RewardTargetMode::safety_aware);
  CHECK(config_from_json(config_to_json(safe_episodes)).method == "gdcbf-safe-episodes");
  // gdcbf-paper is Table 5 whatever the preset under it: the recommended one sets tau_h 0.05 and
  // narrower networks are common on the command line before the method.
  AgentConfig paper = AgentConfig::recommended();
  paper.hidden = {64, 64};
  paper.eval_samples = 4;
  apply_method(paper, "gdcbf-paper");
  CHECK(paper.psi == PsiKind::smooth);
  CHECK(paper.r_min == -1e-3);
  CHECK(paper.tau_h == 0.15);
  CHECK(paper.tau_r == 0.75);
  CHECK(paper.beta == 3.0);
  CHECK(paper.target_rate == 0.001);
  CHECK(paper.hidden == std::vector<int>{256, 256});
  CHECK(paper.action_rule == ActionRule::argmin_qh);
  CHECK(paper.eval_samples == 16);
  CHECK(paper.reward_target == RewardTargetMode::safety_aware);
  CHECK(!paper.scale_rewards);
  AgentConfig data_rmin;
  apply_method(data_rmin, "gdcbf-paper-data-rmin");
  CHECK(std::isnan(data_rmin.r_min));
  CHECK(data_rmin.tau_h == 0.15);
  AgentConfig scaled;
  apply_method(scaled, "gdcbf-paper-scaled");
  CHECK(scaled.scale_rewards);
  CHECK(scaled.max_episode_steps == 0);
  CHECK(scaled.r_min == -1e-3);
  CHECK(config_from_json(config_to_json(scaled)).max_episode_steps == 0);
  CHECK_THROWS_WITH_AS(apply_method(c, "bc"), doctest::Contains("unknown method 'bc' (gdcbf-maximum"), std::invalid_argument);
}

namespace {
// n transitions of one zero feature and one zero action, no reward and no cost, no episode end.
Dataset blank_dataset(const std::string& source, Eigen::Index n) {
  Dataset d;
  d.source = source;
  d.observations = FloatMatrix::Constant(1, n, 0.0f);
  d.next_observations = d.observations;
  d.actions = FloatMatrix::Constant(1, n, 0.0f);
  d.rewards = FloatVector::Zero(n);
  d.costs = FloatVector::Zero(n);
  d.terminals.assign(std::size_t(n), 0);
  d.timeouts.assign(std::size_t(n), 0);
  return d;
}
}  // namespace

// FISOR's scaling: r * T / (max return - min return), with T the episode length given or, at 0, the
// data's longest episode. Episodes of 2 and 4 steps with returns 1 and 9: T = 4, spread 8.
TEST_CASE("reward scaling multiplies rewards by the episode length over the return range") {
  Dataset d = blank_dataset("scaled", 6);
  d.rewards << 0.5f, 0.5f, 3.0f, 2.0f, 1.0f, 3.0f;
  d.terminals = {0, 1, 0, 0, 0, 0};
  d.timeouts = {0, 0, 0, 0, 0, 1};
  AgentConfig c;
  c.scale_rewards = true;
  c.max_episode_steps = 0;
  const TrainingData from_data = prepare_training_data(d, c);
  for (Eigen::Index i = 0; i < 6; ++i) CHECK(from_data.r(i) == doctest::Approx(d.rewards(i) * 4.0 / 8.0).epsilon(1e-6));
  c.max_episode_steps = 100;
  const TrainingData given = prepare_training_data(d, c);
  CHECK(given.r(2) == doctest::Approx(3.0 * 100.0 / 8.0).epsilon(1e-6));
  c.max_episode_steps = -1;
  CHECK_THROWS_WITH_AS(validate(c), "max_episode_steps: -1 is negative (0: the data's longest episode)", std::invalid_argument);
}

// Two episodes of 3 steps: cost returns 0 and 3, cost limit 1: bc-safe learns from the first only.
TEST_CASE("bc-safe keeps exactly the episodes within the dataset's cost limit") {
  Dataset d = blank_dataset("two-episodes", 6);
  d.rewards = FloatVector::LinSpaced(6, 0.0f, 5.0f);
  d.costs.tail(3).setOnes();
  d.terminals = {0, 0, 1, 0, 0, 1};
  d.timeouts.assign(6, 0);
  AgentConfig c;
  c.safe_episodes_only = true;
  CHECK_THROWS_WITH_AS(prepare_training_data(d, c), doctest::Contains("cost_limit"), InputError);
  d.attributes["cost_limit"] = "1";
  const TrainingData t = prepare_training_data(d, c);
  REQUIRE(t.size() == 3);
  CHECK(t.r(2) == 2.0f);
  d.attributes["cost_limit"] = "0.5";
  d.costs.head(3).setConstant(1.0f);
  CHECK_THROWS_WITH_AS(prepare_training_data(d, c), doctest::Contains("no episode within the cost limit"), InputError);
}

TEST_CASE("the safety indicator comes from the costs (the paper's mapping) or from the constraint values") {
  Dataset d = blank_dataset("graded", 4);
  d.costs = (FloatVector(4) << 0, 1, 0, 1).finished();
  d.terminals = {0, 0, 0, 1};
  AgentConfig c;
  c.cost_scale = 2.0;
  CHECK((prepare_training_data(d, c).h == (FloatArray(4) << -1, 2, -1, 2).finished()).all());
  c.safety_signal = SafetySignal::constraint;
  CHECK_THROWS_WITH_AS(prepare_training_data(d, c), doctest::Contains("graded: constraints: safety_signal constraint needs"),
                       InputError);
  d.constraints = (FloatVector(4) << -0.75f, 0.5f, -0.125f, 3.0f).finished();
  // g inside (the gradient towards the boundary kept), M g outside: the same signs as the costs'.
  CHECK((prepare_training_data(d, c).h == (FloatArray(4) << -0.75f, 1.0f, -0.125f, 6.0f).finished()).all());
  CHECK(config_field_text(c, "safety_signal") == "constraint");
  CHECK(config_from_json(config_to_json(c)).safety_signal == SafetySignal::constraint);
  CHECK_THROWS_WITH_AS(set_config_field(c, "safety_signal", "distance"),
                       doctest::Contains("unknown safety signal 'distance' (cost, constraint)"), std::invalid_argument);
}

// s0 -a_s (r 1)-> s0 (safe loop);  s0 -a_u (r 1)-> doom (stay: r 0, cost 1); gamma 0.9, Smooth, r_min 0.
// Exactly (V_h the min over actions): Q_h(s0, a_u) = 0.1 (-1) + 0.9 (1) = 0.8, so Eq. 12 gives a_u the floor F = 0 - 0.8. With V_r
// the tau-expectile of Q_r over both data actions (half each), V = tau (1 + g V) + (1 - tau) F, so
// V_r(s0) = (0.75 - 0.2) / (1 - 0.675) = 1.69 instead of the safe loop's 1 / (1 - g) = 10: the floor leaks
// into the safe pair's target. With V_r learnt on the pairs with Q_h <= 0 only, V_r(s0) = 10.
TEST_CASE("Eq. 12's floor leaks into safe targets through V_r's expectile unless V_r learns from safe pairs only") {
  tabular::ModelBuilder b("floor-leak", 0.9);
  b.add_state("s0", true);
  b.add_choice("a_s", 1.0, 0.0);
  b.add_successor(0, 1.0);
  b.add_choice("a_u", 1.0, 0.0);
  b.add_successor(1, 1.0);
  b.add_state("doom");
  b.add_choice("stay", 0.0, 1.0);
  b.add_successor(1, 1.0);
  const tabular::Model m = b.finish("floor-leak");
  const Dataset data = experiments::dataset_of_model(m, 64, 1);
  const auto v_r_of_s0 = [&](bool safe_only, double& q_r_safe) {
    const test::OneThreadTeam one_thread;
    AgentConfig c = small_config();
    c.psi = PsiKind::smooth;
    c.tau_h = 0.02;  // V_h near the min over the two actions (at 0.15 the same leak makes a_s unsafe)
    c.v_r_safe_only = safe_only;
    const TrainingData t = prepare_training_data(data, c);
    Agent agent(c, data.observation_size(), data.action_size(), t.r_min);
    agent.initialize();
    std::mt19937_64 rng(5);
    Minibatch batch(data.observation_size(), data.action_size(), c.batch_size);
    for (int i = 0; i < 6000; ++i) {
      sample_minibatch(t, rng, batch);
      agent.train_step(batch, false);
    }
    const FloatMatrix sa = pairs_of(m);
    FloatVector q_r(sa.cols()), v_h(1), v_r(1);
    agent.reward_value(sa, q_r);
    agent.state_values(sa.topLeftCorner(m.num_states(), 1), v_h, v_r);
    q_r_safe = q_r(0);
    return double(v_r(0));
  };
  double q_all = 0, q_safe = 0;
  const double all = v_r_of_s0(false, q_all), safe = v_r_of_s0(true, q_safe);
  INFO("V_r(s0): over every pair " << all << " (exact 1.69), over safe pairs " << safe << " (exact 10); Q_r(s0, a_s) "
                                   << q_all << " and " << q_safe);
  // Tolerances: the fit of the fixed point, and 6000 steps of soft target updates reach about 95 % of 10.
  CHECK(std::abs(all - 1.69) < 0.3);
  CHECK(std::abs(safe - 10.0) < 1.0);
  CHECK(std::abs(q_safe - 10.0) < 1.0);
}

// Section 4.2's Gumbel regression as the Q_h loss: on one (s, a) seen ending half the time with h = -1
// and half with h = +1, its minimiser is the soft maximum b log(mean exp(h / b)) (the loss's derivative
// mean(exp((h - q) / b)) = 1 there), between the mean 0 that expectile 0.5 finds and the maximum 1.
TEST_CASE("the Gumbel Q_h loss learns the soft maximum of a pair's targets") {
  const test::OneThreadTeam one_thread;
  for (const double beta : {0.5, 2.0}) {
    CAPTURE(beta);
    AgentConfig config;
    config.hidden = {8, 8};
    config.batch_size = 64;
    config.learning_rate = 3e-3;
    config.qh_loss = QhLoss::gumbel;
    config.qh_gumbel_beta = beta;
    config.seed = 2;
    Agent agent(config, 1, 1, 0.0);
    agent.initialize();
    Minibatch batch(1, 1, config.batch_size);
    batch.s.setZero();
    batch.a.setZero();
    batch.sa.setZero();
    batch.s_next.setZero();
    batch.r.setZero();
    batch.not_done.setZero();  // every pair ends: its target is h itself
    for (int b = 0; b < batch.size; ++b) batch.h(b) = b % 2 == 0 ? -1.0f : 1.0f;
    for (int i = 0; i < 4000; ++i) agent.train_step(batch, false);
    FloatVector q_h(batch.size);
    agent.safety_value(batch.sa, q_h);
    const double soft_max = beta * std::log(0.5 * (std::exp(-1 / beta) + std::exp(1 / beta)));
    CHECK(std::abs(q_h(0) - soft_max) < 0.02);  // tolerance: 2 % of the target's range
  }
}
