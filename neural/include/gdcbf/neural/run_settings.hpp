// Everything that decides a trained run's numbers, and the one order in which its sources combine:
// a preset, then a method (a row of a results table), then a run's record (its config.json), then
// single settings (the command line, the Python keywords). gdcbf train and gdcbf.train both build their
// settings with make_config, and a run's config.json records what make_config reads back: the
// agent's settings, the budget, the data's path and checksum and the trainer's version.
#pragma once

#include "gdcbf/neural/agent_config.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gdcbf::neural {

// The training budget and the cadence of what a run writes (metric rows are part of its numbers).
struct RunBudget {
  std::int64_t steps = 500'000;  // Table 5: 5e5 gradient steps
  std::int64_t metrics_every = 1000;
  std::int64_t checkpoint_every = 50'000;
};

struct RunSettings {
  AgentConfig config;
  RunBudget budget;
  std::string data_path;      // empty: none given
  std::string data_checksum;  // empty: none; else the data must have it (check_data_checksum)
  int threads = -1;           // a settings file's threads; -1: not given (they do not change the numbers)
};

using SettingEntries = std::vector<std::pair<std::string, std::string>>;

// The sources of a run's settings, lowest precedence first.
struct SettingsSources {
  std::string preset = "recommended";  // recommended, paper or code
  std::string method;                  // empty: none
  std::string record;                  // a run's config.json text; empty: none
  std::string record_name;             // where the record came from, for messages
  SettingEntries file;                 // a TOML or INI file's keys (read_settings_text), which may also
  std::string file_name;               //   give the preset and method where the fields above do not
  // key -> value as the command line writes it ("256,256", "smooth", "true"): an AgentConfig field
  // (or its alias), a budget key (steps, metrics_every, checkpoint_every) or data. Later entries win.
  SettingEntries overrides;
};

// make_config's refusal: the source at fault, the key and the problem; what() is "key: problem".
struct SettingsError : std::invalid_argument {
  enum class Source { preset, method, record, file, override, range } source;
  std::string key, problem;
  SettingsError(Source s, std::string k, std::string p)
      : std::invalid_argument(k.empty() ? p : k + ": " + p), source(s), key(std::move(k)), problem(std::move(p)) {}
};

// A TOML (or, with `ini`, INI) text's keys, top level or in a [train] section, in order, with '-' read
// as '_' (a config.json's keys and the command line's option names serve alike) and a list
// (hidden = [64, 64]) as one value "64,64". Throws InputError naming `path` and the key.
SettingEntries read_settings_text(const std::string& text, bool ini, const std::string& path);

// The presets by name; throws std::invalid_argument listing them.
AgentConfig preset_config(std::string_view name);
const std::vector<std::string_view>& preset_names();

// Throws SettingsError naming the key of the first bad entry, or the field out of range (validate). Data
// given with another path than the record's drops the record's checksum (other data, on purpose).
RunSettings make_config(const SettingsSources& sources);

// The keys of a record that are not AgentConfig fields.
const std::vector<std::string_view>& record_keys();

// config.json: the agent's fields (config_to_json's keys), then steps, metrics_every,
// checkpoint_every, data, data_checksum and trainer_version.
std::string run_record_json(const RunSettings& settings);
// The agent's settings of a record (an older record without the budget keys reads the same).
AgentConfig agent_config_of_record(const std::string& record_text);

// "crc32:XXXXXXXX" of the file's bytes; std::invalid_argument naming the file if it cannot be read.
std::string data_checksum(const std::string& path);
// The file's checksum, after checking it against `expected` (empty: anything): throws
// std::invalid_argument when they differ. One read of the file serves the check and the record.
std::string check_data_checksum(const std::string& path, const std::string& expected);

// The version of the trainer a run was made with (the project's version).
std::string_view trainer_version();

}  // namespace gdcbf::neural
