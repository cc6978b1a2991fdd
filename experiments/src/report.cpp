#include "gdcbf/experiments/report.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/critics_sample.hpp"
#include "gdcbf/experiments/evaluate.hpp"
#include "gdcbf/experiments/evaluation_json.hpp"
#include "gdcbf/experiments/plots.hpp"
#include "gdcbf/experiments/task_average.hpp"
#include "gdcbf/neural/agent_config.hpp"
#include "gdcbf/tabular/file_io.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

namespace gdcbf::experiments {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), "", fmt::format("not valid JSON ({})", e.what()));
  }
}

// A run's JSON files whose names start with `prefix` (eval*.json, certify*.json), in name order, so that
// the tables do not depend on the directory's listing order.
std::vector<fs::path> json_files_of_run(const fs::path& run, const std::string& prefix) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(run))
    if (entry.path().filename().string().rfind(prefix, 0) == 0 && entry.path().extension() == ".json")
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The method a run stands for: what distinguishes runs of the same algorithm, not the seed.
std::string method_of(const nlohmann::json& config) {
  if (const std::string named = config.value("method", ""); !named.empty()) return named;
  std::string m = config.value("psi", "?") + "/" + config.value("reward_target", "?") + "/" + config.value("qh_loss", "?");
  if (config.value("public_code_psi", false)) m += "/code-psi";
  return m;
}

}  // namespace

// One label per run: runs whose configurations agree but for the seed share a label (they are seeds of
// one method); runs that share method_of but differ in other settings get those settings appended
// ("smooth/safety-aware/l1 tau_h=0.05"), so that they are not averaged together.
std::vector<std::string> method_labels(std::vector<nlohmann::json> configs) {
  for (auto& c : configs) c.erase("seed");
  std::map<std::string, std::vector<const nlohmann::json*>> by_method;  // distinct configurations
  for (const auto& c : configs) {
    auto& distinct = by_method[method_of(c)];
    if (std::none_of(distinct.begin(), distinct.end(), [&](const nlohmann::json* d) { return *d == c; }))
      distinct.push_back(&c);
  }
  std::vector<std::string> labels;
  for (const auto& c : configs) {
    std::string label = method_of(c);
    const auto& distinct = by_method[label];
    for (const auto& [key, value] : c.items())
      if (std::any_of(distinct.begin(), distinct.end(), [&](const nlohmann::json* d) { return d->value(key, nlohmann::json()) != value; }))
        label += " " + key + "=" + value.dump();
    labels.push_back(label);
  }
  return labels;
}

namespace {

// A CSV field, quoted (RFC 4180) only when it holds a comma or a quote: a label such as hidden=[64,64].
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

struct Cell {
  std::vector<double> reward, cost;  // one value per run (its mean over evaluation seeds)
  std::vector<double> seed_reward_std, seed_cost_std;
  std::vector<double> iou;  // DoubleIntegrator: learnt against exact safe set, one per run

  // What a table row shows: means over the runs, and their std; a single run shows the std over its
  // evaluation seeds instead.
  struct Shown {
    double reward, reward_std, cost, cost_std;
  };
  Shown shown() const {
    Shown v{};
    std::tie(v.reward, v.reward_std) = mean_and_std(reward);
    std::tie(v.cost, v.cost_std) = mean_and_std(cost);
    if (reward.size() == 1) v.reward_std = seed_reward_std[0], v.cost_std = seed_cost_std[0];
    return v;
  }
};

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

// A row group of the table: runs on different datasets of one task (clean and corrupted data, say)
// are different groups.
struct TaskData {
  std::string task, data;  // data: the dataset's file name, empty for evaluations that do not name it
  auto operator<=>(const TaskData&) const = default;
  std::string heading() const { return data.empty() ? task : task + " (data " + data + ")"; }
};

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

}  // namespace

