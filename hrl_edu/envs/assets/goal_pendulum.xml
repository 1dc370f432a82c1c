<!-- hrl-edu GoalPendulum: HAC's pendulum (Levy et al.), rebuilt from its published facts:
     a hinge with damping 0.1, a 1 kg point-like bob 0.5 m from the axis, a torque motor of +-2 N m
     (gear 2 on ctrl in [-1, 1]), timestep 0.002 s. qpos = 0 is upright; the hinge turns about y,
     so positive angles tip the pole towards +x. The rod itself is nearly massless. -->
<mujoco model="goal_pendulum">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.35 0.35 0.35" specular="0 0 0"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.72 0.8 0.9" rgb2="0.96 0.97 0.99" width="64" height="64"/>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.80 0.82 0.85" rgb2="0.70 0.72 0.76" width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8" reflectance="0.05"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 -2 3" dir="0 0.5 -1" directional="true" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <camera name="view" pos="0 -1.9 1.0" xyaxes="1 0 0 0 0 1" fovy="45"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="floor" contype="0" conaffinity="0"/>
    <geom name="post" type="cylinder" fromto="0 0.08 0 0 0.08 1.0" size="0.03" rgba="0.35 0.38 0.45 1" contype="0" conaffinity="0"/>
    <geom name="axle" type="cylinder" fromto="0 0.08 1.0 0 -0.03 1.0" size="0.025" rgba="0.2 0.36 0.62 1" contype="0" conaffinity="0"/>
    <body name="pole" pos="0 0 1.0">
      <joint name="hinge" type="hinge" axis="0 1 0" damping="0.1"/>
      <geom name="rod" type="capsule" fromto="0 0 0 0 0 0.5" size="0.02" mass="0.001" rgba="0.86 0.87 0.9 1" contype="0" conaffinity="0"/>
      <geom name="bob" type="sphere" pos="0 0 0.5" size="0.05" mass="1" rgba="0.9 0.3 0.15 1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="torque" joint="hinge" gear="2" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
</mujoco>
