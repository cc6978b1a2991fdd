// The theorem audit (`gdcbf audit`): verify_psi over thousands of generated models (random MDPs,
// gridworlds, corridors and chutes of growing length, gamma in {0.6, 0.9, 0.99}, cost scale M in
// {1, 4, 25}) for all three mixing functions, tallied per statement and mixing function, with the
// smallest counterexample of every failing cell and, for every derived condition, how often it was met
// and whether the statement held where it was (a met condition with a failing statement is a
// violation: the condition is then wrong).
#pragma once

#include "gdcbf/tabular/theorem_checks.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gdcbf::tabular {

struct AuditCase {
  std::size_t index = 0;
  std::string family, spec;  // spec: how to rebuild it (a gen: spec plus gamma and M)
  Model model;
};

// Case `index` of the audit with `seed`: the same model for the same pair, whatever else runs.
AuditCase make_audit_case(std::uint64_t seed, std::size_t index);

struct AuditOptions {
  std::uint64_t seed = 1;
  std::size_t cases = 5000;
  int threads = 0;  // 0: all cores
  VerifyOptions verify = audit_verify_options();
  // Called now and then with (cases done, cases); returning false stops the audit (finished cases count).
  std::function<bool(std::size_t, std::size_t)> progress;

  // Fewer draws per model than `gdcbf verify` makes: the audit's evidence is in the number of models.
  static VerifyOptions audit_verify_options();
};

struct ConditionTally {
  std::size_t met_holds = 0, met_fails = 0, unmet_holds = 0, unmet_fails = 0;
  // The condition's ratio (left over right side) over the failing and the holding models: a search for
  // the threshold that separates them, to compare with the derived one (1).
  double largest_failing_ratio = -INFINITY, smallest_holding_ratio = INFINITY;
  std::string example;  // the condition text of one model
};

struct AuditCell {
  std::string id, psi;
  std::size_t holds = 0, fails = 0, not_applicable = 0, undecided = 0;
  std::optional<AuditCase> smallest;  // the smallest failing model (states, then transitions, then index)
  std::optional<Check> smallest_check;
  std::optional<ConditionTally> condition;
};

struct AuditResult {
  std::size_t cases = 0, completed = 0;
  bool interrupted = false;
  std::vector<std::pair<std::string, std::size_t>> families;  // family, count
  std::vector<AuditCell> cells;                               // statements() order x maximum, smooth, additive
  double seconds = 0;

  const AuditCell& cell(std::string_view id, std::string_view psi) const;
};

AuditResult run_audit(const AuditOptions& options);

}  // namespace gdcbf::tabular
