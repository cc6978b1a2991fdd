// What a dataset's episodes look like on the reward-cost plane (`gdcbf summary`): the counts and
// ranges DSRL's data sheet gives, the share of episodes in each tenth of the cost range 0..cap with the
// best return there (DSRL's datasets cover the range evenly under a rising frontier, and the generator's
// acceptance checks are stated on these), and the share within each of OSRL's evaluation thresholds.
#pragma once

#include "gdcbf/neural/dataset.hpp"

#include <string>
#include <vector>

namespace gdcbf::experiments {

struct CostTenth {
  double from = 0, to = 0;     // cost range [from, to) (the last one closed)
  std::size_t episodes = 0;
  double share = 0;            // of all episodes
  double best_return = 0;      // NaN where empty
};

struct DatasetSummary {
  std::size_t trajectories = 0, transitions = 0;
  double return_min = 0, return_max = 0, cost_min = 0, cost_max = 0;
  double cap = 0;                          // the cost range the tenths divide
  std::vector<CostTenth> tenths;           // 10
  std::vector<std::pair<double, double>> within;  // (threshold, share of episodes with cost <= it)
  // The acceptance checks of the generator: every tenth holds at least `min_share` of the episodes,
  // and the frontier rises: the best return per tenth has a positive least-squares slope against the
  // tenth's index and the top tenth's best is at least the bottom one's.
  bool covers(double min_share = 0.03) const;
  bool frontier_rises() const;
};

// `cap`: the cost range's top (the task's DSRL cap; NaN: the data's largest episode cost).
DatasetSummary summarise_dataset(const neural::Dataset& data, double cap, const std::vector<double>& thresholds);

// The summary as one Markdown table row: trajectories, transitions, return range, cost range, shares
// within the thresholds, the smallest tenth's share, and whether the frontier rises.
std::string summary_markdown_row(const std::string& task, const DatasetSummary& s);
std::string summary_markdown_header();

// The episodes' (cost, return) pairs as CSV and DSRL's reward-cost scatter of them as a PNG.
void write_episode_returns_csv(const neural::Dataset& data, const std::string& path);
void plot_reward_cost_scatter(const std::string& csv, const std::string& png, const std::string& title, double cap);

}  // namespace gdcbf::experiments
