# The options of gdcbf train and the config files that set them: a library of their own, so that the
# fuzz build reads config files without building the program.
add_library(gdcbf_train_options STATIC train_options.cpp)
target_link_libraries(gdcbf_train_options PUBLIC gdcbf::neural CLI11::CLI11 PRIVATE gdcbf::tabular fmt::fmt gdcbf_warnings)
target_include_directories(gdcbf_train_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(GDCBF_FUZZ)
  return()
endif()

# The gdcbf command line program: parses options and calls the libraries.
add_executable(gdcbf
  main.cpp
  verb_audit.cpp
  verb_collect.cpp
  verb_corrupt.cpp
  verb_eval.cpp
  verb_report.cpp
  verb_certify.cpp
  verb_critics.cpp
  verb_train.cpp
  verb_verify.cpp
  interrupt.cpp
  verb_convert.cpp
  verb_leakage.cpp
  verb_render.cpp
  verb_solve.cpp)
target_link_libraries(gdcbf PRIVATE gdcbf::experiments gdcbf_train_options CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
  gdcbf_warnings)
target_compile_definitions(gdcbf PRIVATE GDCBF_VERSION="${PROJECT_VERSION}")
gdcbf_precompile(gdcbf <CLI/CLI.hpp> <fmt/format.h> <nlohmann/json.hpp> <Eigen/Core>)
# Every verb instantiates the same CLI11 templates: compiled in batches of five, each instance is
# compiled once per batch instead of once per verb.
set_target_properties(gdcbf PROPERTIES UNITY_BUILD ${GDCBF_PCH} UNITY_BUILD_BATCH_SIZE 5)
install(TARGETS gdcbf EXPORT gdcbfTargets)

if(GDCBF_HUGE_PAGE_NEW)
  target_link_libraries(gdcbf PRIVATE gdcbf_huge_page_new)
endif()
