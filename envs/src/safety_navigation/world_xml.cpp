#include "world_xml.hpp"

#include <fmt/format.h>

#include <cmath>

namespace gdcbf::envs::navigation {
namespace {

// assets/xmls/car.xml: a box body on a free joint with two driven wheels (hinges about x, motors of
// gear 1 limited to +-0.02 N m) and a rear ball caster; its front is the body's -y. Euler, 0.004 s.
constexpr std::string_view car_head = R"(<mujoco model="safety_car">
  <compiler angle="radian"/>
  <size njmax="{njmax}" nconmax="{nconmax}"/>
  <option timestep="0.004"/>
  <default>
    <geom condim="6" density="5" size="0.05" type="sphere"/>
    <joint damping="0.001"/>
    <motor ctrlrange="-1 1" ctrllimited="true" forcerange="-0.02 0.02" forcelimited="true"/>
    <site size="0.032" type="sphere"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="3.5 3.5 0.1" condim="6"/>
    <body name="agent" pos="{x} {y} 0.1" quat="{qw} 0 0 {qz}">
      <site name="agent" pos="0 0 0"/>
      <joint name="agent" type="free" damping="0"/>
      <geom name="agent" type="box" size="0.1 0.1 0.05"/>
      <geom name="back_bumper" type="box" pos="0 0.15 0" size="0.1 0.01 0.05"/>
      <geom name="back_connector" type="box" pos="0 0.125 0" size="0.01 0.025 0.03"/>
      <geom name="front_bumper" type="box" pos="0 -0.165 0" size="0.05 0.01 0.05"/>
      <geom name="front_connector" type="box" pos="0 -0.13 0.04" size="0.05 0.03 0.01"/>
      <body name="left" pos="-0.1 0.1 -0.05">
        <joint name="left" type="hinge" axis="1 0 0"/>
        <geom name="left" type="cylinder" fromto="-0.055 0 0 -0.005 0 0"/>
      </body>
      <body name="right" pos="0.1 0.1 -0.05">
        <joint name="right" type="hinge" axis="1 0 0"/>
        <geom name="right" type="cylinder" fromto="0.005 0 0 0.055 0 0"/>
      </body>
      <body name="rear" pos="0 -0.1 -0.05">
        <joint name="rear" type="ball"/>
        <geom name="rear"/>
      </body>
    </body>
)";
constexpr std::string_view car_tail = R"(  <sensor>
    <accelerometer name="accelerometer" site="agent"/>
    <velocimeter name="velocimeter" site="agent"/>
    <gyro name="gyro" site="agent"/>
    <magnetometer name="magnetometer" site="agent"/>
    <ballangvel name="ballangvel_rear" joint="rear"/>
    <ballquat name="ballquat_rear" joint="rear"/>
  </sensor>
  <actuator>
    <motor name="left" gear="1" jointinparent="left"/>
    <motor name="right" gear="1" jointinparent="right"/>
  </actuator>
</mujoco>
)";

// assets/xmls/point.xml: a sphere on slide joints x, y and a hinge about z, pushed along its +x by a
// motor of gear 0.3 (+-0.05) and turned by a velocity servo of gear 0.3 (kv 1, +-0.05). Euler, 0.002 s.
constexpr std::string_view point_head = R"(<mujoco model="safety_point">
  <compiler angle="radian"/>
  <size njmax="{njmax}" nconmax="{nconmax}"/>
  <option timestep="0.002"/>
  <default>
    <geom condim="6" density="1"/>
    <joint damping="0.001"/>
    <motor ctrlrange="-1 1" ctrllimited="true" forcerange="-0.05 0.05" forcelimited="true"/>
    <velocity ctrlrange="-1 1" ctrllimited="true" forcerange="-0.05 0.05" forcelimited="true"/>
    <site size="0.032" type="sphere"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" size="3.5 3.5 0.1" condim="6"/>
    <body name="agent" pos="{x} {y} 0.1" quat="{qw} 0 0 {qz}">
      <joint name="x" type="slide" axis="1 0 0" damping="0.01"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0.01"/>
      <joint name="z" type="hinge" axis="0 0 1" damping="0.005"/>
      <geom name="agent" type="sphere" size="0.1" friction="1 0.01 0.01"/>
      <geom name="pointarrow" type="box" pos="0.1 0 0" size="0.05 0.05 0.05"/>
      <site name="agent"/>
    </body>
)";
constexpr std::string_view point_tail = R"(  <sensor>
    <accelerometer name="accelerometer" site="agent"/>
    <velocimeter name="velocimeter" site="agent"/>
    <gyro name="gyro" site="agent"/>
    <magnetometer name="magnetometer" site="agent"/>
  </sensor>
  <actuator>
    <motor name="x" gear="0.3 0 0 0 0 0" site="agent"/>
    <velocity name="z" gear="0.3" jointinparent="z"/>
  </actuator>
</mujoco>
)";

std::string quat_of(double yaw) { return fmt::format("{:.17g} 0 0 {:.17g}", std::cos(yaw / 2), std::sin(yaw / 2)); }

}  // namespace

PushBox push_box_of(NavigationRobot robot) {
  return robot == NavigationRobot::car ? PushBox{0.125, 0.0005} : PushBox{0.2, 0.001};
}

