#include "gdcbf/experiments/certification_output.hpp"

#include "gdcbf/core/atomic_file.hpp"

#include <fmt/ostream.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace gdcbf::experiments {

CertificationSummary summarize(const CertificationDomain& domain, const CellVerdicts& v) {
  CertificationSummary s;
  std::vector<double> lo, hi;
  domain.cell_box(0, lo, hi);
  s.cell_area = 1;
  for (std::size_t i = 0; i < lo.size(); ++i) s.cell_area *= hi[i] - lo[i];
  s.learnt_area = double(v.learnt_cells) * s.cell_area;
  s.claimed_area = double(v.claimed_cells) * s.cell_area;
  // With subdivision, the certified pieces of partly certified cells count by their area.
  const double certified = v.certified_share.empty() ? double(v.certified_cells) : v.certified_share_cells;
  s.certified_area = certified * s.cell_area;
  s.exact_area = double(v.exact_cells) * s.cell_area;
  s.certified_of_learnt = v.learnt_cells ? certified / double(v.learnt_cells) : NAN;
  s.certified_of_exact = v.exact_cells ? certified / double(v.exact_cells) : NAN;
  return s;
}

void write_certification_csv(const CertificationDomain& domain, const CellVerdicts& v, std::ostream& out) {
  for (const std::string& axis : domain.axis_names()) out << axis << "_lo," << axis << "_hi,";
  const bool shares = !v.subdivisions.empty();  // a tenth column only where cells can be partly certified
  out << "learnt,certified,exact,doomed,claimed" << (shares ? ",certified_share\n" : "\n");
  std::vector<double> lo, hi;
  for (std::size_t cell = 0; cell < domain.plane_cells(); ++cell) {
    domain.cell_box(cell, lo, hi);
    for (std::size_t i = 0; i < lo.size(); ++i) fmt::print(out, "{},{},", lo[i], hi[i]);
    fmt::print(out, "{},{},{},{},{}", int(v.learnt[cell]), int(v.certified[cell]), int(v.exact[cell]), int(v.doomed[cell]),
               int(v.claimed[cell]));
    if (shares) fmt::print(out, ",{}", v.certified_share[cell]);
    out << '\n';
  }
}

void write_certification_json(const CertificationRecord& record, const CertificationDomain& domain, const CellVerdicts& v,
                              const std::string& path) {
  const CertificationSummary s = summarize(domain, v);
  const auto number = [](double x) { return std::isnan(x) ? nlohmann::json() : nlohmann::json(x); };
  nlohmann::json j{{"format", "gdcbf-certify/1"},
                   {"run", record.run},
                   {"task", record.task},
                   {"cells", {record.p_cells, record.v_cells}},
                   {"split", record.split},
                   {"arcs", record.arcs},
                   {"phase_bins", record.phase_bins},
                   {"refine", record.refine},
                   {"horizon", record.horizon},
                   {"branches", record.branches},
                   {"tie_margin", record.tie_margin},
                   {"csv", record.csv},
                   {"axes", domain.axis_names()},
                   {"candidate_actions", std::vector<float>(domain.candidate_actions().data(),
                                                            domain.candidate_actions().data() + domain.candidate_actions().size())},
                   {"area", {{"cell", s.cell_area}, {"learnt", s.learnt_area}, {"claimed", s.claimed_area},
                             {"certified", s.certified_area}, {"exact", s.exact_area}}},
                   {"cells_count", {{"learnt", v.learnt_cells}, {"claimed", v.claimed_cells}, {"certified", v.certified_cells},
                                    {"exact", v.exact_cells}, {"learnt_doomed", v.learnt_doomed},
                                    {"learnt_uncertified", v.learnt_uncertified},
                                    {"certified_outside_exact", v.certified_outside_exact}}},
                   {"share", {{"certified_of_learnt", number(s.certified_of_learnt)},
                              {"certified_of_exact", number(s.certified_of_exact)}}},
                   {"learnt_cells_by_choosable_candidates", v.choosable_count},
                   {"boxes_bounded", v.boxes},
                   {"seconds", v.seconds}};
  if (!record.critic_interval_lipschitz.empty()) j["qh_interval_lipschitz_bounds"] = record.critic_interval_lipschitz;
  if (record.simulated_starts > 0)
    j["simulation"] = {{"starts", record.simulated_starts}, {"steps", record.simulated_steps},
                       {"violations", record.simulated_violations}};
  if (!v.subdivisions.empty()) {
    j["subdivide"] = v.subdivisions.size();
    nlohmann::json levels = nlohmann::json::array();
    for (std::size_t l = 0; l < v.subdivisions.size(); ++l)
      levels.push_back({{"level", l + 1},
                        {"cells_bounded", v.subdivisions[l].bounded_cells},
                        {"pieces_certified", v.subdivisions[l].certified_pieces},
                        {"pieces_certified_outside_exact", v.subdivisions[l].certified_outside_exact}});
    j["subdivision"] = levels;
  }
  if (!v.sampled_invariant.empty())  // an estimate beside the proof, kept apart from it
    j["sampled_diagnostic"] = {{"invariant_cells", v.sampled_invariant_cells},
                               {"learnt_cells_by_candidates_seen", v.sampled_choice_count}};
  write_file_atomically(path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

}  // namespace gdcbf::experiments
