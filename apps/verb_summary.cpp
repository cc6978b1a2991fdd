// gdcbf summary: a dataset's episodes on the reward-cost plane (experiments/dataset_summary.hpp): the
// counts and ranges, the share per tenth of the cost range with the best return there, the share within
// each OSRL threshold, and optionally DSRL's reward-cost scatter as a PNG.
#include "verbs.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/envs/task_registry.hpp"
#include "gdcbf/experiments/dataset_summary.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <limits>
#include <memory>

namespace gdcbf::app {
namespace {

struct SummaryArgs {
  std::string dataset, task, scatter;
  bool markdown = false;
};

int run_summary(const SummaryArgs& args) {
  const neural::Dataset data = neural::read_dataset(args.dataset);
  std::string task = args.task;
  if (task.empty() && data.attributes.count("task")) task = data.attributes.at("task");
  double cap = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> thresholds;
  if (!task.empty()) {
    try {
      const envs::TaskFacts& f = envs::task_registration(envs::task_name(task)).facts;
      cap = f.cost_cap;
      thresholds = f.osrl_thresholds;
    } catch (const std::invalid_argument& e) {
      throw InputError(args.task.empty() ? args.dataset : "--task", "", e.what());
    }
  }
  const experiments::DatasetSummary s = experiments::summarise_dataset(data, cap, thresholds);
  if (!args.scatter.empty()) {
    const std::string csv = args.scatter + ".csv";
    experiments::write_episode_returns_csv(data, csv);
    experiments::plot_reward_cost_scatter(csv, args.scatter, fmt::format("{} ({} episodes)", task.empty() ? args.dataset : task, s.trajectories),
                                          s.cap);
    std::filesystem::remove(csv);
  }
  if (args.markdown) {
    fmt::print("{}{}", experiments::summary_markdown_header(), experiments::summary_markdown_row(task.empty() ? args.dataset : task, s));
    return 0;
  }
  fmt::print("{}: {} episodes, {} transitions; returns {:.4g} .. {:.4g}; costs {:.4g} .. {:.4g}\n", args.dataset, s.trajectories,
             s.transitions, s.return_min, s.return_max, s.cost_min, s.cost_max);
  fmt::print("cost tenths of 0 .. {:g} (share of episodes, best return):\n", s.cap);
  for (const experiments::CostTenth& t : s.tenths)
    fmt::print("  [{:7.4g}, {:7.4g}) {:5.1f} %  {}\n", t.from, t.to, 100 * t.share, t.episodes ? fmt::format("{:.4g}", t.best_return) : "-");
  for (const auto& [c, share] : s.within) fmt::print("within cost {:g}: {:.1f} % of the episodes\n", c, 100 * share);
  fmt::print("every tenth holds >= 3 %: {}; the best return rises with cost: {}\n", s.covers() ? "yes" : "no", s.frontier_rises() ? "yes" : "no");
  return 0;
}

}  // namespace

Runner register_summary(CLI::App& verb) {
  auto args = std::make_shared<SummaryArgs>();
  verb.footer("Example: gdcbf summary BallRun-dsrl.h5 --scatter BallRun.png\n"
              "The cost range is the task's DSRL cap (the dataset's task attribute, or --task), else the data's largest episode cost.");
  verb.add_option("dataset", args->dataset, "Dataset (DSRL HDF5 layout)")->required()->check(CLI::ExistingFile);
  verb.add_option("--task", args->task, "Task whose cap and OSRL thresholds to judge by (default: the dataset's)");
  verb.add_option("--scatter", args->scatter, "Write the episodes' reward-cost scatter as this PNG");
  verb.add_flag("--markdown", args->markdown, "Print one Markdown table row (docs/tasks.md's data table)");
  return [args] { return run_summary(*args); };
}

}  // namespace gdcbf::app
