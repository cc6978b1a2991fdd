// gdcbf critics: the trained critics on dataset pairs (a sample, or one episode in order) as CSV, with
// the reward and V_h, V_r at the state, and the paper's Figure 3 (Q_r against Q_h, the boundary at Q_h = 0).
#include "number_checks.hpp"
#include "verbs.hpp"

#include "gdcbf/experiments/critics_sample.hpp"
#include "gdcbf/experiments/plots.hpp"

#include <fmt/core.h>

#include <memory>

namespace gdcbf::app {
namespace {

struct CriticsArgs {
  std::string run_dir, out;
  experiments::CriticsRequest request;
  bool plot = true;
};

int run_critics(const CriticsArgs& args) {
  const std::string out = args.out.empty() ? args.run_dir + "/critics" : args.out;
  const experiments::CriticsSample r = experiments::sample_critics(args.run_dir, args.request, out + ".csv");
  fmt::print("wrote {}.csv: {} pairs, {} with cost > 0; Q_h > 0 on {}; mean Q_r {:.4g} where Q_h <= 0, {:.4g} where Q_h > 0\n",
             out, r.pairs, r.unsafe_pairs, r.positive, r.mean_qr_safe, r.mean_qr_unsafe);
  if (args.plot) {
    experiments::plot_critics_scatter(out + ".csv", out + ".png", "critics on dataset pairs; the safe set is Q_h <= 0");
    fmt::print("wrote {}.png\n", out);
  }
  return 0;
}

}  // namespace

Runner register_critics(CLI::App& verb) {
  auto args = std::make_shared<CriticsArgs>();
  verb.footer("Example: gdcbf critics runs/first --data data.h5   # runs/first/critics.csv and critics.png");
  verb.add_option("run", args->run_dir, "Run directory of gdcbf train")->required()->check(CLI::ExistingDirectory);
  verb.add_option("--data", args->request.data_path, "Dataset (default: the one the run was trained on)")->check(CLI::ExistingFile);
  verb.add_option("-o,--out", args->out, "Output prefix (default RUN/critics)");
  verb.add_option("--pairs", args->request.pairs, "Dataset pairs to sample")->check(positive_number())->capture_default_str();
  verb.add_option("--seed", args->request.seed, "Seed of the sample")->check(non_negative_number())->capture_default_str();
  verb.add_option("--episode", args->request.episode,
                  "Instead of a sample, every pair of this dataset episode (0-based) in order: Q_r and V_r along a trajectory")
      ->check(non_negative_number());
  verb.add_flag("!--no-plot", args->plot, "Only the CSV");
  return [args] { return run_critics(*args); };
}

}  // namespace gdcbf::app
