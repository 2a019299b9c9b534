<!-- revolvec's door task: a 24-joint hand on a 4-joint arm in front of a
     door with a latch handle, written from ../shared/specs/door-model-facts.txt
     (the numbers of the Adroit door model, mesh-free variant; every value the
     fact table marks as explicit is written here, inherited ones come from the
     default classes below, MuJoCo built-ins are left out). Angles in radians.
     The hand's collision geoms (class DC_Hand, group 4) collide with the
     world but not with each other: hand-hand contacts are the explicit pairs.
     The 44 fixed tendons only limit joint combinations (J0 follows J1). The
     bolt on the latch is blocked by the frame post until the latch is turned. -->
<mujoco model="ADROIT-door(v1.5)">
  <compiler angle="radian"/>
  <option iterations="20" noslip_iterations="20"/>
  <size njmax="500" nconmax="100" nstack="600000"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="0" offsamples="0"/>
    <map force="0.1" fogend="5"/>
  </visual>
  <default>
    <joint limited="true" margin="0.01" armature="0.001" damping="0.05" frictionloss="0.001"/>
    <geom friction="1 0.5 0.01" margin="0.0005"/>
    <site size="0.005 0 0" rgba="0.4 0.9 0.4 1"/>
    <tendon limited="true"/>
    <general ctrllimited="true" ctrlrange="-1 1"/>
    <default class="D_Touch">
      <site size="0.009 0.004 0.013" group="4" type="box" rgba="0.8 0.8 0.8 0.15"/>
    </default>
    <default class="DC_Hand">
      <geom conaffinity="0" group="4" material="MatColl"/>
    </default>
    <default class="D_Vizual"/>
    <default class="free">
      <joint type="free" limited="false" armature="0" damping="0"/>
    </default>
  </default>
  <asset>
    <texture name="texgeom" type="cube" builtin="flat" mark="cross" rgb1="0.3 0.6 0.5" rgb2="0.3 0.6 0.5" width="127" height="762"/>
    <texture name="groundplane" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3" width="100" height="100"/>
    <material name="MatColl" specular="1" shininess="0.3" reflectance="0.5" rgba="0.4 0.5 0.6 1"/>
    <material name="MatViz" specular="0.75" shininess="0.1" reflectance="0.5" rgba="0.9 0.7 0.5 1"/>
    <material name="MatGnd" specular="0.3" shininess="0.3" reflectance="0.3" rgba="0.5 0.55 0.5 1"/>
    <material name="object" texture="texgeom"/>
    <material name="groundplane" texture="groundplane" texrepeat="10 10"/>
    <material name="table2d" reflectance="0.3" rgba="0.8 0.8 0.8 1"/>
    <material name="tablecube" rgba="0.8 0.8 0.8 1"/>
    <material name="MatFoil" specular="1" shininess="0.3" rgba="0.9 0.9 0.9 1"/>
    <material name="MatPlane" specular="0.3" shininess="0.3" rgba="0.3 0.3 0.2 1"/>
    <material name="MatWood" texrepeat="3 3" specular="0.4" shininess="0.1"/>
    <material name="MatSquare" specular="1" shininess="0.6" rgba="0.8 0.8 0.8 1"/>
    <material name="MatWoodR" specular="1" shininess="0.3" rgba="1 0.5 0.5 1"/>
    <material name="MatWoodG" specular="1" shininess="0.3" rgba="0.2 1 0.2 1"/>
    <material name="MatWoodB" specular="1" shininess="0.3"/>
  </asset>
  <worldbody>
    <geom name="ground" type="plane" size="1.5 1.5 0.25" pos="0 0 -1" contype="1" conaffinity="0" material="groundplane"/>
    <body name="table">
      <geom type="box" size="0.45 0.45 0.025" pos="0 0 -0.025" material="tablecube"/>
      <geom type="cylinder" size="0.04 0.5" pos="0.4 0.4 -0.501" quat="0 1 0 0" contype="0" conaffinity="0"/>
      <geom type="cylinder" size="0.04 0.5" pos="-0.4 0.4 -0.501" quat="0 1 0 0" contype="0" conaffinity="0"/>
      <geom type="cylinder" size="0.04 0.5" pos="0.4 -0.4 -0.501" quat="0 1 0 0" contype="0" conaffinity="0"/>
      <geom type="cylinder" size="0.04 0.5" pos="-0.4 -0.4 -0.501" quat="0 1 0 0" contype="0" conaffinity="0"/>
    </body>
    <body name="vive_tracker" pos="0 -0.35 0.25" mocap="true">
      <inertial pos="0 0 0" mass="0.064" diaginertia="1.70667e-05 1.70667e-05 1.70667e-05"/>
      <geom type="cylinder" size="0.03 0.01" contype="0" conaffinity="0" group="3"/>
    </body>
    <body name="forearm" pos="0 -0.7 0.2" euler="-1.57 0 3.14">
      <inertial pos="0.001 -0.002 0.29" quat="0.982037 -0.0160006 0 -0.188007" mass="4" diaginertia="0.01 0.01 0.0075"/>
      <joint name="ARTz" type="slide" pos="0 0 0" axis="0 0 1" range="-0.3 0.5" damping="20"/>
      <joint name="ARRx" pos="0 0 0" axis="1 0 0" range="-0.75 0.75" damping="20"/>
      <joint name="ARRy" pos="0 0 0" axis="0 1 0" range="-0.75 0.75" damping="20"/>
      <joint name="ARRz" pos="0 0 0" axis="0 0 1" range="-1 2" damping="20"/>
      <geom name="C_forearm1" class="DC_Hand" type="capsule" size="0.05 0.033" pos="0 0 0.29"/>
      <body name="wrist" pos="0 0 0.396">
        <inertial pos="0.003 0 0.016" quat="0.504234 0.49623 0.49523 0.504234" mass="0.3" diaginertia="0.001 0.001 0.001"/>
        <joint name="WRJ1" pos="0 0 0" axis="0 1 0" range="-0.524 0.175" damping="0.5" armature="0.005"/>
        <geom name="C_wrist" class="DC_Hand" type="capsule" size="0.015 0.01" quat="0.707107 0.707107 0 0"/>
        <body name="palm" pos="0 0 0.034">
          <inertial pos="0.006 0 0.036" quat="0.715833 0.0439898 0.0749825 0.692839" mass="0.3" diaginertia="0.001 0.001 0.001"/>
          <joint name="WRJ0" pos="0 0 0" axis="1 0 0" range="-0.785 0.611" damping="0.5" armature="0.005"/>
          <geom name="C_palm0" class="DC_Hand" type="box" size="0.032 0.0111 0.049" pos="0.011 0 0.038"/>
          <geom name="C_palm1" class="DC_Hand" type="box" size="0.011 0.0111 0.025" pos="-0.032 0 0.014"/>
          <site name="S_grasp" type="sphere" size="0.01 0 0" pos="0.007 -0.05 0.07" quat="0.0087 -0.6 -0.0034 -0.81" rgba="0 0 0 0"/>
          <site name="Tch_ffmetacarpal" class="D_Touch" size="0.009 0.004 0.006" pos="0.033 -0.008 0.078"/>
          <site name="Tch_mfmetacarpal" class="D_Touch" size="0.009 0.004 0.014" pos="0.011 -0.008 0.074"/>
          <site name="Tch_rfmetacarpal" class="D_Touch" size="0.009 0.004 0.016" pos="-0.011 -0.008 0.068"/>
          <site name="Tch_thmetacarpal" class="D_Touch" size="0.008 0.004 0.015" pos="0.006 -0.008 0.042" euler="0 0.57 0"/>
          <site name="Tch_palm" class="D_Touch" size="0.012 0.004 0.016" pos="-0.017 -0.008 0.024" euler="0 -1 0"/>
          <body name="ffknuckle" pos="0.033 0 0.095">
            <inertial pos="0 0 0" quat="0.520062 0.854102 0.00600072 -0.00300036" mass="0.008" diaginertia="1e-05 1e-05 1e-05"/>
            <joint name="FFJ3" pos="0 0 0" axis="0 1 0" range="-0.436 0.436"/>
            <body name="ffproximal" pos="0 0 0">
              <inertial pos="0 0 0.023" quat="0.707095 -0.00400054 0.00400054 0.707095" mass="0.014" diaginertia="1e-05 1e-05 1e-05"/>
              <joint name="FFJ2" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
              <geom name="C_ffproximal" class="DC_Hand" type="capsule" size="0.01 0.0225" pos="0 0 0.0225"/>
              <site name="Tch_ffproximal" class="D_Touch" size="0.009 0.004 0.012" pos="0 -0.007 0.022"/>
              <body name="ffmiddle" pos="0 0 0.045">
                <inertial pos="0 0 0.011" quat="0.707107 0 0 0.707107" mass="0.012" diaginertia="1e-05 1e-05 1e-05"/>
                <joint name="FFJ1" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
                <geom name="C_ffmiddle" class="DC_Hand" type="capsule" size="0.00805 0.0125" pos="0 0 0.0125"/>
                <site name="Tch_ffmiddle" class="D_Touch" size="0.009 0.002 0.007" pos="0 -0.007 0.013"/>
                <body name="ffdistal" pos="0 0 0.025">
                  <inertial pos="0 0 0.015" quat="0.7071 -0.00300043 0.00300043 0.7071" mass="0.01" diaginertia="1e-05 1e-05 1e-05"/>
                  <joint name="FFJ0" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
                  <geom name="C_ffdistal" class="DC_Hand" type="capsule" size="0.00705 0.012" pos="0 0 0.012" condim="4"/>
                  <site name="S_fftip" pos="0 0 0.026" group="3"/>
                  <site name="Tch_fftip" class="D_Touch" pos="0 -0.004 0.018"/>
                </body>
              </body>
            </body>
          </body>
          <body name="mfknuckle" pos="0.011 0 0.099">
            <inertial pos="0 0 0" quat="0.520062 0.854102 0.00600072 -0.00300036" mass="0.008" diaginertia="1e-05 1e-05 1e-05"/>
            <joint name="MFJ3" pos="0 0 0" axis="0 1 0" range="-0.436 0.436"/>
            <body name="mfproximal" pos="0 0 0">
              <inertial pos="0 0 0.023" quat="0.707095 -0.00400054 0.00400054 0.707095" mass="0.014" diaginertia="1e-05 1e-05 1e-05"/>
              <joint name="MFJ2" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
              <geom name="C_mfproximal" class="DC_Hand" type="capsule" size="0.01 0.0225" pos="0 0 0.0225"/>
              <site name="Tch_mfproximal" class="D_Touch" size="0.009 0.004 0.012" pos="0 -0.007 0.022"/>
              <body name="mfmiddle" pos="0 0 0.045">
                <inertial pos="0 0 0.012" quat="0.707107 0 0 0.707107" mass="0.012" diaginertia="1e-05 1e-05 1e-05"/>
                <joint name="MFJ1" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
                <geom name="C_mfmiddle" class="DC_Hand" type="capsule" size="0.00805 0.0125" pos="0 0 0.0125"/>
                <site name="Tch_mfmiddle" class="D_Touch" size="0.009 0.002 0.007" pos="0 -0.007 0.013"/>
                <body name="mfdistal" pos="0 0 0.025">
                  <inertial pos="0 0 0.015" quat="0.7071 -0.00300043 0.00300043 0.7071" mass="0.01" diaginertia="1e-05 1e-05 1e-05"/>
                  <joint name="MFJ0" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
                  <geom name="C_mfdistal" class="DC_Hand" type="capsule" size="0.00705 0.012" pos="0 0 0.012" condim="4"/>
                  <site name="S_mftip" pos="0 0 0.026" group="3"/>
                  <site name="Tch_mftip" class="D_Touch" pos="0 -0.004 0.018"/>
                </body>
              </body>
            </body>
          </body>
          <body name="rfknuckle" pos="-0.011 0 0.095">
            <inertial pos="0 0 0" quat="0.520062 0.854102 0.00600072 -0.00300036" mass="0.008" diaginertia="1e-05 1e-05 1e-05"/>
            <joint name="RFJ3" pos="0 0 0" axis="0 1 0" range="-0.436 0.436"/>
            <body name="rfproximal" pos="0 0 0">
              <inertial pos="0 0 0.023" quat="0.707095 -0.00400054 0.00400054 0.707095" mass="0.014" diaginertia="1e-05 1e-05 1e-05"/>
              <joint name="RFJ2" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
              <geom name="C_rfproximal" class="DC_Hand" type="capsule" size="0.01 0.0225" pos="0 0 0.0225"/>
              <site name="Tch_rfproximal" class="D_Touch" size="0.009 0.004 0.012" pos="0 -0.007 0.022"/>
              <body name="rfmiddle" pos="0 0 0.045">
                <inertial pos="0 0 0.012" quat="0.707107 0 0 0.707107" mass="0.012" diaginertia="1e-05 1e-05 1e-05"/>
                <joint name="RFJ1" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
                <geom name="C_rfmiddle" class="DC_Hand" type="capsule" size="0.00805 0.0125" pos="0 0 0.0125"/>
                <site name="Tch_rfmiddle" class="D_Touch" size="0.009 0.002 0.007" pos="0 -0.007 0.013"/>
                <body name="rfdistal" pos="0 0 0.025">
                  <inertial pos="0 0 0.015" quat="0.7071 -0.00300043 0.00300043 0.7071" mass="0.01" diaginertia="1e-05 1e-05 1e-05"/>
                  <joint name="RFJ0" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
                  <geom name="C_rfdistal" class="DC_Hand" type="capsule" size="0.00705 0.012" pos="0 0 0.012" condim="4"/>
                  <site name="S_rftip" pos="0 0 0.026" group="3"/>
                  <site name="Tch_rftip" class="D_Touch" pos="0 -0.004 0.018"/>
                </body>
              </body>
            </body>
          </body>
          <body name="lfmetacarpal" pos="-0.017 0 0.044">
            <inertial pos="-0.014 0.001 0.014" quat="0.709167 -0.0920216 -0.0630148 0.696164" mass="0.075" diaginertia="1e-05 1e-05 1e-05"/>
            <joint name="LFJ4" pos="0 0 0" axis="0.570977 0 0.820966" range="0 0.698"/>
            <geom name="C_lfmetacarpal" class="DC_Hand" type="box" size="0.0095 0.0111 0.025" pos="-0.0165 0 0.01"/>
            <site name="Tch_lfmetacarpal" class="D_Touch" size="0.009 0.004 0.014" pos="-0.016 -0.008 0.017"/>
            <body name="lfknuckle" pos="-0.017 0 0.044">
              <inertial pos="0 0 0" quat="0.520062 0.854102 0.00600072 -0.00300036" mass="0.008" diaginertia="1e-05 1e-05 1e-05"/>
              <joint name="LFJ3" pos="0 0 0" axis="0 1 0" range="-0.436 0.436"/>
              <body name="lfproximal" pos="0 0 0">
                <inertial pos="0 0 0.023" quat="0.707095 -0.00400054 0.00400054 0.707095" mass="0.014" diaginertia="1e-05 1e-05 1e-05"/>
                <joint name="LFJ2" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
                <geom name="C_lfproximal" class="DC_Hand" type="capsule" size="0.01 0.0225" pos="0 0 0.0225"/>
                <site name="Tch_lfproximal" class="D_Touch" size="0.009 0.004 0.012" pos="0 -0.007 0.022"/>
                <body name="lfmiddle" pos="0 0 0.045">
                  <inertial pos="0 0 0.012" quat="0.707107 0 0 0.707107" mass="0.012" diaginertia="1e-05 1e-05 1e-05"/>
                  <joint name="LFJ1" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
                  <geom name="C_lfmiddle" class="DC_Hand" type="capsule" size="0.00805 0.0125" pos="0 0 0.0125"/>
                  <site name="Tch_lfmiddle" class="D_Touch" size="0.009 0.002 0.007" pos="0 -0.007 0.013"/>
                  <body name="lfdistal" pos="0 0 0.025">
                    <inertial pos="0 0 0.015" quat="0.7071 -0.00300043 0.00300043 0.7071" mass="0.01" diaginertia="1e-05 1e-05 1e-05"/>
                    <joint name="LFJ0" pos="0 0 0" axis="1 0 0" range="0 1.571"/>
                    <geom name="C_lfdistal" class="DC_Hand" type="capsule" size="0.00705 0.012" pos="0 0 0.012" condim="4"/>
                    <site name="S_lftip" pos="0 0 0.026" group="3"/>
                    <site name="Tch_lftip" class="D_Touch" pos="0 -0.004 0.018"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
          <body name="thbase" pos="0.034 -0.009 0.029" quat="0.923956 0 0.382499 0">
            <inertial pos="0 0 0" mass="0.01" diaginertia="1e-05 1e-05 1e-05"/>
            <joint name="THJ4" pos="0 0 0" axis="0 0 -1" range="-1.047 1.047"/>
            <geom name="V_thbase" type="box" size="0.001 0.001 0.001" group="1"/>
            <body name="thproximal" pos="0 0 0">
              <inertial pos="0 0 0.017" quat="0.981604 0 0.000999597 0.190923" mass="0.016" diaginertia="1e-05 1e-05 1e-05"/>
              <joint name="THJ3" pos="0 0 0" axis="1 0 0" range="0 1.309"/>
              <geom name="C_thproximal" class="DC_Hand" type="capsule" size="0.013 0.019" pos="0 0 0.019"/>
              <site name="Tch_thproximal" class="D_Touch" size="0.005 0.011 0.011" pos="-0.008 0 0.022"/>
              <body name="thhub" pos="0 0 0.038">
                <inertial pos="0 0 0" mass="0.002" diaginertia="1e-05 1e-05 1e-05"/>
                <joint name="THJ2" pos="0 0 0" axis="1 0 0" range="-0.262 0.262"/>
                <geom name="V_thhub" type="box" size="0.001 0.001 0.001" group="1"/>
                <body name="thmiddle" pos="0 0 0">
                  <inertial pos="0 0 0.016" quat="0.999971 -0.000999971 -0.00699979 0.00299991" mass="0.016" diaginertia="1e-05 1e-05 1e-05"/>
                  <joint name="THJ1" pos="0 0 0" axis="0 1 0" range="-0.524 0.524"/>
                  <geom name="C_thmiddle" class="DC_Hand" type="capsule" size="0.011 0.016" pos="0 0 0.016"/>
                  <site name="Tch_thmiddle" class="D_Touch" size="0.005 0.011 0.011" pos="-0.008 0 0.018"/>
                  <body name="thdistal" pos="0 0 0.032">
                    <inertial pos="0 0 0.016" quat="0.99887 -0.00499935 -0.0469939 0.00499935" mass="0.016" diaginertia="1e-05 1e-05 1e-05"/>
                    <joint name="THJ0" pos="0 0 0" axis="0 1 0" range="-1.571 0"/>
                    <geom name="C_thdistal" class="DC_Hand" type="capsule" size="0.00918 0.013" pos="0 0 0.013" condim="4"/>
                    <site name="S_thtip" pos="0 0 0.0275" group="3"/>
                    <site name="Tch_thtip" class="D_Touch" size="0.005 0.011 0.016" pos="-0.005 0 0.02"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="frame" pos="-0.107339 0.0435293 0.447376">
      <inertial pos="0.29 0 0" quat="0.5 0.5 0.5 0.5" mass="7.85398" diaginertia="0.923301 0.764585 0.168533"/>
      <geom type="cylinder" size="0.05 0.25" pos="0.6 0 0" material="MatWood"/>
      <geom type="cylinder" size="0.05 0.25" pos="-0.02 0 0" material="MatWood"/>
      <site name="S_handle_target" size="0.025 0 0" pos="0.75 -0.5 -0.18" group="3"/>
      <body name="door" pos="0.29 0 0">
        <inertial pos="0.0296816 -0.00152345 0" quat="0.701072 0 0 0.713091" mass="2.43455" diaginertia="0.0913751 0.0521615 0.043714"/>
        <joint name="door_hinge" pos="0.31 0 0" axis="0 0 1" range="0 1.57" damping="1" frictionloss="2"/>
        <geom type="box" size="0.2 0.05 0.25" friction="1 1 1" material="MatWood"/>
        <geom type="cylinder" size="0.05 0.25" pos="0.2 0 0" material="MatWood"/>
        <geom type="cylinder" size="0.05 0.25" pos="-0.2 0 0" material="MatWood"/>
        <body name="latch" pos="-0.15 0 -0.025">
          <inertial pos="-0.017762 0.0138544 0" quat="0.365653 0.605347 -0.36522 0.605365" mass="3.53743" diaginertia="0.0483771 0.0410001 0.0111013"/>
          <joint name="latch" pos="0 0 0" axis="0 1 0" range="0 1.8" frictionloss="5"/>
          <geom type="cylinder" size="0.05 0.15" quat="0.707388 0.706825 0 0" material="MatFoil"/>
          <geom type="capsule" size="0.02 0.1" pos="0.1 -0.15 0" quat="0.707388 0 0.706825 0" material="MatFoil"/>
          <geom type="capsule" size="0.04 0.07" pos="-0.1 0.1 0" quat="0.707388 0 0.706825 0" material="MatFoil"/>
          <site name="S_handle" size="0.025 0 0" pos="0.15 -0.15 0" group="3"/>
        </body>
      </body>
    </body>
    <camera name="fixed" pos="0 -0.7 0.7" quat="0.92388 0.382683 0 0"/>
    <camera name="vil_camera" pos="0 -1.2 1.2" quat="0.92388 0.382683 0 0"/>
    <light directional="false" diffuse="0.7 0.7 0.7" specular="0.03 0.03 0.03" pos="-1 -1 4" dir="1 1 -4"/>
  </worldbody>
  <contact>
    <pair geom1="C_palm0" geom2="C_thdistal" condim="1"/>
    <pair geom1="C_ffproximal" geom2="C_mfproximal" condim="1"/>
    <pair geom1="C_ffproximal" geom2="C_thdistal" condim="1"/>
    <pair geom1="C_ffmiddle" geom2="C_thdistal" condim="1"/>
    <pair geom1="C_ffdistal" geom2="C_mfdistal" condim="1"/>
    <pair geom1="C_ffdistal" geom2="C_thdistal" condim="1"/>
    <pair geom1="C_mfproximal" geom2="C_rfproximal" condim="1"/>
    <pair geom1="C_mfproximal" geom2="C_thdistal" condim="1"/>
    <pair geom1="C_mfdistal" geom2="C_rfdistal" condim="1"/>
    <pair geom1="C_mfdistal" geom2="C_lfdistal" condim="1"/>
    <pair geom1="C_mfdistal" geom2="C_thdistal" condim="1"/>
    <pair geom1="C_rfproximal" geom2="C_lfproximal" condim="1"/>
    <pair geom1="C_rfmiddle" geom2="C_lfmiddle" condim="1"/>
    <pair geom1="C_rfmiddle" geom2="C_lfdistal" condim="1"/>
    <pair geom1="C_rfdistal" geom2="C_lfmiddle" condim="1"/>
    <pair geom1="C_rfdistal" geom2="C_lfdistal" condim="1"/>
    <pair geom1="C_rfdistal" geom2="C_lfdistal" condim="1"/>
    <pair geom1="C_rfdistal" geom2="C_thdistal" condim="1"/>
    <pair geom1="C_lfdistal" geom2="C_thdistal" condim="1"/>
  </contact>
  <tendon>
    <fixed name="T_WRJ1r" range="-0.032 0.032">
      <joint joint="WRJ1" coef="0.018"/>
    </fixed>
    <fixed name="T_WRJ1l" range="-0.032 0.032">
      <joint joint="WRJ1" coef="-0.018"/>
    </fixed>
    <fixed name="T_WRJ0u" range="-0.032 0.032">
      <joint joint="WRJ0" coef="0.018"/>
    </fixed>
    <fixed name="T_WRJ0d" range="-0.032 0.032">
      <joint joint="WRJ0" coef="-0.018"/>
    </fixed>
    <fixed name="T_FFJ3r" range="-0.018 0.018">
      <joint joint="FFJ3" coef="0.01"/>
    </fixed>
    <fixed name="T_FFJ3l" range="-0.018 0.018">
      <joint joint="FFJ3" coef="-0.01"/>
    </fixed>
    <fixed name="T_FFJ2u" range="-0.007 0.03">
      <joint joint="FFJ2" coef="0.01"/>
    </fixed>
    <fixed name="T_FFJ2d" range="-0.03 0.007">
      <joint joint="FFJ2" coef="-0.01"/>
    </fixed>
    <fixed name="T_FFJ1c" range="-0.001 0.001">
      <joint joint="FFJ0" coef="0.00705"/>
      <joint joint="FFJ1" coef="-0.00805"/>
    </fixed>
    <fixed name="T_FFJ1u" range="-0.007 0.03">
      <joint joint="FFJ0" coef="0.00705"/>
      <joint joint="FFJ1" coef="0.00805"/>
    </fixed>
    <fixed name="T_FFJ1d" range="-0.03 0.007">
      <joint joint="FFJ0" coef="-0.00705"/>
      <joint joint="FFJ1" coef="-0.00805"/>
    </fixed>
    <fixed name="T_MFJ3r" range="-0.018 0.018">
      <joint joint="MFJ3" coef="0.01"/>
    </fixed>
    <fixed name="T_MFJ3l" range="-0.018 0.018">
      <joint joint="MFJ3" coef="-0.01"/>
    </fixed>
    <fixed name="T_MFJ2u" range="-0.007 0.03">
      <joint joint="MFJ2" coef="0.01"/>
    </fixed>
    <fixed name="T_MFJ2d" range="-0.03 0.007">
      <joint joint="MFJ2" coef="-0.01"/>
    </fixed>
    <fixed name="T_MFJ1c" range="-0.001 0.001">
      <joint joint="MFJ0" coef="0.00705"/>
      <joint joint="MFJ1" coef="-0.00805"/>
    </fixed>
    <fixed name="T_MFJ1u" range="-0.007 0.03">
      <joint joint="MFJ0" coef="0.00705"/>
      <joint joint="MFJ1" coef="0.00805"/>
    </fixed>
    <fixed name="T_MFJ1d" range="-0.03 0.007">
      <joint joint="MFJ0" coef="-0.00705"/>
      <joint joint="MFJ1" coef="-0.00805"/>
    </fixed>
    <fixed name="T_RFJ3r" range="-0.018 0.018">
      <joint joint="RFJ3" coef="0.01"/>
    </fixed>
    <fixed name="T_RFJ3l" range="-0.018 0.018">
      <joint joint="RFJ3" coef="-0.01"/>
    </fixed>
    <fixed name="T_RFJ2u" range="-0.007 0.03">
      <joint joint="RFJ2" coef="0.01"/>
    </fixed>
    <fixed name="T_RFJ2d" range="-0.03 0.007">
      <joint joint="RFJ2" coef="-0.01"/>
    </fixed>
    <fixed name="T_RFJ1c" range="-0.001 0.001">
      <joint joint="RFJ0" coef="0.00705"/>
      <joint joint="RFJ1" coef="-0.00805"/>
    </fixed>
    <fixed name="T_RFJ1u" range="-0.007 0.03">
      <joint joint="RFJ0" coef="0.00705"/>
      <joint joint="RFJ1" coef="0.00805"/>
    </fixed>
    <fixed name="T_RFJ1d" range="-0.03 0.007">
      <joint joint="RFJ0" coef="-0.00705"/>
      <joint joint="RFJ1" coef="-0.00805"/>
    </fixed>
    <fixed name="T_LFJ4u" range="-0.007 0.03">
      <joint joint="LFJ4" coef="0.01"/>
    </fixed>
    <fixed name="T_LFJ4d" range="-0.03 0.007">
      <joint joint="LFJ4" coef="-0.01"/>
    </fixed>
    <fixed name="T_LFJ3r" range="-0.018 0.018">
      <joint joint="LFJ3" coef="0.01"/>
    </fixed>
    <fixed name="T_LFJ3l" range="-0.018 0.018">
      <joint joint="LFJ3" coef="-0.01"/>
    </fixed>
    <fixed name="T_LFJ2u" range="-0.007 0.03">
      <joint joint="LFJ2" coef="0.01"/>
    </fixed>
    <fixed name="T_LFJ2d" range="-0.03 0.007">
      <joint joint="LFJ2" coef="-0.01"/>
    </fixed>
    <fixed name="T_LFJ1c" range="-0.001 0.001">
      <joint joint="LFJ0" coef="0.00705"/>
      <joint joint="LFJ1" coef="-0.00805"/>
    </fixed>
    <fixed name="T_LFJ1u" range="-0.007 0.03">
      <joint joint="LFJ0" coef="0.00705"/>
      <joint joint="LFJ1" coef="0.00805"/>
    </fixed>
    <fixed name="T_LFJ1d" range="-0.03 0.007">
      <joint joint="LFJ0" coef="-0.00705"/>
      <joint joint="LFJ1" coef="-0.00805"/>
    </fixed>
    <fixed name="T_THJ4a" range="-0.018 0.018">
      <joint joint="THJ4" coef="0.01636"/>
    </fixed>
    <fixed name="T_THJ4c" range="-0.018 0.018">
      <joint joint="THJ4" coef="-0.01636"/>
    </fixed>
    <fixed name="T_THJ3u" range="-0.007 0.03">
      <joint joint="THJ3" coef="0.01"/>
    </fixed>
    <fixed name="T_THJ3d" range="-0.03 0.007">
      <joint joint="THJ3" coef="-0.01"/>
    </fixed>
    <fixed name="T_THJ2u" range="-0.018 0.018">
      <joint joint="THJ2" coef="0.011"/>
    </fixed>
    <fixed name="T_THJ2d" range="-0.018 0.018">
      <joint joint="THJ2" coef="-0.011"/>
    </fixed>
    <fixed name="T_THJ1r" range="-0.018 0.018">
      <joint joint="THJ1" coef="0.011"/>
    </fixed>
    <fixed name="T_THJ1l" range="-0.018 0.018">
      <joint joint="THJ1" coef="-0.011"/>
    </fixed>
    <fixed name="T_THJ0r" range="-0.03 0.007">
      <joint joint="THJ0" coef="0.009"/>
    </fixed>
    <fixed name="T_THJ0l" range="-0.007 0.03">
      <joint joint="THJ0" coef="-0.009"/>
    </fixed>
  </tendon>
  <actuator>
    <general name="A_ARTz" joint="ARTz" gainprm="500 0 0" biastype="affine" biasprm="0 -200 0" ctrlrange="-0.3 0.5"/>
    <general name="A_ARRx" joint="ARRx" gainprm="500 0 0" biastype="affine" biasprm="0 -200 0" ctrlrange="-0.75 0.75"/>
    <general name="A_ARRy" joint="ARRy" gainprm="500 0 0" biastype="affine" biasprm="0 -200 0" ctrlrange="-0.75 0.75"/>
    <general name="A_ARRz" joint="ARRz" gainprm="500 0 0" biastype="affine" biasprm="0 -200 0" ctrlrange="-1 2"/>
    <general name="A_WRJ1" joint="WRJ1" gainprm="10 0 0" biastype="affine" biasprm="0 -10 0" ctrlrange="-0.524 0.175"/>
    <general name="A_WRJ0" joint="WRJ0" gainprm="10 0 0" biastype="affine" biasprm="0 -10 0" ctrlrange="-0.79 0.61"/>
    <general name="A_FFJ3" joint="FFJ3" biastype="affine" biasprm="0 -1 0" ctrlrange="-0.44 0.44"/>
    <general name="A_FFJ2" joint="FFJ2" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_FFJ1" joint="FFJ1" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_FFJ0" joint="FFJ0" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_MFJ3" joint="MFJ3" biastype="affine" biasprm="0 -1 0" ctrlrange="-0.44 0.44"/>
    <general name="A_MFJ2" joint="MFJ2" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_MFJ1" joint="MFJ1" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_MFJ0" joint="MFJ0" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_RFJ3" joint="RFJ3" biastype="affine" biasprm="0 -1 0" ctrlrange="-0.44 0.44"/>
    <general name="A_RFJ2" joint="RFJ2" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_RFJ1" joint="RFJ1" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_RFJ0" joint="RFJ0" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_LFJ4" joint="LFJ4" biastype="affine" biasprm="0 -1 0" ctrlrange="0 0.7"/>
    <general name="A_LFJ3" joint="LFJ3" biastype="affine" biasprm="0 -1 0" ctrlrange="-0.44 0.44"/>
    <general name="A_LFJ2" joint="LFJ2" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_LFJ1" joint="LFJ1" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_LFJ0" joint="LFJ0" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.6"/>
    <general name="A_THJ4" joint="THJ4" biastype="affine" biasprm="0 -1 0"/>
    <general name="A_THJ3" joint="THJ3" biastype="affine" biasprm="0 -1 0" ctrlrange="0 1.3"/>
    <general name="A_THJ2" joint="THJ2" biastype="affine" biasprm="0 -1 0" ctrlrange="-0.26 0.26"/>
    <general name="A_THJ1" joint="THJ1" biastype="affine" biasprm="0 -1 0" ctrlrange="-0.52 0.52"/>
    <general name="A_THJ0" joint="THJ0" biastype="affine" biasprm="0 -1 0" ctrlrange="-1.571 0"/>
  </actuator>
  <sensor>
    <actuatorfrc name="Saf_A_WRJ1" actuator="A_WRJ1"/>
    <actuatorfrc name="Saf_A_WRJ0" actuator="A_WRJ0"/>
    <actuatorfrc name="Saf_A_FFJ3" actuator="A_FFJ3"/>
    <actuatorfrc name="Saf_A_FFJ2" actuator="A_FFJ2"/>
    <actuatorfrc name="Saf_A_FFJ1" actuator="A_FFJ1"/>
    <actuatorfrc name="Saf_A_MFJ3" actuator="A_MFJ3"/>
    <actuatorfrc name="Saf_A_MFJ2" actuator="A_MFJ2"/>
    <actuatorfrc name="Saf_A_MFJ1" actuator="A_MFJ1"/>
    <actuatorfrc name="Saf_A_RFJ3" actuator="A_RFJ3"/>
    <actuatorfrc name="Saf_A_RFJ2" actuator="A_RFJ2"/>
    <actuatorfrc name="Saf_A_RFJ1" actuator="A_RFJ1"/>
    <actuatorfrc name="Saf_A_LFJ4" actuator="A_LFJ4"/>
    <actuatorfrc name="Saf_A_LFJ3" actuator="A_LFJ3"/>
    <actuatorfrc name="Saf_A_LFJ2" actuator="A_LFJ2"/>
    <actuatorfrc name="Saf_A_LFJ1" actuator="A_LFJ1"/>
    <actuatorfrc name="Saf_A_THJ4" actuator="A_THJ4"/>
    <actuatorfrc name="Saf_A_THJ3" actuator="A_THJ3"/>
    <actuatorfrc name="Saf_A_THJ2" actuator="A_THJ2"/>
    <actuatorfrc name="Saf_A_THJ1" actuator="A_THJ1"/>
    <actuatorfrc name="Saf_A_THJ0" actuator="A_THJ0"/>
    <touch name="ST_Tch_fftip" site="Tch_fftip"/>
    <touch name="ST_Tch_mftip" site="Tch_mftip"/>
    <touch name="ST_Tch_rftip" site="Tch_rftip"/>
    <touch name="ST_Tch_lftip" site="Tch_lftip"/>
    <touch name="ST_Tch_thtip" site="Tch_thtip"/>
    <touch name="ST_Tch_ffmiddle" site="Tch_ffmiddle"/>
    <touch name="ST_Tch_mfmiddle" site="Tch_mfmiddle"/>
    <touch name="ST_Tch_rfmiddle" site="Tch_rfmiddle"/>
    <touch name="ST_Tch_lfmiddle" site="Tch_lfmiddle"/>
    <touch name="ST_Tch_thmiddle" site="Tch_thmiddle"/>
    <touch name="ST_Tch_ffproximal" site="Tch_ffproximal"/>
    <touch name="ST_Tch_mfproximal" site="Tch_mfproximal"/>
    <touch name="ST_Tch_rfproximal" site="Tch_rfproximal"/>
    <touch name="ST_Tch_lfproximal" site="Tch_lfproximal"/>
    <touch name="ST_Tch_thproximal" site="Tch_thproximal"/>
    <touch name="ST_Tch_ffmetacarpal" site="Tch_ffmetacarpal"/>
    <touch name="ST_Tch_mfmetacarpal" site="Tch_mfmetacarpal"/>
    <touch name="ST_Tch_rfmetacarpal" site="Tch_rfmetacarpal"/>
    <touch name="ST_Tch_lfmetacarpal" site="Tch_lfmetacarpal"/>
    <touch name="ST_Tch_thmetacarpal" site="Tch_thmetacarpal"/>
    <touch name="ST_Tch_palm" site="Tch_palm"/>
    <jointpos name="Sjp_WRJ1" joint="WRJ1"/>
    <jointpos name="Sjp_WRJ0" joint="WRJ0"/>
    <jointpos name="Sjp_FFJ3" joint="FFJ3"/>
    <jointpos name="Sjp_FFJ2" joint="FFJ2"/>
    <jointpos name="Sjp_FFJ1" joint="FFJ1"/>
    <jointpos name="Sjp_FFJ0" joint="FFJ0"/>
    <jointpos name="Sjp_MFJ3" joint="MFJ3"/>
    <jointpos name="Sjp_MFJ2" joint="MFJ2"/>
    <jointpos name="Sjp_MFJ1" joint="MFJ1"/>
    <jointpos name="Sjp_MFJ0" joint="MFJ0"/>
    <jointpos name="Sjp_RFJ3" joint="RFJ3"/>
    <jointpos name="Sjp_RFJ2" joint="RFJ2"/>
    <jointpos name="Sjp_RFJ1" joint="RFJ1"/>
    <jointpos name="Sjp_RFJ0" joint="RFJ0"/>
    <jointpos name="Sjp_LFJ4" joint="LFJ4"/>
    <jointpos name="Sjp_LFJ3" joint="LFJ3"/>
    <jointpos name="Sjp_LFJ2" joint="LFJ2"/>
    <jointpos name="Sjp_LFJ1" joint="LFJ1"/>
    <jointpos name="Sjp_LFJ0" joint="LFJ0"/>
    <jointpos name="Sjp_THJ4" joint="THJ4"/>
    <jointpos name="Sjp_THJ3" joint="THJ3"/>
    <jointpos name="Sjp_THJ2" joint="THJ2"/>
    <jointpos name="Sjp_THJ1" joint="THJ1"/>
    <jointpos name="Sjp_THJ0" joint="THJ0"/>
  </sensor>
</mujoco>
