<!-- hrl-edu PointReach: a disc that slides in the plane inside an open 2x2 arena.
     Two slide joints (x, y) with strong damping and force motors: the terminal speed is
     gear/damping = 1 unit/s per unit action, reached within ~0.05 s, so an action is
     nearly a velocity command. No z joint: gravity does nothing, the floor has no contact. -->
<mujoco model="point_reach">
  <compiler angle="radian"/>
  <option timestep="0.02" integrator="Euler"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.3 0.3 0.3" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.88" rgb2="0.72 0.74 0.78" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="4 4" reflectance="0.1"/>
    <material name="wall" rgba="0.18 0.2 0.28 1" specular="0" shininess="0"/>
  </asset>
  <default>
    <geom contype="1" conaffinity="1" friction="0 0 0"/>
  </default>
  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
    <camera name="top" pos="0 0 2.9" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <geom name="floor" type="plane" size="1.1 1.1 0.1" material="grid" contype="0" conaffinity="0"/>
    <geom name="wall_e" type="box" pos=" 1.05 0 0.05" size="0.05 1.1 0.05" material="wall"/>
    <geom name="wall_w" type="box" pos="-1.05 0 0.05" size="0.05 1.1 0.05" material="wall"/>
    <geom name="wall_n" type="box" pos="0  1.05 0.05" size="1.0 0.05 0.05" material="wall"/>
    <geom name="wall_s" type="box" pos="0 -1.05 0.05" size="1.0 0.05 0.05" material="wall"/>
    <body name="point" pos="0 0 0.05">
      <joint name="x" type="slide" axis="1 0 0" damping="10"/>
      <joint name="y" type="slide" axis="0 1 0" damping="10"/>
      <geom name="point" type="sphere" size="0.05" mass="0.5" rgba="0.85 0.2 0.15 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="fx" joint="x" gear="10" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="fy" joint="y" gear="10" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
</mujoco>
