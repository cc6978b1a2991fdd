// DSRL's data-collecting expert, run online on a built-in task (`gdcbf expert`, and `gdcbf collect
// --generator dsrl --train`): TRPO-Lagrangian (neural/trpo_lagrangian.hpp) trained while the cost limit
// follows the task's schedule (envs/task_registry.hpp's ExpertSchedule), every logged stochastic
// episode offered to DSRL's trajectory buffer (trajectory_buffer.hpp) as training goes.
//
// An epoch is collects of `episodes_per_collect` whole episodes, one update each, until at least
// `steps_per_epoch` steps; then the schedule's test episodes. Training episodes are logged where DSRL's
// script logged them (collect_in_train), test episodes always. The run lives in a directory:
//   checkpoint.h5   learner, multiplier, epoch, episode counter, buffer (rewritten atomically each epoch)
//   episodes.bin    every admitted episode (episode_log.hpp), cut back to the checkpoint on resume
//   progress.csv    one row per epoch: limit, multiplier, training and test returns and costs
//   snapshots.h5    the policy at `snapshots` epochs along the schedule, what `--generator dsrl` replays
// A killed run resumes from its last epoch with the same numbers as one never stopped.
#pragma once

#include "gdcbf/envs/task_registry.hpp"
#include "gdcbf/experiments/episode_log.hpp"
#include "gdcbf/neural/dataset.hpp"
#include "gdcbf/neural/trpo_lagrangian.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>

namespace gdcbf::experiments {

// The schedule with its epochs (and the ramp's ends) scaled by `budget` (1: DSRL's own), at least one
// epoch; throws std::invalid_argument for a budget outside (0, 1] or a schedule DSRL has not.
envs::ExpertSchedule scaled_schedule(const envs::ExpertSchedule& schedule, double budget);

// The learner's settings of DSRL's expert for the schedule: discount, widths, target KL; the rest are
// the DSRL script's (dsrl-data.md section 1.2).
neural::TrpoLagrangianOptions expert_learner_options(const envs::ExpertSchedule& schedule);

struct ExpertEpoch {
  int epoch = 0, epochs = 0;
  double limit = 0, multiplier = 0;
  double train_reward = 0, train_cost = 0;  // mean over the epoch's training episodes
  double test_reward = 0, test_cost = 0;    // mean over its test episodes
  double kl = 0;
  std::uint64_t environment_steps = 0;      // since the run began
  std::size_t offered = 0, buffered = 0;    // episodes offered to the buffer so far, and kept now
  double seconds = 0;                       // of this epoch
};

struct ExpertOptions {
  std::string task;
  std::string directory;
  std::uint64_t seed = 10;  // DSRL's
  double budget = 1.0;      // share of DSRL's epochs
  int steps_per_epoch = 10000, episodes_per_collect = 10;
  int snapshots = 20;
  double log_std_min = -std::numeric_limits<double>::infinity();  // neural::TrpoLagrangianOptions
  // Instead of the task's registered schedule (tests, and tasks DSRL has none for), scaled by `budget` too.
  std::optional<envs::ExpertSchedule> schedule;
  int threads = 1;  // episodes of a collect run in parallel; the numbers do not depend on it
  // Called after every epoch's checkpoint; false stops the run there (it resumes later).
  std::function<bool(const ExpertEpoch&)> progress;
};

struct ExpertOutcome {
  bool finished = false;  // all epochs done (false: stopped by progress)
  ExpertEpoch last;
};

ExpertOutcome train_expert(const ExpertOptions& options);
// Whether `directory` holds a run whose snapshots reach its last epoch.
bool expert_run_finished(const std::string& directory);

// The buffer's episodes at the end of a finished run, as the task's DSRL-style dataset (the cost cap
// applied); throws InputError if the run is missing or unfinished.
neural::Dataset expert_dataset(const std::string& directory);

// One stochastic episode of a Gaussian policy (mean from the learner, its log std) on `task`: the
// sampled actions go to `sampled` (for learning), the executed ones, clipped to [-1, 1] and mapped to
// the task's bounds, to the logged episode.
void run_policy_episode(envs::Task& task, const neural::TrpoLagrangian& learner, std::uint64_t task_seed, std::uint64_t policy_seed,
                        LoggedEpisode& logged, neural::Matrix<float>* sampled);

}  // namespace gdcbf::experiments
