// PRISM's explicit model files, as `prism model.nm -exportmodel m.tra,sta,lab,srew,trew` writes them
// (docs/formats.md): m.tra (first line `states choices transitions`, rows `src choice dst prob [action]`;
// a DTMC has `states transitions` and rows `src dst prob [action]`), m.lab (`0="init" 1="deadlock" ...`
// then `state: label ids`), m.sta (`(x,y)` then `state:(1,2)`), m.srew (`states nonzero`, rows
// `state reward`) and m.trew (`states choices transitions`, rows `src choice dst reward`). Lines
// starting with `#` are comments. A choice's reward is its state's reward plus its transition rewards
// weighted by their probabilities. Errors name the file and the line.
#pragma once

#include "gdcbf/tabular/state_labels.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace gdcbf::tabular {

// The texts of one model's files (views: the caller keeps them alive); errors name tra_path and its
// siblings (stem.lab, ...).
struct PrismTexts {
  std::string tra_path;
  std::string_view tra;
  std::optional<std::string_view> sta, lab, srew, trew;
};
LabelledModel parse_prism_explicit(const PrismTexts& files);

// Reads `tra_path` and the .lab, .sta, .srew and .trew files of the same stem beside it, where present.
LabelledModel read_prism_explicit(const std::string& tra_path);

namespace detail {
// As read_prism_explicit, which reads a .tra of 1 MiB or more in pieces of 256 KiB as it parses, in two
// parts (from the first state after the middle of the rows), each parsed and built on its own thread,
// where there are two cores. Tests read small files so, in tiny pieces, so that lines straddle pieces
// and outgrow them everywhere, and the parts meet at every kind of seam.
LabelledModel read_prism_explicit(const std::string& tra_path, std::size_t piece_bytes, std::size_t pieces_from_bytes);
}  // namespace detail

// Writes stem.tra, stem.lab (init, deadlock and `labels`), stem.trew when a reward is non-zero and
// stem.sta when `state_variables` is set. Costs have no place in these files: give them as a label.
void write_prism_explicit(const Model& model, const StateLabels& labels, const std::string& state_variables,
                          const std::string& tra_path);

}  // namespace gdcbf::tabular
