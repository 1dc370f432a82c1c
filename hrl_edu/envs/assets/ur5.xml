<!-- hrl-edu UR5Reacher (HAC, Levy et al. 2019; facts from docs/reference.md section 1b): a UR5-like arm with
     its three big joints actuated (shoulder pan, shoulder lift, elbow); the wrist is rigid.
     Written for hrl-edu. Link lengths roughly a UR5's (metres): shoulder 0.089 above the base,
     upper arm 0.425, forearm 0.392, shoulder/elbow side offsets 0.136 / -0.12, wrist 0.11 to the
     side and a short hand. Masses are lighter than a real UR5 (1 kg shoulder, 2 kg upper arm,
     0.8 kg forearm, 0.7 kg wrist and hand) so that holding the arm up takes a fraction of the
     action range.

     Angle conventions (all zero: the arm points straight out along +x, horizontal):
       shoulder_pan   about +z, counter-clockwise seen from above
       shoulder_lift  about +y: NEGATIVE raises the upper arm (goals use [-pi/4, 0])
       elbow          about +y: negative raises the forearm relative to the upper arm
     Sites: "elbow" (forearm origin), "wrist" (forearm end), "ee" (hand tip, drawn as the goal).

     Actuators: HAC's `general` actuators with gainprm 10 and biasprm "0 0 -10" (biastype affine),
     i.e. force = 10 (ctrl - joint velocity): a velocity servo whose command is a joint speed in
     rad/s, bounded by ctrlrange +-3.15 / +-5 / +-3.15. Gravity pulls on it, so holding a pose
     takes a small non-zero command. Only the arm's links and the floor collide.
     timestep 0.002 (MuJoCo's default, Euler); the env holds each action for 15 steps (0.03 s). -->
<mujoco model="ur5_reacher">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.4 0.4 0.4" specular="0.05 0.05 0.05"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.8" rgb2="0.95 0.96 0.98" width="64" height="64"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.88" rgb2="0.72 0.74 0.78" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="6 6" reflectance="0.05"/>
    <material name="metal" rgba="0.72 0.75 0.8 1" specular="0.3" shininess="0.3"/>
    <material name="joint" rgba="0.2 0.45 0.75 1" specular="0.2" shininess="0.2"/>
    <material name="dark" rgba="0.2 0.22 0.26 1"/>
  </asset>
  <default>
    <default class="arm">
      <geom contype="1" conaffinity="0" condim="3" material="metal"/>
      <joint type="hinge" axis="0 1 0" armature="0.2" damping="0.2" limited="true"/>
      <default class="housing">
        <geom type="cylinder" material="joint"/>
      </default>
    </default>
  </default>
  <worldbody>
    <light name="key" pos="1 -1 3" dir="-0.3 0.3 -1" directional="true" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <camera name="front" pos="1.5 -1.5 1.8" xyaxes="0.7071 0.7071 0 -0.4341 0.4341 0.7893" fovy="45"/>
    <camera name="top" pos="0 0 3.2" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <geom name="floor" type="plane" size="1.5 1.5 0.5" material="grid" contype="0" conaffinity="1"/>
    <geom name="base" type="cylinder" pos="0 0 0.04" size="0.075 0.04" material="dark" contype="0" conaffinity="0"/>
    <body name="shoulder" pos="0 0 0.089" childclass="arm">
      <joint name="shoulder_pan" axis="0 0 1" range="-6.2832 6.2832"/>
      <geom name="shoulder_link" class="housing" fromto="0 0 -0.05 0 0 0.05" size="0.06" mass="1.0"/>
      <geom name="shoulder_side" class="housing" fromto="0 0 0 0 0.18 0" size="0.058" mass="0.01"/>
      <body name="upper_arm" pos="0 0.136 0">
        <joint name="shoulder_lift" range="-6.2832 6.2832"/>
        <geom name="upper_arm" type="capsule" fromto="0.06 0 0 0.39 0 0" size="0.045" mass="2.0"/>
        <geom name="elbow_housing" class="housing" fromto="0.425 0.04 0 0.425 -0.1 0" size="0.05" mass="0.01"/>
        <body name="forearm" pos="0.425 -0.12 0">
          <site name="elbow" size="0.01"/>
          <joint name="elbow" range="-2.8 2.8"/>
          <geom name="forearm" type="capsule" fromto="0.05 0 0 0.36 0 0" size="0.038" mass="0.8"/>
          <body name="wrist" pos="0.392 0 0">
            <site name="wrist" size="0.01"/>
            <geom name="wrist_1" class="housing" fromto="0 -0.04 0 0 0.14 0" size="0.04" mass="0.4"/>
            <geom name="hand" type="box" pos="0.05 0.11 0" size="0.05 0.035 0.035" material="dark" mass="0.3"/>
            <site name="ee" pos="0.1 0.11 0" size="0.015" rgba="1 0.3 0.2 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="shoulder_pan" joint="shoulder_pan" gainprm="10" biastype="affine" biasprm="0 0 -10" ctrlrange="-3.15 3.15" ctrllimited="true"/>
    <general name="shoulder_lift" joint="shoulder_lift" gainprm="10" biastype="affine" biasprm="0 0 -10" ctrlrange="-5 5" ctrllimited="true"/>
    <general name="elbow" joint="elbow" gainprm="10" biastype="affine" biasprm="0 0 -10" ctrlrange="-3.15 3.15" ctrllimited="true"/>
  </actuator>
</mujoco>
