<!-- hrl-edu AntReacher (HAC, Levy et al. 2019; facts from docs/reference.md section 1a): the ant of
     ant_body.xml in an open arena walled at +-12 (walls 0.5 thick, 0.8 high). Goals lie in
     [-9.5, 9.5]^2, so the torso can always reach them. 0.02 s RK4 steps; 8 motors, gear 16. -->
<mujoco model="ant_reacher">
  <compiler angle="radian"/>
  <option timestep="0.02" integrator="RK4"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.35 0.35 0.35" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.88" rgb2="0.72 0.74 0.78" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="12 12" reflectance="0.1"/>
    <material name="wall" rgba="0.18 0.2 0.28 1" specular="0" shininess="0"/>
  </asset>
  <include file="ant_body.xml"/>
  <default>
    <default class="world">
      <geom contype="0" conaffinity="1" condim="3"/>
    </default>
  </default>
  <worldbody>
    <light name="sun" pos="0 0 20" dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
    <!-- far away and narrow (nearly orthographic): 2 atan(12.75 / 60) = 24 degrees shows 25.5 m -->
    <camera name="top" pos="0 0 60" xyaxes="1 0 0 0 1 0" fovy="24"/>
    <geom name="floor" class="world" type="plane" size="12.5 12.5 2" material="grid"/>
    <geom name="wall_e" class="world" type="box" pos=" 12 0 0.4" size="0.25 12 0.4" material="wall"/>
    <geom name="wall_w" class="world" type="box" pos="-12 0 0.4" size="0.25 12 0.4" material="wall"/>
    <geom name="wall_n" class="world" type="box" pos="0  12 0.4" size="12.25 0.25 0.4" material="wall"/>
    <geom name="wall_s" class="world" type="box" pos="0 -12 0.4" size="12.25 0.25 0.4" material="wall"/>
  </worldbody>
  <actuator>
    <motor name="hip_1" joint="hip_1" gear="16" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="ankle_1" joint="ankle_1" gear="16" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="hip_2" joint="hip_2" gear="16" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="ankle_2" joint="ankle_2" gear="16" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="hip_3" joint="hip_3" gear="16" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="ankle_3" joint="ankle_3" gear="16" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="hip_4" joint="hip_4" gear="16" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="ankle_4" joint="ankle_4" gear="16" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
</mujoco>
