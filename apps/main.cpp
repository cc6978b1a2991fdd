// gdcbf: one program with verbs (docs/cli.md). Exit codes: 0 success, 1 bad input or failed run
// (one line on stderr), 2 bad usage (one line on stderr). Compiled twice: as gdcbf-all with every verb,
// and with GDCBF_EXACT_ENGINE_ONLY as gdcbf, which runs the exact engine's verbs and hands the rest to
// gdcbf-all (all_verbs.hpp).
#include "interrupt.hpp"
#include "verbs.hpp"
#ifdef GDCBF_EXACT_ENGINE_ONLY
#include "all_verbs.hpp"
#endif

#include "gdcbf/tabular/huge_page_setting.hpp"
#include "gdcbf/core/input_error.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <exception>
#include <map>

namespace {

// CLI11 reports errors over several lines; the program's contract is a single line.
std::string first_line(const std::string& text) {
  const auto end = text.find('\n');
  return end == std::string::npos ? text : text.substr(0, end);
}

// CLI11 words a value its option's type cannot hold as "Could not convert: --steps = 1e3"; this says what
// the option takes, as the range checks do (number_checks.hpp). Any other message is kept.
std::string conversion_message(const std::string& message, const CLI::App& app) {
  const std::string prefix = "Could not convert: ";
  const auto equals = message.find(" = ");
  if (!message.starts_with(prefix) || equals == std::string::npos) return message;
  const std::string name = message.substr(prefix.size(), equals - prefix.size()), value = message.substr(equals + 3);
  const CLI::Option* option = app.get_option_no_throw(name);
  for (const CLI::App* verb : app.get_subcommands())
    if (!option) option = verb->get_option_no_throw(name);
  if (!option) return message;
  const std::string type = option->get_type_name();
  const bool list = option->get_items_expected_max() > 1;
  const std::string wanted = type.starts_with("INT") || type.starts_with("UINT") ? (list ? "whole numbers" : "a whole number")
                             : type.starts_with("FLOAT")                         ? (list ? "numbers" : "a number")
                                                                                 : "";
  if (wanted.empty()) return message;
  return fmt::format("{}: expected {}{}, got '{}'", name, wanted, list ? " separated by commas" : "", value);
}

}  // namespace

int main(int argc, char** argv) {
#ifdef GDCBF_EXACT_ENGINE_ONLY
  if (!gdcbf::app::runs_here({argv, std::size_t(argc)})) return gdcbf::app::run_all_verbs(argv);
#endif
  try {
    gdcbf::tabular::check_huge_page_setting();
  } catch (const gdcbf::InputError& e) {
    fmt::print(stderr, "gdcbf: {}\n", e.what());
    return 1;
  }
  CLI::App app{"gdcbf: persistent-safety-set guided offline safe reinforcement learning.\n"
               "Learns control barrier functions Q_h by iterating a generalized Bellman operator.\n"
               "Example: gdcbf solve gen:leakage --psi smooth",
               "gdcbf"};
  app.set_version_flag("--version", std::string("gdcbf ") + GDCBF_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  std::map<const CLI::App*, gdcbf::app::Runner> runners;
  const auto add = [&](const char* name, const char* description, auto registrar) {
    CLI::App* verb = app.add_subcommand(name, description);
    runners[verb] = registrar(*verb);
  };
  // The exact engine's verbs (all that gdcbf runs itself: all_verbs.hpp), then the trainer's.
  add("solve", "Iterate the safety operator B on a model to its fixed point Q_h*", gdcbf::app::register_solve);
  add("verify", "Check every statement of the paper on one model, with witnesses", gdcbf::app::register_verify);
  add("audit", "Check the statements over thousands of generated models", gdcbf::app::register_audit);
  add("leakage", "Compare the standard and the safety-aware (Eq. 12) reward critics", gdcbf::app::register_leakage);
  add("render", "Draw the safe set, Q_h values and safety policy with Graphviz", gdcbf::app::register_render);
#ifndef GDCBF_EXACT_ENGINE_ONLY
  add("convert", "Write a model as gdcbf-mdp/1 JSON, PRISM explicit files or Storm DRN", gdcbf::app::register_convert);
  add("train", "Train the safety and reward critics and the actor on an offline dataset (Algorithm 1)",
      gdcbf::app::register_train);
  add("tasks", "List the built-in continuous tasks", gdcbf::app::register_tasks);
  add("collect", "Collect an offline dataset from a task's behaviour policies", gdcbf::app::register_collect);
  add("expert", "Train DSRL's online TRPO-Lagrangian expert on a task at its moving cost limit, logging every episode",
      gdcbf::app::register_expert);
  add("summary", "A dataset's episodes on the reward-cost plane: counts, ranges, cost tenths, DSRL's scatter", gdcbf::app::register_summary);
  add("corrupt", "Hide the costs of high-cost episodes (DSRL's outlier option)", gdcbf::app::register_corrupt);
  add("eval", "Evaluate a trained run on a task (normalised reward and cost)", gdcbf::app::register_eval);
  add("report", "Tables (Markdown, CSV) and learning curves from evaluated runs", gdcbf::app::register_report);
  add("certify", "Prove where a trained run's safety policy keeps the system safe for ever (DoubleIntegrator)",
      gdcbf::app::register_certify);
  add("critics", "Write and plot a trained run's Q_h and Q_r on dataset pairs (Figure 3)", gdcbf::app::register_critics);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string message = conversion_message(first_line(e.what()), app);
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-')
      message = fmt::format("unknown verb '{}' (run gdcbf --help for the list)", argv[1]);
    else if (dynamic_cast<const CLI::RequiredError*>(&e) && app.get_subcommands().empty())
      message = "a verb is required (run gdcbf --help for the list)";
    fmt::print(stderr, "gdcbf: {}\n", message);
    return 2;
  }

  gdcbf::app::install_interrupt_handler();
  try {
    for (const CLI::App* verb : app.get_subcommands()) return runners.at(verb)();
  } catch (const CLI::Error& e) {
    fmt::print(stderr, "gdcbf: {}\n", first_line(e.what()));
    return 2;
  } catch (const gdcbf::InputError& e) {
    fmt::print(stderr, "gdcbf: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gdcbf: error: {}\n", first_line(e.what()));
    return 1;
  }
  return 0;
}
