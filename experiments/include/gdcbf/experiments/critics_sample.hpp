// The trained critics on a seeded sample of dataset pairs, written as CSV (q_h, q_r, cost): the data of
// the paper's Figure 3, shared by gdcbf critics and gdcbf report.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace gdcbf::experiments {

struct CriticsSample {
  std::size_t pairs = 0, unsafe_pairs = 0, positive = 0;  // with cost > 0; with Q_h > 0
  double mean_qr_safe = 0, mean_qr_unsafe = 0;            // where Q_h <= 0; where Q_h > 0 (NaN when none)
};

// `data_path` empty: the run's own dataset. Throws InputError for a dataset of other dimensions.
CriticsSample sample_critics(const std::string& run_dir, const std::string& data_path, const std::string& csv,
                             std::size_t pairs, std::uint64_t seed);

}  // namespace gdcbf::experiments
