// The report's figures over several runs: normalised reward and cost against the share of corrupted
// episodes per task (the Figure 2 analogue), the critics of a task's runs side by side (Figure 3), and
// the learning curves of each dataset's runs with bands across seeds.
#include "report_parts.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/plots.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace gdcbf::experiments::report_parts {

// The share of corrupted episodes in a group's dataset, by the names the workflow gives its files:
// TASK.h5 is the clean data (0), TASK-mislabelF.h5 the copy of `gdcbf corrupt --mislabel F`; any other
// name has none, and its group stays out of the by-share picture.
std::optional<double> corruption_share(const TaskData& group) {
  if (group.data == group.task + ".h5") return 0.0;
  const std::string prefix = group.task + "-mislabel", suffix = ".h5";
  const std::string& d = group.data;
  if (d.size() <= prefix.size() + suffix.size() || !d.starts_with(prefix) || !d.ends_with(suffix)) return std::nullopt;
  const char* last = d.data() + d.size() - suffix.size();
  double share = 0;
  const auto [end, error] = std::from_chars(d.data() + prefix.size(), last, share);
  if (error != std::errc() || end != last) return std::nullopt;
  return share;
}

void write_by_share(const Table& table, const ReportOptions& args, std::vector<std::string>& pictures) {
  // The Figure 2 analogue: a task's groups at several corruption shares, one line per method.
  std::map<std::string, std::map<std::string, std::vector<std::pair<ShareSeries::Point, std::size_t>>>> by_share;
  for (const auto& [group, methods] : table) {
    const std::optional<double> share = corruption_share(group);
    if (!share) continue;
    for (const auto& [method, cell] : methods) {
      const auto [r, rs, c, cs] = cell.shown();
      ShareSeries::Point point{*share, r, rs, c, cs};
      if (!cell.iou.empty()) std::tie(point.iou_mean, point.iou_std) = mean_and_std(cell.iou);
      by_share[group.task][method].push_back({point, cell.reward.size()});
    }
  }
  for (auto& [task, methods] : by_share) {
    std::set<double> shares;
    for (const auto& [method, points] : methods)
      for (const auto& [p, runs_at] : points) shares.insert(p.share);
    if (shares.size() < 2) continue;
    std::ostringstream share_csv;
    share_csv << "method,share,runs,normalized_reward_mean,normalized_reward_std,normalized_cost_mean,normalized_cost_std,"
                 "safe_set_iou_mean,safe_set_iou_std\n";
    std::vector<ShareSeries> series;
    for (auto& [method, points] : methods) {
      std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.first.share < b.first.share; });
      ShareSeries& line = series.emplace_back(ShareSeries{method, {}});
      for (const auto& [p, runs_at] : points) {
        const auto optional = [](double v) { return std::isnan(v) ? std::string() : fmt::format("{:.6g}", v); };
        share_csv << fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{}\n", csv_field(method), p.share, runs_at,
                                 p.reward_mean, p.reward_std, p.cost_mean, p.cost_std, optional(p.iou_mean), optional(p.iou_std));
        line.points.push_back(p);
      }
    }
    const std::string stem = args.out + "/" + task + "-by-share";
    write_file_atomically(stem + ".csv", [&](std::ostream& o) { o << share_csv.str(); });
    if (args.plots) {
      plot_by_share(series, stem + ".png", task + ": normalised reward and cost against the share of corrupted episodes");
      pictures.push_back(stem + ".png");
    }
  }
}

void write_critics_side_by_side(const Collected& collected, const ReportOptions& args, std::vector<std::string>& pictures) {
  // The Figure 3 analogue: the archived critics samples of one task side by side.
  if (args.plots)
    for (const auto& [task, panels] : collected.critics_of_task) {
      if (panels.size() < 2) continue;
      const std::string png = args.out + "/" + task + "-critics-side-by-side.png";
      plot_critics_side_by_side(panels, png, task + ": Q_r against Q_h on dataset pairs; the safe set is Q_h <= 0");
      pictures.push_back(png);
    }
}

namespace {

// One run's curve.csv as step -> (reward, cost). InputError names the file and line of a bad row.
std::map<double, std::pair<double, double>> read_curve(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::size_t start = 0, end; start <= line.size(); start = end + 1) {
    end = line.find(',', start);
    if (end == std::string::npos) end = line.size();
    header.push_back(line.substr(start, end - start));
  }
  const auto column = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(path.string(), "line 1", fmt::format("no column {} (not a gdcbf curve.csv)", name));
    return std::size_t(it - header.begin());
  };
  const std::size_t step = column("step"), reward = column("reward"), cost = column("cost");
  std::map<double, std::pair<double, double>> rows;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<double> values;
    for (std::size_t start = 0, end; start <= line.size(); start = end + 1) {
      end = line.find(',', start);
      if (end == std::string::npos) end = line.size();
      const std::string field = line.substr(start, end - start);
      try {
        values.push_back(field.empty() ? NAN : std::stod(field));
      } catch (const std::exception&) {
        throw InputError(path.string(), fmt::format("line {}", number), fmt::format("'{}' is not a number", field));
      }
    }
    if (values.size() != header.size())
      throw InputError(path.string(), fmt::format("line {}", number), fmt::format("{} fields, the header has {}", values.size(), header.size()));
    rows[values[step]] = {values[reward], values[cost]};
  }
  return rows;
}

}  // namespace

void write_curve_bands(const Collected& collected, const ReportOptions& args, std::vector<std::string>& pictures) {
  for (const auto& [data, methods] : collected.curves_of_data) {
    std::vector<CurveBand> bands;
    std::ostringstream csv;
    csv << "method,step,runs,reward_mean,reward_std,cost_mean,cost_std\n";
    for (const auto& [method, files] : methods) {
      std::vector<std::map<double, std::pair<double, double>>> curves;
      for (const fs::path& f : files) curves.push_back(read_curve(f));
      CurveBand band{method, files.size(), {}};
      for (const auto& [step, first] : curves.front()) {
        std::vector<double> reward, cost;
        for (const auto& c : curves)
          if (const auto it = c.find(step); it != c.end()) reward.push_back(it->second.first), cost.push_back(it->second.second);
        if (reward.size() != curves.size()) continue;
        // The sample std: a band over seeds estimates the spread of another seed's curve.
        const SeedSpread reward_spread = seed_spread(reward), cost_spread = seed_spread(cost);
        const double r = reward_spread.mean, rs = reward_spread.sample_std, c = cost_spread.mean, cs = cost_spread.sample_std;
        band.points.push_back({step, r, rs, c, cs});
        csv << fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g}\n", csv_field(method), step, curves.size(), r, rs, c, cs);
      }
      if (!band.points.empty()) bands.push_back(std::move(band));
    }
    if (bands.empty()) continue;
    const std::string stem = args.out + "/" + (data.empty() ? std::string("runs") : fs::path(data).stem().string()) + "-curves";
    write_file_atomically(stem + ".csv", [&](std::ostream& o) { o << csv.str(); });
    if (args.plots) {
      plot_curve_bands(bands, stem + ".png", (data.empty() ? std::string("runs") : data) +
                                                 ": normalised reward and cost during training (mean over seeds +- 1 sample std)");
      pictures.push_back(stem + ".png");
    }
  }
}

}  // namespace gdcbf::experiments::report_parts
