// gdcbf verify: every statement of the paper checked by computation on one model (theorem_checks.hpp),
// for each mixing function and gamma asked, printed as one table and optionally written as JSON.
#include "gdcbf/experiments/check_report.hpp"
#include "interrupt.hpp"
#include "model_argument.hpp"
#include "number_checks.hpp"
#include "progress_line.hpp"
#include "psi_option.hpp"
#include "verbs.hpp"

#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/core/atomic_file.hpp"

#include <fmt/core.h>

#include <memory>

namespace gdcbf::app {
namespace {

struct VerifyArgs {
  ModelArgument model;
  std::vector<std::string> psis = builtin_psi_names();
  std::vector<double> gammas;
  double cost_scale = 0;  // 0: the model's
  std::uint64_t seed = 1;
  bool public_code = false;
  std::string json;
};

int run_verify(const VerifyArgs& args) {
  tabular::Model m = args.model.load_model();
  if (args.cost_scale > 0) m = tabular::with_cost_scale(std::move(m), args.cost_scale);
  tabular::VerifyOptions options;
  options.psis.clear();
  for (const auto& name : args.psis) options.psis.push_back(*parse_psi_kind(name));
  options.gammas = args.gammas;
  options.seed = args.seed;
  options.public_code = args.public_code;
  ProgressLine progress("verify");
  std::size_t stages_done = 0, stages = 0;
  options.progress = [&](std::size_t done, std::size_t total) {
    stages_done = done, stages = total;
    progress.update("stages (a solve or a group of checks)", done, total);
    return !interrupt_requested();
  };
  const auto checks = tabular::verify_model(m, options);
  progress.end_line();
  const bool interrupted = stages_done < stages;
  const auto exact = tabular::compute_exact_safe_set(m);
  fmt::print("model {}: {} states, {} choices, {} transitions, cost scale {}; exact safe set: {} pairs, {} states\n\n",
             m.name, m.num_states(), m.num_choices(), m.num_transitions(), m.cost_scale, exact.num_safe_choices,
             exact.num_safe_states);
  experiments::print_check_table(stdout, checks);
  std::size_t fails = 0, undecided = 0;
  for (const auto& c : checks) {
    fails += c.verdict == tabular::Verdict::fails;
    undecided += c.verdict == tabular::Verdict::undecided;
  }
  fmt::print("\n{} checks: {} fail, {} undecided (seed {})\n", checks.size(), fails, undecided, args.seed);
  if (interrupted) {
    // The finished groups' verdicts stand; a report file would pass for the whole.
    fmt::print(stderr, "gdcbf: verify interrupted after {} of {} stages: the checks above are complete{}\n", stages_done, stages,
               args.json.empty() ? "" : "; no JSON written");
    return 130;
  }
  if (!args.json.empty()) {
    nlohmann::json report{{"format", "gdcbf-verify/1"},
                          {"model", m.name},
                          {"states", m.num_states()},
                          {"choices", m.num_choices()},
                          {"cost_scale", m.cost_scale},
                          {"seed", args.seed},
                          {"public_code", args.public_code}};
    report["checks"] = nlohmann::json::array();
    for (const auto& c : checks) report["checks"].push_back(experiments::check_to_json(c));
    write_file_atomically(args.json, [&](std::ostream& out) { out << report.dump(2) << '\n'; });
  }
  return 0;
}

}  // namespace

Runner register_verify(CLI::App& verb) {
  auto args = std::make_shared<VerifyArgs>();
  verb.footer("Example: gdcbf verify gen:corridor:8 --psi smooth,additive --gamma 0.9,0.99 --json report.json\n"
              "Verdicts: holds, fails (with a witness), n/a, undecided (a sign within the error bound of 0).\n"
              "proofs/README.md explains each statement and the conditions printed for failures.");
  add_model_argument(verb, args->model);
  verb.add_option("--psi", args->psis, "Mixing functions, comma-separated")
      ->delimiter(',')
      ->check(psi_spelling())
      ->capture_default_str();
  verb.add_option("--gamma", args->gammas, "Discounts, comma-separated (default: the model's)")
      ->delimiter(',')
      ->check(number_from(1e-6, 1.0 - 1e-9));
  verb.add_option("--cost-scale", args->cost_scale, "Recompute h = M c with this cost scale M")->check(positive_number());
  verb.add_option("--seed", args->seed, "Seed of the random pairs, starts and candidates")
      ->check(non_negative_number())
      ->capture_default_str();
  verb.add_flag("--public-code", args->public_code,
                "Check the public code's mixing functions (undiscounted maximum, offset additive)");
  verb.add_option("--json", args->json, "Write the checks as gdcbf-verify/1 JSON here");
  return [args] { return run_verify(*args); };
}

}  // namespace gdcbf::app
