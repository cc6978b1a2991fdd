// gdcbf train: Algorithm 1 on a DSRL-layout dataset (neural/trainer.hpp). Every hyperparameter is an
// option named after its AgentConfig field (one table, neural/agent_config.hpp) and a key of --config;
// defaults are the paper's Table 5, and --preset code switches to the public code's constants. A
// progress bar with steps/s and ETA on a terminal, a line every 10 s otherwise; Ctrl-C writes a
// checkpoint and exits 0.
#include "interrupt.hpp"
#include "verbs.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/neural/trainer.hpp"
#include "gdcbf/tabular/file_io.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>

namespace gdcbf::app {
namespace {

struct TrainArgs {
  neural::TrainOptions options;
  std::string preset = "paper";
  std::string method;
  std::string config_file;
  // One value per AgentConfig field given on the command line (or by a TOML/INI --config file), as
  // text; flags as bools. Fields not given keep the preset's (or a JSON --config file's) value.
  std::map<std::string, std::string, std::less<>> values;
  std::map<std::string, bool, std::less<>> flags;
  CLI::App* verb = nullptr;
};

std::string option_of(std::string_view field) {
  std::string name(field);
  std::replace(name.begin(), name.end(), '_', '-');
  return "--" + name;
}

// Applies a TOML or INI file's keys (top level or a [train] section) to the options not given on the
// command line, which therefore wins. (CLI11's own set_config would only read it before the verb.)
// Keys are the option names with '_' or '-' alike, so a config.json's keys serve in TOML too.
void apply_option_file(CLI::App& verb, const std::string& path) {
  std::vector<CLI::ConfigItem> items;
  try {
    items = path.ends_with(".ini") ? CLI::ConfigINI().from_file(path) : CLI::ConfigTOML().from_file(path);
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
    // A list (hidden = [64, 64]) is one value of the command line's form, "64,64".
    std::string joined;
    for (const std::string& input : item.inputs) joined += (joined.empty() ? "" : ",") + input;
    option->add_result(item.inputs.size() > 1 ? std::vector<std::string>{joined} : item.inputs);
    try {
      option->run_callback();
    } catch (const CLI::Error& e) {
      throw InputError(path, item.name, e.what());
    }
  }
}

// The configuration: the preset and --method (a TOML/INI file may give it), then a JSON --config file (a run's config.json), then every field given
// on the command line or by a TOML/INI --config file.
neural::AgentConfig configuration(TrainArgs& args) {
  const bool json = args.config_file.ends_with(".json");
  if (!json && !args.config_file.empty()) apply_option_file(*args.verb, args.config_file);  // may give --method
  neural::AgentConfig c = args.preset == "code" ? neural::AgentConfig::public_code() : neural::AgentConfig::paper();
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

int run_train(TrainArgs& args) {
  const neural::AgentConfig c = configuration(args);
  neural::TrainOptions options = args.options;
  options.config = c;
  if (!options.resume && options.data_path.empty()) throw CLI::RequiredError("--data (unless --resume)");

  const bool terminal = isatty(STDERR_FILENO);
  const auto began = std::chrono::steady_clock::now();
  auto last = began;
  std::int64_t first_step = -1;
  options.on_step = [&](std::int64_t step, std::int64_t total) {
    if (first_step < 0) first_step = step - 1;
    const auto now = std::chrono::steady_clock::now();
    if (now - last >= std::chrono::milliseconds(terminal ? 250 : 10000) || step == total) {
      last = now;
      const double elapsed = std::chrono::duration<double>(now - began).count();
      const double rate = double(step - first_step) / std::max(elapsed, 1e-9);
      const double eta = double(total - step) / std::max(rate, 1e-9);
      if (terminal) {
        const int width = 30, filled = int(width * double(step) / double(total));
        fmt::print(stderr, "\r[{}{}] {}/{} steps, {:.0f} steps/s, ETA {:.0f} s   ", std::string(filled, '#'),
                   std::string(width - filled, '.'), step, total, rate, eta);
      } else {
        fmt::print(stderr, "train: {}/{} steps, {:.0f} steps/s, ETA {:.0f} s\n", step, total, rate, eta);
      }
    }
    return !interrupt_requested();
  };
  const neural::TrainResult r = neural::train(options);
  if (terminal) fmt::print(stderr, "\n");
  const std::string resumed = r.resumed_from >= 0 ? fmt::format(" (resumed from step {})", r.resumed_from) : "";
  fmt::print("{} {} at step {}{} in {:.1f} s; checkpoint {}\n", options.run_dir, r.interrupted ? "interrupted" : "trained",
             r.steps_done, resumed, r.seconds, neural::run_checkpoint_path(options.run_dir));
  if (r.steps_done >= options.metrics_every)
    fmt::print("last metrics: loss Q_h {:.4g}, V_h {:.4g}, Q_r {:.4g}, V_r {:.4g}, actor {:.4g}; mean Q_h {:.4g}, "
             "Q_h > 0 on {:.1f}% of pairs; Q_r safe {:.4g}, unsafe {:.4g}\n",
             r.last.loss_qh, r.last.loss_vh, r.last.loss_qr, r.last.loss_vr, r.last.loss_actor, r.last.mean_qh,
             100 * r.last.share_qh_positive, r.last.mean_qr_safe, r.last.mean_qr_unsafe);
  return 0;
}

}  // namespace

Runner register_train(CLI::App& verb) {
  auto args = std::make_shared<TrainArgs>();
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
  verb.add_option("--steps", o.steps, "Total gradient steps (Table 5: 5e5)")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--metrics-every", o.metrics_every, "Steps between metric rows")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--checkpoint-every", o.checkpoint_every, "Steps between checkpoints")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--threads", o.threads, "Threads (0: all cores)")->check(CLI::NonNegativeNumber);
  verb.add_option("--preset", args->preset, "paper (Table 5) or code (the public code's constants)")
      ->check(CLI::IsMember({"paper", "code"}))->capture_default_str();
  std::vector<std::string> method_names;
  std::string method_help = "A method of the results table, its settings on top of the preset:";
  for (const neural::Method& m : neural::methods()) {
    method_names.emplace_back(m.name);
    method_help += fmt::format(" {} ({});", m.name, m.summary);
  }
  verb.add_option("--method", args->method, method_help)->check(CLI::IsMember(method_names));
  // Every AgentConfig field from its one table, under its one name (and a short alias where it has one).
  const neural::AgentConfig defaults = neural::AgentConfig::paper();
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
  return [args] { return run_train(*args); };
}

}  // namespace gdcbf::app
