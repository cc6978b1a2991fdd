// The readers as the fuzz targets drive them, one function per target: bytes in, the reader's one
// clean failure (InputError, and CLI11's usage errors for config files) accepted, anything else
// escaping. Shared by the libFuzzer programs (fuzz/*.cpp) and the regression suite that replays every
// finding in the normal builds (tests/fuzz_regressions_test.cpp).
#pragma once

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/neural/checkpoint.hpp"
#include "gdcbf/neural/dataset.hpp"
#include "gdcbf/neural/run_settings.hpp"
#include "gdcbf/tabular/dataset_restriction.hpp"
#include "gdcbf/tabular/drn.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/tabular/mdp_json.hpp"
#include "gdcbf/tabular/prism_explicit.hpp"
#include "gdcbf/tabular/solution_json.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::fuzz {

using Bytes = std::span<const std::uint8_t>;

inline std::string text_of(Bytes data) { return std::string(reinterpret_cast<const char*>(data.data()), data.size()); }

// Splits `text` at lines holding only `%%` into `parts` files (the rest empty): one input for readers
// of several files.
inline std::vector<std::string> split_files(const std::string& text, std::size_t parts) {
  std::vector<std::string> files(parts);
  std::size_t at = 0, part = 0;
  while (part < parts) {
    const std::size_t mark = text.find("\n%%\n", at);
    if (mark == std::string::npos || part + 1 == parts) {
      files[part] = text.substr(at);
      break;
    }
    files[part++] = text.substr(at, mark + 1 - at);
    at = mark + 4;
  }
  return files;
}

inline void mdp_json(Bytes data) { tabular::parse_mdp_json(text_of(data), "fuzz.json"); }

// .tra, .sta, .lab, .srew and .trew separated by `%%` lines; an empty part is a file that is not there.
// A directory of this process's own for readers fed from files, removed at its exit.
inline const std::filesystem::path& scratch_directory() {
  static const struct ScratchDirectory {
    std::filesystem::path path = std::filesystem::temp_directory_path() / fmt::format("gdcbf-fuzz-{}", ::getpid());
    ScratchDirectory() { std::filesystem::create_directories(path); }
    ~ScratchDirectory() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } scratch;
  return scratch.path;
}

// What a read gave, as text: every array of the model and its labels, or the error. A model the reader
// accepted must also pass validate(), which the PRISM and DRN readers leave out where their own checks
// of every row cover it (ModelBuilder::finish_checked): a model it refuses escapes as a logic_error.
inline std::string model_outcome(const std::function<tabular::LabelledModel()>& read) {
  try {
    const tabular::LabelledModel r = read();
    const tabular::Model& m = r.model;
    try {
      tabular::validate(m, "the model read");
    } catch (const InputError& e) {
      throw std::logic_error(std::string("the reader accepted a model that validate refuses: ") + e.what());
    }
    std::string out;
    const auto add = [&](const auto& values) {
      for (const auto& v : values) out += fmt::format("{} ", v);
      out += "| ";
    };
    add(m.choice_begin), add(m.transition_begin), add(m.successor), add(m.probability), add(m.reward);
    add(m.choice_action), add(m.action_names), add(m.initial), add(m.state_names.to_vector()), add(r.labels.names);
    for (const auto& members : r.labels.states) add(members);
    return out + r.state_variables;
  } catch (const InputError& e) {
    return std::string("error: ") + e.what();
  }
}

