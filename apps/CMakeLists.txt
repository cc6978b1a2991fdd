# The fuzz build reads config files through the libraries (neural/run_settings.hpp) and needs no program.
if(GDCBF_FUZZ)
  return()
endif()

# The gdcbf command line program (all_verbs.hpp): gdcbf-all has every verb; gdcbf runs the exact
# engine's verbs itself, linked without the trainer's shared libraries, and hands the others to gdcbf-all.
# The verbs' sources are compiled once, into two object libraries, and each executable compiles main.cpp.
# Every verb instantiates the same CLI11 templates: compiled in batches, each instance is compiled once per
# batch instead of once per verb.
set(gdcbf_cli_libraries gdcbf::experiments CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
add_library(gdcbf_exact_engine_verbs OBJECT
  interrupt.cpp
  verb_audit.cpp
  verb_leakage.cpp
  verb_render.cpp
  verb_solve.cpp
  verb_verify.cpp)
add_library(gdcbf_learning_verbs OBJECT
  verb_certify.cpp
  verb_collect.cpp
  verb_convert.cpp
  verb_corrupt.cpp
  verb_critics.cpp
  verb_eval.cpp
  verb_expert.cpp
  verb_report.cpp
  verb_summary.cpp
  verb_train.cpp
  cell_grid.cpp
  learning_curve.cpp
  train_options.cpp)
target_link_libraries(gdcbf_exact_engine_verbs PUBLIC ${gdcbf_cli_libraries} PRIVATE gdcbf_warnings)
target_link_libraries(gdcbf_learning_verbs PUBLIC ${gdcbf_cli_libraries} PRIVATE gdcbf_warnings)
# The two share one precompiled header (the same flags and headers).
gdcbf_precompile(gdcbf_exact_engine_verbs <CLI/CLI.hpp> <fmt/format.h> <nlohmann/json.hpp> <Eigen/Core>)
if(GDCBF_PCH)
  target_precompile_headers(gdcbf_learning_verbs REUSE_FROM gdcbf_exact_engine_verbs)
endif()
foreach(verbs gdcbf_exact_engine_verbs gdcbf_learning_verbs)
  set_target_properties(${verbs} PROPERTIES UNITY_BUILD ${GDCBF_PCH} UNITY_BUILD_BATCH_SIZE 5)
endforeach()

add_executable(gdcbf_all_verbs main.cpp)
set_target_properties(gdcbf_all_verbs PROPERTIES OUTPUT_NAME gdcbf-all)
target_link_libraries(gdcbf_all_verbs PRIVATE gdcbf_exact_engine_verbs gdcbf_learning_verbs gdcbf_warnings)

add_executable(gdcbf main.cpp all_verbs.cpp)
target_compile_definitions(gdcbf PRIVATE GDCBF_EXACT_ENGINE_ONLY)
target_link_libraries(gdcbf PRIVATE gdcbf_exact_engine_verbs gdcbf_warnings)
# A shared library is recorded only where an object needs it: the exact engine's verbs need neither HDF5
# nor MuJoCo, which the static gdcbf::experiments brings as link items (tests/cli checks with ldd).
target_link_options(gdcbf PRIVATE LINKER:--as-needed)
add_dependencies(gdcbf gdcbf_all_verbs)

# main.cpp is each executable's only large source: a precompiled header of its own would be compiled for
# it alone, and cost more than it saves.
foreach(program gdcbf gdcbf_all_verbs)
  target_compile_definitions(${program} PRIVATE GDCBF_VERSION="${PROJECT_VERSION}")
endforeach()
install(TARGETS gdcbf gdcbf_all_verbs EXPORT gdcbfTargets)

if(GDCBF_HUGE_PAGE_NEW)
  target_link_libraries(gdcbf PRIVATE gdcbf_huge_page_new)
  target_link_libraries(gdcbf_all_verbs PRIVATE gdcbf_huge_page_new)
endif()
