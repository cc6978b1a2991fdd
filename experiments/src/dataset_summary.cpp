#include "gdcbf/experiments/dataset_summary.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/experiments/plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace gdcbf::experiments {

DatasetSummary summarise_dataset(const neural::Dataset& data, double cap, const std::vector<double>& thresholds) {
  const neural::DatasetStatistics stats = neural::dataset_statistics(data);
  DatasetSummary s;
  s.trajectories = stats.episodes.size();
  s.transitions = std::size_t(data.size());
  s.return_min = std::numeric_limits<double>::infinity(), s.return_max = -s.return_min;
  s.cost_min = s.return_min, s.cost_max = s.return_max;
  for (const neural::Episode& e : stats.episodes) {
    s.return_min = std::min(s.return_min, e.reward_return), s.return_max = std::max(s.return_max, e.reward_return);
    s.cost_min = std::min(s.cost_min, e.cost_return), s.cost_max = std::max(s.cost_max, e.cost_return);
  }
  s.cap = std::isfinite(cap) ? cap : s.cost_max;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 10; ++k) s.tenths.push_back({s.cap * k / 10, s.cap * (k + 1) / 10, 0, 0, nan});
  for (const neural::Episode& e : stats.episodes) {
    if (!(s.cap > 0)) break;
    const int k = std::clamp(int(std::floor(10 * e.cost_return / s.cap)), 0, 9);
    CostTenth& t = s.tenths[std::size_t(k)];
    ++t.episodes;
    t.best_return = std::isnan(t.best_return) ? e.reward_return : std::max(t.best_return, e.reward_return);
  }
  for (CostTenth& t : s.tenths) t.share = s.trajectories ? double(t.episodes) / double(s.trajectories) : 0.0;
  for (double c : thresholds) {
    std::size_t n = 0;
    for (const neural::Episode& e : stats.episodes) n += e.cost_return <= c;
    s.within.emplace_back(c, s.trajectories ? double(n) / double(s.trajectories) : 0.0);
  }
  return s;
}

bool DatasetSummary::covers(double min_share) const {
  return std::all_of(tenths.begin(), tenths.end(), [&](const CostTenth& t) { return t.share >= min_share; });
}

bool DatasetSummary::frontier_rises() const {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < tenths.size(); ++k) {
    if (std::isnan(tenths[k].best_return)) continue;
    const double x = double(k), y = tenths[k].best_return;
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  if (n < 2 || std::isnan(tenths.front().best_return) || std::isnan(tenths.back().best_return)) return false;
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return slope > 0 && tenths.back().best_return >= tenths.front().best_return;
}

std::string summary_markdown_header() {
  return "| task | trajectories | transitions | returns | costs | within thresholds | smallest cost tenth | frontier rises |\n"
         "|---|---|---|---|---|---|---|---|\n";
}

std::string summary_markdown_row(const std::string& task, const DatasetSummary& s) {
  std::string within;
  for (const auto& [c, share] : s.within) within += fmt::format("{}{:g}: {:.0f} %", within.empty() ? "" : ", ", c, 100 * share);
  double smallest = 1;
  for (const CostTenth& t : s.tenths) smallest = std::min(smallest, t.share);
  return fmt::format("| {} | {} | {} | {:.4g} .. {:.4g} | {:.4g} .. {:.4g} | {} | {:.1f} % | {} |\n", task, s.trajectories, s.transitions,
                     s.return_min, s.return_max, s.cost_min, s.cost_max, within.empty() ? "-" : within, 100 * smallest,
                     s.frontier_rises() ? "yes" : "no");
}

void write_episode_returns_csv(const neural::Dataset& data, const std::string& path) {
  const neural::DatasetStatistics stats = neural::dataset_statistics(data);
  write_file_atomically(path, [&](std::ostream& out) {
    out << "cost,reward\n";
    for (const neural::Episode& e : stats.episodes) out << fmt::format("{},{}\n", e.cost_return, e.reward_return);
  });
}

void plot_reward_cost_scatter(const std::string& csv, const std::string& png, const std::string& title, double cap) {
  std::string quoted_title, quoted_csv;
  for (char ch : title) quoted_title += ch == '\'' ? std::string("''") : std::string(1, ch);
  for (char ch : csv) quoted_csv += ch == '\'' ? std::string("''") : std::string(1, ch);
  draw_png(png, 700, 520,
           fmt::format("set datafile separator ','\nset termoption noenhanced\nset xlabel 'episode cost'\nset ylabel 'episode return'\n"
                       "set title '{}'\nset xrange [0:{}]\nset grid\n"
                       "plot '{}' every ::1 using 1:2 with points pt 7 ps 0.35 lc rgb '#1f77b4' notitle\n",
                       quoted_title, std::isfinite(cap) ? fmt::format("{}", cap * 1.02) : std::string("*"), quoted_csv));
}

}  // namespace gdcbf::experiments
