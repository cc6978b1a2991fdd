#include "gdcbf/experiments/certify_run.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/memory_limit.hpp"

#include <fmt/core.h>

#include <stdexcept>
#include <string>

namespace gdcbf::experiments {

void check_certification_grid(std::uint32_t cells_x, std::uint32_t cells_y, const std::string& source, const std::string& text) {
  if (cells_x < 2 || cells_y < 2) throw InputError(source, text, "expected PxV with at least 2 cells per axis, such as 161x161");
  check_memory(double(cells_x) * double(cells_y), 10240.0, source, text, fmt::format("a grid of {} x {} cells", cells_x, cells_y));
}

RunCertification certify_run(const std::string& run_dir, const RunCertificationSettings& settings) {
  RunCertification r;
  r.run = neural::load_run(run_dir, 1);
  // The bounds are sound for the float32 evaluation; a bf16 run's critics and policy evaluate otherwise.
  if (r.run.agent->config().precision != neural::Precision::f32)
    throw InputError(run_dir, "config.json",
                     "the run was trained with --precision bf16: its networks evaluate through bfloat16 products, which the "
                     "certificate's float32 bounds do not cover");
  r.task = task_of_run(settings.task, neural::read_dataset(r.run.data_path));
  r.capability = task_capabilities(r.task.task->name()).certification;
  if (!r.capability)
    throw InputError(r.task.spec, "", fmt::format("certify needs known dynamics; the tasks with a sound abstraction so far: {}",
                                                  certifiable_task_names()));
  check_run_fits_task(run_dir, r.run.agent->observation_size(), r.run.agent->action_size(), r.task);
  r.grid = settings.grid;
  if (r.grid.arcs == 0) r.grid.arcs = r.grid.track_phase ? 1 : 8;
  try {
    r.domain = r.capability->domain(*r.task.task, r.grid);
  } catch (const std::invalid_argument& e) {
    throw InputError(r.task.spec, "", e.what());
  }
  if (settings.options.subdivide > 0 && settings.options.subdivide <= 8) {  // the finest level's per-cell records
    const double scale = double(1u << (2 * settings.options.subdivide));
    check_memory(double(r.domain->cells()) * scale, 256.0, "subdivide", std::to_string(settings.options.subdivide),
                 fmt::format("{} subdivisions of {} cells", settings.options.subdivide, r.domain->cells()));
  }
  r.critic = SafetyCritic{r.run.agent->safety_members(), r.run.normalizer};
  try {
    r.verdicts = certify(*r.domain, r.critic, settings.options);
  } catch (const std::invalid_argument& e) {  // CertifyInterrupted is not one: it passes through
    throw InputError(run_dir, "", e.what());
  }
  return r;
}

}  // namespace gdcbf::experiments
