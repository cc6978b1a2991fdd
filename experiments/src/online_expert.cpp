#include "gdcbf/experiments/online_expert.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/thread_count.hpp"
#include "gdcbf/experiments/episode_streams.hpp"
#include "gdcbf/experiments/trajectory_buffer.hpp"
#include "gdcbf/neural/checkpoint.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace gdcbf::experiments {

namespace fs = std::filesystem;
using neural::Checkpoint;
using neural::Matrix;
using neural::TrpoLagrangian;
using neural::Vector;

envs::ExpertSchedule scaled_schedule(const envs::ExpertSchedule& schedule, double budget) {
  if (!schedule.known()) throw std::invalid_argument("the task has no DSRL expert schedule");
  if (!(budget > 0 && budget <= 1)) throw std::invalid_argument(fmt::format("budget {}: it must lie in (0, 1]", budget));
  envs::ExpertSchedule s = schedule;
  s.epochs = std::max(1, int(std::lround(budget * schedule.epochs)));
  s.ramp_start = int(std::lround(budget * schedule.ramp_start));
  s.ramp_end = std::max(s.ramp_start, int(std::lround(budget * schedule.ramp_end)));
  return s;
}

neural::TrpoLagrangianOptions expert_learner_options(const envs::ExpertSchedule& schedule) {
  neural::TrpoLagrangianOptions o;
  o.hidden = {schedule.hidden, schedule.hidden};
  o.gamma = schedule.gamma;
  o.target_kl = schedule.target_kl;
  return o;
}

void run_policy_episode(envs::Task& task, const TrpoLagrangian& learner, std::uint64_t task_seed, std::uint64_t policy_seed,
                        LoggedEpisode& logged, Matrix<float>* sampled) {
  logged.clear();
  std::mt19937_64 rng(policy_seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  const Vector<float> std_dev = learner.log_std().array().exp();
  const double low = task.action_low(), high = task.action_high();
  const int length = task.episode_length();
  if (sampled) sampled->resize(task.action_size(), length);
  envs::State s = task.reset(task_seed);
  Matrix<float> observation(task.observation_size(), 1);
  for (int t = 0; t < length; ++t) {
    observation.col(0) = s.cast<float>();
    Vector<float> a = learner.mean_action(observation).col(0);
    for (Eigen::Index k = 0; k < a.size(); ++k) a(k) += std_dev(k) * normal(rng);
    // FSRL's "clip" bounding with action scaling: [-1, 1] onto [low, high].
    const envs::State executed = low + (a.cast<double>().array().max(-1.0).min(1.0) + 1.0) * (0.5 * (high - low));
    envs::StepResult r = task.step(executed);
    if (sampled) sampled->col(t) = a;
    logged.record(s, executed, r, t + 1 == length);
    const bool last = r.terminal || r.timeout || t + 1 == length;
    s = std::move(r.observation);
    if (last) break;
  }
  if (sampled) sampled->conservativeResize(Eigen::NoChange, Eigen::Index(logged.size()));
}

namespace {

// The run's state between epochs, what checkpoint.h5 holds.
struct RunState {
  int epochs_done = 0;
  std::uint64_t next_episode = 0, environment_steps = 0, offered = 0;
  std::vector<std::string> progress_rows;
  std::vector<double> logged_per_epoch;
};

const char* progress_header = "epoch,limit,multiplier,train_reward,train_cost,test_reward,test_cost,kl,environment_steps,offered,buffered,seconds";

std::string run_identity(const ExpertOptions& o, const envs::ExpertSchedule& s) {
  return fmt::format("task={} seed={} budget={} steps_per_epoch={} episodes_per_collect={} snapshots={} schedule={}->{}@{}..{}/{} "
                     "capacity={} window=R>={},C<={} logged={}+{} gamma={} hidden={} kl={}",
                     o.task, o.seed, o.budget, o.steps_per_epoch, o.episodes_per_collect, o.snapshots, s.limit_start, s.limit_end,
                     s.ramp_start, s.ramp_end, s.epochs, s.capacity, s.reward_min, s.cost_max, s.collect_in_train ? "train" : "",
                     s.test_episodes, s.gamma, s.hidden, s.target_kl) +
         (std::isfinite(o.log_std_min) ? fmt::format(" log_std_min={}", o.log_std_min) : std::string());
}

std::string join_lines(const std::vector<std::string>& rows) {
  std::string out;
  for (const std::string& r : rows) out += r + "\n";
  return out;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(line);
  return rows;
}

Eigen::VectorXd to_vector(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size())); }

