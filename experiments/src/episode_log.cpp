#include "gdcbf/experiments/episode_log.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numeric>

namespace gdcbf::experiments {

double LoggedEpisode::reward_return() const { return std::accumulate(rewards.begin(), rewards.end(), 0.0); }
double LoggedEpisode::cost_return() const { return std::accumulate(costs.begin(), costs.end(), 0.0); }

void LoggedEpisode::record(const envs::State& observation, const envs::State& action, const envs::StepResult& result,
                           bool length_reached) {
  observations.push_back(observation);
  actions.push_back(action);
  next_observations.push_back(result.observation);
  rewards.push_back(result.reward);
  costs.push_back(result.cost);
  constraints.push_back(result.constraint);
  terminals.push_back(result.terminal);
  timeouts.push_back(!result.terminal && (result.timeout || length_reached));
}

void LoggedEpisode::clear() {
  observations.clear(), next_observations.clear(), actions.clear();
  rewards.clear(), costs.clear(), constraints.clear();
  terminals.clear(), timeouts.clear();
}

namespace {

std::size_t floats_per_step(int observations, int actions) { return std::size_t(2 * observations + actions + 5); }

}  // namespace

EpisodeLog::EpisodeLog(std::string path, int observations, int actions, std::uint64_t keep_bytes)
    : path_(std::move(path)), observations_(observations), actions_(actions) {
  namespace fs = std::filesystem;
  std::error_code error;
  const std::uint64_t existing = fs::exists(path_) ? fs::file_size(path_, error) : 0;
  if (existing < keep_bytes)
    throw InputError(path_, "", fmt::format("the episode log has {} bytes; its checkpoint saw {}", existing, keep_bytes));
  if (fs::exists(path_)) fs::resize_file(path_, keep_bytes, error);
  if (error) throw InputError(path_, "", "cannot cut the episode log back to its checkpoint: " + error.message());
  out_.open(path_, std::ios::binary | std::ios::app);
  if (!out_) throw InputError(path_, "", "cannot open the episode log for writing");
  size_ = keep_bytes;
}

std::uint64_t EpisodeLog::append(const LoggedEpisode& e) {
  const std::uint64_t offset = size_;
  const std::uint32_t steps = std::uint32_t(e.size());
  std::vector<float> row;
  row.reserve(floats_per_step(observations_, actions_) * steps);
  for (std::size_t t = 0; t < e.size(); ++t) {
    for (double x : e.observations[t]) row.push_back(float(x));
    for (double x : e.next_observations[t]) row.push_back(float(x));
    for (double x : e.actions[t]) row.push_back(float(x));
    row.push_back(float(e.rewards[t]));
    row.push_back(float(e.costs[t]));
    row.push_back(float(e.constraints[t]));
    row.push_back(float(e.terminals[t]));
    row.push_back(float(e.timeouts[t]));
  }
  out_.write(reinterpret_cast<const char*>(&steps), sizeof steps);
  out_.write(reinterpret_cast<const char*>(row.data()), std::streamsize(row.size() * sizeof(float)));
  if (!out_) throw InputError(path_, "", "cannot append to the episode log (disk full?)");
  size_ += sizeof steps + row.size() * sizeof(float);
  return offset;
}

void EpisodeLog::sync() {
  out_.flush();
  if (!out_) throw InputError(path_, "", "cannot flush the episode log");
  if (const int status = sync_file(path_); status != 0)
    throw InputError(path_, "", fmt::format("cannot flush the episode log to the disk (errno {})", status));
}

neural::Dataset EpisodeLog::read_episode_log(const std::string& path, int observations, int actions,
                                             const std::vector<std::uint64_t>& offsets) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the episode log");
  const std::size_t width = floats_per_step(observations, actions);
  std::vector<LoggedEpisode> episodes(offsets.size());
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    std::uint32_t steps = 0;
    in.seekg(std::streamoff(offsets[k]));
    in.read(reinterpret_cast<char*>(&steps), sizeof steps);
    std::vector<float> row(width * steps);
    in.read(reinterpret_cast<char*>(row.data()), std::streamsize(row.size() * sizeof(float)));
    if (!in || steps == 0) throw InputError(path, fmt::format("byte {}", offsets[k]), "no whole episode record there");
    LoggedEpisode& e = episodes[k];
    const float* p = row.data();
    for (std::uint32_t t = 0; t < steps; ++t) {
      e.observations.push_back(Eigen::Map<const Eigen::VectorXf>(p, observations).cast<double>()), p += observations;
      e.next_observations.push_back(Eigen::Map<const Eigen::VectorXf>(p, observations).cast<double>()), p += observations;
      e.actions.push_back(Eigen::Map<const Eigen::VectorXf>(p, actions).cast<double>()), p += actions;
      e.rewards.push_back(*p++);
      e.costs.push_back(*p++);
      e.constraints.push_back(*p++);
      e.terminals.push_back(*p++ != 0);
      e.timeouts.push_back(*p++ != 0);
    }
  }
  std::vector<const LoggedEpisode*> pointers;
  for (const LoggedEpisode& e : episodes) pointers.push_back(&e);
  return episodes_dataset(pointers, observations, actions);
}

std::map<std::string, std::string> task_attributes(const std::string& spec, const envs::Task& task) {
  return {{"task", spec},
          {"task_parameters", task.parameters()},
          {"cost_limit", fmt::format("{}", task.cost_limit())},
          {"action_low", fmt::format("{}", task.action_low())},
          {"action_high", fmt::format("{}", task.action_high())},
          {"max_episode_steps", std::to_string(task.episode_length())}};
}

neural::Dataset episodes_dataset(const std::vector<const LoggedEpisode*>& episodes, int observations, int actions) {
  std::size_t n = 0;
  for (const LoggedEpisode* e : episodes) n += e->size();
  // A task states its constraint values everywhere or nowhere; only then are they worth storing.
  bool graded = n > 0;
  for (const LoggedEpisode* e : episodes)
    for (double g : e->constraints) graded = graded && std::isfinite(g);
  neural::Dataset data;
  data.observations.resize(observations, Eigen::Index(n));
  data.next_observations.resize(observations, Eigen::Index(n));
  data.actions.resize(actions, Eigen::Index(n));
  data.rewards.resize(Eigen::Index(n));
  data.costs.resize(Eigen::Index(n));
  if (graded) data.constraints.resize(Eigen::Index(n));
  Eigen::Index i = 0;
  for (const LoggedEpisode* e : episodes)
    for (std::size_t t = 0; t < e->size(); ++t, ++i) {
      data.observations.col(i) = e->observations[t].cast<float>();
      data.next_observations.col(i) = e->next_observations[t].cast<float>();
      data.actions.col(i) = e->actions[t].cast<float>();
      data.rewards(i) = float(e->rewards[t]);
      data.costs(i) = float(e->costs[t]);
      if (graded) data.constraints(i) = float(e->constraints[t]);
      data.terminals.push_back(e->terminals[t]);
      data.timeouts.push_back(e->timeouts[t]);
    }
  return data;
}

}  // namespace gdcbf::experiments
