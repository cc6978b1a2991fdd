// One run's part of a report: a runs.csv row and a table cell per evaluation (eval*.json), a row per
// certificate (certify*.json), and the run's own pictures (safe set, certificate, curves, critics).
#include "report_parts.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/critics_sample.hpp"
#include "gdcbf/experiments/evaluate.hpp"
#include "gdcbf/experiments/evaluation_json.hpp"
#include "gdcbf/experiments/plots.hpp"

#include <fmt/core.h>

#include <cmath>
#include <fstream>

namespace gdcbf::experiments::report_parts {
namespace {

std::size_t metric_rows(const fs::path& metrics) {
  std::ifstream in(metrics);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) lines += !line.empty();
  return lines > 0 ? lines - 1 : 0;  // without the header
}

// The step of the last row of a run's metrics.csv (the steps it was trained for), empty without one:
// runs.csv says how far every evaluated run was trained.
std::string last_metric_step(const fs::path& metrics) {
  std::ifstream in(metrics);
  std::string line, last;
  std::getline(in, line);  // the header
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last.substr(0, last.find(','));
}

}  // namespace

const char* const runs_csv_header =
    "task,data,method,run,seed,normalized_reward_mean,normalized_reward_std,normalized_cost_mean,"
    "normalized_cost_std,safe,safe_set_iou,steps\n";

void collect_run(const ReportRun& r, const ReportOptions& args, Collected& out) {
  const bool run_plots = args.plots && args.run_plots;  // a single run's pictures
  const fs::path& run = r.dir;
  for (const fs::path& file : json_files_of_run(run, "eval")) {
    const EvaluationRecord e = read_evaluation_json(file.string());
    // An evaluation under another action rule than the run's own (gdcbf eval --action-rule) is its
    // own row: averaging it with the others would mix two policies.
    const std::string configured_rule = r.config.value("action_rule", "");
    const std::string method = e.action_rule.empty() || e.action_rule == configured_rule
                                   ? r.label
                                   : r.label + " [" + e.action_rule + "]";
    out.runs_csv << fmt::format("{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{}\n", csv_field(e.task),
                            csv_field(fs::path(e.data).filename().string()), csv_field(method),
                            csv_field(run.string()), r.config.value("seed", std::uint64_t(0)), e.report.reward_mean,
                            e.report.reward_std, e.report.cost_mean, e.report.cost_std, is_safe(e.report.cost_mean) ? 1 : 0,
                            std::isnan(e.safe_set_iou) ? std::string() : fmt::format("{:.6g}", e.safe_set_iou),
                            last_metric_step(run / "metrics.csv"));
    if (fs::exists(run / "critics.csv") && file.filename() == "eval.json")
      out.critics_of_task[e.task].emplace_back(fmt::format("{}, seed {}", r.label, r.config.value("seed", std::uint64_t(0))),
                                           (run / "critics.csv").string());
    TaskData group{e.task, fs::path(e.data).filename().string()};
    Cell& cell = out.table[group][method];
    cell.reward.push_back(e.report.reward_mean);
    cell.cost.push_back(e.report.cost_mean);
    cell.seed_reward_std.push_back(e.report.reward_std);
    cell.seed_cost_std.push_back(e.report.cost_std);
    if (!std::isnan(e.safe_set_iou)) cell.iou.push_back(e.safe_set_iou);
    double without_cost = 0;
    for (const EpisodeScore& episode : e.report.episodes) without_cost += episode.cost_return == 0 ? 1.0 : 0.0;
    cell.zero_cost.push_back(e.report.episodes.empty() ? NAN : without_cost / double(e.report.episodes.size()));
    ++out.evaluations;
    fs::path safe_set = file;
    safe_set.replace_extension(".safe-set.csv");
    if (run_plots && fs::exists(safe_set)) {
      const std::string stem = file.stem().string();
      const fs::path png = fs::path(args.out) / (r.name + (stem == "eval" ? "" : "-" + stem) + "-safe-set.png");
      plot_safe_set(safe_set.string(), png.string(),
                    fmt::format("{}: learnt safe set (green) against the exact one (black), IoU {:.3f}",
                                r.name, e.safe_set_iou));
      out.pictures.push_back(png.string());
    }
  }
  // gdcbf certify's summaries in the run (certify*.json, gdcbf-certify/1): a row each and the picture,
  // redrawn here from the CSV beside the summary.
  for (const fs::path& file : json_files_of_run(run, "certify")) {
    const nlohmann::json j = read_json(file);
    if (j.value("format", "") != "gdcbf-certify/1") throw InputError(file.string(), "format", "not a gdcbf-certify/1 summary");
    const auto share = [&](const char* key) {
      const auto& v = j.at("share").at(key);
      return v.is_null() ? std::string("-") : fmt::format("{:.3f}", v.get<double>());
    };
    out.certificates.push_back(fmt::format("| {} | {}x{} x {} | {:.4f} | {:.4f} | {:.4f} | {} | {} |", r.name,
                                       j.at("cells")[0].get<int>(), j.at("cells")[1].get<int>(), j.value("phase_bins", 1),
                                       j.at("area").at("learnt").get<double>(), j.at("area").at("certified").get<double>(),
                                       j.at("area").at("exact").get<double>(), share("certified_of_learnt"),
                                       share("certified_of_exact")));
    const fs::path cells = file.parent_path() / j.value("csv", "");
    const bool plane = !j.contains("axes") || j.at("axes").size() == 2;  // the picture is of a plane
    if (run_plots && plane && fs::exists(cells)) {
      const fs::path png = fs::path(args.out) / (r.name + "-" + file.stem().string() + ".png");
      plot_certification(cells.string(), png.string(), r.name + ": certified (green), learnt only (orange), exact only (grey)",
                         j.contains("subdivision"));
      out.pictures.push_back(png.string());
    }
  }
  if (fs::exists(run / "curve.csv")) {
    const std::string data = fs::path(read_json(run / "config.json").value("data", "")).filename().string();
    out.curves_of_data[data][r.label].push_back(run / "curve.csv");
  }
  if (!run_plots) return;
  const std::string& name = r.name;
  if (metric_rows(run / "metrics.csv") >= 2) {  // a curve needs two points
    const fs::path png = fs::path(args.out) / (name + "-curves.png");
    plot_learning_curves((run / "metrics.csv").string(), png.string(), name + " (" + r.label + ")");
    out.pictures.push_back(png.string());
  }
  // The critics on dataset pairs: sampled into the run beforehand (gdcbf critics; an archived run has
  // no checkpoint), else sampled here from the checkpoint.
  const fs::path png = fs::path(args.out) / (name + "-critics.png");
  const std::string title = name + ": critics on dataset pairs; the safe set is Q_h <= 0";
  if (fs::exists(run / "critics.csv")) {
    plot_critics_scatter((run / "critics.csv").string(), png.string(), title);
    out.pictures.push_back(png.string());
  } else if (args.scatter_pairs > 0 && fs::exists(run / "checkpoint.h5")) {
    const fs::path csv = fs::path(args.out) / (name + "-critics.csv");
    sample_critics(run.string(), CriticsRequest{.data_path = "", .pairs = args.scatter_pairs, .seed = 1, .episode = std::nullopt}, csv.string());
    plot_critics_scatter(csv.string(), png.string(), title);
    out.pictures.push_back(png.string());
  }
}

}  // namespace gdcbf::experiments::report_parts
