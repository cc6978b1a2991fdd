// Everything public of gdcbf::envs in one include.
#pragma once

#include "gdcbf/envs/behaviour.hpp"
#include "gdcbf/envs/double_integrator.hpp"
#include "gdcbf/envs/double_integrator_dynamics.hpp"
#include "gdcbf/envs/mujoco_velocity.hpp"
#include "gdcbf/envs/task.hpp"
#include "gdcbf/envs/task_registry.hpp"
