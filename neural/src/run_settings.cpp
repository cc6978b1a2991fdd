#include "gdcbf/neural/run_settings.hpp"

#include "gdcbf/core/input_error.hpp"

#include <CLI/Config.hpp>  // the TOML and INI readers only (all of CLI11 cost this file 3.7 s more)
#include <zlib.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace gdcbf::neural {
namespace {

using Source = SettingsError::Source;

std::int64_t whole_number(const std::string& text) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    throw std::invalid_argument(fmt::format("expected a whole number, got '{}'", text));
  return value;  // check_train_options refuses counts below 1, as for every other source
}

bool is_record_key(std::string_view key) {
  const auto& keys = record_keys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// An AgentConfig field's name from its name or alias; empty if neither.
std::string field_name(std::string key) {
  std::replace(key.begin(), key.end(), '-', '_');
  for (const ConfigField& f : config_fields()) {
    std::string alias(f.alias);
    std::replace(alias.begin(), alias.end(), '-', '_');
    if (key == f.name || (!alias.empty() && key == alias)) return std::string(f.name);
  }
  return key;
}

// One key of a record, a file or the overrides onto `s`; std::invalid_argument with the problem alone.
void set_key(RunSettings& s, const std::string& key, const std::string& text) {
  if (key == "steps") s.budget.steps = whole_number(text);
  else if (key == "metrics_every") s.budget.metrics_every = whole_number(text);
  else if (key == "checkpoint_every") s.budget.checkpoint_every = whole_number(text);
  else if (key == "data") s.data_path = text;
  else if (key == "data_checksum") s.data_checksum = text;
  else if (key == "trainer_version") {}  // what made the record: informative only
  else {
    try {
      set_config_field(s.config, key, text);
    } catch (const std::invalid_argument& e) {
      std::string problem = e.what();
      if (problem.starts_with(key + ": ")) problem.erase(0, key.size() + 2);
      throw std::invalid_argument(problem);
    }
  }
}

// The record's JSON object split into its agent part (for config_from_json) and the rest.
std::pair<nlohmann::json, nlohmann::json> split_record(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  if (!j.is_object()) throw std::invalid_argument("a configuration is a JSON object");
  nlohmann::json agent = nlohmann::json::object(), run = nlohmann::json::object();
  for (const auto& item : j.items()) (is_record_key(item.key()) ? run : agent)[item.key()] = item.value();
  return {agent, run};
}

std::string text_of_json(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_integer()) return std::to_string(value.get<std::int64_t>());
  return value.dump();  // set_key refuses what is no whole number
}

// The value of `key` among a file's entries, or empty.
std::string entry(const SettingEntries& entries, std::string_view key) {
  std::string value;
  for (const auto& [k, v] : entries)
    if (k == key) value = v;
  return value;
}

}  // namespace

const std::vector<std::string_view>& preset_names() {
  static const std::vector<std::string_view> names{"recommended", "paper", "code"};
  return names;
}

AgentConfig preset_config(std::string_view name) {
  if (name == "recommended") return AgentConfig::recommended();
  if (name == "paper") return AgentConfig::paper();
  if (name == "code") return AgentConfig::public_code();
  throw std::invalid_argument(fmt::format("unknown preset '{}' (recommended, paper, code)", name));
}

const std::vector<std::string_view>& record_keys() {
  static const std::vector<std::string_view> keys{"steps", "metrics_every", "checkpoint_every", "data", "data_checksum",
                                                  "trainer_version"};
  return keys;
}

SettingEntries read_settings_text(const std::string& text, bool ini, const std::string& path) {
  std::vector<CLI::ConfigItem> items;
  try {
    std::istringstream in(text);
    items = ini ? CLI::ConfigINI().from_config(in) : CLI::ConfigTOML().from_config(in);
  } catch (const CLI::Error& e) {
    throw InputError(path, "", e.what());
  }
  SettingEntries entries;
  for (const CLI::ConfigItem& item : items) {
    if (item.name == "++" || item.name == "--") continue;  // section markers
    if (!(item.parents.empty() || (item.parents.size() == 1 && item.parents[0] == "train")))
      throw InputError(path, item.fullname(), "only top-level keys or a [train] section");
    // `key = [` (an unclosed list) reaches here with no value at all.
    if (item.inputs.empty()) throw InputError(path, item.name, "has no value");
    std::string joined;
    for (const std::string& input : item.inputs) joined += (joined.empty() ? "" : ",") + input;
    entries.emplace_back(item.name, joined);
  }
  return entries;
}

