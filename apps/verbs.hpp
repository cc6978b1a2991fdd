// Each verb of the gdcbf program registers its options on a CLI11 subcommand and returns the function
// that runs it once parsing has succeeded. Runners return the process exit code (docs/cli.md: 0 success, 1 bad input or failed run, 2 usage).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace gdcbf::app {

using Runner = std::function<int()>;

Runner register_solve(CLI::App& app);
Runner register_leakage(CLI::App& app);
Runner register_render(CLI::App& app);
Runner register_convert(CLI::App& app);
Runner register_verify(CLI::App& app);
Runner register_audit(CLI::App& app);
Runner register_train(CLI::App& app);
Runner register_critics(CLI::App& app);
Runner register_collect(CLI::App& app);
Runner register_expert(CLI::App& app);
Runner register_summary(CLI::App& app);
Runner register_tasks(CLI::App& app);
Runner register_eval(CLI::App& app);
Runner register_corrupt(CLI::App& app);
Runner register_report(CLI::App& app);
Runner register_certify(CLI::App& app);

}  // namespace gdcbf::app
