// Solving a model the way `gdcbf solve` does: optionally restricted to a dataset's transitions (A.4),
// solved in breadth-first state order (faster where successors are scattered), warm-started from a
// previous solution, and the answer mapped back to the model's own states and choices.
#pragma once

#include "gdcbf/tabular/dataset_restriction.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <optional>
#include <span>
#include <vector>

namespace gdcbf::tabular {

struct PipelineOptions {
  std::optional<std::vector<TransitionSample>> dataset;  // restrict to these transitions
  bool breadth_first = false;                             // solve in breadth-first state order
  std::optional<std::vector<double>> q0;                  // a warm start, one value per choice of the model
};

struct PipelineResult {
  Solution solution;                        // in the model's order, per choice of the model
  std::optional<RestrictedModel> restricted;  // the dataset-restricted model, when a dataset was given
};

// `options.solve.q0` is ignored: the warm start is `pipeline.q0`, in the model's own numbering.
PipelineResult solve_model(const Model& model, const BuiltinPsi& psi, const PipelineOptions& pipeline,
                           SolveOptions options);

}  // namespace gdcbf::tabular