RunSettings make_config(const SettingsSources& sources) {
  // Each stage's std::invalid_argument as a SettingsError of that stage and key.
  const auto stage = [](Source source, const std::string& key, auto&& run) {
    try {
      run();
    } catch (const SettingsError&) {
      throw;
    } catch (const nlohmann::json::exception& e) {
      throw SettingsError(source, key, e.what());
    } catch (const std::invalid_argument& e) {
      throw SettingsError(source, key, e.what());
    }
  };
  RunSettings s;
  const std::string file_preset = entry(sources.file, "preset"), file_method = entry(sources.file, "method");
  const std::string preset = sources.preset.empty() ? file_preset : sources.preset;
  const std::string method = sources.method.empty() ? file_method : sources.method;
  stage(Source::preset, "preset", [&] { s.config = preset_config(preset.empty() ? "recommended" : preset); });
  stage(Source::method, "method", [&] {
    if (!method.empty()) apply_method(s.config, method);
  });
  if (!sources.record.empty()) {
    std::pair<nlohmann::json, nlohmann::json> parts;
    stage(Source::record, "", [&] { parts = split_record(sources.record); });
    // config_from_json names the key itself.
    stage(Source::record, "", [&] { s.config = config_from_json(parts.first.dump(), s.config); });
    for (const auto& item : parts.second.items())
      stage(Source::record, item.key(), [&] { set_key(s, item.key(), text_of_json(item.value())); });
  }
  const std::string recorded_data = s.data_path;
  bool checksum_given = false;
  // No structured bindings below: clang 14 (the fuzz build) cannot capture one in a lambda.
  for (const auto& entry : sources.file) {
    const std::string& raw = entry.first;
    const std::string& text = entry.second;
    const std::string key = field_name(raw);
    if (key == "preset" || key == "method") continue;  // above
    stage(Source::file, raw, [&] {
      if (key == "threads") {
        const auto n = std::strtoll(text.c_str(), nullptr, 10);
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || n > 1024)
          throw std::invalid_argument(fmt::format("must be from 0 to 1024, got {}", text));
        s.threads = int(n);
      } else if (key == "config" || key == "out" || key == "resume" || key == "record") {
        throw std::invalid_argument("not a setting of a run (give it on the command line)");
      } else {
        set_key(s, key, text);
      }
    });
    checksum_given = checksum_given || key == "data_checksum";
  }
  for (const auto& entry : sources.overrides) {
    const std::string& raw = entry.first;
    const std::string& text = entry.second;
    const std::string key = field_name(raw);
    stage(Source::override, raw, [&] {
      if (key == "method" || key == "preset") throw std::invalid_argument("give it as the method or preset, not as a setting");
      set_key(s, key, text);
    });
    checksum_given = checksum_given || key == "data_checksum";
  }
  if (!checksum_given && s.data_path != recorded_data) s.data_checksum.clear();
  stage(Source::range, "", [&] { validate(s.config); });
  return s;
}

std::string run_record_json(const RunSettings& s) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(config_to_json(s.config));
  j["steps"] = s.budget.steps;
  j["metrics_every"] = s.budget.metrics_every;
  j["checkpoint_every"] = s.budget.checkpoint_every;
  j["data"] = s.data_path;
  j["data_checksum"] = s.data_checksum;
  j["trainer_version"] = std::string(trainer_version());
  return j.dump(2);
}

AgentConfig agent_config_of_record(const std::string& text) { return config_from_json(split_record(text).first.dump()); }

std::string data_checksum(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot read the data for its checksum");
  uLong crc = crc32(0L, Z_NULL, 0);
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), std::streamsize(buffer.size()));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(buffer.data()), uInt(in.gcount()));
  }
  if (in.bad()) throw std::invalid_argument(path + ": cannot read the data for its checksum");
  return fmt::format("crc32:{:08x}", crc);
}

std::string check_data_checksum(const std::string& path, const std::string& expected) {
  const std::string got = data_checksum(path);
  if (!expected.empty() && got != expected)
    throw std::invalid_argument(fmt::format("{}: the data's checksum is {}, the run's record says {}: not the run's data",
                                            path, got, expected));
  return got;
}

std::string_view trainer_version() { return GDCBF_TRAINER_VERSION; }

}  // namespace gdcbf::neural
