<!-- revolvec's pendulum task: a cart on a 2 m rail balancing a hinged pole,
     driven by one horizontal force (the inverted-pendulum benchmark). -->
<mujoco model="pendulum">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.02" integrator="RK4"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="0" offsamples="0"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.6 0.6 0.6"/>
  </visual>
  <default>
    <joint limited="true" damping="1" armature="0"/>
    <geom contype="0" conaffinity="0" friction="1 0.1 0.1" rgba="0.8 0.6 0.2 1"/>
  </default>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.5 0.65 0.8" rgb2="0.1 0.1 0.15" width="64" height="384"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.45 0.5 0.55" rgb2="0.35 0.4 0.45" width="64" height="64"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0 -1 3" dir="0 0.3 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" pos="0 0 -0.6" size="3 3 0.1" material="floor"/>
    <geom name="rail" type="capsule" fromto="-1 0 0 1 0 0" size="0.02" rgba="0.4 0.4 0.8 1"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" range="-1 1" damping="0"/>
      <geom name="cart" type="capsule" fromto="-0.1 0 0 0.1 0 0" size="0.1" rgba="0.3 0.6 0.3 1"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" range="-90 90"/>
        <geom name="pole" type="capsule" fromto="0 0 0 0.001 0 0.6" size="0.049"/>
      </body>
    </body>
    <camera name="side" pos="0 -3 0.3" xyaxes="1 0 0 0 0 1"/>
  </worldbody>
  <actuator>
    <motor name="push" joint="slider" gear="100" ctrllimited="true" ctrlrange="-3 3"/>
  </actuator>
</mujoco>
