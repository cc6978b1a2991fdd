# gdcbf::neural: the offline actor-critic trainer (Algorithm 1) on Eigen float32, its
# products on Eigen or oneDNN.
find_package(HDF5 REQUIRED COMPONENTS CXX)
# oneDNN (Debian's libdnnl-dev): the fast matrix products of float networks (matrix_kernel.hpp).
# Its CMake package asks for OpenCL's development files, which the CPU products do not need: the
# library and header are found directly.
find_library(GDCBF_DNNL_LIBRARY NAMES dnnl REQUIRED)
find_path(GDCBF_DNNL_INCLUDE_DIR dnnl.h REQUIRED)
gdcbf_add_library(neural
  src/agent.cpp
  src/agent_state.cpp
  src/agent_config.cpp
  src/batch_targets.cpp
  src/checkpoint.cpp
  src/dataset.cpp
  src/dataset_statistics.cpp
  src/dataset_validation.cpp
  src/gaussian_actor.cpp
  src/h5_attributes.cpp
  src/interval_bounds.cpp
  src/interval_lipschitz.cpp
  src/mlp.cpp
  src/onednn_bf16_products.cpp
  src/onednn_products.cpp
  src/policy.cpp
  src/run_settings.cpp
  src/task_graph.cpp
  src/training_data.cpp
  src/trainer.cpp
  src/trpo_lagrangian.cpp)
target_link_libraries(gdcbf_neural PUBLIC gdcbf::core OpenMP::OpenMP_CXX PRIVATE ${HDF5_LIBRARIES} ${GDCBF_DNNL_LIBRARY} fmt::fmt nlohmann_json::nlohmann_json ZLIB::ZLIB
  $<BUILD_INTERFACE:CLI11::CLI11>
  $<BUILD_INTERFACE:gdcbf_warnings>)
# HDF5's C++ library and the C library under it (HDF5_LIBRARIES holds both for the CXX component).
target_include_directories(gdcbf_neural SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS} ${GDCBF_DNNL_INCLUDE_DIR})
target_compile_definitions(gdcbf_neural PRIVATE ${HDF5_DEFINITIONS})
# Eigen runs single-threaded inside a step; the trainer spreads whole networks over the cores, so that
# results do not depend on the thread count (products see the same blocking on every thread).
target_compile_definitions(gdcbf_neural PUBLIC EIGEN_DONT_PARALLELIZE)
# The version a run records in config.json (run_settings.hpp).
set_property(SOURCE src/run_settings.cpp APPEND PROPERTY COMPILE_DEFINITIONS GDCBF_TRAINER_VERSION="${PROJECT_VERSION}")
gdcbf_precompile(gdcbf_neural <fmt/format.h> <Eigen/Core>)
