#include "gdcbf/tabular/load_model.hpp"

#include "gdcbf/tabular/drn.hpp"
#include "gdcbf/core/text_file.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/mdp_json.hpp"
#include "gdcbf/tabular/prism_explicit.hpp"

#include <filesystem>

namespace gdcbf::tabular {
namespace {

LabelledModel read_any(const std::string& spec_or_path) {
  if (is_generator_spec(spec_or_path)) return {generate(spec_or_path), {}, {}};
  if (spec_or_path.ends_with(".json")) return {read_mdp_json(spec_or_path), {}, {}};
  if (spec_or_path.ends_with(".map")) {
    GridSpec grid = parse_grid_map(read_text_file(spec_or_path), spec_or_path);
    grid.name = std::filesystem::path(spec_or_path).stem().string();
    return {grid_world(grid), {}, {}};
  }
  if (spec_or_path.ends_with(".tra")) return read_prism_explicit(spec_or_path);
  if (spec_or_path.ends_with(".drn")) return read_drn(spec_or_path);
  throw InputError(spec_or_path, "", "unknown model format (expected .json, .map, .tra, .drn or a gen: spec)");
}

}  // namespace

LabelledModel load_labelled_model(const std::string& spec_or_path, const LoadOptions& options) {
  LabelledModel loaded = read_any(spec_or_path);
  if (!options.unsafe_label.empty()) {
    if (loaded.labels.names.empty())
      throw InputError(spec_or_path, "--unsafe-label", "the model has no state labels (only .tra/.lab and .drn models carry them)");
    apply_unsafe_label(loaded.model, loaded.labels, options.unsafe_label, spec_or_path);
  }
  return loaded;
}

Model load_model(const std::string& spec_or_path, const LoadOptions& options) {
  return std::move(load_labelled_model(spec_or_path, options).model);
}

}  // namespace gdcbf::tabular
