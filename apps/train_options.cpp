#include "train_options.hpp"

#include "number_checks.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/text_file.hpp"
#include "gdcbf/neural/run_settings.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <utility>

namespace gdcbf::app {
namespace {

std::string option_of(std::string_view field) {
  std::string name(field);
  std::replace(name.begin(), name.end(), '_', '-');
  return "--" + name;
}

}  // namespace

// The settings in make_config's order (neural/run_settings.hpp): the preset and --method (a TOML or INI
// file may give either), a JSON --config file (a run's config.json; on --resume the run's own), a TOML
// or INI file's keys, then every option given on the command line.
neural::TrainOptions configuration(TrainArgs& args) {
  const CLI::App& verb = *args.verb;
  const std::string& file = args.config_file;
  neural::SettingsSources sources;
  sources.preset = verb.count("--preset") > 0 ? args.preset : "";
  sources.method = args.method;
  const std::string own_record = neural::run_config_path(args.options.run_dir);
  if (file.ends_with(".json")) {
    sources.record = read_text_file(file);
    sources.record_name = file;
  } else if (!file.empty()) {
    sources.file = neural::read_settings_text(read_text_file(file), file.ends_with(".ini"), file);
    sources.file_name = file;
  } else if (args.options.resume && std::filesystem::exists(own_record)) {
    sources.record = read_text_file(own_record);
    sources.record_name = own_record;
  }
  for (const neural::ConfigField& field : neural::config_fields()) {
    if (field.name == "method" || verb.count(option_of(field.name)) == 0) continue;
    sources.overrides.emplace_back(field.name, field.flag ? (args.flags[std::string(field.name)] ? "true" : "false")
                                                          : args.values[std::string(field.name)]);
  }
  const neural::TrainOptions& given = args.options;
  for (const auto& [key, value] : {std::pair{"steps", given.steps}, std::pair{"metrics_every", given.metrics_every},
                                   std::pair{"checkpoint_every", given.checkpoint_every}})
    if (verb.count(option_of(key)) > 0) sources.overrides.emplace_back(key, std::to_string(value));
  if (verb.count("--data") > 0) sources.overrides.emplace_back("data", given.data_path);
  neural::RunSettings settings;
  try {
    settings = neural::make_config(sources);
  } catch (const neural::SettingsError& e) {
    using Source = neural::SettingsError::Source;
    switch (e.source) {
      case Source::preset:
      case Source::method: throw InputError(sources.file.empty() ? "--" + e.key : file, e.key, e.problem);
      case Source::record: throw InputError(sources.record_name, e.key, e.problem);
      case Source::file: throw InputError(file, e.key, e.problem);
      case Source::override: throw InputError(option_of(e.key), "", e.problem);
      case Source::range: throw InputError("gdcbf train", "", e.what());
    }
  }
  neural::TrainOptions o = neural::train_options(settings);
  o.run_dir = given.run_dir;
  o.resume = given.resume;
  o.threads = verb.count("--threads") == 0 && settings.threads >= 0 ? settings.threads : given.threads;
  return o;
}

void declare_train_options(CLI::App& verb, TrainArgs& a) {
  TrainArgs* args = &a;
  args->verb = &verb;
  auto& o = args->options;
  verb.footer("Example: gdcbf train --data data.h5 -o runs/first --steps 20000 --psi smooth\n"
              "         gdcbf train -o runs/first --resume --steps 40000      # continue bit for bit\n"
              "A run directory holds config.json, metrics.csv and checkpoint.h5. --config RUN/config.json trains\n"
              "with a run's configuration again; a TOML or INI file may set any option (`psi = \"smooth\"`,\n"
              "`steps = 20000`). The command line wins over both.");
  verb.add_option("--config", args->config_file,
                  "A run's config.json, or a TOML or INI file with any of these options (the command line wins)")
      ->check(CLI::ExistingFile);
  verb.add_option("--data", o.data_path, "Dataset in the DSRL HDF5 layout")->check(CLI::ExistingFile);
  verb.add_option("-o,--out", o.run_dir, "Run directory")->required();
  verb.add_flag("--resume", o.resume, "Continue the run in --out from its checkpoint");
  verb.add_option("--steps", o.steps, "Total gradient steps (Table 5: 5e5)")->check(positive_number())->capture_default_str();
  verb.add_option("--metrics-every", o.metrics_every, "Steps between metric rows")->check(positive_number())->capture_default_str();
  verb.add_option("--checkpoint-every", o.checkpoint_every, "Steps between checkpoints")->check(positive_number())->capture_default_str();
  verb.add_option("--threads", o.threads, "Threads (0: all cores)")->check(number_from(0, max_threads));
  verb.add_option("--preset", args->preset,
                  "recommended (Table 5 with Smooth, tau_h 0.05, normalised observations), paper (Table 5 as printed) or "
                  "code (the public code's constants)")
      ->check(CLI::IsMember({"recommended", "paper", "code"}))->capture_default_str();
  std::vector<std::string> method_names;
  std::string method_help = "A method of the results table, its settings on top of the preset:";
  for (const neural::Method& m : neural::methods()) {
    method_names.emplace_back(m.name);
    method_help += fmt::format(" {} ({});", m.name, m.summary);
  }
  verb.add_option("--method", args->method, method_help)->check(CLI::IsMember(method_names));
  // Every AgentConfig field from its one table, under its one name (and a short alias where it has one).
  const neural::AgentConfig defaults = neural::AgentConfig::recommended();
  for (const neural::ConfigField& field : neural::config_fields()) {
    if (field.name == "method") continue;  // its option is --method, which brings the method's settings
    std::string names = option_of(field.name);
    if (!field.alias.empty()) names += ",--" + std::string(field.alias);
    if (field.flag) {
      verb.add_flag(names, args->flags[std::string(field.name)], std::string(field.help));
    } else {
      // A value that does not parse is a usage error (exit 2), as for any other option.
      const auto parses = [name = std::string(field.name)](const std::string& text) {
        neural::AgentConfig scratch;
        try {
          neural::set_config_field(scratch, name, text);
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      };
      verb.add_option(names, args->values[std::string(field.name)], std::string(field.help))
          ->default_str(neural::config_field_text(defaults, field.name))
          ->check(CLI::Validator(parses, "", std::string(field.name)));
    }
  }
}

}  // namespace gdcbf::app