// The epochs at whose start snapshot k (of `count`) is taken: evenly spread, the first at epoch 0.
int snapshot_epoch(int k, int count, int epochs) { return int((std::int64_t(k) * epochs) / count); }

}  // namespace

ExpertOutcome train_expert(const ExpertOptions& o) {
  check_thread_count(o.threads, "expert");
  const envs::TaskRegistration& registration = envs::task_registration(envs::task_name(o.task));
  const envs::ExpertSchedule schedule = scaled_schedule(o.schedule ? *o.schedule : registration.facts.expert, o.budget);
  if (o.steps_per_epoch < 1 || o.episodes_per_collect < 1 || o.snapshots < 1)
    throw std::invalid_argument("expert: steps per epoch, episodes per collect and snapshots must each be at least 1");
  const std::string identity = run_identity(o, schedule);
  fs::create_directories(o.directory);
  const std::string checkpoint_path = (fs::path(o.directory) / "checkpoint.h5").string();
  const std::string snapshots_path = (fs::path(o.directory) / "snapshots.h5").string();

  std::vector<std::unique_ptr<envs::Task>> slots;
  const int slot_count = std::max(o.episodes_per_collect, schedule.test_episodes);
  for (int k = 0; k < slot_count; ++k) slots.push_back(envs::make_task(o.task));
  envs::Task& probe = *slots.front();
  const int obs = probe.observation_size(), act = probe.action_size(), length = probe.episode_length();
  neural::TrpoLagrangianOptions learner_options = expert_learner_options(schedule);
  learner_options.log_std_min = o.log_std_min;
  TrpoLagrangian learner(obs, act, learner_options, o.episodes_per_collect * length, o.seed);
  const ReturnWindow window{schedule.reward_min, 9999, 0, schedule.cost_max};
  TrajectoryBuffer buffer(std::size_t(schedule.capacity), window, 1.5, o.seed);

  RunState run;
  run.logged_per_epoch.assign(std::size_t(schedule.epochs), 0.0);
  Checkpoint snapshots;
  std::uint64_t log_bytes = 0;
  if (fs::exists(checkpoint_path)) {
    const Checkpoint c = neural::read_checkpoint(checkpoint_path);
    if (c.text.at("identity") != identity)
      throw InputError(checkpoint_path, "", fmt::format("it belongs to another run ({}); this one is {}", c.text.at("identity"), identity));
    learner.load(c, "learner/");
    const Eigen::VectorXd& k = c.arrays.at("counters");
    run.epochs_done = int(k(0));
    run.next_episode = std::uint64_t(k(1));
    run.environment_steps = std::uint64_t(k(2));
    run.offered = std::uint64_t(k(3));
    log_bytes = std::uint64_t(k(4));
    const Eigen::VectorXd &r = c.arrays.at("buffer_reward"), &cst = c.arrays.at("buffer_cost"), &id = c.arrays.at("buffer_offset");
    std::vector<EpisodeReturns> kept;
    for (Eigen::Index i = 0; i < r.size(); ++i) kept.push_back({r(i), cst(i), std::uint64_t(id(i))});
    buffer.restore(std::move(kept), c.text.at("buffer_generator"), std::size_t(k(5)));
    run.progress_rows = split_lines(c.text.at("progress"));
    const Eigen::VectorXd& logged = c.arrays.at("logged_per_epoch");
    run.logged_per_epoch.assign(logged.data(), logged.data() + logged.size());
    if (fs::exists(snapshots_path)) snapshots = neural::read_checkpoint(snapshots_path);
  }
  EpisodeLog log((fs::path(o.directory) / "episodes.bin").string(), obs, act, log_bytes);
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();

  const std::size_t slot_total = slots.size();
  std::vector<LoggedEpisode> episodes(slot_total);
  std::vector<Matrix<float>> sampled(slot_total);
  const auto run_episodes = [&](int count, bool keep_samples) {
    const std::uint64_t first = run.next_episode;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int k = 0; k < count; ++k) {
      const EpisodeStreams streams = episode_streams(o.seed, first + std::uint64_t(k));
      run_policy_episode(*slots[std::size_t(k)], learner, streams.task_seed, streams.policy_seed, episodes[std::size_t(k)],
                         keep_samples ? &sampled[std::size_t(k)] : nullptr);
    }
    run.next_episode += std::uint64_t(count);
    for (int k = 0; k < count; ++k) run.environment_steps += episodes[std::size_t(k)].size();
  };
  const auto offer = [&](const LoggedEpisode& e, int epoch) {
    const double reward = e.reward_return(), cost = e.cost_return();
    ++run.offered;
    if (!window.admits(reward, cost)) return;
    buffer.offer({reward, cost, log.append(e)});
    run.logged_per_epoch[std::size_t(epoch)] += 1;
  };
  const auto take_snapshot = [&](int k, int epoch) {
    learner.save_policy(snapshots, fmt::format("snapshot/{}/", k));
    snapshots.arrays[fmt::format("snapshot/{}/epoch", k)] = Eigen::VectorXd::Constant(1, epoch);
  };
  const auto write_snapshots = [&] {
    snapshots.text["identity"] = identity;
    snapshots.text["task"] = o.task;
    snapshots.arrays["logged_per_epoch"] = to_vector(run.logged_per_epoch);
    snapshots.arrays["schedule"] = to_vector({schedule.limit_start, schedule.limit_end, double(schedule.ramp_start), double(schedule.ramp_end), double(schedule.epochs)});
    snapshots.arrays["seed"] = Eigen::VectorXd::Constant(1, double(o.seed));
    snapshots.arrays["buffer"] = to_vector({double(schedule.capacity), schedule.reward_min, schedule.cost_max});
    snapshots.arrays["learner"] = to_vector({double(schedule.hidden), schedule.gamma, schedule.target_kl});
    neural::write_checkpoint(snapshots, snapshots_path);
  };

  ExpertOutcome outcome;
  for (int epoch = run.epochs_done; epoch < schedule.epochs; ++epoch) {
    const auto started = std::chrono::steady_clock::now();
    for (int k = 0; k < o.snapshots; ++k)
      if (snapshot_epoch(k, o.snapshots, schedule.epochs) == epoch) take_snapshot(k, epoch);
    // DSRL's limit starts at c_start and becomes d(e) after epoch e.
    const double limit = epoch == 0 ? schedule.limit_start : schedule.limit_at(epoch - 1);
    ExpertEpoch row;
    row.epoch = epoch, row.epochs = schedule.epochs, row.limit = limit;
    int steps = 0, train_episodes = 0, updates = 0;
    while (steps < o.steps_per_epoch) {
      run_episodes(o.episodes_per_collect, true);
      neural::OnPolicyBatch batch;
      Eigen::Index n = 0;
      for (int k = 0; k < o.episodes_per_collect; ++k) n += Eigen::Index(episodes[std::size_t(k)].size());
      batch.observations.resize(obs, n), batch.next_observations.resize(obs, n), batch.actions.resize(act, n);
      batch.rewards.resize(n), batch.costs.resize(n);
      Eigen::Index i = 0;
      for (int k = 0; k < o.episodes_per_collect; ++k) {
        const LoggedEpisode& e = episodes[std::size_t(k)];
        batch.actions.middleCols(i, Eigen::Index(e.size())) = sampled[std::size_t(k)];
        for (std::size_t t = 0; t < e.size(); ++t, ++i) {
          batch.observations.col(i) = e.observations[t].cast<float>();
          batch.next_observations.col(i) = e.next_observations[t].cast<float>();
          batch.rewards(i) = float(e.rewards[t]);
          batch.costs(i) = float(e.costs[t]);
          batch.terminals.push_back(e.terminals[t]);
          batch.ends.push_back(t + 1 == e.size());
        }
        batch.episode_costs.push_back(e.cost_return());
        row.train_reward += e.reward_return();
        row.train_cost += e.cost_return();
        steps += int(e.size());
        ++train_episodes;
        if (schedule.collect_in_train) offer(e, epoch);
      }
      const neural::TrpoUpdateStatistics u = learner.update(batch, limit);
      row.multiplier = u.multiplier;
      row.kl += u.kl;
      ++updates;
    }
    row.train_reward /= train_episodes, row.train_cost /= train_episodes, row.kl /= updates;
    run_episodes(schedule.test_episodes, false);
    for (int k = 0; k < schedule.test_episodes; ++k) {
      offer(episodes[std::size_t(k)], epoch);
      row.test_reward += episodes[std::size_t(k)].reward_return() / schedule.test_episodes;
      row.test_cost += episodes[std::size_t(k)].cost_return() / schedule.test_episodes;
    }
    row.environment_steps = run.environment_steps;
    row.offered = run.offered;
    row.buffered = buffer.episodes().size();
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    run.progress_rows.push_back(fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.4g},{},{},{},{:.3f}", epoch, limit, row.multiplier,
                                            row.train_reward, row.train_cost, row.test_reward, row.test_cost, row.kl,
                                            row.environment_steps, row.offered, row.buffered, row.seconds));
    run.epochs_done = epoch + 1;
    if (run.epochs_done == schedule.epochs) take_snapshot(o.snapshots, schedule.epochs);

    // The log reaches the disk before the checkpoint that names its size.
    log.sync();
    Checkpoint c;
    learner.save(c, "learner/");
    c.text["identity"] = identity;
    c.text["task"] = o.task;
    c.text["progress"] = join_lines(run.progress_rows);
    c.text["buffer_generator"] = buffer.generator_state();
    c.arrays["counters"] = to_vector({double(run.epochs_done), double(run.next_episode), double(run.environment_steps),
                                                    double(run.offered), double(log.size()), double(buffer.thinnings())});
    std::vector<double> r, cst, id;
    for (const EpisodeReturns& e : buffer.episodes()) r.push_back(e.reward), cst.push_back(e.cost), id.push_back(double(e.id));
    c.arrays["buffer_reward"] = to_vector(r);
    c.arrays["buffer_cost"] = to_vector(cst);
    c.arrays["buffer_offset"] = to_vector(id);
    c.arrays["logged_per_epoch"] = to_vector(run.logged_per_epoch);
    write_snapshots();
    neural::write_checkpoint(c, checkpoint_path);
    write_file_atomically((fs::path(o.directory) / "progress.csv").string(),
                          [&](std::ostream& out) { out << progress_header << "\n" << join_lines(run.progress_rows); });
    outcome.last = row;
    if (o.progress && !o.progress(row)) return outcome;
  }
  outcome.finished = true;
  return outcome;
}

