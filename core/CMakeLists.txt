# gdcbf::core: header-only templates shared by the tabular engine (double) and the neural trainer
# (Eigen float arrays), and the atomic file writes every layer uses. No state.
add_library(gdcbf_core INTERFACE)
add_library(gdcbf::core ALIAS gdcbf_core)
set_target_properties(gdcbf_core PROPERTIES EXPORT_NAME core)
target_compile_features(gdcbf_core INTERFACE cxx_std_20)
target_include_directories(gdcbf_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gdcbf_core INTERFACE Eigen3::Eigen)
install(TARGETS gdcbf_core EXPORT gdcbfTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
