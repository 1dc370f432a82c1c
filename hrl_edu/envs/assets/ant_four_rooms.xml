<!-- hrl-edu AntFourRooms (HAC, Levy et al. 2019; facts from docs/reference.md section 1a): the ant of
     ant_body.xml in four rooms. Walls are 2 m high (half-height 1):
       outer walls   centred at +-8.25, half-sizes 0.25 x 8.25 (east/west), 8.5 x 0.25 (north/south)
       centre cross  half-sizes 0.5 x 3.5 and 3.5 x 0.5 at the origin
       stick-outs    centred at +-7.25 on the axes, half-sizes 0.75 x 0.5 (east/west), 0.5 x 0.75 (north/south)
     so the free area is +-8 and the four doorways span 3.5..6.5 from the centre along each axis.
     0.02 s RK4 steps; 8 motors, gear 15. -->
<mujoco model="ant_four_rooms">
  <compiler angle="radian"/>
  <option timestep="0.02" integrator="RK4"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.35 0.35 0.35" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.88" rgb2="0.72 0.74 0.78" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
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
    <!-- far away and narrow (nearly orthographic): 2 atan(8.9 / 60) = 17 degrees shows 17.8 m -->
    <camera name="top" pos="0 0 60" xyaxes="1 0 0 0 1 0" fovy="17"/>
    <geom name="floor" class="world" type="plane" size="8.5 8.5 2" material="grid"/>
    <!-- outer walls -->
    <geom name="wall_e" class="world" type="box" pos=" 8.25 0 1" size="0.25 8.25 1" material="wall"/>
    <geom name="wall_w" class="world" type="box" pos="-8.25 0 1" size="0.25 8.25 1" material="wall"/>
    <geom name="wall_n" class="world" type="box" pos="0  8.25 1" size="8.5 0.25 1" material="wall"/>
    <geom name="wall_s" class="world" type="box" pos="0 -8.25 1" size="8.5 0.25 1" material="wall"/>
    <!-- centre cross -->
    <geom name="center_vertical" class="world" type="box" pos="0 0 1" size="0.5 3.5 1" material="wall"/>
    <geom name="center_horizontal" class="world" type="box" pos="0 0 1" size="3.5 0.5 1" material="wall"/>
    <!-- stick-outs from the outer walls, leaving doorways at 3.5..6.5 -->
    <geom name="stick_e" class="world" type="box" pos=" 7.25 0 1" size="0.75 0.5 1" material="wall"/>
    <geom name="stick_w" class="world" type="box" pos="-7.25 0 1" size="0.75 0.5 1" material="wall"/>
    <geom name="stick_n" class="world" type="box" pos="0  7.25 1" size="0.5 0.75 1" material="wall"/>
    <geom name="stick_s" class="world" type="box" pos="0 -7.25 1" size="0.5 0.75 1" material="wall"/>
  </worldbody>
  <actuator>
    <motor name="hip_1" joint="hip_1" gear="15" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="ankle_1" joint="ankle_1" gear="15" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="hip_2" joint="hip_2" gear="15" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="ankle_2" joint="ankle_2" gear="15" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="hip_3" joint="hip_3" gear="15" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="ankle_3" joint="ankle_3" gear="15" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="hip_4" joint="hip_4" gear="15" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="ankle_4" joint="ankle_4" gear="15" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
</mujoco>