bool expert_run_finished(const std::string& directory) {
  const fs::path snapshots = fs::path(directory) / "snapshots.h5";
  if (!fs::exists(snapshots)) return false;
  const Checkpoint c = neural::read_checkpoint(snapshots.string());
  const auto schedule = c.arrays.find("schedule");
  if (schedule == c.arrays.end() || schedule->second.size() != 5) return false;
  for (const auto& [name, values] : c.arrays)
    if (name.starts_with("snapshot/") && name.ends_with("/epoch") && values.size() == 1 && values(0) == schedule->second(4)) return true;
  return false;
}

neural::Dataset expert_dataset(const std::string& directory) {
  const std::string checkpoint_path = (fs::path(directory) / "checkpoint.h5").string();
  if (!fs::exists(checkpoint_path)) throw InputError(directory, "", "no expert run here (no checkpoint.h5)");
  const Checkpoint c = neural::read_checkpoint(checkpoint_path);
  const std::string task = c.text.at("task");
  const std::unique_ptr<envs::Task> task_object = envs::make_task(task);
  const envs::Task& probe = *task_object;
  const Checkpoint snapshots = neural::read_checkpoint((fs::path(directory) / "snapshots.h5").string());
  const int epochs = int(snapshots.arrays.at("schedule")(4));
  if (int(c.arrays.at("counters")(0)) != epochs)
    throw InputError(checkpoint_path, "", fmt::format("the run has done {} of its {} epochs; resume it first", int(c.arrays.at("counters")(0)), epochs));
  const double cap = envs::task_registration(envs::task_name(task)).facts.cost_cap;
  const Eigen::VectorXd &cost = c.arrays.at("buffer_cost"), &offset = c.arrays.at("buffer_offset");
  std::vector<std::uint64_t> kept;
  for (Eigen::Index i = 0; i < cost.size(); ++i)
    if (!(cost(i) > cap)) kept.push_back(std::uint64_t(offset(i)));
  neural::Dataset data = EpisodeLog::read_episode_log((fs::path(directory) / "episodes.bin").string(), probe.observation_size(),
                                                      probe.action_size(), kept);
  data.source = "gdcbf expert " + task;
  data.attributes = task_attributes(task, probe);
  data.attributes.insert({{"generator", "dsrl"},
                          {"expert_run", c.text.at("identity")},
                          {"episodes", std::to_string(kept.size())},
                          {"cost_cap", fmt::format("{}", cap)}});
  return data;
}

}  // namespace gdcbf::experiments
