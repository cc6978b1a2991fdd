#include "gdcbf/experiments/episode_streams.hpp"

#include <random>

namespace gdcbf::experiments {

EpisodeStreams episode_streams(std::uint64_t seed, std::uint64_t episode) {
  const auto draw = [&](std::uint32_t stream) {
    std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(episode), std::uint32_t(episode >> 32),
                      stream};
    std::mt19937_64 rng(seq);
    return rng();
  };
  return {draw(0), draw(1)};
}

}  // namespace gdcbf::experiments
