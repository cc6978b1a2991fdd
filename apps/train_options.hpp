// The options of gdcbf train: every hyperparameter is an option named after its AgentConfig field (one
// table, neural/agent_config.hpp) and a key of --config (a run's config.json, or a TOML or INI file).
// How they combine is the library's (neural/run_settings.hpp: make_config), shared with the Python
// module; this file only declares the options and hands what was given to it.
#pragma once

#include "gdcbf/neural/trainer.hpp"

#include <CLI/CLI.hpp>

#include <map>
#include <string>

namespace gdcbf::app {

struct TrainArgs {
  neural::TrainOptions options;
  std::string preset = "recommended";
  std::string method;
  std::string config_file;
  // One value per AgentConfig field given on the command line (or by a TOML/INI --config file), as
  // text; flags as bools. Fields not given keep the preset's (or a JSON --config file's) value.
  std::map<std::string, std::string, std::less<>> values;
  std::map<std::string, bool, std::less<>> flags;
  CLI::App* verb = nullptr;
};

// Declares every option of gdcbf train on `verb`, bound to `args` (which must outlive it).
void declare_train_options(CLI::App& verb, TrainArgs& args);

// The run's options from the preset, --method, a --config file and every option given, in
// neural::make_config's order; InputError names the file or option and the key at fault.
neural::TrainOptions configuration(TrainArgs& args);

}  // namespace gdcbf::app
