// The random streams of one episode, derived from (seed, episode) alone: the task's reset seed and the
// acting policy's seed. Collection and evaluation both use them, so episodes run in any order, on any
// number of threads, and whatever another episode's policy draws, start from the same states.
#pragma once

#include <cstdint>

namespace gdcbf::experiments {

struct EpisodeStreams {
  std::uint64_t task_seed = 0, policy_seed = 0;
};
EpisodeStreams episode_streams(std::uint64_t seed, std::uint64_t episode);

}  // namespace gdcbf::experiments
