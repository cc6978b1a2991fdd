#include "gdcbf/tabular/state_labels.hpp"

#include "gdcbf/core/indicator.hpp"
#include "gdcbf/core/input_error.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace gdcbf::tabular {

namespace {

// Models have a handful of labels: a linear search is the fastest lookup.
std::size_t position(const std::vector<std::string>& names, std::string_view name) {
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

}  // namespace

std::size_t StateLabels::index(std::string_view name) {
  const std::size_t i = position(names, name);
  if (i == names.size()) {
    names.emplace_back(name);
    states.emplace_back();
  }
  return i;
}

const std::vector<Index>* StateLabels::find(std::string_view name) const {
  const std::size_t i = position(names, name);
  return i < names.size() ? &states[i] : nullptr;
}

void apply_unsafe_label(Model& model, const StateLabels& labels, const std::string& label, const std::string& source) {
  const auto* states = labels.find(label);
  if (!states) {
    std::string known;
    for (const auto& name : labels.names) known += (known.empty() ? "" : ", ") + name;
    throw InputError(source, "--unsafe-label",
                     fmt::format("no label '{}' in the model (its labels: {})", label, known.empty() ? "none" : known));
  }
  const double h = SafetyIndicator{model.cost_scale}(1.0);
  for (const Index s : *states)
    for (Index c = model.first_choice(s); c < model.end_choice(s); ++c) {
      model.cost[c] = 1.0;
      model.h[c] = h;
    }
}

bool add_unsafe_label(const Model& model, StateLabels& labels, const std::string& label) {
  std::vector<Index> unsafe;
  bool exact = true;
  for (Index s = 0; s < model.num_states(); ++s) {
    bool all = true, any = false;
    for (Index c = model.first_choice(s); c < model.end_choice(s); ++c) {
      all = all && model.cost[c] > 0.0;
      any = any || model.cost[c] > 0.0;
      exact = exact && (model.cost[c] == 0.0 || model.cost[c] == 1.0);
    }
    exact = exact && all == any;
    if (all) unsafe.push_back(s);
  }
  if (!unsafe.empty()) labels.states[labels.index(label)] = std::move(unsafe);
  return exact;
}

}  // namespace gdcbf::tabular
