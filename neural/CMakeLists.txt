# gdcbf::neural: the offline actor-critic trainer (Algorithm 1) on Eigen float32.
find_package(HDF5 REQUIRED COMPONENTS CXX)
add_library(gdcbf_neural
  src/agent.cpp
  src/agent_config.cpp
  src/batch_targets.cpp
  src/checkpoint.cpp
  src/dataset.cpp
  src/gaussian_actor.cpp
  src/mlp.cpp
  src/policy.cpp
  src/tasks/circle_run.cpp
  src/tasks/circle_run_behaviour.cpp
  src/tasks/collect.cpp
  src/tasks/corrupt.cpp
  src/tasks/double_integrator.cpp
  src/tasks/double_integrator_safe_set.cpp
  src/tasks/evaluate.cpp
  src/tasks/planar_agent.cpp
  src/tasks/point_goal.cpp
  src/tasks/point_goal_behaviour.cpp
  src/tasks/task.cpp
  src/trainer.cpp)
add_library(gdcbf::neural ALIAS gdcbf_neural)
set_target_properties(gdcbf_neural PROPERTIES EXPORT_NAME neural OUTPUT_NAME gdcbf_neural)
target_include_directories(gdcbf_neural PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gdcbf_neural PUBLIC gdcbf::core gdcbf::envs OpenMP::OpenMP_CXX PRIVATE ${HDF5_LIBRARIES} fmt::fmt nlohmann_json::nlohmann_json
  $<BUILD_INTERFACE:gdcbf_warnings>)
# HDF5's C++ library and the C library under it (HDF5_LIBRARIES holds both for the CXX component).
target_include_directories(gdcbf_neural SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(gdcbf_neural PRIVATE ${HDF5_DEFINITIONS})
# Eigen runs single-threaded inside a step; the trainer spreads whole networks over the cores, so that
# results do not depend on the thread count (products see the same blocking on every thread).
target_compile_definitions(gdcbf_neural PUBLIC EIGEN_DONT_PARALLELIZE)
# The MuJoCo velocity tasks: on when MuJoCo (Debian's libmujoco-dev) is found.
find_package(mujoco QUIET)
option(GDCBF_WITH_MUJOCO "Build the MuJoCo velocity tasks (CheetahVelocity, SwimmerVelocity)" ${mujoco_FOUND})
if(GDCBF_WITH_MUJOCO)
  find_package(mujoco REQUIRED)
  file(READ models/planar_runner.xml PLANAR_RUNNER_XML)
  file(READ models/swimmer.xml SWIMMER_XML)
  configure_file(src/tasks/mujoco_models.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/mujoco_models.hpp @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS models/planar_runner.xml models/swimmer.xml)
  target_sources(gdcbf_neural PRIVATE src/tasks/mujoco_velocity.cpp src/tasks/velocity_behaviour.cpp)
  target_include_directories(gdcbf_neural PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(gdcbf_neural PRIVATE mujoco::mujoco)
  target_compile_definitions(gdcbf_neural PUBLIC GDCBF_WITH_MUJOCO)
  message(STATUS "gdcbf: MuJoCo velocity tasks on (MuJoCo ${mujoco_VERSION})")
else()
  message(STATUS "gdcbf: MuJoCo not found; CheetahVelocity and SwimmerVelocity left out")
endif()
install(TARGETS gdcbf_neural EXPORT gdcbfTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
