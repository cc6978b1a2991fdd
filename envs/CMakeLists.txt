# gdcbf::envs: the built-in continuous tasks (the task interface, every task's parameters and dynamics,
# their behaviour policies, the MuJoCo models) and nothing of the trainer.
# gdcbf::envs_dynamics: the header-only dynamics that the exact engine's abstractions share with them.
add_library(gdcbf_envs_dynamics INTERFACE)
add_library(gdcbf::envs_dynamics ALIAS gdcbf_envs_dynamics)
set_target_properties(gdcbf_envs_dynamics PROPERTIES EXPORT_NAME envs_dynamics)
target_include_directories(gdcbf_envs_dynamics INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(gdcbf_envs_dynamics INTERFACE cxx_std_20)
if(GDCBF_FUZZ)
  return()  # the readers need the dynamics only
endif()

gdcbf_add_library(envs
  src/double_integrator.cpp
  src/double_integrator_behaviour.cpp
  src/dubins_car.cpp
  src/dubins_car_behaviour.cpp
  src/registry.cpp)
target_link_libraries(gdcbf_envs PUBLIC gdcbf::envs_dynamics Eigen3::Eigen PRIVATE fmt::fmt $<BUILD_INTERFACE:gdcbf_warnings>)

# Simulated tasks amplify a rounding difference (the racecar's slipping gears, a point sliding past a
# vase) into centimetres within a second: their files compute without fused multiply-adds, so that
# every build and preset computes the same trajectories, and without the precompiled header, whose
# saved options would override that flag. A changed option does not rebuild an object: touch them.
function(gdcbf_same_arithmetic_everywhere)
  set_source_files_properties(${ARGN} TARGET_DIRECTORY gdcbf_envs PROPERTIES COMPILE_OPTIONS -ffp-contract=off SKIP_PRECOMPILE_HEADERS ON)
endfunction()

# The MuJoCo velocity tasks: on when MuJoCo (Debian's libmujoco-dev) is found. MuJoCo stays private:
# no header of gdcbf::envs includes it, and only gdcbf::envs links it.
find_package(mujoco QUIET)
option(GDCBF_WITH_MUJOCO "Build the Safety-Gymnasium tasks on MuJoCo (velocity and navigation)" ${mujoco_FOUND})
if(GDCBF_WITH_MUJOCO)
  find_package(mujoco REQUIRED)
  file(READ models/ant.xml ANT_XML)
  file(READ models/half_cheetah.xml HALF_CHEETAH_XML)
  file(READ models/swimmer.xml SWIMMER_XML)
  configure_file(src/mujoco_models.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/mujoco_models.hpp @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS models/ant.xml models/half_cheetah.xml models/swimmer.xml)
  target_sources(gdcbf_envs PRIVATE src/mujoco_load.cpp src/mujoco_velocity.cpp src/mujoco_velocity_behaviour.cpp
    src/safety_navigation/layout.cpp src/safety_navigation/world_xml.cpp src/safety_navigation/task.cpp src/safety_navigation/behaviour.cpp)
  gdcbf_same_arithmetic_everywhere(src/mujoco_velocity.cpp src/safety_navigation/layout.cpp src/safety_navigation/world_xml.cpp
    src/safety_navigation/task.cpp)
  target_include_directories(gdcbf_envs PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(gdcbf_envs PRIVATE mujoco::mujoco)
  target_compile_definitions(gdcbf_envs PUBLIC GDCBF_WITH_MUJOCO)
  message(STATUS "gdcbf: MuJoCo velocity tasks on (MuJoCo ${mujoco_VERSION})")
else()
  message(STATUS "gdcbf: MuJoCo not found; the velocity tasks are left out")
endif()

# Bullet-Safety-Gym's tasks: on when Debian's Bullet (libbullet-dev, the engine PyBullet wraps) is
# found in double precision (bullet-float64, as PyBullet builds it). Private like MuJoCo.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(BULLET QUIET IMPORTED_TARGET bullet-float64)
endif()
option(GDCBF_WITH_BULLET "Build the Bullet-Safety-Gym tasks (Ball, Car, Drone and Ant; Circle and Run)" ${BULLET_FOUND})
if(GDCBF_WITH_BULLET)
  pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
  target_sources(gdcbf_envs PRIVATE src/bullet_circle_run/world.cpp src/bullet_circle_run/ball.cpp src/bullet_circle_run/car.cpp src/bullet_circle_run/drone.cpp
    src/bullet_circle_run/ant.cpp src/bullet_circle_run/task.cpp src/bullet_circle_run/behaviour.cpp)
  target_link_libraries(gdcbf_envs PRIVATE PkgConfig::BULLET)
  gdcbf_same_arithmetic_everywhere(src/bullet_circle_run/world.cpp src/bullet_circle_run/ball.cpp src/bullet_circle_run/car.cpp
    src/bullet_circle_run/drone.cpp src/bullet_circle_run/ant.cpp src/bullet_circle_run/task.cpp)
  target_compile_definitions(gdcbf_envs PUBLIC GDCBF_WITH_BULLET)
  message(STATUS "gdcbf: Bullet tasks on (Bullet ${BULLET_VERSION}, double precision)")
else()
  message(STATUS "gdcbf: Bullet (bullet-float64) not found; the Bullet-Safety-Gym tasks are left out")
endif()

gdcbf_precompile(gdcbf_envs <Eigen/Core> <fmt/format.h>)
install(TARGETS gdcbf_envs_dynamics EXPORT gdcbfTargets)
