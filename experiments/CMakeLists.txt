# gdcbf::experiments: what runs the trainer on the tasks and compares it with the exact engine:
# collection, corruption, the evaluation protocol, the learnt-vs-exact comparisons, finite models as
# datasets, report aggregation and plots, and the gdcbf-eval/1 and gdcbf-audit/1 formats.
gdcbf_add_library(experiments
  src/audit_json.cpp
  src/check_report.cpp
  src/collect.cpp
  src/critics_sample.cpp
  src/certification_output.cpp
  src/certify.cpp
  src/certify_run.cpp
  src/corrupt.cpp
  src/double_integrator_capabilities.cpp
  src/double_integrator_certification.cpp
  src/dubins_car_capabilities.cpp
  src/dubins_certification.cpp
  src/double_integrator_simulation.cpp
  src/double_integrator_safe_set.cpp
  src/episode_streams.cpp
  src/evaluate.cpp
  src/evaluation_json.cpp
  src/model_dataset.cpp
  src/plots.cpp
  src/report.cpp
  src/report_collect.cpp
  src/report_figures.cpp
  src/report_runs.cpp
  src/report_tables.cpp
  src/seed_statistics.cpp
  src/task_average.cpp
  src/task_capabilities.cpp
  src/trajectory_buffer.cpp
  src/episode_log.cpp
  src/online_expert.cpp
  src/dsrl_generator.cpp
  src/dataset_summary.cpp)
target_link_libraries(gdcbf_experiments PUBLIC gdcbf::neural gdcbf::envs gdcbf::tabular OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt ZLIB::ZLIB $<BUILD_INTERFACE:gdcbf_warnings>)
# The repository's archived expert snapshots (experiments/experts/), which `gdcbf collect --generator dsrl` replays.
set_property(SOURCE src/dsrl_generator.cpp APPEND PROPERTY COMPILE_DEFINITIONS GDCBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gdcbf_precompile(gdcbf_experiments <fmt/format.h> <nlohmann/json.hpp> <Eigen/Core>)
