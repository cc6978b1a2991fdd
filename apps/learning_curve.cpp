#include "learning_curve.hpp"

#include "cell_grid.hpp"
#include "number_checks.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/certification_output.hpp"
#include "gdcbf/experiments/certify_run.hpp"
#include "gdcbf/experiments/evaluate.hpp"
#include "gdcbf/experiments/run_task.hpp"
#include "gdcbf/experiments/task_capabilities.hpp"

#include <fmt/core.h>

#include <cmath>
#include <memory>

namespace gdcbf::app {

void declare_curve_options(CLI::App& verb, CurveArgs& args) {
  verb.add_option("--eval-every", args.every,
                  "Score the policy every K steps on the evaluation episodes into RUN/curve.csv (0: no curve; give it again with --resume)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  verb.add_option("--eval-task", args.task, "Task of the curve's episodes (default: the one the dataset came from)");
  verb.add_option("--eval-episodes", args.episodes, "Curve: episodes per evaluation seed")
      ->check(positive_number())
      ->capture_default_str();
  verb.add_option("--eval-seeds", args.seeds, "Curve: evaluation seeds, comma-separated")
      ->delimiter(',')
      ->check(non_negative_number())
      ->capture_default_str();
  verb.add_option("--certify-every", args.certify_every,
                  "Curve: also certify the safety policy every C steps (a multiple of --eval-every; tasks with a certification "
                  "domain), its certified shares into curve.csv")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  verb.add_option("--certify-cells", args.certify_cells, "Curve: the certification grid, PxV")->capture_default_str();
  verb.add_option("--certify-subdivide", args.certify_subdivide,
                  "Curve: subdivide the cells the certificate leaves open this many times (gdcbf certify --subdivide)")
      ->check(CLI::Range(0, 8))
      ->capture_default_str();
}

void attach_learning_curve(const CurveArgs& args, neural::TrainOptions& options) {
  if (args.every == 0) return;
  const std::string data_path = options.data_path.empty() ? neural::load_run(options.run_dir, 1).data_path : options.data_path;
  const neural::Dataset data = neural::read_dataset(data_path);
  auto run_task = std::make_shared<experiments::RunTask>(experiments::task_of_run(args.task, data));
  if (run_task->task->observation_size() != data.observation_size() || run_task->task->action_size() != data.action_size())
    throw InputError(run_task->spec, "", fmt::format("the curve's task has {}/{} observation/action dimensions, the data {} {}/{}",
                                                     run_task->task->observation_size(), run_task->task->action_size(), data_path,
                                                     data.observation_size(), data.action_size()));
  const experiments::ReturnRange range = experiments::evaluation_return_range(*run_task->task, data);
  if (!(range.high > range.low))
    throw InputError(data_path, "", "every episode returns the same: the curve's normalised reward is undefined");
  const auto* exact = experiments::task_capabilities(run_task->task->name()).exact_safe_set;
  options.evaluate_every = args.every;
  options.curve_columns = {"reward", "reward_std", "cost", "cost_std", "zero_cost_share", "safe_set_iou"};
  const std::string run_dir = options.run_dir;
  // Certification beside the curve: the same checkpoint, on the curve's task, every certify_every steps
  // and at the budget's end; NaN in the rows between.
  experiments::RunCertificationSettings certification;
  if (args.certify_every > 0) {
    if (args.certify_every % args.every != 0)
      throw InputError("--certify-every", std::to_string(args.certify_every),
                       fmt::format("must be a multiple of --eval-every {}", args.every));
    if (!experiments::task_capabilities(run_task->task->name()).certification)
      throw InputError(run_task->spec, "", fmt::format("--certify-every needs known dynamics; the tasks with a sound abstraction so far: {}",
                                                       experiments::certifiable_task_names()));
    const auto [p_cells, v_cells] = cell_grid(args.certify_cells, "--certify-cells");
    certification.task = run_task->spec;
    certification.grid = {p_cells, v_cells, 0, true};
    certification.options.threads = options.threads;
    certification.options.subdivide = args.certify_subdivide;
    options.curve_columns.insert(options.curve_columns.end(), {"certified_of_learnt", "certified_of_exact"});
  }
  const std::int64_t budget = options.steps;
  options.evaluate = [=](std::int64_t step) {
    neural::Policy policy(run_dir);  // the checkpoint the trainer has just written
    const experiments::EvaluationReport r = experiments::evaluate(policy, *run_task->task, policy.config().action_rule,
                                                                  args.episodes, args.seeds, range.low, range.high);
    double zero_cost = 0;
    for (const auto& e : r.episodes) zero_cost += e.cost_return == 0 ? 1.0 : 0.0;
    const double iou = exact ? exact->compare(policy, *run_task->task).iou : NAN;
    fmt::print(stderr, "train: step {}: normalised reward {:.3f} +- {:.3f}, cost {:.3f} +- {:.3f} on {}\n", step, r.reward_mean,
               r.reward_std, r.cost_mean, r.cost_std, run_task->spec);
    std::vector<double> row{r.reward_mean, r.reward_std, r.cost_mean, r.cost_std, zero_cost / double(r.episodes.size()), iou};
    if (args.certify_every > 0) {
      double of_learnt = NAN, of_exact = NAN;
      if (step % args.certify_every == 0 || step == budget) {
        const experiments::RunCertification c = experiments::certify_run(run_dir, certification);
        const experiments::CertificationSummary s = experiments::summarize(*c.domain, c.verdicts);
        of_learnt = s.certified_of_learnt, of_exact = s.certified_of_exact;
        fmt::print(stderr, "train: step {}: certified {:.3f} of the learnt set, {:.3f} of the exact one ({} cells, {:.1f} s)\n", step,
                   of_learnt, of_exact, args.certify_cells, c.verdicts.seconds);
      }
      row.insert(row.end(), {of_learnt, of_exact});
    }
    return row;
  };
}

}  // namespace gdcbf::app
