find_package(doctest REQUIRED)

# One doctest main shared by every suite.
add_library(gdcbf_doctest_main OBJECT support/doctest_main.cpp)
target_link_libraries(gdcbf_doctest_main PUBLIC doctest::doctest)

# One precompiled header of what the suites include, compiled once and reused by every suite (it was
# compiled into each suite's first object before). GCC takes a reused header only where the options
# that shape it agree, so its owner is an executable like the suites (-fPIE, not an object library's
# -fPIC), and every suite gets OpenMP (-fopenmp defines _OPENMP) and EIGEN_DONT_PARALLELIZE, which
# gdcbf::neural and gdcbf::tabular give most of them anyway. doctest_main.cpp cannot use it: it
# defines DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN before doctest.h.
add_executable(gdcbf_test_header support/precompiled_header_owner.cpp)
target_link_libraries(gdcbf_test_header PRIVATE gdcbf_doctest_main gdcbf::core fmt::fmt Eigen3::Eigen OpenMP::OpenMP_CXX gdcbf_warnings)
target_compile_definitions(gdcbf_test_header PUBLIC EIGEN_DONT_PARALLELIZE)
gdcbf_precompile(gdcbf_test_header <doctest/doctest.h> <fmt/format.h> <Eigen/Core> <algorithm> <cmath> <random> <string> <vector>)

# gdcbf_add_suite(NAME source... [LIBS lib...]): one executable, one CTest test.
function(gdcbf_add_suite name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE gdcbf_doctest_main gdcbf::core fmt::fmt OpenMP::OpenMP_CXX gdcbf_warnings ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE EIGEN_DONT_PARALLELIZE)
  if(GDCBF_PCH)
    target_precompile_headers(${name} REUSE_FROM gdcbf_test_header)
    target_compile_options(${name} PRIVATE -Winvalid-pch)  # says so if a suite's options ever part from it
  endif()
  add_test(NAME ${name} COMMAND ${name})
endfunction()

