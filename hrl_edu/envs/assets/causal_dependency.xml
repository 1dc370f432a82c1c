<!-- hrl-edu CausalDependency: a rod must touch the white button(s) before it can reach the red
     goal cylinder, which sits under a glass cage. Written for hrl-edu from the facts of CHAC's
     causal-dependency task (table pose, thresholds); the geometry below is our own.

     Frames: the table top is at z = 0.5, centred at (0.922, 0.25).
     * rod: a vertical capsule (radius 0.015) on two slide joints (x, y); z is fixed at 0.55
       (its lowest point 0.535 hovers above the goal cylinder's top, 0.53). A `connect`
       equality ties it to the mocap body `rod_target`, which the env moves by 0.05 x action.
       The joint ranges keep the rod over the table (+-0.26 around its centre).
     * object0: mocap body holding the red goal cylinder (no collision) and the cage.
     * cage: a glass box (outer half-width 0.05, walls up to z = 0.64) on a vertical hinge at
       one of its corners (range [-2, 0]). Walls collide with the rod only (contype/conaffinity 2),
       so the rod's centre stays >= 0.065 from object0 in x or y while the cage is closed:
       more than the 0.041 success threshold. Equality `cage_shut` holds the hinge at 0 until
       every button is pressed; then the env switches to `cage_open` (hinge at -1.99) and turns
       the glass's collisions off.
     * button1..3: mocap bodies with a flat white disc each (no collision; green once pressed). The env uses the first
       n_buttons and parks the others, hidden, under the table. -->
<mujoco model="causal_dependency">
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
    <material name="glass" rgba="0.65 0.85 1.0 0.28" specular="0.6" shininess="0.8"/>
    <material name="frame" rgba="0.35 0.45 0.6 0.9"/>
  </asset>
  <default>
    <geom contype="1" conaffinity="1" friction="0.3 0.005 0.0001"/>
    <default class="glass">
      <geom type="box" material="glass" contype="2" conaffinity="2" mass="0.05" solref="0.005 1"/>
    </default>
    <default class="button">
      <geom type="cylinder" size="0.03 0.004" rgba="0.96 0.96 0.92 1" contype="0" conaffinity="0"/>
    </default>
  </default>
  <worldbody>
    <light name="sun" pos="0.9 0.2 2.5" dir="0 0 -1" directional="true" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1"/>
    <camera name="view" pos="0.922 -0.5 1.3" xyaxes="1 0 0 0 0.731 0.682" fovy="45"/>
    <camera name="top" pos="0.922 0.25 1.75" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="floor" contype="0" conaffinity="0"/>
    <geom name="table0" type="box" pos="0.922 0.25 0.25" size="0.35 0.35 0.25" material="table"/>

    <body name="rod_target" mocap="true" pos="0.922 0.25 0.55">
      <geom type="sphere" size="0.005" rgba="0 0 0 0" contype="0" conaffinity="0"/>
    </body>
    <body name="rod" pos="0.922 0.25 0.55">
      <joint name="rod_x" type="slide" axis="1 0 0" range="-0.26 0.26" damping="2"/>
      <joint name="rod_y" type="slide" axis="0 1 0" range="-0.26 0.26" damping="2"/>
      <geom name="rod" type="capsule" fromto="0 0 0 0 0 0.12" size="0.015" mass="0.1"
            rgba="0.25 0.25 0.28 1" contype="2" conaffinity="2"/>
    </body>

    <body name="object0" mocap="true" pos="0.922 0.25 0.515">
      <geom name="object0" type="cylinder" size="0.025 0.015" rgba="0.9 0.12 0.1 1" contype="0" conaffinity="0"/>
      <!-- the hinge sits at the cage's (+x, +y) corner -->
      <body name="cage" pos="0.05 0.05 0">
        <joint name="cage_hinge" type="hinge" axis="0 0 1" range="-2 0" damping="1" armature="0.01"/>
        <site name="cage_centre" pos="-0.05 -0.05 0.06" size="0.004" rgba="0 0 0 0"/>
        <geom name="glass_px" class="glass" pos="-0.005 -0.05 0.0555" size="0.005 0.05 0.0695"/>
        <geom name="glass_mx" class="glass" pos="-0.095 -0.05 0.0555" size="0.005 0.05 0.0695"/>
        <geom name="glass_py" class="glass" pos="-0.05 -0.005 0.0555" size="0.04 0.005 0.0695"/>
        <geom name="glass_my" class="glass" pos="-0.05 -0.095 0.0555" size="0.04 0.005 0.0695"/>
        <geom name="glass_top" class="glass" pos="-0.05 -0.05 0.1275" size="0.05 0.05 0.0025"/>
        <geom name="hinge_post" type="cylinder" pos="0 0 0.0625" size="0.006 0.0625" material="frame"
              contype="0" conaffinity="0" mass="0.01"/>
      </body>
    </body>

    <body name="button1" mocap="true" pos="0.8 0.1 0.504"><geom name="button1" class="button"/></body>
    <body name="button2" mocap="true" pos="0.8 0.3 0.504"><geom name="button2" class="button"/></body>
    <body name="button3" mocap="true" pos="0.8 0.4 0.504"><geom name="button3" class="button"/></body>
  </worldbody>
  <equality>
    <connect name="rod_drive" body1="rod" body2="rod_target" anchor="0 0 0" solref="0.01 1"/>
    <joint name="cage_shut" joint1="cage_hinge" polycoef="0 0 0 0 0" solref="0.005 1"/>
    <joint name="cage_open" joint1="cage_hinge" polycoef="-1.99 0 0 0 0" solref="0.005 1" active="false"/>
  </equality>
</mujoco>
