// gdcbf expert: DSRL's data-collecting expert trained online on a built-in task at the task's moving
// cost limit (experiments/online_expert.hpp); resumes a run directory it finds, and writes the logged
// episodes' dataset when the run is done.
#include "interrupt.hpp"
#include "number_checks.hpp"
#include "verbs.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/dsrl_generator.hpp"
#include "gdcbf/experiments/online_expert.hpp"

#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <memory>

namespace gdcbf::app {
namespace {

struct ExpertArgs {
  experiments::ExpertOptions options;
  std::string dataset, archive;
  int archive_snapshots = 0;
  std::size_t archive_replay = 0;
  int every = 10;  // epochs between progress lines
};

int run_expert(ExpertArgs& args) {
  auto& o = args.options;
  try {
    const envs::TaskRegistration& r = envs::task_registration(envs::task_name(o.task));
    experiments::scaled_schedule(r.facts.expert, o.budget);
  } catch (const std::invalid_argument& e) {
    throw InputError(o.task, "", e.what());
  }
  const auto began = std::chrono::steady_clock::now();
  o.progress = [&](const experiments::ExpertEpoch& e) {
    if ((e.epoch + 1) % args.every == 0 || e.epoch + 1 == e.epochs)
      fmt::print(stderr, "expert: epoch {}/{}  limit {:.4g}  lambda {:.3g}  train R {:.4g} C {:.4g}  test R {:.4g} C {:.4g}  "
                         "buffer {} of {} offered  {:.3g} M steps  {:.0f} s\n",
                 e.epoch + 1, e.epochs, e.limit, e.multiplier, e.train_reward, e.train_cost, e.test_reward, e.test_cost, e.buffered,
                 e.offered, double(e.environment_steps) / 1e6,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
    return !interrupt_requested();
  };
  // A finished run is archived (or written) as it is, whatever options it was started with.
  const bool done = !args.archive.empty() && experiments::expert_run_finished(o.directory);
  const experiments::ExpertOutcome outcome = done ? experiments::ExpertOutcome{true, {}} : experiments::train_expert(o);
  if (!outcome.finished) {
    fmt::print(stderr, "gdcbf: expert interrupted after epoch {}; run it again to resume\n", outcome.last.epoch + 1);
    return 130;
  }
  if (!args.archive.empty()) {
    experiments::write_snapshot_archive((std::filesystem::path(o.directory) / "snapshots.h5").string(), args.archive, args.archive_snapshots,
                                           args.archive_replay);
    fmt::print("wrote {}: {} bytes\n", args.archive, std::filesystem::file_size(args.archive));
  }
  if (!args.dataset.empty()) {
    const neural::Dataset data = experiments::expert_dataset(o.directory);
    neural::write_dataset(data, args.dataset);
    fmt::print("wrote {}: {} episodes, {} transitions\n", args.dataset, data.attributes.at("episodes"), data.size());
  }
  return 0;
}

}  // namespace

Runner register_expert(CLI::App& verb) {
  auto args = std::make_shared<ExpertArgs>();
  verb.footer("Example: gdcbf expert BallRun --dir runs/expert-BallRun --budget 0.1 -o BallRun-dsrl.h5\n"
              "TRPO-Lagrangian with a PID multiplier, trained while the cost limit follows DSRL's schedule for the task\n"
              "(gdcbf tasks --markdown lists them); every logged episode is offered to DSRL's trajectory buffer. A run\n"
              "directory that exists is resumed. docs/dsrl-generator.md has the reference.");
  verb.add_option("task", args->options.task, "Built-in task with a DSRL expert schedule")->required();
  verb.add_option("--dir", args->options.directory, "Run directory (resumed if it holds a checkpoint)")->required();
  verb.add_option("--seed", args->options.seed, "Seed (DSRL's: 10)")->check(non_negative_number())->capture_default_str();
  verb.add_option("--budget", args->options.budget, "Share of DSRL's epochs, in (0, 1]")->capture_default_str();
  verb.add_option("--steps-per-epoch", args->options.steps_per_epoch, "Training steps per epoch (DSRL's: 10000)")
      ->check(positive_number())->capture_default_str();
  verb.add_option("--snapshots", args->options.snapshots, "Policies kept along the schedule for replay")->check(positive_number())
      ->capture_default_str();
  verb.add_option("--log-std-min", args->options.log_std_min,
                  "A floor under the policy's log std (default none, as FSRL; docs/dsrl-generator.md says when it is needed)");
  verb.add_option("--threads", args->options.threads, "Threads for a collect's episodes (0: all cores); the numbers do not depend on it")
      ->check(number_from(0, max_threads))->capture_default_str();
  verb.add_option("--every", args->every, "Epochs between progress lines")->check(positive_number())->capture_default_str();
  verb.add_option("--archive", args->archive, "When the run is done, its snapshots as the repository archives them (experiments/experts/TASK.h5.gz)");
  verb.add_option("--archive-snapshots", args->archive_snapshots,
                  "Snapshots the archive keeps, evenly spread, the first and last always (0: all; the replay's cover needs them)")
      ->check(number_from(0, 100000))->capture_default_str();
  verb.add_option("--archive-replay", args->archive_replay, "The archive's default replay count (default: every episode the run logged)");
  verb.add_option("-o,--out", args->dataset, "When the run is done, its buffer's episodes as a dataset (DSRL HDF5 layout)");
  return [args] { return run_expert(*args); };
}

}  // namespace gdcbf::app
