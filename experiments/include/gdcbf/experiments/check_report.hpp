// Printing theorem checks: the table `gdcbf verify` shows and the JSON it writes (gdcbf-verify/1).
#pragma once

#include "gdcbf/tabular/model.hpp"
#include "gdcbf/tabular/theorem_checks.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <vector>

namespace gdcbf::experiments {

void print_check_table(std::FILE* out, const std::vector<tabular::Check>& checks);
nlohmann::json check_to_json(const tabular::Check& check);

}  // namespace gdcbf::experiments
