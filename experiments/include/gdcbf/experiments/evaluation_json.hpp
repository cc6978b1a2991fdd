// gdcbf-eval/1: one evaluation of a trained run on a task, as `gdcbf eval --json` writes it and
// `gdcbf report` reads it. Fields: format, run, task (the spec, settings included), data, action_rule,
// return_range [low, high], return_range_source ("reference" or "data"), cost_limit, normalized_reward and normalized_cost ({mean, std} over the
// evaluation seeds), safe, seeds, safe_set_iou (DoubleIntegrator, else null), per_seed, and episodes
// (each with its task seed, initial observation, return, cost, normalised scores and steps).
#pragma once

#include "gdcbf/experiments/evaluate.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace gdcbf::experiments {

struct EvaluationRecord {
  std::string run, task, data, action_rule;
  // Where the return range came from: "reference" (the task's registered returns, DSRL's infos.py) or
  // "data" (the training data's episode returns, for a task without reference returns).
  std::string return_range_source = "data";
  std::vector<std::uint64_t> seeds;
  EvaluationReport report;
  double safe_set_iou = std::numeric_limits<double>::quiet_NaN();  // NaN: not measured
};

// Written atomically; nothing is left behind on failure.
void write_evaluation_json(const EvaluationRecord& record, const std::string& path);

// What a report needs of one file: task, data, the normalised scores and the IoU. Throws InputError
// naming the file for anything but a complete gdcbf-eval/1 file.
EvaluationRecord read_evaluation_json(const std::string& path);

}  // namespace gdcbf::experiments
