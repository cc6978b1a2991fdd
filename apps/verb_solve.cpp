// gdcbf solve: value iteration of the safety operator to its fixed point, printed as a summary and
// optionally written as gdcbf-solution/1 JSON.
#include "interrupt.hpp"
#include "model_argument.hpp"
#include "number_checks.hpp"
#include "psi_option.hpp"
#include "verbs.hpp"

#include "gdcbf/core/psi.hpp"
#include "gdcbf/tabular/solve_pipeline.hpp"
#include "gdcbf/tabular/solve_settings.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/tabular/load_model.hpp"
#include "gdcbf/tabular/solution_json.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <fmt/core.h>

#include <chrono>
#include <memory>
#include <optional>
#include <unistd.h>

namespace gdcbf::app {
namespace {

struct SolveArgs {
  ModelArgument model;
  std::string psi = "smooth";
  double gamma = 0;  // 0: the model's
  tabular::SolveSettings settings;
  std::string out;
  std::size_t show = 20;
  bool exact_set = false;
  std::string q0;
  std::string dataset;
  std::string renumber = "none";
};

// One line per second on stderr while iterating, so long solves show they are alive.
class SweepProgress {
 public:
  bool operator()(std::size_t iteration, double residual) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ >= std::chrono::seconds(1)) {
      last_ = now;
      fmt::print(stderr, "solve: sweep {} residual {:.3e}\n", iteration, residual);
    }
    return !interrupt_requested();
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

int run_solve(const SolveArgs& args) {
  const tabular::Model model = args.model.load_model();
  tabular::PipelineOptions pipeline;
  if (!args.dataset.empty()) pipeline.dataset = tabular::read_transition_samples(model, args.dataset);
  pipeline.breadth_first = args.renumber == "bfs";
  if (!args.q0.empty()) pipeline.q0 = tabular::read_solution_q(model, args.q0);
  const double gamma = args.gamma > 0 ? args.gamma : model.gamma;
  const PsiKind kind = *parse_psi_kind(args.psi);
  tabular::SolveOptions options = tabular::make_solve_options(args.settings);
  options.on_sweep = SweepProgress{};

  const auto start = std::chrono::steady_clock::now();
  const tabular::PipelineResult result = tabular::solve_model(model, make_builtin_psi(kind, gamma), pipeline, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const tabular::Solution& solution = result.solution;
  const auto& restricted = result.restricted;
  if (restricted)
    fmt::print("dataset {}: {} triples; pairs seen {} of {}; data-end states {}; terminal pairs {}\n", args.dataset,
               pipeline.dataset->size(), restricted->original.size(), model.num_choices(), restricted->data_end_states,
               restricted->terminal_pairs);

  std::size_t safe_states = 0, safe_pairs = 0, uncertain = 0;
  for (double v : solution.v) safe_states += v <= 0.0;
  for (double q : solution.q) {
    safe_pairs += q <= 0.0;
    uncertain += !tabular::verdict_certain(q, solution.error_bound);
  }
  fmt::print("model {}: {} states, {} choices, {} transitions\n", model.name.empty() ? args.model.spec : model.name,
             model.num_states(), model.num_choices(), model.num_transitions());
  fmt::print("psi {} gamma {} aggregation {}{}\n", to_string(kind), gamma, tabular::to_string(options.aggregation.kind),
             options.aggregation.kind == tabular::Aggregation::Kind::max ? "" : fmt::format(" tau {}", args.settings.tau));
  if (solution.iterations == 0)
    fmt::print("no sweep (--max-iter 0): Q = Q0, error bound infinite, every numeric verdict uncertain\n");
  else
    fmt::print("{} after {} sweeps ({:.3f} s): residual {:.3e}, error bound {:.3e}\n",
               solution.converged ? "converged" : (solution.interrupted ? "INTERRUPTED" : "NOT converged"),
               solution.iterations, seconds, solution.residual, solution.error_bound);
  fmt::print("persistently safe states {} of {}; safe pairs {} of {}; uncertain verdicts {}\n", safe_states,
             model.num_states(), safe_pairs, model.num_choices(), uncertain);
  std::optional<tabular::ExactSafeSet> exact;
  if (args.exact_set) {
    exact = tabular::compute_exact_safe_set(model);
    fmt::print("graph-exact safe states {} of {} (exact, whatever the sweeps)\n", exact->num_safe_states,
               model.num_states());
  }
  const std::size_t shown = std::min<std::size_t>(args.show, model.num_states());
  for (tabular::Index s = 0; s < shown; ++s) {
    fmt::print("  {:<16} V {:>13.6g} {}\n", model.state_names[s], solution.v[s],
               solution.v[s] <= 0 ? "safe" : "doomed");
    for (auto c = model.first_choice(s); c < model.end_choice(s); ++c)
      fmt::print("      {:<12} Q {:>13.6g}{}{}\n", model.action_name(c), solution.q[c],
                 tabular::verdict_certain(solution.q[c], solution.error_bound) ? "" : "  (uncertain)",
                 restricted && !restricted->seen[c] ? "  (not in the dataset: h)" : "");
  }
  if (shown < model.num_states()) fmt::print("  ... {} more states (--show N, or --out FILE)\n", model.num_states() - shown);

  if (!args.out.empty()) {
    const tabular::SolutionHeader header{to_string(kind), gamma, options.aggregation, exact ? &*exact : nullptr,
                                         restricted ? &restricted->seen : nullptr};
    write_file_atomically(args.out, [&](std::ostream& out) {
      tabular::write_solution_json(model, solution, header, out);
    });
    fmt::print("wrote {}\n", args.out);
  }
  if (solution.interrupted) {
    fmt::print(stderr, "gdcbf: solve interrupted after {} sweeps (residual {:.3e})\n", solution.iterations, solution.residual);
    return 130;
  }
  if (!solution.converged && args.settings.max_iter > 0) {
    fmt::print(stderr, "gdcbf: solve did not converge within {} sweeps (residual {:.3e} > tol {:.3e})\n",
               solution.iterations, solution.residual, args.settings.tol);
    return 1;
  }
  return 0;
}

}  // namespace

Runner register_solve(CLI::App& verb) {
  auto args = std::make_shared<SolveArgs>();
  verb.footer("Example: gdcbf solve gen:leakage --psi maximum --out leakage.json\n"
              "MODEL is a gdcbf-mdp/1 .json file or a gen: spec. Exit 1 when the iteration does not converge\n"
              "within --max-iter; Ctrl-C writes the partial solution (converged: false) and exits 130.\n"
              "--max-iter 0 sweeps nothing: every numeric verdict is uncertain, --exact-set's are exact.");
  add_model_argument(verb, args->model);
  verb.add_option("--psi", args->psi, "Mixing function")->check(psi_spelling())
      ->capture_default_str();
  verb.add_option("--gamma", args->gamma, "Discount (default: the model's)")->check(number_from(1e-12, 1.0 - 1e-12));
  verb.add_option("--aggregate", args->settings.aggregate, "Successor aggregation: max (Eq. 7) or expectile/quantile (Eq. 11)")
      ->check(CLI::IsMember(tabular::aggregate_names()))->capture_default_str();
  verb.add_option("--tau", args->settings.tau, "Level of the expectile or quantile")->check(number_from(0.0, 1.0))
      ->capture_default_str();
  verb.add_option("--tol", args->settings.tol, "Stop when the sup-norm change is <= this")->check(positive_number())
      ->capture_default_str();
  verb.add_option("--max-iter", args->settings.max_iter, "Most sweeps")->check(non_negative_number())->capture_default_str();
  verb.add_option("--sweep", args->settings.sweep, "jacobi or gauss-seidel")->check(CLI::IsMember(tabular::sweep_names()))
      ->capture_default_str();
  verb.add_option("--threads", args->settings.threads, "Threads (0: all cores)")->check(number_from(0, max_threads));
  verb.add_option("--out,-o", args->out, "Write the gdcbf-solution/1 JSON here");
  verb.add_option("--show", args->show, "States to print")->check(non_negative_number())->capture_default_str();
  verb.add_option("--q0", args->q0, "Start from the Q of this gdcbf-solution/1 file (default: Q0 = h)")
      ->check(CLI::ExistingFile);
  verb.add_option("--dataset", args->dataset,
                  "Dataset-restricted operator (A.4): successors limited to the `s a s'` triples in this file");
  verb.add_option("--renumber", args->renumber,
                  "Solve in another state order (bfs: breadth-first, for scattered successors); results keep the model's order")
      ->check(CLI::IsMember({"none", "bfs"}))->capture_default_str();
  verb.add_flag("--exact-set", args->exact_set,
                "Add the graph-exact verdict and the steps to an unavoidable violation to the JSON");
  return [args] { return run_solve(*args); };
}

}  // namespace gdcbf::app
