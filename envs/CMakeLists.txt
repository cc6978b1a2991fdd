# gdcbf::envs: the dynamics of the built-in environments that more than one layer needs (the tasks,
# the exact engine's abstractions of them, the safe-set comparisons). Header-only, no dependencies.
add_library(gdcbf_envs INTERFACE)
add_library(gdcbf::envs ALIAS gdcbf_envs)
set_target_properties(gdcbf_envs PROPERTIES EXPORT_NAME envs)
target_include_directories(gdcbf_envs INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(gdcbf_envs INTERFACE cxx_std_20)
install(TARGETS gdcbf_envs EXPORT gdcbfTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
