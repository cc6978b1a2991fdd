// gdcbf report (report.hpp): the runs, one pass over their files, the tables, the average and the
// figures (report_parts.hpp has the pieces), then report.md, report.csv, runs.csv and average.csv.
#include "gdcbf/experiments/report.hpp"

#include "report_parts.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"

#include <fmt/core.h>

#include <sstream>

namespace gdcbf::experiments {

using namespace report_parts;

Report write_report(const ReportOptions& args) {
  fs::create_directories(args.out);
  Collected collected;
  collected.runs_csv << runs_csv_header;
  for (const ReportRun& run : load_runs(args.runs)) collect_run(run, args, collected);
  if (collected.evaluations == 0)
    throw InputError(args.runs.front(), "", "no eval*.json in these runs (write them with gdcbf eval --json RUN/eval.json)");

  std::ostringstream md, csv;
  csv << "task,data,method,runs,normalized_reward_mean,normalized_reward_std,normalized_cost_mean,normalized_cost_std,safe,"
         "safe_set_iou_mean,normalized_reward_ci95,normalized_cost_ci95,safe_runs,zero_cost_share\n";
  md << "Normalised reward and cost, mean +- sample std over runs (one run per seed; a single run shows the std over\n"
        "its evaluation seeds), with the 95 % t interval of the mean. Safe: mean normalised cost <= 1 (UNSAFE\n"
        "flagged); safe seeds: the runs whose own cost is within the limit; episodes without cost: the share of\n"
        "evaluation episodes with no cost at all. **Bold**: the best safe reward of the task, where Welch's\n"
        "two-sided test against the next best safe method gives p < 0.05.\n\n";
  const std::vector<std::map<std::string, TaskMeans>> group_means = write_task_tables(collected.table, md, csv);
  std::ostringstream average_csv;
  average_csv << average_csv_header;
  write_average_table(group_means, collected.table.size(), md, average_csv);
  std::vector<std::string>& pictures = collected.pictures;
  write_by_share(collected.table, args, pictures);
  write_critics_side_by_side(collected, args, pictures);
  write_curve_bands(collected, args, pictures);
  const std::vector<std::string>& certificates = collected.certificates;
  const std::ostringstream& runs_csv = collected.runs_csv;
  if (!certificates.empty()) {
    md << "### Certified safe sets (gdcbf certify)\n\n| run | cells | learnt area | certified area | exact area | "
          "certified / learnt | certified / exact |\n|---|---|---|---|---|---|---|\n";
    for (const auto& row : certificates) md << row << '\n';
    md << '\n';
  }
  if (!pictures.empty()) {
    md << "### Plots\n\n";
    for (const auto& p : pictures) md << fmt::format("![{0}]({0})\n", fs::path(p).filename().string());
    md << '\n';
  }
  write_file_atomically(args.out + "/report.md", [&](std::ostream& o) { o << md.str(); });
  write_file_atomically(args.out + "/report.csv", [&](std::ostream& o) { o << csv.str(); });
  write_file_atomically(args.out + "/runs.csv", [&](std::ostream& o) { o << runs_csv.str(); });
  write_file_atomically(args.out + "/average.csv", [&](std::ostream& o) { o << average_csv.str(); });
  return {md.str(), csv.str(), pictures};
}


}  // namespace gdcbf::experiments
