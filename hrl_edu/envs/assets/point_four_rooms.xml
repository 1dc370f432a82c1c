<!-- hrl-edu PointFourRooms: the Ant Four Rooms layout (HAC, Levy et al. 2019) scaled by 1/4 for a
     point mass. Ant geometry (docs/reference.md section 1a) -> here: outer walls at +-8.25 -> +-2.0625 (half
     thickness 0.0625); centre cross 0.5x3.5 / 3.5x0.5 -> 0.125x0.875 / 0.875x0.125; stick-outs at
     +-7.25 on the axes, 0.75x0.5 -> 0.1875x0.125. Doorways span 0.875..1.625 from the centre on
     each axis (3.5..6.5 in the ant's units). The disc has radius 0.1 and the same damped force
     dynamics as PointReach (terminal speed 1 unit/s). -->
<mujoco model="point_four_rooms">
  <compiler angle="radian"/>
  <option timestep="0.02" integrator="Euler"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.3 0.3 0.3" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.88" rgb2="0.72 0.74 0.78" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
    <material name="wall" rgba="0.18 0.2 0.28 1" specular="0" shininess="0"/>
  </asset>
  <default>
    <geom contype="1" conaffinity="1" friction="0 0 0"/>
  </default>
  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
    <camera name="top" pos="0 0 5.3" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <geom name="floor" type="plane" size="2.2 2.2 0.1" material="grid" contype="0" conaffinity="0"/>
    <!-- outer walls -->
    <geom name="wall_e" type="box" pos=" 2.0625 0 0.125" size="0.0625 2.0625 0.125" material="wall"/>
    <geom name="wall_w" type="box" pos="-2.0625 0 0.125" size="0.0625 2.0625 0.125" material="wall"/>
    <geom name="wall_n" type="box" pos="0  2.0625 0.125" size="2.125 0.0625 0.125" material="wall"/>
    <geom name="wall_s" type="box" pos="0 -2.0625 0.125" size="2.125 0.0625 0.125" material="wall"/>
    <!-- centre cross -->
    <geom name="center_vertical" type="box" pos="0 0 0.125" size="0.125 0.875 0.125" material="wall"/>
    <geom name="center_horizontal" type="box" pos="0 0 0.125" size="0.875 0.125 0.125" material="wall"/>
    <!-- stick-outs from the outer walls, leaving doorways at 0.875..1.625 -->
    <geom name="stick_e" type="box" pos=" 1.8125 0 0.125" size="0.1875 0.125 0.125" material="wall"/>
    <geom name="stick_w" type="box" pos="-1.8125 0 0.125" size="0.1875 0.125 0.125" material="wall"/>
    <geom name="stick_n" type="box" pos="0  1.8125 0.125" size="0.125 0.1875 0.125" material="wall"/>
    <geom name="stick_s" type="box" pos="0 -1.8125 0.125" size="0.125 0.1875 0.125" material="wall"/>
    <body name="point" pos="0 0 0.1">
      <joint name="x" type="slide" axis="1 0 0" damping="10"/>
      <joint name="y" type="slide" axis="0 1 0" damping="10"/>
      <geom name="point" type="sphere" size="0.1" mass="0.5" rgba="0.85 0.2 0.15 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="fx" joint="x" gear="10" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="fy" joint="y" gear="10" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
</mujoco>
