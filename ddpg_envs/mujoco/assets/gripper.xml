<!-- Planar arm with a two-finger gripper of the paper's gripper tasks (our own model). The
     arm moves in the x-z plane: a shoulder 0.5 m above the floor, two 0.3 m links and a hand on
     three hinges about y, and two fingers that slide toward each other: 5 actuators, as the
     paper's gripper had. The payload is a 4 cm box on planar joints (x, z, pitch). The target
     is a mocap marker that exerts no force. Angles: a hinge rotates about +y, so the hand
     points along (cos a, 0, -sin a) for the sum a of the three angles (a = pi/2: down). -->
<mujoco model="ddpg_gripper">
  <compiler angle="radian"/>
  <!-- Elliptic friction cones with a high impratio keep a grasped box from creeping out of
       the fingers (soft contacts otherwise slip slowly under a steady load). -->
  <option timestep="0.005" cone="elliptic" impratio="10"/>

  <visual>
    <global offwidth="1280" offheight="1280"/>
    <quality shadowsize="2048"/>
  </visual>

  <default>
    <joint type="hinge" axis="0 1 0" damping="0.2" armature="0.01"/>
    <geom type="capsule" size="0.02" density="1000" friction="1 0.01 0.001" material="arm"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
    <default class="finger">
      <joint type="slide" limited="true" range="0 0.045" damping="1" armature="0.01"/>
      <geom type="box" size="0.03 0.02 0.005" friction="1.5 0.01 0.001" material="finger"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
             width="256" height="256" mark="edge" markrgb="0.3 0.4 0.5"/>
    <material name="grid" texture="grid" texrepeat="8 8"/>
    <material name="arm" rgba="0.7 0.5 0.3 1"/>
    <material name="finger" rgba="0.9 0.6 0.3 1"/>
    <material name="object" rgba="0.3 0.5 0.8 1"/>
    <material name="target" rgba="0.3 0.8 0.3 0.4"/>
  </asset>

  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1"/>
    <camera name="fixed" pos="0.1 -1.6 0.35" xyaxes="1 0 0 0 0 1"/>
    <geom name="floor" type="plane" size="2 1 0.1" material="grid"/>
    <geom name="pillar" type="cylinder" fromto="0 0.05 0 0 0.05 0.5" size="0.03" contype="0"
          conaffinity="0"/>

    <body name="upper_arm" pos="0 0 0.5">
      <joint name="shoulder" limited="true" range="-3 3"/>
      <geom name="upper_arm" fromto="0 0 0 0.3 0 0"/>
      <body name="forearm" pos="0.3 0 0">
        <joint name="elbow" limited="true" range="-2.6 2.6"/>
        <geom name="forearm" fromto="0 0 0 0.3 0 0"/>
        <body name="hand" pos="0.3 0 0">
          <joint name="wrist" limited="true" range="-2.6 2.6"/>
          <geom name="palm" type="box" pos="0.03 0 0" size="0.01 0.02 0.06"/>
          <site name="grasp" pos="0.08 0 0" size="0.008"/>
          <body name="finger_top" pos="0.08 0 0.05" childclass="finger">
            <joint name="finger_top" axis="0 0 -1"/>
            <geom name="finger_top"/>
          </body>
          <body name="finger_bottom" pos="0.08 0 -0.05" childclass="finger">
            <joint name="finger_bottom" axis="0 0 1"/>
            <geom name="finger_bottom"/>
          </body>
        </body>
      </body>
    </body>

    <body name="object" pos="0.4 0 0.02">
      <joint name="object_x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="object_z" type="slide" axis="0 0 1" damping="0" armature="0"/>
      <joint name="object_pitch" type="hinge" axis="0 1 0" damping="0" armature="0"/>
      <geom name="object" type="box" size="0.02 0.02 0.02" mass="0.1" material="object"/>
    </body>

    <body name="target" mocap="true" pos="0.2 0 0.3">
      <geom name="target" type="sphere" size="0.05" material="target" contype="0"
            conaffinity="0"/>
      <site name="target" size="0.008"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="shoulder" joint="shoulder" gear="12"/>
    <motor name="elbow" joint="elbow" gear="8"/>
    <motor name="wrist" joint="wrist" gear="6"/>
    <motor name="finger_top" joint="finger_top" gear="8"/>
    <motor name="finger_bottom" joint="finger_bottom" gear="8"/>
  </actuator>
</mujoco>
