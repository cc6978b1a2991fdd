// Graphviz pictures of a solved model: states coloured by the critic's verdict V <= 0 against the exact
// safe set (green safe, red doomed with its steps to an unavoidable violation, amber where the critic
// calls a doomed state safe, blue where it calls a safe state unsafe), each choice labelled with its Q_h,
// the safety policy (argmin_a Q_h) in bold. Models with a layout (gridworlds) are drawn as grids with
// fixed node positions and the safe set shaded. Models above `max_nodes` states are summarised: one
// node per class (safe; doomed in k steps) with the number of transitions between classes.
#pragma once

#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/model.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <iosfwd>
#include <span>
#include <string>

namespace gdcbf::tabular {

struct RenderOptions {
  std::string title;
  std::size_t max_nodes = 400;
};

// Whether write_dot will draw node by node (false: the class summary).
bool renders_in_full(const Model& model, const RenderOptions& options);
// The Graphviz layout program the picture is meant for: "neato" for fixed positions, else "dot".
std::string layout_engine(const Model& model, const RenderOptions& options);

void write_dot(const Model& model, const Solution& safety, const ExactSafeSet& exact, const RenderOptions& options,
               std::ostream& out);

// A gridworld drawn once per solution, side by side (e.g. one panel per mixing function), for neato -n.
struct GridPanel {
  std::string title;
  const Solution* solution;
};
void write_grid_panels(const Model& model, std::span<const GridPanel> panels, const ExactSafeSet& exact,
                       const RenderOptions& options, std::ostream& out);

}  // namespace gdcbf::tabular
