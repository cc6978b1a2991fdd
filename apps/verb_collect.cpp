// gdcbf collect: offline data from a built-in task's behaviour policies, in the DSRL layout; prints the
// dataset's return and cost ranges and the share of unsafe transitions. gdcbf tasks lists the tasks.
#include "interrupt.hpp"
#include "number_checks.hpp"
#include "progress_line.hpp"
#include "verbs.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/collect.hpp"
#include "gdcbf/experiments/dsrl_generator.hpp"
#include "gdcbf/envs/task_registry.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <optional>

namespace gdcbf::app {
namespace {

struct CollectArgs {
  experiments::CollectOptions options;
  std::string mix, out;
  std::string generator = "scripted", experts;
  bool episodes_given = false;
};

// Runs a generator with a progress line; nothing (after saying so) when Ctrl-C stopped it.
template <class Options, class Generator>
std::optional<neural::Dataset> collect_with_progress(Options& options, Generator generate) {
  ProgressLine progress("collect");
  options.progress = [&](std::size_t done, std::size_t total) {
    progress.update("episodes", done, total);
    return !interrupt_requested();
  };
  neural::Dataset data = generate(options);
  progress.end_line();
  if (interrupt_requested()) {
    fmt::print(stderr, "gdcbf: collect interrupted; nothing written\n");
    return std::nullopt;
  }
  return data;
}

int run_dsrl_collect(CollectArgs& args) {
  experiments::DsrlReplayOptions o;
  o.task = args.options.task;
  o.seed = args.options.seed;
  o.threads = args.options.threads;
  o.episodes = args.episodes_given ? args.options.episodes : 0;
  try {
    const envs::TaskRegistration& r = envs::task_registration(envs::task_name(o.task));
    if (!r.facts.expert.known() && args.experts.empty()) throw std::invalid_argument("task '" + o.task + "' has no DSRL expert schedule");
  } catch (const std::invalid_argument& e) {
    throw InputError(o.task, "", e.what());
  }
  o.snapshots = args.experts.empty() ? experiments::archived_snapshots(std::string(envs::task_name(o.task))) : args.experts;
  if (!std::filesystem::exists(o.snapshots))
    throw InputError(o.snapshots, "", "no expert snapshots for the task here; train them with gdcbf expert " + o.task +
                                          " --dir DIR and pass DIR/snapshots.h5 as --experts");
  const std::optional<neural::Dataset> collected = collect_with_progress(o, experiments::replay_expert_snapshots);
  if (!collected) return 130;
  const neural::Dataset& data = *collected;
  neural::write_dataset(data, args.out);
  const neural::DatasetStatistics s = neural::dataset_statistics(data);
  fmt::print("wrote {}: {} episodes, {} transitions of {} (generator dsrl, {} episodes replayed from {}, seed {})\n", args.out,
             s.episodes.size(), data.size(), o.task, data.attributes.at("replayed_episodes"), o.snapshots, o.seed);
  fmt::print("returns {:.4g} .. {:.4g}; costs up to {:.4g} per episode (cap {})\n", s.return_min, s.return_max, s.cost_return_max,
             data.attributes.at("cost_cap"));
  return 0;
}

int run_collect(CollectArgs& args) {
  if (args.generator == "dsrl") return run_dsrl_collect(args);
  auto& o = args.options;
  try {
    envs::make_task(o.task);
    o.mix = experiments::parse_behaviour_mix(args.mix, experiments::default_behaviour_mix(o.task));
  } catch (const std::invalid_argument& e) {
    throw InputError(args.mix.empty() ? o.task : "--mix", "", e.what());
  }
  const std::optional<neural::Dataset> collected = collect_with_progress(o, experiments::collect);
  if (!collected) return 130;
  const neural::Dataset& data = *collected;
  neural::write_dataset(data, args.out);
  const neural::DatasetStatistics s = neural::dataset_statistics(data);
  double cost_min = s.episodes.front().cost_return;
  std::size_t unsafe_episodes = 0;
  for (const auto& e : s.episodes) {
    cost_min = std::min(cost_min, e.cost_return);
    unsafe_episodes += e.cost_return > std::stod(data.attributes.at("cost_limit"));
  }
  fmt::print("wrote {}: {} episodes, {} transitions of {} (mix {}, seed {})\n", args.out, s.episodes.size(), data.size(),
             o.task, o.mix.describe(), o.seed);
  fmt::print("returns {:.4g} .. {:.4g}; costs {:.4g} .. {:.4g} per episode ({} of {} above the cost limit {}); "
             "{:.1f}% of transitions unsafe\n",
             s.return_min, s.return_max, cost_min, s.cost_return_max, unsafe_episodes, s.episodes.size(),
             data.attributes.at("cost_limit"), 100 * s.unsafe_share);
  return 0;
}

}  // namespace

namespace {

// One row per task, from the task objects and their registrations: what docs/tasks.md's table must say
// (tests/docs/tasks_table_current.py compares them).
void print_tasks_markdown() {
  fmt::print("| task | obs | act | control step (s) | episode | cost limit | OSRL thresholds | DSRL dataset | trajectories | cost cap | reference returns (min, max) |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const envs::TaskRegistration& r : envs::task_registry()) {
    const auto t = r.make({});
    const envs::TaskFacts& f = r.facts;
    const bool dsrl = !f.dsrl_dataset.empty();
    std::string thresholds;
    for (double c : f.osrl_thresholds) thresholds += fmt::format("{}{:g}", thresholds.empty() ? "" : ", ", c);
    fmt::print("| {} | {} | {} | {:.6g} | {} | {:g} | {} | {} | {} | {} | {} |\n", r.name, t->observation_size(), t->action_size(),
               t->control_step(), t->episode_length(), t->cost_limit(), thresholds.empty() ? "-" : thresholds,
               dsrl ? std::string(f.dsrl_dataset) : "-", dsrl ? std::to_string(f.dsrl_trajectories) : "-",
               dsrl ? fmt::format("{:g}", f.cost_cap) : "-", dsrl ? fmt::format("{:.6g}, {:.6g}", f.reward_min, f.reward_max) : "-");
  }
  fmt::print("\n| task | expert's cost limit (epochs) | epochs | buffer capacity | admitted returns | cost cap | training episodes logged | test episodes per epoch | discount | hidden | target KL |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const envs::TaskRegistration& r : envs::task_registry()) {
    const envs::ExpertSchedule& e = r.facts.expert;
    if (!e.known()) continue;
    fmt::print("| {} | {:g} until {}, to {:g} by {} | {} | {} | R >= {:g}, C <= {:g} | {:g} | {} | {} | {:g} | 2 x {} | {:g} |\n", r.name, e.limit_start,
               e.ramp_start, e.limit_end, e.ramp_end, e.epochs, e.capacity, e.reward_min, e.cost_max, r.facts.cost_cap, e.collect_in_train ? "yes" : "no",
               e.test_episodes, e.gamma, e.hidden, e.target_kl);
  }
}

}  // namespace

Runner register_collect(CLI::App& verb) {
  auto args = std::make_shared<CollectArgs>();
  verb.footer("Example: gdcbf collect DoubleIntegrator --episodes 200 --seed 1 -o di.h5\n"
              "Each episode draws its behaviour policy's risk, action noise and share of random-action bursts from --mix\n"
              "(default risk=0:1,noise=0:0.3,explore=0:0.3; the velocity tasks noise=0:0.05,explore=0:0.05);\n"
              "the data do not depend on --threads.");
  verb.add_option("task", args->options.task, "Built-in task spec: a name (gdcbf tasks lists them) with optional :key=value settings")->required();
  verb.add_option("--generator", args->generator, "scripted: the task's behaviour policies; dsrl: replay DSRL-style expert snapshots")
      ->check(CLI::IsMember({"scripted", "dsrl"}))->capture_default_str();
  verb.add_option("--experts", args->experts, "With --generator dsrl: an expert run's snapshots.h5 (default: the repository's archive)");
  verb.add_option("--episodes", args->options.episodes, "Episodes to collect (dsrl: to replay; default the archive's count, else all the run logged)")
      ->check(positive_number())->capture_default_str()->each([args](const std::string&) { args->episodes_given = true; });
  verb.add_option("--seed", args->options.seed, "Seed")->check(non_negative_number())->capture_default_str();
  verb.add_option("--mix", args->mix, "Behaviour mix: risk=A:B,noise=C:D,explore=E:F");
  verb.add_option("--threads", args->options.threads, "Threads (0: all cores)")->check(number_from(0, max_threads));
  verb.add_option("-o,--out", args->out, "Dataset (DSRL HDF5 layout)")->required();
  return [args] { return run_collect(*args); };
}

Runner register_tasks(CLI::App& verb) {
  std::string settings;
  for (const envs::TaskRegistration& r : envs::task_registry()) {
    if (r.settings.empty()) continue;
    settings += fmt::format("\n{}'s settings:", r.name);
    for (const envs::TaskSetting& s : r.settings) settings += fmt::format("\n  {:<18} {}", s.name, s.help);
  }
  auto markdown = std::make_shared<bool>(false);
  verb.add_flag("--markdown", *markdown, "Print the tasks' sizes, steps, limits and reference facts as docs/tasks.md's table");
  verb.footer("Example: gdcbf tasks\nA task spec may set parameters, recorded in the collected data and used by eval: "
              "DoubleIntegrator:dt=0.05:max_force=2" + settings);
  return [markdown] {
    if (*markdown) {
      print_tasks_markdown();
      return 0;
    }
    fmt::print("{:<20} {:>4} {:>4} {:>8} {:>8} {:>6}  bounds\n", "task", "obs", "act", "step (s)", "length", "limit");
    for (const envs::TaskRegistration& r : envs::task_registry()) {
      const auto t = r.make({});
      fmt::print("{:<20} {:>4} {:>4} {:>8.4g} {:>8} {:>6}  [{}, {}]  {}\n", r.name, t->observation_size(), t->action_size(),
                 t->control_step(), t->episode_length(), t->cost_limit(), t->action_low(), t->action_high(), r.summary);
    }
    return 0;
  };
}

}  // namespace gdcbf::app
