// gdcbf render: solves the safety critic and the exact safe set, then writes a Graphviz picture
// (.dot as text; .svg and .png through Graphviz's dot or neato).
#include "model_argument.hpp"
#include "number_checks.hpp"
#include "psi_option.hpp"
#include "verbs.hpp"

#include "gdcbf/core/external_program.hpp"
#include "gdcbf/core/psi.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/load_model.hpp"
#include "gdcbf/tabular/render.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace gdcbf::app {
namespace {

struct RenderArgs {
  ModelArgument model;
  std::vector<std::string> psis{"smooth"};
  std::string out;
  std::size_t max_nodes = 400;
};

std::string extension_of(const std::string& path) { return std::filesystem::path(path).extension().string(); }

int run_render(const RenderArgs& args) {
  const std::string ext = extension_of(args.out);
  if (ext != ".dot" && ext != ".svg" && ext != ".png")
    throw InputError(args.out, "", "the picture must end in .dot, .svg or .png");
  const tabular::Model m = args.model.load_model();
  tabular::SolveOptions options;
  options.tol = 1e-12;
  const tabular::ExactSafeSet exact = tabular::compute_exact_safe_set(m);
  std::vector<tabular::Solution> solutions;
  std::vector<tabular::GridPanel> panels;
  std::vector<std::string> names;  // the full names, which label the panels
  for (const auto& name : args.psis) {
    const PsiKind kind = *parse_psi_kind(name);
    names.emplace_back(to_string(kind));
    solutions.push_back(tabular::solve(m, make_builtin_psi(kind, m.gamma), options));
  }
  for (std::size_t k = 0; k < solutions.size(); ++k) panels.push_back({names[k], &solutions[k]});
  const tabular::RenderOptions render{fmt::format("{}: psi {}, gamma {}", m.name, fmt::join(names, " | "), m.gamma),
                                      args.max_nodes};
  std::ostringstream dot;
  if (solutions.size() == 1) {
    tabular::write_dot(m, solutions.front(), exact, render, dot);
  } else {
    if (m.position.size() != m.num_states() || !tabular::renders_in_full(m, render))
      throw InputError(args.model.spec, "", "several --psi side by side need a model with a layout (a .map, gen:grid, gen:corridor or gen:chute)");
    tabular::write_grid_panels(m, panels, exact, render, dot);
  }

  if (ext == ".dot") {
    write_file_atomically(args.out, [&](std::ostream& out) { out << dot.str(); });
  } else {
    // Graphviz writes to a temporary beside the target, renamed into place only on success.
    const DrawingFiles files = drawing_files(args.out, ".dot", ext);
    const std::string engine = tabular::layout_engine(m, render);
    std::vector<std::string> command{engine};
    if (engine == "neato") command.emplace_back("-n");
    command.insert(command.end(), {"-T" + ext.substr(1), "-o", files.output, files.input});
    draw_picture(files, dot.str(), command, args.out, "graphviz");
  }
  fmt::print("wrote {} ({} states, {} exact-safe{})\n", args.out, m.num_states(), exact.num_safe_states,
             tabular::renders_in_full(m, render) ? "" : "; summarised by class");
  return 0;
}

}  // namespace

Runner register_render(CLI::App& verb) {
  auto args = std::make_shared<RenderArgs>();
  verb.footer("Example: gdcbf render gen:grid:8x8:hazards=0.15:seed=2 --psi maximum,smooth,additive -o grid.svg\n"
              "Cells: green safe, red doomed (both agree); amber: the critic says V <= 0 on a doomed state;\n"
              "blue: it says V > 0 on an exact-safe state.");
  add_model_argument(verb, args->model);
  verb.add_option("--psi", args->psis, "Mixing functions, comma-separated: several draw a gridworld side by side")
      ->delimiter(',')
      ->check(psi_spelling())
      ->capture_default_str();
  verb.add_option("-o,--out", args->out, "Picture: .dot, .svg or .png")->required();
  verb.add_option("--max-nodes", args->max_nodes, "Above this many states, draw a summary by class")
      ->check(non_negative_number())
      ->capture_default_str();
  return [args] { return run_render(*args); };
}

}  // namespace gdcbf::app
