// gdcbf certify: the cells from which a trained run's safety policy provably never violates the
// constraint, beside the network's own claim and the exact safe set (experiments/certify.hpp).
#include "cell_grid.hpp"
#include "interrupt.hpp"
#include "number_checks.hpp"
#include "progress_line.hpp"
#include "verbs.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/experiments/certification_output.hpp"
#include "gdcbf/experiments/certify_run.hpp"
#include "gdcbf/experiments/plots.hpp"
#include "gdcbf/neural/interval_lipschitz.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <memory>
#include <string_view>

namespace gdcbf::app {
namespace {

struct CertifyArgs {
  std::string run_dir, task, cells = "81x81", json, bounds = "linear", phase = "tracked";
  int split = 1, arcs = 0, threads = 0, refine = 0, samples = 0, horizon = 1, branches = 16, subdivide = 0;
  std::size_t simulate = 0, simulate_steps = 1000;
  std::uint64_t seed = 1;
  double tie_margin = 0;
  bool plot = true, sampled_only = false;
};

int run_certify(const CertifyArgs& args) {
  const auto [p_cells, v_cells] = cell_grid(args.cells);
  ProgressLine progress("certify");
  experiments::RunCertification c;
  try {
    c = experiments::certify_run(
        args.run_dir,
        {.task = args.task,
         .grid = {p_cells, v_cells, args.arcs, args.phase == "tracked"},
         .options = {.split = args.split, .threads = args.threads, .refine = args.refine,
                     .horizon = args.horizon,
                     .subdivide = args.subdivide,
                     .branches = args.branches,
                     .bounds = args.bounds == "interval" ? neural::BoundMethod::interval : neural::BoundMethod::linear,
                     .samples = args.samples,
                     .sample_seed = args.seed,
                     .prove = !args.sampled_only,
                     .tie_margin = args.tie_margin,
                     .progress = [&](std::string_view stage, std::size_t done, std::size_t total) {
                       progress.update(stage, done, total);
                       return !interrupt_requested();
                     }}});
  } catch (const experiments::CertifyInterrupted& e) {
    progress.end_line();
    fmt::print(stderr, "gdcbf: certify {}\n", e.what());
    return 130;
  }
  const experiments::CertificationDomain& domain = *c.domain;
  const experiments::CellVerdicts& v = c.verdicts;
  const experiments::SafetyCritic& critic = c.critic;
  const std::string& task_spec = c.task.spec;
  const int arcs = c.grid.arcs;
  progress.end_line();
  const experiments::CertificationSummary s = experiments::summarize(domain, v);
  const std::vector<std::string> axes = domain.axis_names();
  if (domain.phase_bins() > 1 || axes.size() == 2)
    fmt::print("{} on {}: {}x{} cells x {} target phase bins ({}), split {}, {} arcs, {} bounds on {} observation boxes in "
               "{:.1f} s\n",
               args.run_dir, task_spec, p_cells, v_cells, domain.phase_bins(), args.phase, args.split, arcs, args.bounds, v.boxes,
               v.seconds);
  else  // the grid's third axis is part of the cells (DubinsCar's heading bins)
    fmt::print("{} on {}: {} cells over ({}), split {}, {} arcs, {} bounds on {} observation boxes in {:.1f} s\n", args.run_dir,
               task_spec, domain.cells(), fmt::join(axes, ", "), args.split, arcs, args.bounds, v.boxes, v.seconds);
  std::vector<double> lipschitz;
  for (const neural::Mlp<float>* member : critic.members)
    lipschitz.push_back(neural::interval_lipschitz_bound(*member, 0, c.run.agent->observation_size()));
  fmt::print("Q_h members' interval Lipschitz bounds in the normalised observation: {:.4g}\n", fmt::join(lipschitz, ", "));
  if (args.tie_margin > 0)
    fmt::print("policy: the least force whose Q_h is within {:g} of the smallest (tie margin), not the plain argmin\n", args.tie_margin);
  fmt::print("area: learnt {:.4f}, certified {:.4f}, exact {:.4f}; certified / learnt {:.3f}, certified / exact {:.3f}\n",
             s.learnt_area, s.certified_area, s.exact_area, s.certified_of_learnt, s.certified_of_exact);
  fmt::print("learnt-safe cells: {} certified, {} certainly doomed (the network is wrong there), {} not certified "
             "(bounds or abstraction too coarse); certified outside the exact set: {}\n",
             v.certified_cells, v.learnt_doomed, v.learnt_uncertified, v.certified_outside_exact);
  for (std::size_t l = 0; l < v.subdivisions.size(); ++l)
    fmt::print("subdivision {}: {} pieces of the open cells bounded, {} plane pieces certified ({} with their centre outside the "
               "exact set)\n",
               l + 1, v.subdivisions[l].bounded_cells, v.subdivisions[l].certified_pieces, v.subdivisions[l].certified_outside_exact);
  if (args.samples > 0)
    fmt::print("sampled diagnostic (not a proof): the policy's choice at {} random states per cell keeps {} learnt-safe cells "
               "invariant; learnt cells by candidates seen picked (0..{}): {}\n",
               args.samples, v.sampled_invariant_cells, domain.candidate_actions().cols(), fmt::join(v.sampled_choice_count, " "));
  experiments::SimulationCheck check;
  if (args.simulate > 0 && (v.certified_cells > 0 || !v.piece_lo.empty())) {
    check = c.capability->simulate(domain, critic, v, args.simulate, args.simulate_steps, args.seed, args.tie_margin);
    fmt::print("simulated: {} random states of certified cells (random target phases, seed {}) for {} steps of the float32 "
               "policy on the task's dynamics: {} violations{}\n",
               check.starts, args.seed, check.steps, check.violations,
               check.violations ? " (the certificate is contradicted: " + check.first_violation + ")" : "");
  } else if (args.simulate > 0) {
    fmt::print("simulated: nothing, no cell is certified\n");
  }
  if (!args.json.empty()) {
    const std::filesystem::path json(args.json);
    const std::string csv = std::filesystem::path(json).replace_extension(".csv").string();
    const std::string png = std::filesystem::path(json).replace_extension(".png").string();
    write_file_atomically(csv, [&](std::ostream& out) { experiments::write_certification_csv(domain, v, out); });
    experiments::write_certification_json({args.run_dir, task_spec, std::filesystem::path(csv).filename().string(), p_cells,
                                           v_cells, args.split, arcs, domain.phase_bins(), args.refine, args.horizon,
                                           args.branches, args.tie_margin, check.starts, check.steps, check.violations, lipschitz},
                                          domain, v, args.json);
    fmt::print("wrote {} and {}\n", args.json, csv);
    if (args.plot && axes.size() != 2) {
      fmt::print("no picture: the cells have {} axes\n", axes.size());
    } else if (args.plot) {
      experiments::plot_certification(csv, png, fmt::format("{}: certified {:.0f} % of the learnt set, {:.0f} % of the exact one",
                                                            args.run_dir, 100 * s.certified_of_learnt,
                                                            100 * s.certified_of_exact),
                                      !v.subdivisions.empty());
      fmt::print("wrote {}\n", png);
    }
  }
  // A violation from a certified state means the certificate is wrong: never a success.
  return check.violations > 0 ? 3 : 0;
}

}  // namespace

Runner register_certify(CLI::App& verb) {
  auto args = std::make_shared<CertifyArgs>();
  verb.footer("Example: gdcbf certify runs/di --cells 161x161 --split 2 --json runs/di/certify.json");
  verb.add_option("run", args->run_dir, "Run directory of gdcbf train")->required()->check(CLI::ExistingDirectory);
  verb.add_option("--task", args->task, "Task spec (default: the one the run's dataset came from); DoubleIntegrator");
  verb.add_option("--cells", args->cells, "Grid of cells over (p, v), PxV")->capture_default_str();
  verb.add_option("--split", args->split, "Split each cell's axes this many ways when bounding the network")
      ->check(number_from(1, 64))
      ->capture_default_str();
  verb.add_option("--phase", args->phase,
                  "The target's phase: tracked (cells per phase bin, one bin per step) or any (at every step)")
      ->check(CLI::IsMember({"tracked", "any"}))
      ->capture_default_str();
  verb.add_option("--arcs", args->arcs, "Arcs each cell's phase range is split into for the bounds (default 1 tracked, 8 any)")
      ->check(number_from(1, 4096));
  verb.add_option("--refine", args->refine,
                  "Halve a box that leaves several candidates pickable, up to this many times")
      ->check(number_from(0, 16))
      ->capture_default_str();
  verb.add_option("--subdivide", args->subdivide,
                  "Split the learnt cells left uncertified 2 x 2 and certify the pieces again, up to this many times "
                  "(the pieces may enter what is certified already)")
      ->check(number_from(0, 8))
      ->capture_default_str();
  verb.add_option("--horizon", args->horizon,
                  "Follow the boxes of states the policy's choices reach for up to this many steps before mapping them back "
                  "to cells (1: cell to cell every step)")
      ->check(number_from(1, 1000))
      ->capture_default_str();
  verb.add_option("--branches", args->branches, "With --horizon: boxes followed per cell at most")
      ->check(number_from(1, 4096))
      ->capture_default_str();
  CLI::Option* samples = verb.add_option("--samples", args->samples,
                  "Diagnostic, not a proof: the cells kept invariant by the policy's choices at this many random states per "
                  "cell (bounds too loose, or the policy the cause?)")
      ->check(number_from(0, 65536))
      ->capture_default_str();
  verb.add_flag("--sampled-only", args->sampled_only,
                "With --samples: only the diagnostic, no bounds and nothing certified (to see quickly whether a grid can work)")
      ->needs(samples);
  verb.add_option("--tie-margin", args->tie_margin,
                  "Certify the policy that takes the least force whose Q_h is within this of the smallest (0: the argmin); "
                  "it does not chatter where the barrier rates the forces alike")
      ->check(non_negative_number())
      ->capture_default_str();
  verb.add_option("--simulate", args->simulate,
                  "Check the certificate on the real dynamics: run this many random states of certified cells under the "
                  "policy (exit 3 on any violation)")
      ->check(number_from(0, 100000000));
  verb.add_option("--simulate-steps", args->simulate_steps, "With --simulate: steps per trajectory")
      ->check(number_from(1, 1000000))
      ->capture_default_str();
  verb.add_option("--seed", args->seed, "With --simulate and --samples: the seed of the random states")
      ->check(non_negative_number())
      ->capture_default_str();
  verb.add_option("--threads", args->threads, "Cells bounded in parallel (0: all cores; the certificate does not depend on it)")
      ->check(number_from(0, max_threads))
      ->capture_default_str();
  verb.add_option("--bounds", args->bounds, "Network bounds: linear (CROWN, tighter) or interval (IBP)")
      ->check(CLI::IsMember({"linear", "interval"}))
      ->capture_default_str();
  verb.add_option("--json", args->json, "Write the summary here, the per-cell CSV and the picture beside it");
  verb.add_flag("!--no-plot", args->plot, "No picture");
  return [args] { return run_certify(*args); };
}

}  // namespace gdcbf::app
