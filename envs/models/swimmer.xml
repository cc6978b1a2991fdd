<!-- gdcbf's swimmer for SwimmerVelocity: three capsule links joined by two hinges, in a viscous fluid
     (MuJoCo's inertia-box fluid model: density and viscosity below), moving in the x-y plane. -->
<mujoco model="swimmer">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.01" integrator="RK4" density="4000" viscosity="0.1" gravity="0 0 0"/>
  <default>
    <geom type="capsule" size="0.1" density="1000" contype="0" conaffinity="0"/>
    <joint damping="0" armature="0"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="150"/>
  </default>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <body name="head" pos="0 0 0">
      <joint name="slide_x" type="slide" axis="1 0 0"/>
      <joint name="slide_y" type="slide" axis="0 1 0"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      <geom fromto="1.5 0 0 0.5 0 0"/>
      <body name="middle" pos="0.5 0 0">
        <joint name="joint_1" type="hinge" axis="0 0 1" range="-100 100" limited="true"/>
        <geom fromto="0 0 0 -1 0 0"/>
        <body name="tail" pos="-1 0 0">
          <joint name="joint_2" type="hinge" axis="0 0 1" range="-100 100" limited="true"/>
          <geom fromto="0 0 0 -1 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="joint_1"/>
    <motor joint="joint_2"/>
  </actuator>
</mujoco>
