<!-- A box dropped onto a floor, for the test of the variable sources
     (tests/env/humanoid_mjcf_test.cpp): contact, sensors, time, body
     orientation and a keyframe. -->
<mujoco model="drop">
  <option timestep="0.01"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="box" pos="0 0 0.5">
      <joint name="fall" type="slide" axis="0 0 1"/>
      <joint name="spin" type="hinge" axis="0 0 1"/>
      <geom name="box_geom" type="box" size="0.05 0.05 0.05" mass="1"/>
      <site name="top" pos="0 0 0.05"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="twist" joint="spin" ctrllimited="true" ctrlrange="-1 1" gear="1"/>
  </actuator>
  <sensor>
    <framepos name="top_pos" objtype="site" objname="top"/>
    <jointpos name="spin_angle" joint="spin"/>
  </sensor>
  <keyframe>
    <key name="high" qpos="0.2 0.3"/>
  </keyframe>
</mujoco>
