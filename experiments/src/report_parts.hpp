// The pieces write_report (report.cpp) is made of: the runs with their labels and picture names
// (report_runs.cpp), one pass over each run's files (report_collect.cpp), the task tables and their
// average (report_tables.cpp), and the figures over several runs (report_figures.cpp).
#pragma once

#include "gdcbf/experiments/evaluate.hpp"
#include "gdcbf/experiments/report.hpp"
#include "gdcbf/experiments/seed_statistics.hpp"
#include "gdcbf/experiments/task_average.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace gdcbf::experiments::report_parts {

namespace fs = std::filesystem;

// Throws InputError naming the file when it is not valid JSON.
nlohmann::json read_json(const fs::path& path);
// A run's JSON files whose names start with `prefix` (eval*.json, certify*.json), in name order, so that
// the tables do not depend on the directory's listing order.
std::vector<fs::path> json_files_of_run(const fs::path& run, const std::string& prefix);
std::string csv_field(const std::string& text);

// A run of the report: its directory, its agent's settings as the trainer reads them, the label of its
// method, and the name its pictures carry (the shortest tail of its path no other run shares).
struct ReportRun {
  fs::path dir;
  nlohmann::json config;
  std::string label, name;
};
// Throws InputError for a directory without config.json, or a run given twice.
std::vector<ReportRun> load_runs(const std::vector<std::string>& dirs);

struct Cell {
  std::vector<double> reward, cost;  // one value per run (its mean over evaluation seeds)
  std::vector<double> seed_reward_std, seed_cost_std;
  std::vector<double> iou;  // DoubleIntegrator: learnt against exact safe set, one per run
  std::vector<double> zero_cost;  // per run: the share of its evaluation episodes without any cost

  // What a table row shows: means over the runs, and their sample std (the spread another training
  // seed would show); a single run shows the std over its evaluation seeds instead.
  struct Shown {
    double reward, reward_std, cost, cost_std;
  };
  Shown shown() const {
    const SeedSpread r = seed_spread(reward), c = seed_spread(cost);
    Shown v{r.mean, r.sample_std, c.mean, c.sample_std};
    if (reward.size() == 1) v.reward_std = seed_reward_std[0], v.cost_std = seed_cost_std[0];
    return v;
  }
  // Runs whose own mean normalised cost is within the limit: safety per seed, beside the mean's.
  std::size_t safe_runs() const {
    std::size_t k = 0;
    for (double c : cost) k += is_safe(c) ? 1 : 0;
    return k;
  }
};

// A row group of the table: runs on different datasets of one task (clean and corrupted data, say)
// are different groups.
struct TaskData {
  std::string task, data;  // data: the dataset's file name, empty for evaluations that do not name it
  auto operator<=>(const TaskData&) const = default;
  std::string heading() const { return data.empty() ? task : task + " (data " + data + ")"; }
};

using Table = std::map<TaskData, std::map<std::string, Cell>>;

// What the pass over the runs gathers, in the runs' order.
struct Collected {
  Table table;
  std::ostringstream runs_csv;  // every evaluation on its own row
  std::size_t evaluations = 0;
  std::vector<std::string> pictures;      // each run's own
  std::vector<std::string> certificates;  // Markdown rows of gdcbf certify summaries
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> critics_of_task;  // archived samples
  // Learning curves (gdcbf train --eval-every): by the data's file name, then by method, each run's curve.csv.
  std::map<std::string, std::map<std::string, std::vector<fs::path>>> curves_of_data;
};
extern const char* const runs_csv_header;
void collect_run(const ReportRun& run, const ReportOptions& args, Collected& out);

// The task tables (Markdown and CSV rows); the means of each group, for the average.
std::vector<std::map<std::string, TaskMeans>> write_task_tables(const Table& table, std::ostream& md, std::ostream& csv);
extern const char* const average_csv_header;
void write_average_table(const std::vector<std::map<std::string, TaskMeans>>& group_means, std::size_t groups,
                         std::ostream& md, std::ostream& csv);

// The share of corrupted episodes in a group's dataset, by the names the workflow gives its files:
// TASK.h5 is the clean data (0), TASK-mislabelF.h5 the copy of `gdcbf corrupt --mislabel F`; any other
// name has none, and its group stays out of the by-share picture.
std::optional<double> corruption_share(const TaskData& group);
// The Figure 2 analogue (a task's groups at several corruption shares, one line per method: TASK-by-share
// .csv and .png) and the Figure 3 analogue (the archived critics samples of a task side by side).
void write_by_share(const Table& table, const ReportOptions& args, std::vector<std::string>& pictures);
void write_critics_side_by_side(const Collected& collected, const ReportOptions& args, std::vector<std::string>& pictures);
// The learning curves of each dataset's runs, one band per method across its seeds: DATA-curves.csv
// (method, step, runs, means and sample stds) and DATA-curves.png. Steps that not every run of a
// method reached are left out, so a band always averages the same runs.
void write_curve_bands(const Collected& collected, const ReportOptions& args, std::vector<std::string>& pictures);

}  // namespace gdcbf::experiments::report_parts
