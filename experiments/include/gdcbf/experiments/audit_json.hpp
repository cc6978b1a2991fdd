// gdcbf-audit/1: a whole audit (`gdcbf audit --json`): format, seed, cases, completed, interrupted,
// seconds, the model families with their counts, and per (statement, mixing function) cell the tallies
// holds / fails / not_applicable / undecided, the smallest counterexample with its check (as
// gdcbf-verify/1 writes a check) and the derived condition's tallies.
#pragma once

#include "gdcbf/tabular/audit.hpp"

#include <cstdint>
#include <string>

namespace gdcbf::experiments {

std::string audit_json(const tabular::AuditResult& result, std::uint64_t seed);

}  // namespace gdcbf::experiments
