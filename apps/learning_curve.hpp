// gdcbf train --eval-every K: the learning curve of a run, its policy scored on the evaluation
// protocol's fixed episodes (gdcbf eval's) every K steps, into the run's curve.csv; with
// --certify-every C (a multiple of K), its safety policy certified every C steps as well (gdcbf
// certify on --certify-cells), the certified shares as two more columns.
#pragma once

#include "gdcbf/neural/trainer.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace gdcbf::app {

struct CurveArgs {
  std::int64_t every = 0;  // 0: no curve
  std::string task;        // empty: the task the run's dataset came from
  std::size_t episodes = 10;
  std::vector<std::uint64_t> seeds{1};
  std::int64_t certify_every = 0;  // 0: no certification; else a multiple of `every`
  std::string certify_cells = "121x121";
  int certify_subdivide = 0;  // gdcbf certify --subdivide
};

void declare_curve_options(CLI::App& verb, CurveArgs& args);

// Gives `options` the curve's columns and its evaluation (nothing when args.every is 0). Reads the
// run's data to find the task and the return range; InputError when the task does not fit the data,
// or certification is asked for on a task without a certification domain, on a bad grid or at a
// cadence that is not a multiple of the curve's.
void attach_learning_curve(const CurveArgs& args, neural::TrainOptions& options);

}  // namespace gdcbf::app
