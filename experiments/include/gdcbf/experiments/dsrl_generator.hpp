// `gdcbf collect TASK --generator dsrl`: a task's DSRL-style dataset regenerated from an expert run's
// snapshots (online_expert.hpp) in minutes instead of the run's hours. The online run logged every
// episode of a policy that changed after each batch; the replay runs the snapshot policies along the
// schedule instead, each for as many episodes as the run logged in the epochs nearer to it than to its
// neighbours (scaled to `episodes` in all), in schedule order, offers them to a fresh trajectory buffer with the task's
// capacity and window, and caps the cost as DSRL's process_dataset.py does. Episodes are seeded from
// (seed, index) and offered in index order: the data do not depend on the thread count.
#pragma once

#include "gdcbf/neural/dataset.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace gdcbf::experiments {

struct DsrlReplayOptions {
  std::string task;
  std::string snapshots;     // an expert run's snapshots.h5 (or the repository's archived copy)
  std::uint64_t seed = 0;
  std::size_t episodes = 0;  // 0: the archive's replay count, else every episode the run logged
  int threads = 1;
  std::string scratch;       // where the replay's episode log lives while it runs (removed after)
  std::function<bool(std::size_t, std::size_t)> progress;  // (episodes done, total); false stops
};

// The replayed dataset; throws InputError for a snapshot file of another task or a damaged one.
neural::Dataset replay_expert_snapshots(const DsrlReplayOptions& options);

// A finished run's snapshots.h5 as the repository archives it: `keep` of its snapshots (0: all), evenly
// spread and always the first and last, in an HDF5 file compressed by gzip (level 9, no time stamp, so the
// same run gives the same bytes). The replay treats the dropped ones' spans as their predecessors'.
// `replay_episodes` (0: every episode the run logged) becomes the archive's default replay count, so
// that the tasks whose episodes are slow regenerate within their time budget.
void write_snapshot_archive(const std::string& snapshots, const std::string& archive, int keep, std::size_t replay_episodes = 0);

// Where the repository keeps a task's archived snapshots (experiments/experts/TASK.h5 under the
// source tree this program was built from).
std::string archived_snapshots(const std::string& task);

}  // namespace gdcbf::experiments
