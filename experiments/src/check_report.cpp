#include "gdcbf/experiments/check_report.hpp"

#include <fmt/core.h>

#include <cmath>

namespace gdcbf::experiments {

void print_check_table(std::FILE* out, const std::vector<tabular::Check>& checks) {
  fmt::print(out, "{:<3} {:<20} {:<62} {:<9} {:<6} {:<9} {}\n", "id", "paper", "statement", "psi", "gamma", "verdict",
             "measured");
  for (const auto& check : checks) {
    const auto& s = tabular::statement(check.id);
    fmt::print(out, "{:<3} {:<20} {:<62} {:<9} {:<6} {:<9} {}\n", check.id, s.paper, s.text, check.psi, check.gamma,
               to_string(check.verdict), check.measure);
    if (!check.witness.empty()) fmt::print(out, "{:<4}witness: {}\n", "", check.witness);
    if (check.condition && check.verdict != tabular::Verdict::holds)
      fmt::print(out, "{:<4}condition {}: {}\n", "", *check.condition ? "met" : "not met", check.condition_text);
  }
}

nlohmann::json check_to_json(const tabular::Check& check) {
  const auto& s = tabular::statement(check.id);
  nlohmann::json j{{"id", check.id},
                   {"paper", s.paper},
                   {"statement", s.text},
                   {"psi", check.psi},
                   {"gamma", check.gamma},
                   {"verdict", to_string(check.verdict)},
                   {"measure", check.measure}};
  j["value"] = std::isfinite(check.value) ? nlohmann::json(check.value) : nlohmann::json(nullptr);
  if (!check.witness.empty()) j["witness"] = check.witness;
  if (check.condition) j["condition"] = {{"met", *check.condition}, {"text", check.condition_text}};
  return j;
}

}  // namespace gdcbf::experiments
