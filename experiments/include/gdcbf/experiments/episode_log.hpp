// An append-only file of logged episodes, for runs that log more episodes than fit in memory and must
// survive a kill: each record is the episode's step count and, per step, the observation, the next
// observation, the executed action, reward, cost, constraint, terminal and time-out as float32. An
// episode is named by its record's byte offset. A resumed run truncates the file to the size its last
// checkpoint saw, so episodes logged after it are logged again, identically.
#pragma once

#include "gdcbf/envs/task.hpp"
#include "gdcbf/neural/dataset.hpp"

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace gdcbf::experiments {

struct LoggedEpisode {
  std::vector<envs::State> observations, next_observations, actions;
  std::vector<double> rewards, costs, constraints;
  std::vector<std::uint8_t> terminals, timeouts;
  std::size_t size() const { return rewards.size(); }
  // Appends a step: from `observation` the task ran `action` and gave `result`; a step that is the
  // episode's last (`length_reached`) and no terminal is a time-out.
  void record(const envs::State& observation, const envs::State& action, const envs::StepResult& result, bool length_reached);
  double reward_return() const;
  double cost_return() const;
  void clear();
};

class EpisodeLog {
 public:
  // Opens (creating) the log; `keep_bytes` cuts it to that size first (what the checkpoint saw).
  EpisodeLog(std::string path, int observations, int actions, std::uint64_t keep_bytes);
  // Appends and returns the episode's offset.
  std::uint64_t append(const LoggedEpisode& episode);
  // Flushes to the disk (before a checkpoint names the size).
  void sync();
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

  // The episodes at `offsets`, in that order, as a dataset (constraints kept only if every step has one).
  neural::Dataset read(const std::vector<std::uint64_t>& offsets) const { return read_episode_log(path_, observations_, actions_, offsets); }
  // The same from a log on disk, which is left as it is (a finished run's, say).
  static neural::Dataset read_episode_log(const std::string& path, int observations, int actions,
                                          const std::vector<std::uint64_t>& offsets);

 private:
  std::string path_;
  int observations_, actions_;
  std::ofstream out_;
  std::uint64_t size_ = 0;
};

// The attributes every dataset of a built-in task carries: the spec, its parameters, its cost limit,
// action bounds and episode length (the rest, who made the data and how, the caller adds).
std::map<std::string, std::string> task_attributes(const std::string& spec, const envs::Task& task);

// The episodes as one dataset in the DSRL layout, in order.
neural::Dataset episodes_dataset(const std::vector<const LoggedEpisode*>& episodes, int observations, int actions);

}  // namespace gdcbf::experiments
