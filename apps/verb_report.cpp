// gdcbf report: the results table and plots of run directories (experiments/report.hpp).
#include "number_checks.hpp"
#include "verbs.hpp"

#include "gdcbf/experiments/report.hpp"

#include <fmt/core.h>

#include <memory>

namespace gdcbf::app {

Runner register_report(CLI::App& verb) {
  auto args = std::make_shared<experiments::ReportOptions>();
  verb.footer("Example: gdcbf report runs/* -o report\n"
              "Each run needs its config.json and at least one eval*.json from gdcbf eval --json.");
  verb.add_option("runs", args->runs, "Run directories")->required()->check(CLI::ExistingDirectory);
  verb.add_option("-o,--out", args->out, "Output directory")->capture_default_str();
  verb.add_flag("!--no-plots", args->plots, "Only the tables");
  verb.add_flag("!--no-run-plots", args->run_plots,
                "No picture of a single run: only those that sum up several (by share, critics side by side)");
  verb.add_option("--scatter-pairs", args->scatter_pairs, "Dataset pairs in each run's Q_r-vs-Q_h scatter (0: none)")
      ->check(non_negative_number())
      ->capture_default_str();
  return [args] {
    const experiments::Report report = experiments::write_report(*args);
    fmt::print("{}", report.markdown);
    fmt::print("wrote {0}/report.md, {0}/report.csv, {0}/average.csv, {0}/runs.csv", args->out);
    for (const auto& p : report.pictures) fmt::print(", {}", p);
    fmt::print("\n");
    return 0;
  };
}

}  // namespace gdcbf::app
