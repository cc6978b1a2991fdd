#include "gdcbf/tabular/solve_pipeline.hpp"

#include "gdcbf/tabular/renumber.hpp"

namespace gdcbf::tabular {
namespace {

// values[from[k]] for every k: values carried to the choices of a derived model.
std::vector<double> gather(const std::vector<double>& values, const std::vector<Index>& from) {
  std::vector<double> out(from.size());
  for (std::size_t k = 0; k < from.size(); ++k) out[k] = values[from[k]];
  return out;
}

}  // namespace

PipelineResult solve_model(const Model& model, const BuiltinPsi& psi, const PipelineOptions& pipeline,
                           SolveOptions options) {
  PipelineResult result;
  if (pipeline.q0) check_per_choice(model, pipeline.q0->size(), "solve", "q0");
  if (pipeline.dataset) result.restricted = restrict_to_dataset(model, *pipeline.dataset);
  const Model& unordered = result.restricted ? result.restricted->model : model;
  // Another state order only moves values in memory; the answer is mapped back below.
  std::optional<Renumbering> renumbered;
  if (pipeline.breadth_first) renumbered = renumber_states(unordered, breadth_first_order(unordered));
  const Model& solved = renumbered ? renumbered->model : unordered;
  options.q0.reset();
  if (pipeline.q0) {
    std::vector<double> q0 = *pipeline.q0;
    if (result.restricted) q0 = gather(q0, result.restricted->original);
    if (renumbered) q0 = gather(q0, renumbered->old_choice);
    options.q0 = std::move(q0);
  }
  result.solution = solve(solved, psi, options);
  if (renumbered) result.solution = restore_order(*renumbered, result.solution);
  if (result.restricted) result.solution = expand_solution(model, *result.restricted, result.solution);
  return result;
}

}  // namespace gdcbf::tabular
