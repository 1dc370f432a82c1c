<!-- hrl-edu ant, heavy variant (AntReacherEnv(body="heavy")): the body of ant_body.xml at density
     50 (7.55 kg), joint armature 0.5 and default friction and margin. Otherwise identical.

     hrl-edu ant: a four-legged walker shared by AntReacher and AntFourRooms (included by
     ant_reacher.xml and ant_four_rooms.xml; each of those sets its own motor gear).

     Written for hrl-edu from the facts of HAC's ant tasks (docs/reference.md section 1a): a free-floating
     torso and four legs, each with a hip hinge (yaw, about the vertical) and an ankle hinge
     (bending the lower leg down), so qpos = 7 (free joint) + 8 = 15 and qvel = 6 + 8 = 14.
     Joint order = qpos order: hip_1, ankle_1, hip_2, ankle_2, hip_3, ankle_3, hip_4, ankle_4.

     Geometry (metres), legs on the diagonals 45/135/225/315 degrees:
       torso   sphere r 0.25
       thigh   capsule r 0.08 from 0.2 to 0.5 from the torso centre, horizontal
       shin    capsule r 0.08, length 0.55, hinged at the thigh's end
     Each ankle's axis is chosen so that HAC's fixed start pose
       qpos[7:] = [0, 1, 0, -1, 0, -1, 0, 1]
     bends all four shins 1 rad below the horizontal: then, with the torso at z = 0.55, the feet
     are 0.55 - 0.55 sin(1) - 0.08 = 0.007 above the floor. Ankles may bend 0.5..1.25 rad; with
     no torque the ant settles at a torso height of about 0.50 (ankles near 0.87 rad), inside
     the goal heights 0.45..0.55.
     Only the ant's geoms and the world's (floor, walls) collide, not the legs with each other. -->
<mujoco>
  <default>
    <default class="ant">
      <geom type="capsule" size="0.08" density="50" rgba="0.85 0.55 0.25 1"
            contype="1" conaffinity="0" condim="3"/>
      <joint type="hinge" armature="0.5" damping="1" limited="true"/>
    </default>
  </default>
  <worldbody>
    <body name="torso" pos="0 0 0.55" childclass="ant">
      <camera name="track" mode="trackcom" pos="0 -4 3.5" xyaxes="1 0 0 0 0.66 0.75"/>
      <freejoint name="root"/>
      <geom name="torso" type="sphere" size="0.25" rgba="0.75 0.35 0.15 1"/>
      <!-- leg 1: front left (+x, +y) -->
      <body name="thigh_1" pos="0.1414 0.1414 0">
        <joint name="hip_1" axis="0 0 1" range="-0.6 0.6"/>
        <geom name="thigh_1" fromto="0 0 0 0.2121 0.2121 0"/>
        <body name="shin_1" pos="0.2121 0.2121 0">
          <joint name="ankle_1" axis="-0.7071 0.7071 0" range="0.5 1.25"/>
          <geom name="shin_1" fromto="0 0 0 0.3889 0.3889 0"/>
        </body>
      </body>
      <!-- leg 2: (-x, +y) -->
      <body name="thigh_2" pos="-0.1414 0.1414 0">
        <joint name="hip_2" axis="0 0 1" range="-0.6 0.6"/>
        <geom name="thigh_2" fromto="0 0 0 -0.2121 0.2121 0"/>
        <body name="shin_2" pos="-0.2121 0.2121 0">
          <joint name="ankle_2" axis="0.7071 0.7071 0" range="-1.25 -0.5"/>
          <geom name="shin_2" fromto="0 0 0 -0.3889 0.3889 0"/>
        </body>
      </body>
      <!-- leg 3: (-x, -y) -->
      <body name="thigh_3" pos="-0.1414 -0.1414 0">
        <joint name="hip_3" axis="0 0 1" range="-0.6 0.6"/>
        <geom name="thigh_3" fromto="0 0 0 -0.2121 -0.2121 0"/>
        <body name="shin_3" pos="-0.2121 -0.2121 0">
          <joint name="ankle_3" axis="-0.7071 0.7071 0" range="-1.25 -0.5"/>
          <geom name="shin_3" fromto="0 0 0 -0.3889 -0.3889 0"/>
        </body>
      </body>
      <!-- leg 4: (+x, -y) -->
      <body name="thigh_4" pos="0.1414 -0.1414 0">
        <joint name="hip_4" axis="0 0 1" range="-0.6 0.6"/>
        <geom name="thigh_4" fromto="0 0 0 0.2121 -0.2121 0"/>
        <body name="shin_4" pos="0.2121 -0.2121 0">
          <joint name="ankle_4" axis="0.7071 0.7071 0" range="0.5 1.25"/>
          <geom name="shin_4" fromto="0 0 0 0.3889 -0.3889 0"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
