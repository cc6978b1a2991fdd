// The trained critics on dataset pairs, written as CSV: the data of the paper's Figure 3 (q_h, q_r, cost)
// and what the targets bootstrap from (reward, V_h and V_r at the pair's state), shared by gdcbf critics
// and gdcbf report. Either a seeded sample of pairs or one episode's pairs in order (a trajectory).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace gdcbf::experiments {

struct CriticsRequest {
  std::string data_path;               // empty: the run's own dataset
  std::size_t pairs = 10000;           // sampled pairs (ignored for an episode)
  std::uint64_t seed = 1;
  std::optional<std::size_t> episode;  // the dataset's episode (0-based), every step in order
};

struct CriticsSample {
  std::size_t pairs = 0, unsafe_pairs = 0, positive = 0;  // with cost > 0; with Q_h > 0
  double mean_qr_safe = 0, mean_qr_unsafe = 0;            // where Q_h <= 0; where Q_h > 0 (NaN when none)
};

// CSV columns: q_h,q_r,cost,reward,v_h,v_r,index (index: the transition's row in the dataset). Throws
// InputError for a dataset of other dimensions or an episode past the last.
CriticsSample sample_critics(const std::string& run_dir, const CriticsRequest& request, const std::string& csv);

}  // namespace gdcbf::experiments