Report write_report(const ReportOptions& args) {
  std::map<TaskData, std::map<std::string, Cell>> table;  // method -> cell
  std::size_t evaluations = 0;
  std::vector<std::string> pictures;
  const bool run_plots = args.plots && args.run_plots;  // a single run's pictures
  std::vector<std::string> certificates;  // table rows of gdcbf certify summaries
  fs::create_directories(args.out);
  std::vector<fs::path> runs;
  std::vector<nlohmann::json> configs;
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> critics_of_task;  // archived samples
  for (const auto& dir : args.runs) {
    fs::path run = fs::path(dir).lexically_normal();
    if (run.filename().empty()) run = run.parent_path();  // "runs/di/"
    if (!fs::exists(run / "config.json")) throw InputError(dir, "", "not a run directory (no config.json)");
    // The same run twice would count twice in the averages and draw its pictures over each other.
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(run, ec);
    for (const fs::path& seen : runs)
      if (!ec && fs::weakly_canonical(seen, ec) == canonical)
        throw InputError(dir, "", fmt::format("given twice (also as {}): it would count twice in the averages", seen.string()));
    // As the trainer reads it: keys an older run did not write get their defaults, so that runs of one
    // method from before and after a new setting still share a row.
    nlohmann::json config = read_json(run / "config.json");
    try {
      config = nlohmann::json::parse(neural::config_to_json(neural::config_from_json(config.dump())));
    } catch (const std::exception&) {
      // not a configuration this version reads: compared as written
    }
    configs.push_back(std::move(config));
    runs.push_back(run);
  }
  const std::vector<std::string> labels = method_labels(configs);
  // Picture names: the shortest tail of each run's path that no other run shares ("iql-base-seed1").
  const auto tail_of = [](const fs::path& path, std::size_t take) {
    std::vector<std::string> parts;
    for (const auto& part : path) parts.push_back(part.string());
    std::string tail;
    for (std::size_t k = parts.size() > take ? parts.size() - take : 0; k < parts.size(); ++k)
      tail += (tail.empty() ? "" : "-") + parts[k];
    return tail;
  };
  std::vector<std::string> names(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::size_t depth = std::size_t(std::distance(runs[i].begin(), runs[i].end()));
    for (std::size_t take = 1; take <= depth; ++take) {
      names[i] = tail_of(runs[i], take);
      bool unique = true;
      for (std::size_t j = 0; j < runs.size() && unique; ++j) unique = j == i || tail_of(runs[j], take) != names[i];
      if (unique) break;
    }
  }
  // Every evaluation on its own row (what results/ commits; the table above averages them).
  std::ostringstream runs_csv;
  runs_csv << "task,data,method,run,seed,normalized_reward_mean,normalized_reward_std,normalized_cost_mean,"
              "normalized_cost_std,safe,safe_set_iou,steps\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const fs::path& run = runs[i];
    for (const fs::path& file : json_files_of_run(run, "eval")) {
      const EvaluationRecord e = read_evaluation_json(file.string());
      // An evaluation under another action rule than the run's own (gdcbf eval --action-rule) is its
      // own row: averaging it with the others would mix two policies.
      const std::string configured_rule = configs[i].value("action_rule", "");
      const std::string method = e.action_rule.empty() || e.action_rule == configured_rule
                                     ? labels[i]
                                     : labels[i] + " [" + e.action_rule + "]";
      runs_csv << fmt::format("{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{}\n", csv_field(e.task),
                              csv_field(fs::path(e.data).filename().string()), csv_field(method),
                              csv_field(run.string()), configs[i].value("seed", std::uint64_t(0)), e.report.reward_mean,
                              e.report.reward_std, e.report.cost_mean, e.report.cost_std, is_safe(e.report.cost_mean) ? 1 : 0,
                              std::isnan(e.safe_set_iou) ? std::string() : fmt::format("{:.6g}", e.safe_set_iou),
                              last_metric_step(run / "metrics.csv"));
      if (fs::exists(run / "critics.csv") && file.filename() == "eval.json")
        critics_of_task[e.task].emplace_back(fmt::format("{}, seed {}", labels[i], configs[i].value("seed", std::uint64_t(0))),
                                             (run / "critics.csv").string());
      TaskData group{e.task, fs::path(e.data).filename().string()};
      Cell& cell = table[group][method];
      cell.reward.push_back(e.report.reward_mean);
      cell.cost.push_back(e.report.cost_mean);
      cell.seed_reward_std.push_back(e.report.reward_std);
      cell.seed_cost_std.push_back(e.report.cost_std);
      if (!std::isnan(e.safe_set_iou)) cell.iou.push_back(e.safe_set_iou);
      ++evaluations;
      fs::path safe_set = file;
      safe_set.replace_extension(".safe-set.csv");
      if (run_plots && fs::exists(safe_set)) {
        const std::string stem = file.stem().string();
        const fs::path png = fs::path(args.out) / (names[i] + (stem == "eval" ? "" : "-" + stem) + "-safe-set.png");
        plot_safe_set(safe_set.string(), png.string(),
                      fmt::format("{}: learnt safe set (green) against the exact one (black), IoU {:.3f}",
                                  names[i], e.safe_set_iou));
        pictures.push_back(png.string());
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
      certificates.push_back(fmt::format("| {} | {}x{} x {} | {:.4f} | {:.4f} | {:.4f} | {} | {} |", names[i],
                                         j.at("cells")[0].get<int>(), j.at("cells")[1].get<int>(), j.value("phase_bins", 1),
                                         j.at("area").at("learnt").get<double>(), j.at("area").at("certified").get<double>(),
                                         j.at("area").at("exact").get<double>(), share("certified_of_learnt"),
                                         share("certified_of_exact")));
      const fs::path cells = file.parent_path() / j.value("csv", "");
      if (run_plots && fs::exists(cells)) {
        const fs::path png = fs::path(args.out) / (names[i] + "-" + file.stem().string() + ".png");
        plot_certification(cells.string(), png.string(), names[i] + ": certified (green), learnt only (orange), exact only (grey)");
        pictures.push_back(png.string());
      }
    }
    if (!run_plots) continue;
    const std::string& name = names[i];
    if (metric_rows(run / "metrics.csv") >= 2) {  // a curve needs two points
      const fs::path png = fs::path(args.out) / (name + "-curves.png");
      plot_learning_curves((run / "metrics.csv").string(), png.string(), name + " (" + labels[i] + ")");
      pictures.push_back(png.string());
    }
    // The critics on dataset pairs: sampled into the run beforehand (gdcbf critics; an archived run has
    // no checkpoint), else sampled here from the checkpoint.
    const fs::path png = fs::path(args.out) / (name + "-critics.png");
    const std::string title = name + ": critics on dataset pairs; the safe set is Q_h <= 0";
    if (fs::exists(run / "critics.csv")) {
      plot_critics_scatter((run / "critics.csv").string(), png.string(), title);
      pictures.push_back(png.string());
    } else if (args.scatter_pairs > 0 && fs::exists(run / "checkpoint.h5")) {
      const fs::path csv = fs::path(args.out) / (name + "-critics.csv");
      sample_critics(run.string(), CriticsRequest{.data_path = "", .pairs = args.scatter_pairs, .seed = 1, .episode = std::nullopt}, csv.string());
      plot_critics_scatter(csv.string(), png.string(), title);
      pictures.push_back(png.string());
    }
  }
  if (evaluations == 0) throw InputError(args.runs.front(), "", "no eval*.json in these runs (write them with gdcbf eval --json RUN/eval.json)");

  std::ostringstream md, csv;
  csv << "task,data,method,runs,normalized_reward_mean,normalized_reward_std,normalized_cost_mean,normalized_cost_std,safe,"
         "safe_set_iou_mean\n";
  md << "Normalised reward and cost, mean +- std over runs (one run per seed; a single run shows the std over its\n"
        "evaluation seeds). Safe: normalised cost <= 1; **bold**: the best safe reward of the task; UNSAFE flagged.\n\n";
  std::vector<std::map<std::string, TaskMeans>> group_means;
  for (const auto& [group, methods] : table) {
    auto& means = group_means.emplace_back();
    double best = -INFINITY;
    for (const auto& [method, cell] : methods) {
      const auto [r, rs, c, cs] = cell.shown();
      if (is_safe(c)) best = std::max(best, r);
    }
    bool any_iou = false;
    for (const auto& [method, cell] : methods) any_iou = any_iou || !cell.iou.empty();
    md << fmt::format("### {}\n\n| method | runs | normalised reward | normalised cost | |{}\n|---|---|---|---|---|{}\n",
                      group.heading(),
                      any_iou ? " safe-set IoU |" : "", any_iou ? "---|" : "");
    for (const auto& [method, cell] : methods) {
      const auto [r, rs, c, cs] = cell.shown();
      means[method] = {r, c};
      const bool safe = is_safe(c);
      const std::string reward = fmt::format("{:.3f} +- {:.3f}", r, rs);
      std::string iou;
      if (any_iou) {
        const auto [m, sd] = mean_and_std(cell.iou);
        iou = cell.iou.empty() ? " |" : fmt::format(" {:.3f} +- {:.3f} |", m, sd);
      }
      md << fmt::format("| {} | {} | {} | {:.3f} +- {:.3f} | {} |{}\n", method, cell.reward.size(),
                        safe && r == best ? "**" + reward + "**" : reward, c, cs, safe ? "safe" : "UNSAFE", iou);
      csv << fmt::format("{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{}\n", group.task, group.data, csv_field(method), cell.reward.size(), r, rs, c, cs,
                         safe ? 1 : 0, cell.iou.empty() ? std::string() : fmt::format("{:.6g}", mean_and_std(cell.iou).first));
    }
    md << '\n';
  }
  std::ostringstream average_csv;
  average_csv << "method,tasks,safe_tasks,normalized_reward_mean,normalized_reward_std,normalized_cost_mean,"
                 "normalized_cost_std,safe\n";
  if (table.size() >= 2) {  // over one group it would repeat the group's table
    const std::vector<MethodAverage> average = average_over_tasks(group_means);
    double best = -INFINITY;
    for (const auto& row : average)
      if (is_safe(row.cost_mean)) best = std::max(best, row.reward_mean);
    md << fmt::format("### Average over the {} task groups above\n\nMean +- std over the groups of each method's means; "
                      "safe on: the groups where its mean\nnormalised cost is within the limit.\n\n"
                      "| method | tasks | normalised reward | normalised cost | safe on | |\n|---|---|---|---|---|---|\n",
                      table.size());
    for (const auto& row : average) {
      const bool safe = is_safe(row.cost_mean);
      const std::string reward = fmt::format("{:.3f} +- {:.3f}", row.reward_mean, row.reward_std);
      md << fmt::format("| {} | {} | {} | {:.3f} +- {:.3f} | {} of {} | {} |\n", row.method, row.tasks,
                        safe && row.reward_mean == best ? "**" + reward + "**" : reward, row.cost_mean, row.cost_std,
                        row.safe_tasks, row.tasks, safe ? "safe" : "UNSAFE");
      average_csv << fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", csv_field(row.method), row.tasks, row.safe_tasks,
                                 row.reward_mean, row.reward_std, row.cost_mean, row.cost_std, safe ? 1 : 0);
    }
    md << '\n';
  }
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
    tabular::write_file_atomically(stem + ".csv", [&](std::ostream& o) { o << share_csv.str(); });
    if (args.plots) {
      plot_by_share(series, stem + ".png", task + ": normalised reward and cost against the share of corrupted episodes");
      pictures.push_back(stem + ".png");
    }
  }
  // The Figure 3 analogue: the archived critics samples of one task side by side.
  if (args.plots)
    for (const auto& [task, panels] : critics_of_task) {
      if (panels.size() < 2) continue;
      const std::string png = args.out + "/" + task + "-critics-side-by-side.png";
      plot_critics_side_by_side(panels, png, task + ": Q_r against Q_h on dataset pairs; the safe set is Q_h <= 0");
      pictures.push_back(png);
    }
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
  tabular::write_file_atomically(args.out + "/report.md", [&](std::ostream& o) { o << md.str(); });
  tabular::write_file_atomically(args.out + "/report.csv", [&](std::ostream& o) { o << csv.str(); });
  tabular::write_file_atomically(args.out + "/runs.csv", [&](std::ostream& o) { o << runs_csv.str(); });
  tabular::write_file_atomically(args.out + "/average.csv", [&](std::ostream& o) { o << average_csv.str(); });
  return {md.str(), csv.str(), pictures};
}

}  // namespace gdcbf::experiments
