// One entry point for every way a model can be named on the command line: a `gen:` spec or a file,
// whose format follows from its extension (.json: gdcbf-mdp/1, .map: ASCII gridworld, .tra: PRISM
// explicit files with their .lab/.sta/.srew/.trew siblings, .drn: Storm's DRN).
#pragma once

#include "gdcbf/tabular/state_labels.hpp"

#include <string>

namespace gdcbf::tabular {

struct LoadOptions {
  // PRISM and DRN models: every choice of the states with this label costs 1.
  std::string unsafe_label;
};

LabelledModel load_labelled_model(const std::string& spec_or_path, const LoadOptions& options = {});
Model load_model(const std::string& spec_or_path, const LoadOptions& options = {});

}  // namespace gdcbf::tabular
