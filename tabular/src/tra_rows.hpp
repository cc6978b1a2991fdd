// The rows of a PRISM .tra after its header, into a Model: on two cores a large file's rows are cut in
// two parts at a state's first row, and each part is parsed and built on its own thread, the parts
// joined at the end. The model, and the first error in file order with its line, are those of one
// pass over the rows. Private to the PRISM reader (prism_explicit.cpp).
#pragma once

#include "gdcbf/tabular/model.hpp"
#include "gdcbf/tabular/state_labels.hpp"
#include "line_pieces.hpp"

#include <cstdint>
#include <string>
#include <string_view>

namespace gdcbf::tabular::detail {

struct TraHeader {
  Index states = 0;
  std::size_t choices = 0, transitions = 0;
  bool nondeterministic = true;  // a choice column (MDP), or none (DTMC: one choice per state)
};

// The model of the rows (named after the .tra's stem), with `names` (empty: every state's default)
// and the initial states of `labels`' "init"; errors name `path` and the line.
Model read_tra_rows(const TextRange& rows, const std::string& path, const TraHeader& header, StateNames&& names,
                    const StateLabels& labels);

}  // namespace gdcbf::tabular::detail
