// gdcbf audit: the theorem checks over thousands of generated models (tabular/audit.hpp). Prints the
// statement x mixing function table, the derived conditions checked over the same models, and saves
// the smallest counterexample of each failing cell as gdcbf-mdp/1. Ctrl-C stops after the cases in
// flight and reports the finished ones.
#include "gdcbf/experiments/audit_json.hpp"
#include "interrupt.hpp"
#include "number_checks.hpp"
#include "progress_line.hpp"
#include "verbs.hpp"

#include "gdcbf/tabular/audit.hpp"
#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/tabular/mdp_json.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <memory>
#include <sstream>

namespace gdcbf::app {
namespace {

struct AuditArgs {
  std::uint64_t seed = 1;
  std::size_t cases = 5000;
  int threads = 0;
  std::string counterexamples = "audit-counterexamples";
  std::string json, markdown;
};

std::string cell_text(const tabular::AuditCell& cell) {
  const std::size_t decided = cell.holds + cell.fails;
  if (decided + cell.undecided == 0) return "n/a";
  const std::size_t n = decided + cell.undecided;
  std::string text = cell.fails > 0 ? fmt::format("fails {}/{}", cell.fails, n) : fmt::format("holds {}/{}", cell.holds, n);
  if (cell.undecided > 0) text += fmt::format(" ({} undecided)", cell.undecided);
  return text;
}

// The summary as a Markdown table: what proofs/README.md quotes and the audit test compares.
std::string markdown_table(const tabular::AuditResult& r, std::uint64_t seed) {
  std::ostringstream out;
  out << fmt::format("Audit of {} models (seed {}): `holds k/n` holds in k of the n models where the statement applies,\n"
                     "`fails k/n` fails in k of them.\n\n", r.completed, seed);
  out << "| id | paper | statement |";
  for (const PsiInfo& psi : builtin_psis) out << ' ' << psi.name << " |";
  out << "\n|---|---|---|";
  for (std::size_t i = 0; i < builtin_psis.size(); ++i) out << "---|";
  out << '\n';
  for (const auto& s : tabular::statements()) {
    out << fmt::format("| {} | {} | {} |", s.id, s.paper, s.text);
    for (const PsiInfo& psi : builtin_psis) out << ' ' << cell_text(r.cell(s.id, psi.name)) << " |";
    out << '\n';
  }
  return out.str();
}

std::string condition_line(const tabular::AuditCell& cell) {
  const auto& t = *cell.condition;
  std::string line = fmt::format("met in {} models ({} fail: {}), not met in {} ({} fail)", t.met_holds + t.met_fails,
                                 t.met_fails, t.met_fails == 0 ? "no violation" : "VIOLATED", t.unmet_holds + t.unmet_fails,
                                 t.unmet_fails);
  if (std::isfinite(t.largest_failing_ratio))
    line += fmt::format("; search: every failure has ratio <= {:.4g}, the holding models ratio >= {:.4g} (derived threshold 1)",
                        t.largest_failing_ratio, t.smallest_holding_ratio);
  return line;
}

int run_audit(const AuditArgs& args) {
  tabular::AuditOptions options;
  options.seed = args.seed;
  options.cases = args.cases;
  options.threads = args.threads;
  ProgressLine progress("audit");
  options.progress = [&](std::size_t done, std::size_t total) {
    progress.update("models", done, total);
    return !interrupt_requested();
  };
  const tabular::AuditResult r = tabular::run_audit(options);
  progress.end_line();

  fmt::print("audit: {} of {} models in {:.1f} s (seed {}):", r.completed, r.cases, r.seconds, args.seed);
  for (const auto& [family, count] : r.families) fmt::print(" {} {}", count, family);
  fmt::print("\n\n{:<3} {:<20} {:<62}", "id", "paper", "statement");
  for (const PsiInfo& psi : builtin_psis) fmt::print(" {:<18}", psi.name);
  fmt::print("\n");
  for (const auto& s : tabular::statements()) {
    fmt::print("{:<3} {:<20} {:<62}", s.id, s.paper, s.text);
    for (const PsiInfo& psi : builtin_psis) fmt::print(" {:<18}", cell_text(r.cell(s.id, psi.name)));
    fmt::print("\n");
  }

  fmt::print("\nconditions, where a statement fails (proofs/README.md):\n");
  for (const auto& cell : r.cells) {
    if (cell.fails == 0 || !cell.condition) continue;
    const std::string& text = cell.condition->example;
    fmt::print("  {} {}: {}\n      {}\n", cell.id, cell.psi, text.substr(0, text.find(':')), condition_line(cell));
  }

  bool wrote = false;
  for (const auto& cell : r.cells) {
    if (!cell.smallest) continue;
    if (!wrote) {
      std::filesystem::create_directories(args.counterexamples);
      fmt::print("\nsmallest counterexamples, in {}/:\n", args.counterexamples);
      wrote = true;
    }
    const std::string path = fmt::format("{}/{}-{}.json", args.counterexamples, cell.id, cell.psi);
    tabular::write_mdp_json_file(cell.smallest->model, path);
    fmt::print("  {:<28} {} states: {}\n      {}\n", path, cell.smallest->model.num_states(), cell.smallest->spec,
               cell.smallest_check->witness);
  }
  if (!args.markdown.empty())
    write_file_atomically(args.markdown, [&](std::ostream& out) { out << markdown_table(r, args.seed); });
  if (!args.json.empty())
    write_file_atomically(args.json, [&](std::ostream& out) { out << experiments::audit_json(r, args.seed) << '\n'; });
  if (r.interrupted) {
    fmt::print(stderr, "gdcbf: audit interrupted after {} of {} models; the tables above count those\n", r.completed, r.cases);
    return 130;
  }
  return 0;
}

}  // namespace

Runner register_audit(CLI::App& verb) {
  auto args = std::make_shared<AuditArgs>();
  verb.footer(fmt::format("Example: gdcbf audit --cases 5000 --markdown audit.md\n"
                          "Each case is a generated model (random MDP, gridworld, corridor or chute; gamma 0.6/0.9/0.99; cost\n"
                          "scale 1/4/25) checked for each built-in mixing function ({}). `gdcbf verify SPEC --cost-scale M\n"
                          "--psi P` reproduces a case from the spec printed with its counterexample.",
                          fmt::join(builtin_psi_names(), ", ")));
  verb.add_option("--cases", args->cases, "Number of generated models")->check(positive_number())->capture_default_str();
  verb.add_option("--seed", args->seed, "Seed of the model generator")->check(non_negative_number())->capture_default_str();
  verb.add_option("--threads", args->threads, "Threads (0: all cores)")->check(number_from(0, max_threads));
  verb.add_option("--counterexamples", args->counterexamples, "Directory for the smallest counterexamples")
      ->capture_default_str();
  verb.add_option("--markdown", args->markdown, "Write the summary table as Markdown here");
  verb.add_option("--json", args->json, "Write the whole audit as gdcbf-audit/1 JSON here");
  return [args] { return run_audit(*args); };
}

}  // namespace gdcbf::app
