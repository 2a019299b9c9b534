<!-- A planar two-link arm reaching for a target on the table (revolvec's
     worked example of a MuJoCo task without C++, docs/tasks.md). The
     target's two slide joints are part of qpos, so the reset noise of
     task.toml places it somewhere new in every episode. -->
<mujoco model="reacher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4"/>
  <default>
    <joint damping="1" armature="1"/>
    <geom contype="0" conaffinity="0" friction="1 0.1 0.1" rgba="0.7 0.7 0.1 1"/>
  </default>
  <worldbody>
    <light name="top" pos="0 0 1.5" dir="0 0 -1"/>
    <geom name="table" type="plane" pos="0 0 0" size="0.4 0.4 0.02" rgba="0.85 0.85 0.8 1"/>
    <body name="upper_arm" pos="0 0 0.01">
      <joint name="shoulder" type="hinge" axis="0 0 1"/>
      <geom name="upper" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" rgba="0.1 0.5 0.8 1"/>
      <body name="forearm" pos="0.1 0 0">
        <joint name="elbow" type="hinge" axis="0 0 1" limited="true" range="-3.0 3.0"/>
        <geom name="lower" type="capsule" fromto="0 0 0 0.1 0 0" size="0.01" rgba="0.1 0.6 0.9 1"/>
        <site name="fingertip" pos="0.11 0 0" size="0.012" rgba="0.2 0.2 0.2 1"/>
      </body>
    </body>
    <body name="target" pos="0.05 0.05 0.01">
      <joint name="target_x" type="slide" axis="1 0 0" limited="true" range="-0.27 0.27" damping="0" armature="0"/>
      <joint name="target_y" type="slide" axis="0 1 0" limited="true" range="-0.27 0.27" damping="0" armature="0"/>
      <geom name="target" type="sphere" size="0.012" rgba="0.9 0.2 0.2 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder_motor" joint="shoulder" ctrllimited="true" ctrlrange="-1 1" gear="200"/>
    <motor name="elbow_motor" joint="elbow" ctrllimited="true" ctrlrange="-1 1" gear="200"/>
  </actuator>
</mujoco>
