// gdcbf eval: a trained run on a built-in task with the evaluation protocol (neural/tasks/evaluate.hpp):
// return, cost, normalised reward with the task's reference returns (else the training data's
// episode-return range), normalised cost;
// a one-line summary and optionally JSON.
#include "number_checks.hpp"
#include "verbs.hpp"

#include "gdcbf/experiments/run_task.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/envs/task_registry.hpp"
#include "gdcbf/experiments/evaluate.hpp"
#include "gdcbf/experiments/evaluation_json.hpp"
#include "gdcbf/experiments/task_capabilities.hpp"
#include "gdcbf/core/atomic_file.hpp"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <memory>

namespace gdcbf::app {
namespace {

struct EvalArgs {
  std::string run_dir, task, rule, json, data, safe_set;
  std::size_t episodes = 20;
  std::vector<std::uint64_t> seeds{1};
};

int run_eval(const EvalArgs& args) {
  neural::Policy policy(args.run_dir);
  const std::string data_path = args.data.empty() ? neural::load_run(args.run_dir, 1).data_path : args.data;
  const neural::Dataset data = neural::read_dataset(data_path);
  const experiments::RunTask run_task = experiments::task_of_run(args.task, data);
  experiments::check_run_fits_task(args.run_dir, policy.observation_size(), policy.action_size(), run_task);
  const std::string& task_spec = run_task.spec;
  envs::Task* task = run_task.task.get();
  const neural::ActionRule rule = args.rule.empty() ? policy.config().action_rule : neural::parse_action_rule(args.rule);
  const experiments::ReturnRange range = experiments::evaluation_return_range(*task, data);
  const bool reference = range.reference;
  const double return_low = range.low, return_high = range.high;
  experiments::EvaluationReport r;
  try {
    r = experiments::evaluate(policy, *task, rule, args.episodes, args.seeds, return_low, return_high);
  } catch (const std::invalid_argument& e) {
    throw InputError(data_path, "", e.what());
  }
  double reward = 0, cost = 0;
  for (const auto& e : r.episodes) reward += e.reward_return, cost += e.cost_return;
  fmt::print("{} on {} ({}, {} episodes x {} seeds): return {:.4g}, cost {:.4g}; normalised reward {:.3f} +- {:.3f} "
             "({} returns {:.4g} .. {:.4g}), normalised cost {:.3f} +- {:.3f} (limit {:g}): {}\n",
             args.run_dir, task_spec, neural::to_string(rule), args.episodes, args.seeds.size(),
             reward / double(r.episodes.size()), cost / double(r.episodes.size()), r.reward_mean, r.reward_std,
             reference ? "reference" : "the data's", return_low, return_high, r.cost_mean, r.cost_std, r.cost_limit,
             r.safe() ? "safe" : "UNSAFE");
  double iou = NAN;
  if (const auto* exact = experiments::task_capabilities(task->name()).exact_safe_set) {
    const auto set = exact->compare(policy, *task);
    iou = set.iou;
    fmt::print("learnt safe set {{min_u Q_h <= 0}} against the exact one on a {}x{} (p, v) grid: IoU {:.3f} "
               "(over {} target phases: {:.3f} .. {:.3f}; {:.0f} learnt, {} exact, {:.0f} both cells)\n",
               set.p_cells, set.v_cells, set.iou, set.phases, set.iou_low, set.iou_high, set.learnt_cells, set.exact_cells,
               set.both);
    // Beside the JSON by default, so that gdcbf report can draw the level set.
    std::string csv = args.safe_set;
    if (csv.empty() && !args.json.empty()) csv = std::filesystem::path(args.json).replace_extension(".safe-set.csv").string();
    if (!csv.empty())
      write_file_atomically(csv, [&](std::ostream& out) { experiments::write_safe_set_csv(set, out); });
  } else if (!args.safe_set.empty()) {
    throw InputError(args.safe_set, "", fmt::format("--safe-set needs a task whose exact safe set is known; {} has none", task->name()));
  }
  if (!args.json.empty())
    experiments::write_evaluation_json({args.run_dir, task_spec, data_path, std::string(neural::to_string(rule)),
                                        reference ? "reference" : "data", args.seeds, r, iou},
                                       args.json);
  return 0;
}

}  // namespace

Runner register_eval(CLI::App& verb) {
  auto args = std::make_shared<EvalArgs>();
  verb.footer("Example: gdcbf eval runs/di --episodes 20 --seeds 1,2,3 --json eval.json\n"
              "Normalised reward uses the task's reference returns (DSRL's) where it has them, else the training\n"
              "data's episode-return range; safe = normalised cost <= 1.");
  verb.add_option("run", args->run_dir, "Run directory of gdcbf train")->required()->check(CLI::ExistingDirectory);
  verb.add_option("--task", args->task, "Built-in task spec (default: the one the run's dataset came from, settings included)");
  verb.add_option("--episodes", args->episodes, "Episodes per seed")->check(positive_number())->capture_default_str();
  verb.add_option("--seeds", args->seeds, "Evaluation seeds, comma-separated")
      ->delimiter(',')
      ->check(non_negative_number())
      ->capture_default_str();
  verb.add_option("--action-rule", args->rule, "argmin-qh, mean or safest-then-best (default: the run's)")
      ->check(CLI::IsMember({"argmin-qh", "mean", "safest-then-best"}));
  verb.add_option("--data", args->data, "Dataset for the return range (default: the run's)")->check(CLI::ExistingFile);
  verb.add_option("--json", args->json, "Write the evaluation as JSON here");
  verb.add_option("--safe-set", args->safe_set,
                  "DoubleIntegrator: write the learnt and exact safe sets on the (p, v) grid as CSV here "
                  "(default with --json: beside it, NAME.safe-set.csv)");
  return [args] { return run_eval(*args); };
}

}  // namespace gdcbf::app
