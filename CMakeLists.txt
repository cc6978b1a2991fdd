cmake_minimum_required(VERSION 3.25)
project(gdcbf VERSION 0.2.0 DESCRIPTION "Persistent-safety-set guided offline safe RL" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GDCBF_BUILD_TESTS "Build the doctest suites" ON)
option(GDCBF_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GDCBF_BUILD_EXAMPLES "Build the teaching examples" ON)
option(GDCBF_PCH "Precompile the heavy third-party headers (CLI11, nlohmann-json, fmt, Eigen) per target" ON)
option(GDCBF_HUGE_PAGE_NEW "Programs put large allocations on transparent huge pages (off under sanitizers)" ON)
option(GDCBF_FUZZ "Build only the readers and their libFuzzer targets (the fuzz preset, with clang)" OFF)
option(GDCBF_PYTHON "Build the gdcbf Python module (pybind11, numpy)" ON)
if(GDCBF_PYTHON AND NOT GDCBF_FUZZ)
  # The libraries go into a shared Python module.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  # Debian's interpreter, which has Debian's numpy and pytest, even where another python3 comes first on
  # PATH (pyenv, a virtualenv without them).
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(ZLIB REQUIRED)  # CRC-32 of solution files at 5 GB/s (Boost.CRC: 0.4 GB/s)

# Warnings apply to our own targets only, never to consumers of the installed package.
add_library(gdcbf_warnings INTERFACE)
# GCC 12 warns inside its own AVX-512 intrinsics that Eigen uses (_mm512_undefined_ps, GCC bug 105593).
target_compile_options(gdcbf_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-maybe-uninitialized>)

# gdcbf_precompile(TARGET header...): the third-party headers every source of TARGET includes, compiled
# once per target instead of once per source file (where most of a cold build went).
function(gdcbf_precompile target)
  if(GDCBF_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# gdcbf_add_library(NAME source...): the installed library gdcbf::NAME (target gdcbf_NAME) with its
# public headers in include/ beside the calling CMakeLists.txt.
function(gdcbf_add_library name)
  add_library(gdcbf_${name} ${ARGN})
  add_library(gdcbf::${name} ALIAS gdcbf_${name})
  set_target_properties(gdcbf_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME gdcbf_${name})
  target_include_directories(gdcbf_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS gdcbf_${name} EXPORT gdcbfTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(core)
add_subdirectory(envs)
add_subdirectory(tabular)
add_subdirectory(neural)
if(GDCBF_FUZZ)
  add_subdirectory(apps)  # the train options' library only
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(experiments)
add_subdirectory(apps)
if(GDCBF_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GDCBF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GDCBF_PYTHON)
  add_subdirectory(python)  # after enable_testing(): it adds the package's tests
endif()
if(GDCBF_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# Installed CMake package: find_package(gdcbf) gives gdcbf::core, gdcbf::envs, gdcbf::tabular, gdcbf::neural,
# gdcbf::experiments.
install(EXPORT gdcbfTargets NAMESPACE gdcbf:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gdcbf)
configure_package_config_file(cmake/gdcbfConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/gdcbfConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gdcbf)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gdcbfConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gdcbfConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/gdcbfConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gdcbf)
