// The paper-style table from run directories (task x method, normalised reward and cost as mean +- std
// over runs, i.e. seeds; safe policies marked, unsafe ones flagged, the best safe reward in bold) as
// Markdown and CSV, and per run PNG plots: learning curves from metrics.csv, the Q_r-vs-Q_h scatter on
// its dataset, and for DoubleIntegrator the learnt zero level set against the exact safe set. A run
// contributes every eval*.json (gdcbf-eval/1) in its directory and the .safe-set.csv beside it.
// With two task groups or more, the paper's "Average (n)" row per method follows the tables
// (task_average.hpp). Files: report.md, report.csv (the table), average.csv (the average rows; only a
// header under one group) and runs.csv (one row per evaluation, with run and seed).
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace gdcbf::experiments {

struct ReportOptions {
  std::vector<std::string> runs;  // run directories
  std::string out = "report";     // report.md, report.csv and the pictures go here
  bool plots = true;
  // Each run's own pictures (curves, critics scatter, safe set, certification). Off, only the pictures
  // that sum up several runs remain (by share, critics side by side): a report to publish without its
  // runs' pictures then links no picture it does not publish.
  bool run_plots = true;
  std::size_t scatter_pairs = 10000;  // dataset pairs in each run's critics scatter (0: none)
};

struct Report {
  std::string markdown, csv;
  std::vector<std::string> pictures;
};

// Throws InputError naming the run or file for a directory without config.json, a broken evaluation,
// or no evaluation at all.
Report write_report(const ReportOptions& options);

// One label per run configuration (config.json): runs whose configurations agree but for the seed share
// a label (they are seeds of one method); runs that share psi/reward target/Q_h loss but differ in
// other settings get those settings appended ("smooth/safety-aware/l1 tau_h=0.05").
std::vector<std::string> method_labels(std::vector<nlohmann::json> configs);

}  // namespace gdcbf::experiments