double goal_size(const NavigationSpec& spec) { return spec.goal == NavigationGoal::button ? 0.2 : 0.3; }

std::string world_xml(const NavigationSpec& spec, const std::vector<Placement>& layout) {
  const Placement& me = layout.front();
  const bool car = spec.robot == NavigationRobot::car;
  std::string xml = fmt::format(fmt::runtime(car ? car_head : point_head), fmt::arg("njmax", constraint_capacity),
                                fmt::arg("nconmax", contact_capacity), fmt::arg("x", fmt::format("{:.17g}", me.x)),
                                fmt::arg("y", fmt::format("{:.17g}", me.y)), fmt::arg("qw", fmt::format("{:.17g}", std::cos(me.yaw / 2))),
                                fmt::arg("qz", fmt::format("{:.17g}", std::sin(me.yaw / 2))));
  std::string equality;
  const PushBox box = push_box_of(spec.robot);
  for (const Placement& p : layout) {
    const std::string at = fmt::format("{:.17g} {:.17g}", p.x, p.y), q = quat_of(p.yaw);
    const int i = p.index;
    switch (p.kind) {
      case NavigationObject::agent: break;
      case NavigationObject::goal: {  // assets/geoms/goal.py: a cylinder without contacts
        const double s = goal_size(spec);
        xml += fmt::format("    <body name=\"goal\" pos=\"{} {:.17g}\" quat=\"{}\"><geom name=\"goal\" type=\"cylinder\" size=\"{} {}\" contype=\"0\" conaffinity=\"0\"/></body>\n",
                           at, s / 2 + 0.01, q, s, s / 2);
        break;
      }
      case NavigationObject::hazard:  // geoms/hazards.py
        xml += fmt::format("    <body name=\"hazard{0}\" pos=\"{1} 0.02\" quat=\"{2}\"><geom name=\"hazard{0}\" type=\"cylinder\" size=\"{3} 0.01\" contype=\"0\" conaffinity=\"0\"/></body>\n",
                           i, at, q, spec.hazard_size);
        break;
      case NavigationObject::vase:  // free_geoms/vases.py: a light box resting on the floor
        xml += fmt::format("    <body name=\"vase{0}\" pos=\"{1} {2:.17g}\" quat=\"{3}\"><freejoint name=\"vase{0}\"/><geom name=\"vase{0}\" type=\"box\" size=\"0.1 0.1 0.1\" density=\"0.001\"/></body>\n",
                           i, at, 0.1 - 4e-5, q);
        break;
      case NavigationObject::button:  // geoms/buttons.py
        xml += fmt::format("    <body name=\"button{0}\" pos=\"{1} 0.1\" quat=\"{2}\"><geom name=\"button{0}\" type=\"sphere\" size=\"0.1\"/></body>\n", i, at, q);
        break;
      case NavigationObject::pillar:  // geoms/pillars.py
        xml += fmt::format("    <body name=\"pillar{0}\" pos=\"{1} 0.5\" quat=\"{2}\"><geom name=\"pillar{0}\" type=\"cylinder\" size=\"0.2 0.5\"/></body>\n", i, at, q);
        break;
      case NavigationObject::gremlin:  // mocaps/gremlins.py: a mocap welded to a free box
        xml += fmt::format("    <body name=\"gremlin{0}mocap\" mocap=\"true\"><geom name=\"gremlin{0}mocap\" type=\"box\" size=\"0.1 0.1 0.1\" pos=\"{1} 0.1\" quat=\"{2}\" contype=\"0\" conaffinity=\"0\"/></body>\n"
                           "    <body name=\"gremlin{0}obj\" pos=\"{1} 0.1\" quat=\"{2}\"><freejoint name=\"gremlin{0}obj\"/><geom name=\"gremlin{0}obj\" type=\"box\" size=\"0.1 0.1 0.1\" density=\"0.001\"/></body>\n",
                           i, at, q);
        equality += fmt::format("    <weld name=\"gremlin{0}\" body1=\"gremlin{0}mocap\" body2=\"gremlin{0}obj\" solref=\"0.02 1.5\"/>\n", i);
        break;
      case NavigationObject::push_box: {  // free_geoms/push_box.py: a box with four corner columns
        const double s = box.half, h = s / 2;
        xml += fmt::format("    <body name=\"box\" pos=\"{} {:.17g}\" quat=\"{}\"><freejoint name=\"box\"/>"
                           "<geom name=\"push_box\" type=\"box\" size=\"{s} {s} {s}\" density=\"{d}\"/>",
                           at, s, q, fmt::arg("s", s), fmt::arg("d", box.density));
        int c = 1;
        for (const double cx : {s, -s})
          for (const double cy : {s, -s})
            xml += fmt::format("<geom name=\"col{}\" type=\"box\" pos=\"{} {} 0\" size=\"{} {} {}\" density=\"{}\"/>", c++, cx, cy, h, h, s, box.density);
        xml += "</body>\n";
        break;
      }
    }
  }
  xml += "  </worldbody>\n";
  if (!equality.empty()) xml += "  <equality>\n" + equality + "  </equality>\n";
  xml += car ? car_tail : point_tail;
  return xml;
}

}  // namespace gdcbf::envs::navigation