gdcbf_add_suite(core_psi core/psi_test.cpp)
gdcbf_add_suite(core_losses core/losses_test.cpp)
gdcbf_add_suite(core_statistics core/statistics_test.cpp)
gdcbf_add_suite(core_targets core/targets_test.cpp)
gdcbf_add_suite(core_error_bound core/error_bound_test.cpp)
gdcbf_add_suite(core_class_k_indicator core/class_k_indicator_test.cpp)
gdcbf_add_suite(neural_batch_targets neural/batch_targets_test.cpp LIBS gdcbf::neural)
gdcbf_add_suite(neural_nn neural/nn_test.cpp LIBS gdcbf::neural)
gdcbf_add_suite(neural_interval_lipschitz neural/interval_lipschitz_test.cpp LIBS gdcbf::neural)
gdcbf_add_suite(neural_trpo_lagrangian neural/trpo_lagrangian_test.cpp LIBS gdcbf::neural)
gdcbf_add_suite(neural_interval_bounds neural/interval_bounds_test.cpp LIBS gdcbf::neural)
gdcbf_add_suite(neural_task_graph neural/task_graph_test.cpp LIBS gdcbf::neural)
target_include_directories(neural_task_graph PRIVATE ${PROJECT_SOURCE_DIR}/neural/src)
find_package(HDF5 REQUIRED COMPONENTS CXX)
gdcbf_add_suite(fuzz_regressions fuzz_regressions_test.cpp LIBS gdcbf::tabular gdcbf::neural)
target_include_directories(fuzz_regressions PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_compile_definitions(fuzz_regressions PRIVATE GDCBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# HDF5's own defects on malformed files (fuzz/asan.supp, fuzz/lsan.supp) are not gdcbf's findings.
set_tests_properties(fuzz_regressions PROPERTIES ENVIRONMENT
  "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1:suppressions=${PROJECT_SOURCE_DIR}/fuzz/asan.supp;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/fuzz/lsan.supp:print_suppressions=0")
gdcbf_add_suite(neural_dataset neural/dataset_test.cpp LIBS gdcbf::neural ${HDF5_LIBRARIES})
target_include_directories(neural_dataset SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
gdcbf_add_suite(neural_agent neural/agent_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(neural_engines_agree neural/engines_agree_test.cpp LIBS gdcbf::neural gdcbf::tabular)
gdcbf_add_suite(envs_registry envs/registry_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(envs_tasks envs/tasks_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(envs_all_tasks envs/all_tasks_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(envs_dubins_car envs/dubins_car_test.cpp LIBS gdcbf::envs)
if(GDCBF_WITH_BULLET)
  gdcbf_add_suite(envs_bullet_tasks envs/bullet_tasks_test.cpp LIBS gdcbf::envs)
endif()
if(GDCBF_WITH_MUJOCO)
  gdcbf_add_suite(envs_mujoco_tasks envs/mujoco_tasks_test.cpp LIBS gdcbf::experiments)
  gdcbf_add_suite(envs_navigation_tasks envs/navigation_tasks_test.cpp LIBS gdcbf::envs)
endif()
gdcbf_add_suite(tabular_model_json tabular/model_json_test.cpp LIBS gdcbf::tabular)
gdcbf_add_suite(tabular_value_iteration tabular/value_iteration_test.cpp LIBS gdcbf::tabular)
gdcbf_add_suite(tabular_solve_settings tabular/solve_settings_test.cpp LIBS gdcbf::tabular)
gdcbf_add_suite(tabular_exact_safe_set tabular/exact_safe_set_test.cpp LIBS gdcbf::tabular)
gdcbf_add_suite(tabular_double_integrator_grid tabular/double_integrator_grid_test.cpp LIBS gdcbf::tabular)
gdcbf_add_suite(tabular_dubins_grid tabular/dubins_grid_test.cpp LIBS gdcbf::tabular)
gdcbf_add_suite(tabular_explicit_formats tabular/explicit_formats_test.cpp LIBS gdcbf::tabular)
# The parsing primitives of tabular/src are tested against the standard library's.
target_include_directories(tabular_explicit_formats PRIVATE ${PROJECT_SOURCE_DIR}/tabular/src)
target_compile_definitions(tabular_explicit_formats PRIVATE GDCBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gdcbf_add_suite(tabular_huge_page_setting tabular/huge_page_setting_test.cpp LIBS gdcbf::tabular)
target_include_directories(tabular_huge_page_setting PRIVATE ${PROJECT_SOURCE_DIR}/tabular/src)
set_tests_properties(tabular_huge_page_setting PROPERTIES ENVIRONMENT GDCBF_HUGE_PAGES=off)
gdcbf_add_suite(tabular_solution_json tabular/solution_json_test.cpp LIBS gdcbf::tabular nlohmann_json::nlohmann_json)
gdcbf_add_suite(tabular_dataset_restriction tabular/dataset_restriction_test.cpp LIBS gdcbf::tabular)
gdcbf_add_suite(tabular_reward_critic tabular/reward_critic_test.cpp LIBS gdcbf::tabular)
gdcbf_add_suite(tabular_renumber tabular/renumber_test.cpp LIBS gdcbf::tabular)
gdcbf_add_suite(tabular_theorem_checks tabular/theorem_checks_test.cpp LIBS gdcbf::tabular)
target_compile_definitions(tabular_theorem_checks PRIVATE GDCBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The command line contract: exit codes and one-line errors.
add_test(NAME cli_contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:gdcbf>)

# The results workflow on its smoke grid: through local Snakemake, and through a single-node Slurm the
# test starts and stops (both need scripts/setup's snakemake, slurm-wlm and munge; the Slurm one root).
add_test(NAME workflow_local COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/workflow_test.sh $<TARGET_FILE:gdcbf> ${PROJECT_SOURCE_DIR} local)
add_test(NAME workflow_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/workflow_test.sh $<TARGET_FILE:gdcbf> ${PROJECT_SOURCE_DIR} slurm)
set_tests_properties(workflow_local workflow_slurm PROPERTIES PASS_REGULAR_EXPRESSION "workflow checks passed")

# The teaching examples run and agree with what their READMEs say.
if(GDCBF_BUILD_EXAMPLES)
  add_test(NAME example_corridor COMMAND example_corridor 12 0.9 1)
  add_test(NAME example_corridor_long COMMAND example_corridor 100 0.99 1)
  add_test(NAME example_gridworld COMMAND bash ${PROJECT_SOURCE_DIR}/examples/gridworld/run.sh ${CMAKE_CURRENT_BINARY_DIR}/rooms.png)
  add_test(NAME example_leakage COMMAND bash ${PROJECT_SOURCE_DIR}/examples/leakage/run.sh)
  set_tests_properties(example_gridworld example_leakage PROPERTIES ENVIRONMENT GDCBF=$<TARGET_FILE:gdcbf>)
  set_tests_properties(example_gridworld PROPERTIES PASS_REGULAR_EXPRESSION "smooth .* fails .* 17 states.*additive .* fails .* 29 states")
  set_tests_properties(example_leakage PROPERTIES PASS_REGULAR_EXPRESSION "safety-aware critic prefers a_s \\(safe\\)")
endif()

# docs/results.md's tables are the published ones of experiments/results/ (experiments/workflow/results-to-docs.py).
add_test(NAME results_docs_current COMMAND python3 ${PROJECT_SOURCE_DIR}/experiments/workflow/results-to-docs.py --check)
# docs/tasks.md's table of task facts against the task objects and registrations.
add_test(NAME tasks_docs_current COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/tasks_table_current.py $<TARGET_FILE:gdcbf> ${PROJECT_SOURCE_DIR}/docs/tasks.md)
# The file lists of docs/development.md ("How to add ...") against the code.
add_test(NAME architecture_touch_points COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/touch_points.py ${PROJECT_SOURCE_DIR})

# gdcbf audit against the table and counterexamples of proofs/README.md (quick in sanitizer builds).
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(audit_mode quick)
else()
  set(audit_mode full)
endif()
add_test(NAME audit_matches_proofs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/audit_test.sh $<TARGET_FILE:gdcbf> ${PROJECT_SOURCE_DIR} ${audit_mode})

# find_package(gdcbf) from another project, against a fresh install of this build tree.
set(consumer_prefix ${CMAKE_CURRENT_BINARY_DIR}/consumer-prefix)
add_test(NAME consumer_clean
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${consumer_prefix} ${CMAKE_CURRENT_BINARY_DIR}/consumer-build)
add_test(NAME consumer_install COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${consumer_prefix})
set_tests_properties(consumer_clean PROPERTIES FIXTURES_SETUP gdcbf_install_clean)
set_tests_properties(consumer_install PROPERTIES FIXTURES_SETUP gdcbf_installed FIXTURES_REQUIRED gdcbf_install_clean)
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${CMAKE_CURRENT_BINARY_DIR}/consumer-build
          --build-generator ${CMAKE_GENERATOR}
          --build-options -DCMAKE_PREFIX_PATH=${consumer_prefix} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
                          "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
          --test-command gdcbf_consumer)
set_tests_properties(consumer_find_package PROPERTIES FIXTURES_REQUIRED gdcbf_installed)
gdcbf_add_suite(experiments_certify experiments/certify_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(experiments_dubins_certification experiments/dubins_certification_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(experiments_task_average experiments/task_average_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(experiments_seed_statistics experiments/seed_statistics_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(experiments_plots experiments/plots_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(experiments_trajectory_buffer experiments/trajectory_buffer_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(experiments_online_expert experiments/online_expert_test.cpp LIBS gdcbf::experiments)
gdcbf_add_suite(experiments_dataset_summary experiments/dataset_summary_test.cpp LIBS gdcbf::experiments)

# Crash safety: gdcbf train killed with SIGKILL and resumed, against an uninterrupted run.
gdcbf_add_suite(crash_resume crash/crash_resume_test.cpp LIBS gdcbf::neural)
target_compile_definitions(crash_resume PRIVATE GDCBF_BINARY="$<TARGET_FILE:gdcbf>")
add_dependencies(crash_resume gdcbf)
# A full file system: every writer fails with one line and leaves the earlier files as they were.
add_test(NAME full_disk COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crash/full_disk_test.sh $<TARGET_FILE:gdcbf>)
set_tests_properties(full_disk PROPERTIES PASS_REGULAR_EXPRESSION "full-disk checks passed")

# A clean clone has no timing history, so ctest would start its tests in the order above and a long one
# declared late would run alone at the end of `ctest -j`. These costs (roughly seconds in the sanitizer
# build, 2026-12-25) start the long tests first; ctest refines them from each run's timings.
foreach(test_cost IN ITEMS cli_contract:300 envs_all_tasks:160 workflow_local:200 workflow_slurm:150
                           experiments_certify:190 neural_agent:100 experiments_online_expert:85 envs_bullet_tasks:90
                           tabular_exact_safe_set:80 crash_resume:60 envs_navigation_tasks:60)
  string(REPLACE ":" ";" test_cost "${test_cost}")
  list(GET test_cost 0 test_name)
  list(GET test_cost 1 cost)
  if(TEST ${test_name})  # the Bullet and MuJoCo suites exist only where their engines do
    set_tests_properties(${test_name} PROPERTIES COST ${cost})
  endif()
endforeach()
