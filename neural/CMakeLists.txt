# gdcbf::neural: the offline actor-critic trainer (Algorithm 1) on Eigen float32.
find_package(HDF5 REQUIRED COMPONENTS CXX)
gdcbf_add_library(neural
  src/agent.cpp
  src/agent_config.cpp
  src/batch_targets.cpp
  src/checkpoint.cpp
  src/dataset.cpp
  src/gaussian_actor.cpp
  src/h5_attributes.cpp
  src/interval_bounds.cpp
  src/mlp.cpp
  src/policy.cpp
  src/task_graph.cpp
  src/trainer.cpp)
target_link_libraries(gdcbf_neural PUBLIC gdcbf::core OpenMP::OpenMP_CXX PRIVATE ${HDF5_LIBRARIES} fmt::fmt nlohmann_json::nlohmann_json
  $<BUILD_INTERFACE:gdcbf_warnings>)
# HDF5's C++ library and the C library under it (HDF5_LIBRARIES holds both for the CXX component).
target_include_directories(gdcbf_neural SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(gdcbf_neural PRIVATE ${HDF5_DEFINITIONS})
# Eigen runs single-threaded inside a step; the trainer spreads whole networks over the cores, so that
# results do not depend on the thread count (products see the same blocking on every thread).
target_compile_definitions(gdcbf_neural PUBLIC EIGEN_DONT_PARALLELIZE)
gdcbf_precompile(gdcbf_neural <fmt/format.h> <Eigen/Core>)
