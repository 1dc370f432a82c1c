<!-- hrl-edu ArmReach7DoF: the 7-DoF arm of arm7dof_robot.xml on a table; reach a point in 3-D.
     No objects: the goal is drawn as a marker at render time. -->
<mujoco model="arm7dof_reach">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.35 0.35 0.35" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.72 0.8 0.9" rgb2="0.96 0.97 0.99" width="64" height="64"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.80 0.82 0.85" rgb2="0.70 0.72 0.76" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="12 12" reflectance="0.05"/>
    <material name="table" rgba="0.62 0.48 0.34 1" specular="0.1"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0.4 0 2.5" dir="0 0 -1" directional="true" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <camera name="view" pos="1.35 -0.9 1.2" xyaxes="0.669 0.743 0 -0.294 0.265 0.918" fovy="45"/>
    <camera name="top" pos="0.45 0 1.9" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="floor"/>
  </worldbody>
  <include file="arm7dof_robot.xml"/>
</mujoco>