// The files' texts in memory, read in one pass; then the same files on disk, read as large files are
// (in pieces of 1 to 64 bytes, the rows in two parts where a state starts after their middle): both
// must give the same model, or the same first error. A difference escapes as a logic_error.
inline void prism(Bytes data) {
  const std::vector<std::string> parts = split_files(text_of(data), 5);
  const std::filesystem::path& dir = scratch_directory();
  const std::vector<std::string> extensions = {".tra", ".sta", ".lab", ".srew", ".trew"};
  tabular::PrismTexts files;
  files.tra_path = (dir / "fuzz.tra").string();
  files.tra = parts[0];
  const auto optional = [](const std::string& text) {
    return text.empty() ? std::nullopt : std::optional<std::string_view>(text);
  };
  files.sta = optional(parts[1]);
  files.lab = optional(parts[2]);
  files.srew = optional(parts[3]);
  files.trew = optional(parts[4]);
  const std::string whole = model_outcome([&] { return tabular::parse_prism_explicit(files); });
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto path = dir / ("fuzz" + extensions[i]);
    if (i > 0 && parts[i].empty()) {
      std::filesystem::remove(path);
      continue;
    }
    std::ofstream(path, std::ios::binary) << parts[i];
  }
  const std::size_t piece = 1 + data.size() % 64;
  const std::string in_parts = model_outcome([&] { return tabular::detail::read_prism_explicit(files.tra_path, piece, 0); });
  if (in_parts != whole)
    throw std::logic_error(fmt::format("read from disk in pieces of {} bytes: {}\nin memory: {}", piece, in_parts, whole));
}

// In memory in one pass, then from a file in pieces of 1 to 64 bytes with the body in two parts: the
// same model, or the same first error.
inline void drn(Bytes data) {
  const std::string text = text_of(data), path = (scratch_directory() / "fuzz.drn").string();
  const std::string whole = model_outcome([&] { return tabular::parse_drn(text, path); });
  std::ofstream(path, std::ios::binary) << text;
  const std::size_t piece = 1 + data.size() % 64;
  const std::string in_parts = model_outcome([&] { return tabular::detail::read_drn(path, piece, 0); });
  if (in_parts != whole)
    throw std::logic_error(fmt::format("read from disk in pieces of {} bytes: {}\nin memory: {}", piece, in_parts, whole));
}

inline void grid_map(Bytes data) { tabular::grid_world(tabular::parse_grid_map(text_of(data), "fuzz.map")); }

inline void gen_spec(Bytes data) { tabular::generate("gen:" + text_of(data)); }

inline void dataset_triples(Bytes data) {
  static const tabular::Model model = tabular::generate("gen:grid:4x3:slip=0.1:hazards=0.2");
  const auto samples = tabular::parse_transition_samples(model, text_of(data), "fuzz.txt");
  tabular::restrict_to_dataset(model, samples);
}

inline void solution(Bytes data) {
  static const tabular::Model model = tabular::generate("gen:grid:3x2:hazards=0.3");
  tabular::parse_solution_q(model, text_of(data), "fuzz.json");
}

// The first byte picks TOML (even) or INI (odd); the settings are then made and validated as gdcbf
// train and gdcbf.train make them (neural/run_settings.hpp), with the refusal as the program words it.
inline void train_config(Bytes data) {
  if (data.empty()) return;
  const bool ini = (data[0] & 1) != 0;
  const std::string path = ini ? "fuzz.ini" : "fuzz.toml";
  neural::SettingsSources sources;
  sources.preset = "";
  sources.file = neural::read_settings_text(text_of(data.subspan(1)), ini, path);
  sources.file_name = path;
  try {
    neural::make_config(sources);
  } catch (const neural::SettingsError& e) {
    throw InputError(path, e.key, e.problem);
  }
}

inline void dataset_h5(Bytes data) {
  neural::read_dataset_image({reinterpret_cast<const char*>(data.data()), data.size()}, "fuzz.h5");
}

inline void checkpoint_h5(Bytes data) {
  neural::read_checkpoint_image({reinterpret_cast<const char*>(data.data()), data.size()}, "fuzz.h5");
}

struct Reader {
  std::string_view name;
  void (*read)(Bytes);
};

inline const std::vector<Reader>& readers() {
  static const std::vector<Reader> all = {
      {"mdp_json", mdp_json},         {"prism", prism},       {"drn", drn},
      {"grid_map", grid_map},         {"gen_spec", gen_spec}, {"dataset_triples", dataset_triples},
      {"solution", solution},         {"train_config", train_config},
      {"dataset_h5", dataset_h5},     {"checkpoint_h5", checkpoint_h5}};
  return all;
}

// Runs one input; false when the reader failed any other way than InputError (the exception escapes
// in the fuzz programs, so that libFuzzer reports it).
inline void run(const Reader& reader, Bytes data) {
  try {
    reader.read(data);
  } catch (const InputError&) {
  }
}

}  // namespace gdcbf::fuzz
