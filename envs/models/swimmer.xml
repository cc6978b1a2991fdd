<!-- Swimmer for SwimmerVelocity, rebuilt from the published parameters of Gymnasium 0.28.1's
     swimmer.xml (docs/tasks.md): three capsules of radius 0.1, length 1 and density 1000 joined by two
     hinges (+-100 degrees, armature 0.1), in MuJoCo's viscous fluid (density 4000, viscosity 0.1),
     RK4 at 0.01 s, no contacts (collision="predefined" with no pairs). -->
<mujoco model="swimmer">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" collision="predefined" density="4000" viscosity="0.1"/>
  <default>
    <geom condim="1" contype="1" conaffinity="1"/>
    <joint armature="0.1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="150"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -0.1" size="40 40 0.1" condim="3"/>
    <body name="torso" pos="0 0 0">
      <geom type="capsule" density="1000" fromto="1.5 0 0 0.5 0 0" size="0.1"/>
      <joint name="slider1" type="slide" axis="1 0 0"/>
      <joint name="slider2" type="slide" axis="0 1 0"/>
      <joint name="free_body_rot" type="hinge" axis="0 0 1"/>
      <body name="mid" pos="0.5 0 0">
        <geom type="capsule" density="1000" fromto="0 0 0 -1 0 0" size="0.1"/>
        <joint name="motor1_rot" type="hinge" axis="0 0 1" limited="true" range="-100 100"/>
        <body name="back" pos="-1 0 0">
          <geom type="capsule" density="1000" fromto="0 0 0 -1 0 0" size="0.1"/>
          <joint name="motor2_rot" type="hinge" axis="0 0 1" limited="true" range="-100 100"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="motor1_rot"/>
    <motor joint="motor2_rot"/>
  </actuator>
</mujoco>
