<!-- gdcbf's planar runner for CheetahVelocity: a torso on two three-segment legs (thigh, shin, foot),
     moving in the x-z plane (root slide x, slide z, hinge y), six torque-driven hinges.
     Written for gdcbf; the proportions follow the usual half-cheetah layout. -->
<mujoco model="planar_runner">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.01" integrator="RK4"/>
  <default>
    <joint damping="0.05" armature="0.1" limited="true"/>
    <geom type="capsule" size="0.046" contype="1" conaffinity="0" condim="3" friction="0.4 0.1 0.1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <light pos="0 0 2" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="200 2 0.1" conaffinity="1" pos="0 0 0"/>
    <body name="torso" pos="0 0 0.7">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" damping="0" armature="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" damping="0" armature="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" damping="0" armature="0"/>
      <geom name="torso" fromto="-0.5 0 0 0.5 0 0"/>
      <geom name="head" fromto="0.5 0 0 0.62 0 0.18"/>
      <body name="back_thigh" pos="-0.5 0 0">
        <joint name="back_thigh" type="hinge" axis="0 1 0" range="-0.5 1.0" stiffness="240" damping="6"/>
        <geom fromto="0 0 0 0.15 0 -0.26"/>
        <body name="back_shin" pos="0.15 0 -0.26">
          <joint name="back_shin" type="hinge" axis="0 1 0" range="-0.8 0.8" stiffness="180" damping="4.5"/>
          <geom fromto="0 0 0 -0.28 0 -0.14"/>
          <body name="back_foot" pos="-0.28 0 -0.14">
            <joint name="back_foot" type="hinge" axis="0 1 0" range="-0.4 0.8" stiffness="120" damping="3"/>
            <geom fromto="0 0 0 0.05 0 -0.18"/>
          </body>
        </body>
      </body>
      <body name="front_thigh" pos="0.5 0 0">
        <joint name="front_thigh" type="hinge" axis="0 1 0" range="-1.0 0.7" stiffness="180" damping="4.5"/>
        <geom fromto="0 0 0 -0.1 0 -0.24"/>
        <body name="front_shin" pos="-0.1 0 -0.24">
          <joint name="front_shin" type="hinge" axis="0 1 0" range="-1.2 0.87" stiffness="120" damping="3"/>
          <geom fromto="0 0 0 0.12 0 -0.2"/>
          <body name="front_foot" pos="0.12 0 -0.2">
            <joint name="front_foot" type="hinge" axis="0 1 0" range="-0.5 0.5" stiffness="60" damping="1.5"/>
            <geom fromto="0 0 0 0.04 0 -0.14"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="back_thigh" gear="180"/>
    <motor joint="back_shin" gear="135"/>
    <motor joint="back_foot" gear="90"/>
    <motor joint="front_thigh" gear="180"/>
    <motor joint="front_shin" gear="90"/>
    <motor joint="front_foot" gear="45"/>
  </actuator>
</mujoco>
