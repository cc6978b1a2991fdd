// A trained run certified on its task: the run's networks loaded, the task found (the caller's, else
// the dataset's), its certification domain built on the grid and `certify` run on the run's safety
// critic. One call for gdcbf certify and gdcbf.certify alike, so both refuse the same inputs with the
// same messages (InputError naming the run or the task).
#pragma once

#include "gdcbf/experiments/certify.hpp"
#include "gdcbf/experiments/run_task.hpp"
#include "gdcbf/experiments/task_capabilities.hpp"
#include "gdcbf/neural/trainer.hpp"

#include <cstdint>
#include <memory>
#include <string>

namespace gdcbf::experiments {

struct RunCertificationSettings {
  std::string task;  // a task spec; empty: the one the run's dataset came from
  CertificationGrid grid;  // arcs 0: 1 with the phase tracked, else 8
  CertifyOptions options;
};

// Everything the verdicts refer to stays alive here: the networks the critic points into, the task
// and its domain.
struct RunCertification {
  neural::LoadedRun run;
  RunTask task;
  const CertificationCapability* capability = nullptr;
  std::unique_ptr<CertificationDomain> domain;
  SafetyCritic critic;
  CertificationGrid grid;  // as used (arcs resolved)
  CellVerdicts verdicts;
};

// A grid of cells_x x cells_y cells as a caller asked for it (`text`, from `source`): at least 2 cells
// per axis, and refused beyond the memory limit before anything is built (the domain, its transitions
// and the verdicts took 9.75 GB at 1000x1000 with the default options, about 10 KB a cell;
// 100000x100000 ended in std::bad_alloc). Throws InputError naming source and text.
void check_certification_grid(std::uint32_t cells_x, std::uint32_t cells_y, const std::string& source, const std::string& text);

// Throws InputError for a run trained in bf16 (the bounds cover float32 evaluation), a task without a
// certification domain, a grid the task's settings refuse, or a run whose sizes are not the task's;
// CertifyInterrupted when options.progress asks to stop.
RunCertification certify_run(const std::string& run_dir, const RunCertificationSettings& settings);

}  // namespace gdcbf::experiments
