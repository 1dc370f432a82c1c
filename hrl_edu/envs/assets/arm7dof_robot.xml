<!-- hrl-edu 7-DoF arm and its table, included by arm7dof.xml (Reach) and arm7dof_push.xml (Push).
     Our own design (no robot description copied): a yaw / pitch / roll / pitch / roll / pitch / roll
     chain, like most 7-DoF research arms, with round numbers.

       base on the table top (z = 0.4) at the origin
       j1 shoulder yaw   (z)  at z = 0.50
       j2 shoulder pitch (y)  at z = 0.62   (the "shoulder")
       j3 upper-arm roll (z)  0.15 along the upper arm
       j4 elbow pitch    (y)  0.35 from the shoulder
       j5 forearm roll   (z)  0.15 along the forearm
       j6 wrist pitch    (y)  0.35 from the elbow
       j7 wrist roll     (z)  0.06 further; the fingertip (sphere r = 0.02, site "ee") 0.07 beyond

     Every link has gravcomp="1" (MuJoCo cancels gravity on it), and each joint has a stiff position
     servo on its full range (kp 5000 / 1000, kv 100 / 12, force limits 200 / 40 N m for j1-j4 / j5-j7;
     a 0.05 rad step settles in about 0.04 s), so a held target is held without droop. The env sends
     joint targets; see hrl_edu/envs/arm.py for the two action modes.
     Collision bits: arm links are contype 2 / conaffinity 1, so they hit the table and the block
     (contype 1 / conaffinity 1) but never each other. -->
<mujoco>
  <default>
    <default class="arm">
      <joint damping="0.5" armature="0.05" limited="true"/>
      <geom type="capsule" contype="2" conaffinity="1" rgba="0.86 0.87 0.9 1" friction="0.5 0.005 0.0001"/>
      <position kv="0" inheritrange="1"/>
      <default class="big">
        <position kp="5000" kv="100" forcerange="-200 200"/>
      </default>
      <default class="small">
        <position kp="1000" kv="12" forcerange="-40 40"/>
      </default>
      <default class="accent">
        <geom rgba="0.2 0.36 0.62 1"/>
      </default>
    </default>
  </default>
  <worldbody>
    <geom name="table" type="box" pos="0.4 0 0.2" size="0.45 0.55 0.2" material="table" friction="0.5 0.005 0.0001"/>
    <body name="base" pos="0 0 0.4" childclass="arm">
      <geom name="base" type="cylinder" pos="0 0 0.05" size="0.08 0.05" class="accent" mass="5"/>
      <body name="link1" pos="0 0 0.1" gravcomp="1">
        <joint name="j1" axis="0 0 1" range="-2.9 2.9"/>
        <geom name="link1" fromto="0 0 0 0 0 0.1" size="0.06" mass="2"/>
        <body name="link2" pos="0 0 0.12" gravcomp="1">
          <joint name="j2" axis="0 1 0" range="-1.9 1.9"/>
          <geom name="shoulder" type="cylinder" fromto="0 -0.06 0 0 0.06 0" size="0.055" class="accent" mass="1"/>
          <geom name="link2" fromto="0 0 0 0 0 0.13" size="0.05" mass="1.5"/>
          <body name="link3" pos="0 0 0.15" gravcomp="1">
            <joint name="j3" axis="0 0 1" range="-2.9 2.9"/>
            <geom name="link3" fromto="0 0 0 0 0 0.18" size="0.045" mass="1.5"/>
            <body name="link4" pos="0 0 0.2" gravcomp="1">
              <joint name="j4" axis="0 1 0" range="-2.6 2.6"/>
              <geom name="elbow" type="cylinder" fromto="0 -0.05 0 0 0.05 0" size="0.045" class="accent" mass="0.5"/>
              <geom name="link4" fromto="0 0 0 0 0 0.13" size="0.04" mass="1"/>
              <body name="link5" pos="0 0 0.15" gravcomp="1">
                <joint name="j5" axis="0 0 1" range="-2.9 2.9"/>
                <geom name="link5" fromto="0 0 0 0 0 0.18" size="0.035" mass="0.8"/>
                <body name="link6" pos="0 0 0.2" gravcomp="1">
                  <joint name="j6" axis="0 1 0" range="-2.2 2.2"/>
                  <geom name="wrist" type="cylinder" fromto="0 -0.04 0 0 0.04 0" size="0.035" class="accent" mass="0.3"/>
                  <geom name="link6" fromto="0 0 0 0 0 0.05" size="0.03" mass="0.3"/>
                  <body name="link7" pos="0 0 0.06" gravcomp="1">
                    <joint name="j7" axis="0 0 1" range="-2.9 2.9"/>
                    <geom name="hand" type="cylinder" fromto="0 0 0 0 0 0.04" size="0.03" class="accent" mass="0.2"/>
                    <geom name="finger" fromto="0 0 0.04 0 0 0.06" size="0.012" mass="0.05"/>
                    <geom name="fingertip" type="sphere" pos="0 0 0.07" size="0.02" rgba="0.95 0.55 0.1 1" mass="0.05"/>
                    <site name="ee" pos="0 0 0.07" size="0.005" rgba="0 0 0 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="j1" joint="j1" class="big"/>
    <position name="j2" joint="j2" class="big"/>
    <position name="j3" joint="j3" class="big"/>
    <position name="j4" joint="j4" class="big"/>
    <position name="j5" joint="j5" class="small"/>
    <position name="j6" joint="j6" class="small"/>
    <position name="j7" joint="j7" class="small"/>
  </actuator>
</mujoco>
