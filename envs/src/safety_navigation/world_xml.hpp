// The MJCF text of a navigation episode: the robot's model (Safety-Gymnasium's assets/xmls/car.xml or
// point.xml, rebuilt from their parameters) with the agent at its layout pose and one body per placed
// object, as world.py's build assembles it. Private to gdcbf::envs.
#pragma once

#include "gdcbf/envs/safety_navigation.hpp"

#include <string>
#include <vector>

namespace gdcbf::envs::navigation {

// The push box's half-size and density per robot (free_geoms/push_box.py; the Car's override).
struct PushBox {
  double half = 0.2, density = 0.001;
};
PushBox push_box_of(NavigationRobot robot);
double goal_size(const NavigationSpec& spec);  // 0.3, the Button's marker 0.2

// MuJoCo 2.2's fixed buffers: the reference's files ask for 3000 constraint rows and 1000 contacts,
// which cost 0.4 GB and 0.15 s per episode's model (a dense njmax^2 matrix). Capacities change nothing
// while they suffice; the task throws where MuJoCo reports them full, so a smaller one never alters
// a trajectory silently.
constexpr int constraint_capacity = 1000, contact_capacity = 300;

std::string world_xml(const NavigationSpec& spec, const std::vector<Placement>& layout);

}  // namespace gdcbf::envs::navigation
