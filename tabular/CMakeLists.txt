# gdcbf::tabular: exact iteration of the safety operator on finite stochastic MDPs.
gdcbf_add_library(tabular
  src/audit.cpp
  src/check_barrier.cpp
  src/check_context.cpp
  src/check_dataset.cpp
  src/check_expectile.cpp
  src/check_minimality.cpp
  src/check_operator.cpp
  src/dataset_restriction.cpp
  src/double_integrator_grid.cpp
  src/dubins_grid.cpp
  src/drn.cpp
  src/exact_safe_set.cpp
  src/file_io.cpp
  src/line_pieces.cpp
  src/generators.cpp
  src/huge_pages.cpp
  src/load_model.cpp
  src/mdp_json.cpp
  src/render.cpp
  src/renumber.cpp
  src/reward_critic.cpp
  src/model.cpp
  src/model_builder.cpp
  src/prism_explicit.cpp
  src/tra_rows.cpp
  src/state_labels.cpp
  src/state_names.cpp
  src/solution_json.cpp
  src/solve_pipeline.cpp
  src/solve_settings.cpp
  src/value_iteration.cpp
  src/verify_model.cpp)
target_link_libraries(gdcbf_tabular
  PUBLIC gdcbf::core gdcbf::envs_dynamics OpenMP::OpenMP_CXX
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json Boost::headers ZLIB::ZLIB $<BUILD_INTERFACE:gdcbf_warnings>)
gdcbf_precompile(gdcbf_tabular <fmt/format.h> <nlohmann/json.hpp> <Eigen/Core> <vector> <string>)

# Large allocations on huge pages for the program and the benchmarks (src/huge_page_new.cpp): an object
# library they link, not part of the installed engine.
add_library(gdcbf_huge_page_new OBJECT src/huge_page_new.cpp)
target_link_libraries(gdcbf_huge_page_new PRIVATE gdcbf::tabular gdcbf_warnings)
