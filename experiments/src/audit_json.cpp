#include "gdcbf/experiments/audit_json.hpp"

#include "gdcbf/experiments/check_report.hpp"

#include <nlohmann/json.hpp>

namespace gdcbf::experiments {

std::string audit_json(const tabular::AuditResult& r, std::uint64_t seed) {
  nlohmann::json j{{"format", "gdcbf-audit/1"}, {"seed", seed}, {"cases", r.cases}, {"completed", r.completed},
                   {"interrupted", r.interrupted}, {"seconds", r.seconds}};
  for (const auto& [family, count] : r.families) j["families"][family] = count;
  j["cells"] = nlohmann::json::array();
  for (const auto& cell : r.cells) {
    nlohmann::json c{{"id", cell.id}, {"psi", cell.psi}, {"holds", cell.holds}, {"fails", cell.fails},
                     {"not_applicable", cell.not_applicable}, {"undecided", cell.undecided}};
    if (cell.smallest) {
      c["counterexample"] = {{"case", cell.smallest->index}, {"spec", cell.smallest->spec},
                             {"states", cell.smallest->model.num_states()}, {"check", check_to_json(*cell.smallest_check)}};
    }
    if (cell.condition) {
      const auto& t = *cell.condition;
      c["condition"] = {{"example", t.example}, {"met_holds", t.met_holds}, {"met_fails", t.met_fails},
                        {"unmet_holds", t.unmet_holds}, {"unmet_fails", t.unmet_fails}};
    }
    j["cells"].push_back(std::move(c));
  }
  return j.dump(2);
}

}  // namespace gdcbf::experiments
