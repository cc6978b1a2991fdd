#include "gdcbf/tabular/render.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <array>
#include <map>
#include <ostream>
#include <stdexcept>

namespace gdcbf::tabular {
namespace {

constexpr const char* safe_fill = "#b7e4c7";
constexpr const char* doomed_fill = "#f4a6a6";
constexpr const char* false_safe_fill = "#ffd166";    // V <= 0 on a doomed state: the critic is wrong, dangerously
constexpr const char* conservative_fill = "#a9c5eb";  // V > 0 on an exact-safe state: the critic is too careful
constexpr const char* legend =
    "green: safe (V <= 0 and exact), red: doomed (both), amber: V <= 0 but doomed, blue: V > 0 but safe";

// A state's colour: the critic's verdict V(s) <= 0 against the exact one.
const char* fill_of(bool exact_safe, double v) {
  if (exact_safe) return v <= 0 ? safe_fill : conservative_fill;
  return v <= 0 ? false_safe_fill : doomed_fill;
}

std::string escape(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out;
}

Index safety_policy(const Model& m, const Solution& safety, Index s) {
  Index best = m.first_choice(s);
  for (Index c = best + 1; c < m.end_choice(s); ++c)
    if (safety.q[c] < safety.q[best]) best = c;
  return best;
}

std::string state_label(const Model& m, const Solution& safety, const ExactSafeSet& exact, Index s) {
  std::string label = fmt::format("{}\\nV={:.3g}", escape(m.state_names[s]), safety.v[s]);
  if (!exact.safe_state[s]) label += fmt::format("\\ndoomed in {}", exact.state_steps[s]);
  return label;
}

void write_graph(const Model& m, const Solution& safety, const ExactSafeSet& exact, const RenderOptions& options,
                 std::ostream& out) {
  out << "digraph gdcbf {\n";
  fmt::print(out, "  label=\"{}\"; labelloc=t; fontname=Helvetica;\n", escape(options.title));
  out << "  node [shape=ellipse, style=filled, fontname=Helvetica, fontsize=10];\n"
         "  edge [fontname=Helvetica, fontsize=8];\n";
  for (Index s = 0; s < m.num_states(); ++s) {
    fmt::print(out, "  s{} [label=\"{}\", fillcolor=\"{}\"{}];\n", s, state_label(m, safety, exact, s),
               fill_of(exact.safe_state[s], safety.v[s]), m.initial[s] ? ", peripheries=2" : "");
  }
  // One small node per choice when a state has several, so the label sits on the choice, not on every
  // successor edge.
  for (Index s = 0; s < m.num_states(); ++s) {
    const Index policy = safety_policy(m, safety, s);
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
      const bool bold = c == policy;
      const std::string style = bold ? "bold" : "solid";
      fmt::print(out, "  c{} [shape=point, width=0.06, fillcolor=\"{}\"];\n", c, exact.safe_choice[c] ? "black" : "red");
      fmt::print(out, "  s{} -> c{} [label=\"{} Q={:.3g}\", style={}, arrowhead=none{}];\n", s, c,
                 escape(m.action_name(c)), safety.q[c], style, bold ? ", penwidth=2.5" : "");
      for (Index t = m.first_transition(c); t < m.end_transition(c); ++t)
        fmt::print(out, "  c{} -> s{} [label=\"{:.2g}\", style={}{}];\n", c, m.successor[t], m.probability[t], style,
                   bold ? ", penwidth=2.5" : "");
    }
  }
  out << "}\n";
}

// Gridworlds: one square per cell at its (column, row), coloured by fill_of, the safety policy's action
// written in the cell; several solutions side by side, one panel each, under their titles.
void write_grid(const Model& m, std::span<const GridPanel> panels, const ExactSafeSet& exact, const RenderOptions& options,
                std::ostream& out) {
  static const std::map<std::string, std::string> arrows{
      {"up", "^"}, {"down", "v"}, {"left", "<"}, {"right", ">"}, {"stay", "o"}};
  float columns = 0;
  for (const auto& p : m.position) columns = std::max(columns, p[0] + 1);
  out << "digraph gdcbf {\n";
  fmt::print(out, "  label=\"{}\\n{}\"; labelloc=t; fontname=Helvetica;\n", escape(options.title), legend);
  out << "  node [shape=square, style=filled, fixedsize=true, width=0.95, fontname=Helvetica, fontsize=9];\n";
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Solution& safety = *panels[k].solution;
    // neato -n reads positions in points: one cell is 72 points, the width of a node.
    const double x0 = 72.0 * double(k) * (columns + 1);
    if (panels.size() > 1)
      fmt::print(out, "  t{} [shape=plaintext, style=\"\", fixedsize=false, fontsize=14, pos=\"{},{}\", label=\"{}\"];\n", k,
                 x0 + 36.0 * (columns - 1), 60, escape(panels[k].title));
    for (Index s = 0; s < m.num_states(); ++s) {
      const auto& action = m.action_name(safety_policy(m, safety, s));
      const auto arrow = arrows.find(action);
      const bool hazard = m.h[m.first_choice(s)] > 0;
      std::string label = fmt::format("{}\\nV={:.3g}", arrow == arrows.end() ? escape(action) : arrow->second, safety.v[s]);
      if (!exact.safe_state[s]) label += fmt::format("\\n{} step{}", exact.state_steps[s], exact.state_steps[s] == 1 ? "" : "s");
      fmt::print(out, "  p{}s{} [pos=\"{},{}\", label=\"{}\", fillcolor=\"{}\"{}{}];\n", k, s, x0 + 72 * m.position[s][0],
                 -72 * m.position[s][1], label, fill_of(exact.safe_state[s], safety.v[s]), m.initial[s] ? ", penwidth=3" : "",
                 hazard ? ", color=\"#7a0000\", fontcolor=\"#7a0000\"" : "");
    }
  }
  out << "}\n";
}

