// What gdcbf certify writes: one CSV row per cell (its box and the flags learnt, certified, exact,
// doomed, claimed) and the gdcbf-certify/1 JSON summary (areas, shares, counts, time).
#pragma once

#include "gdcbf/experiments/certify.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace gdcbf::experiments {

struct CertificationSummary {
  double cell_area = 0;
  double learnt_area = 0, claimed_area = 0, certified_area = 0, exact_area = 0;
  double certified_of_learnt = 0, certified_of_exact = 0;  // shares (NaN when the denominator is empty)
};
CertificationSummary summarize(const CertificationDomain& domain, const CellVerdicts& v);

// Header: the domain's axes as lo/hi pairs (p_lo,p_hi,v_lo,v_hi), then learnt,certified,exact,doomed,claimed,
// and with subdivision certified_share (the share of the cell's area certified).
void write_certification_csv(const CertificationDomain& domain, const CellVerdicts& v, std::ostream& out);

struct CertificationRecord {
  std::string run, task, csv;
  std::uint32_t p_cells = 0, v_cells = 0;
  int split = 1, arcs = 0, phase_bins = 1;
  int refine = 0, horizon = 1, branches = 16;
  double tie_margin = 0;  // the policy certified (CertifyOptions::tie_margin)
  // The check on the real dynamics (double_integrator_simulation.hpp), when run: starts 0 means none.
  std::size_t simulated_starts = 0, simulated_steps = 0, simulated_violations = 0;
  // Each Q_h member's interval Lipschitz bound in the normalised observation (interval_lipschitz.hpp):
  // what the remedy --qh-interval-lipschitz makes small. Empty: not written.
  std::vector<double> critic_interval_lipschitz;
};
// Written atomically.
void write_certification_json(const CertificationRecord& record, const CertificationDomain& domain, const CellVerdicts& v,
                              const std::string& path);

}  // namespace gdcbf::experiments
