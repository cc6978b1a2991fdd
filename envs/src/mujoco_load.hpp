// MJCF text compiled by MuJoCo through a virtual file, one compile at a time (MuJoCo 2.2's XML
// compiler keeps global state). Private to gdcbf::envs: the velocity tasks' embedded models and the
// navigation tasks' per-episode layouts.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <string_view>

namespace gdcbf::envs {

// The compiled model, or nullptr with `error` saying why.
mjModel* load_mjcf(std::string_view xml, const std::string& file, std::string& error);

}  // namespace gdcbf::envs
