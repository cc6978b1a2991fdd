#include "gdcbf/experiments/evaluation_json.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/text_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace gdcbf::experiments {

void write_evaluation_json(const EvaluationRecord& e, const std::string& path) {
  const EvaluationReport& r = e.report;
  nlohmann::json j{{"format", "gdcbf-eval/1"}, {"run", e.run}, {"task", e.task}, {"data", e.data},
                   {"action_rule", e.action_rule}, {"return_range", {r.return_low, r.return_high}},
                   {"return_range_source", e.return_range_source},
                   {"cost_limit", r.cost_limit}, {"normalized_reward", {{"mean", r.reward_mean}, {"std", r.reward_std}}},
                   {"normalized_cost", {{"mean", r.cost_mean}, {"std", r.cost_std}}}, {"safe", r.safe()},
                   {"seeds", e.seeds},
                   {"safe_set_iou", std::isnan(e.safe_set_iou) ? nlohmann::json(nullptr) : nlohmann::json(e.safe_set_iou)},
                   {"per_seed", {{"normalized_reward", r.seed_reward}, {"normalized_cost", r.seed_cost}}}};
  j["episodes"] = nlohmann::json::array();
  for (const auto& ep : r.episodes)
    j["episodes"].push_back({{"task_seed", ep.seed}, {"initial_observation", ep.initial_observation}, {"return", ep.reward_return}, {"cost", ep.cost_return},
                             {"normalized_reward", ep.normalized_reward}, {"normalized_cost", ep.normalized_cost},
                             {"steps", ep.steps}});
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

EvaluationRecord read_evaluation_json(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", fmt::format("not valid JSON ({})", e.what()));
  }
  if (!j.is_object() || j.value("format", "") != "gdcbf-eval/1") throw InputError(path, "format", "expected gdcbf-eval/1");
  EvaluationRecord e;
  try {
    e.task = j.at("task").get<std::string>();
    e.data = j.value("data", "");
    e.run = j.value("run", "");
    e.action_rule = j.value("action_rule", "");
    e.report.reward_mean = j.at("normalized_reward").at("mean").get<double>();
    e.report.reward_std = j.at("normalized_reward").at("std").get<double>();
    e.report.cost_mean = j.at("normalized_cost").at("mean").get<double>();
    e.report.cost_std = j.at("normalized_cost").at("std").get<double>();
    if (j.contains("safe_set_iou") && j["safe_set_iou"].is_number()) e.safe_set_iou = j["safe_set_iou"].get<double>();
    // Each episode's return and cost (the report's share of episodes without cost).
    for (const auto& episode : j.value("episodes", nlohmann::json::array())) {
      EpisodeScore score;
      score.reward_return = episode.at("return").get<double>();
      score.cost_return = episode.at("cost").get<double>();
      score.normalized_reward = episode.value("normalized_reward", NAN);
      score.normalized_cost = episode.value("normalized_cost", NAN);
      score.steps = episode.value("steps", 0);
      e.report.episodes.push_back(score);
    }
  } catch (const nlohmann::json::exception& error) {
    throw InputError(path, "", fmt::format("not a complete gdcbf-eval/1 file ({})", error.what()));
  }
  return e;
}

}  // namespace gdcbf::experiments
