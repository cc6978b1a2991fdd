#include "train_options.hpp"

#include "number_checks.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/file_io.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <sstream>

namespace gdcbf::app {
namespace {

std::string option_of(std::string_view field) {
  std::string name(field);
  std::replace(name.begin(), name.end(), '_', '-');
  return "--" + name;
}

// CLI11's message for an option's value starts with the option ("--threads: ..."), and a field's own
// check with the field ("hidden: ..."): after "file: key: " either says the key again.
std::string without_option_name(std::string message, const std::string& key) {
  if (message.starts_with("--"))
    if (const auto colon = message.find(": "); colon != std::string::npos) message.erase(0, colon + 2);
  if (message.starts_with(key + ": ")) message.erase(0, key.size() + 2);
  return message;
}

}  // namespace

// Applies a TOML or INI text's keys (top level or a [train] section) to the options not given on the
// command line, which therefore wins. (CLI11's own set_config would only read it before the verb.)
// Keys are the option names with '_' or '-' alike, so a config.json's keys serve in TOML too.
void apply_option_text(CLI::App& verb, const std::string& text, bool ini, const std::string& path) {
  std::vector<CLI::ConfigItem> items;
  try {
    std::istringstream in(text);
    items = ini ? CLI::ConfigINI().from_config(in) : CLI::ConfigTOML().from_config(in);
  } catch (const CLI::Error& e) {
    throw InputError(path, "", e.what());
  }
  for (const CLI::ConfigItem& item : items) {
    if (item.name == "++" || item.name == "--") continue;  // section markers
    if (!(item.parents.empty() || (item.parents.size() == 1 && item.parents[0] == "train")))
      throw InputError(path, item.fullname(), "only top-level keys or a [train] section");
    CLI::Option* option = verb.get_option_no_throw(option_of(item.name));
    if (!option || item.name == "config") throw InputError(path, item.name, "not an option of gdcbf train");
    if (option->count() > 0) continue;
    // `key = [` (an unclosed list) reaches here with no value at all, and CLI11's flag callback reads the
    // first value unchecked.
    if (item.inputs.empty()) throw InputError(path, item.name, "has no value");
    // A list (hidden = [64, 64]) is one value of the command line's form, "64,64".
    std::string joined;
    for (const std::string& input : item.inputs) joined += (joined.empty() ? "" : ",") + input;
    option->add_result(item.inputs.size() > 1 ? std::vector<std::string>{joined} : item.inputs);
    try {
      option->run_callback();
    } catch (const CLI::Error& e) {
      throw InputError(path, item.name, without_option_name(e.what(), item.name));
    }
  }
}

// The configuration: the preset and --method (a TOML/INI file may give it), then a JSON --config file (a run's config.json), then every field given
// on the command line or by a TOML/INI --config file.
neural::AgentConfig configuration(TrainArgs& args) {
  const bool json = args.config_file.ends_with(".json");
  if (!json && !args.config_file.empty())
    apply_option_text(*args.verb, tabular::read_text_file(args.config_file), args.config_file.ends_with(".ini"), args.config_file);  // may give --method
  neural::AgentConfig c = args.preset == "code"    ? neural::AgentConfig::public_code()
                          : args.preset == "paper" ? neural::AgentConfig::paper()
                                                   : neural::AgentConfig::recommended();
  if (!args.method.empty()) neural::apply_method(c, args.method);
  if (json) {
    try {
      c = neural::config_from_json(tabular::read_text_file(args.config_file), c);
    } catch (const std::exception& e) {
      throw InputError(args.config_file, "", e.what());
    }
  }
  for (const neural::ConfigField& field : neural::config_fields()) {
    if (field.name == "method") continue;  // --method, above
    const std::string option = option_of(field.name);
    if (args.verb->count(option) == 0) continue;
    try {
      neural::set_config_field(c, field.name, field.flag ? (args.flags[std::string(field.name)] ? "true" : "false")
                                                         : args.values[std::string(field.name)]);
    } catch (const std::invalid_argument& e) {
      throw InputError(option, "", e.what());
    }
  }
  try {
    neural::validate(c);
  } catch (const std::invalid_argument& e) {
    throw InputError("gdcbf train", "", e.what());
  }
  return c;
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