// Above max_nodes: classes "safe" and "doomed in k steps", with transition counts between them.
void write_summary(const Model& m, const ExactSafeSet& exact, const RenderOptions& options, std::ostream& out) {
  const auto class_of = [&](Index s) { return exact.safe_state[s] ? -1 : static_cast<long>(exact.state_steps[s]); };
  std::map<long, std::size_t> sizes;
  std::map<std::pair<long, long>, std::size_t> flows;
  for (Index s = 0; s < m.num_states(); ++s) ++sizes[class_of(s)];
  for (Index c = 0; c < m.num_choices(); ++c) {
    const long from = class_of(m.state_of_choice(c));
    for (Index t : m.successors(c)) ++flows[{from, class_of(t)}];
  }
  out << "digraph gdcbf {\n";
  fmt::print(out, "  label=\"{} (summary of {} states)\"; labelloc=t; fontname=Helvetica; rankdir=LR;\n",
             escape(options.title), m.num_states());
  out << "  node [shape=box, style=filled, fontname=Helvetica];\n";
  for (const auto& [k, count] : sizes)
    fmt::print(out, "  k{} [label=\"{}\\n{} states\", fillcolor=\"{}\"];\n", k + 1,
               k < 0 ? std::string("persistently safe") : fmt::format("doomed in {} steps", k), count,
               k < 0 ? safe_fill : doomed_fill);
  for (const auto& [edge, count] : flows)
    fmt::print(out, "  k{} -> k{} [label=\"{}\"];\n", edge.first + 1, edge.second + 1, count);
  out << "}\n";
}

}  // namespace

bool renders_in_full(const Model& m, const RenderOptions& options) { return m.num_states() <= options.max_nodes; }

std::string layout_engine(const Model& m, const RenderOptions& options) {
  return renders_in_full(m, options) && m.position.size() == m.num_states() ? "neato" : "dot";
}

void write_dot(const Model& m, const Solution& safety, const ExactSafeSet& exact, const RenderOptions& options,
               std::ostream& out) {
  if (!renders_in_full(m, options))
    write_summary(m, exact, options, out);
  else if (m.position.size() == m.num_states())
    write_grid(m, std::array{GridPanel{options.title, &safety}}, exact, options, out);
  else
    write_graph(m, safety, exact, options, out);
}

void write_grid_panels(const Model& m, std::span<const GridPanel> panels, const ExactSafeSet& exact,
                       const RenderOptions& options, std::ostream& out) {
  if (m.position.size() != m.num_states() || !renders_in_full(m, options))
    throw std::invalid_argument("side-by-side panels need a gridworld small enough to draw in full");
  write_grid(m, panels, exact, options, out);
}

}  // namespace gdcbf::tabular
