<!-- Planar 3-link arm of the paper's reacher tasks (our own model). The arm moves in the
     horizontal plane on three hinges about z, so gravity does no work; links are 0.10, 0.08 and
     0.06 m (reach 0.24 m, so every target at radius 0.05 - 0.20 m is reachable). Self-contacts
     are disabled: the links pass over each other, as in the Control Suite's reacher. -->
<mujoco model="ddpg_reacher3">
  <option timestep="0.01">
    <flag contact="disable"/>
  </option>

  <visual>
    <global offwidth="1280" offheight="1280"/>
    <quality shadowsize="2048"/>
  </visual>

  <default>
    <joint type="hinge" axis="0 0 1" damping="0.01" armature="1e-4"/>
    <geom type="capsule" size="0.01" density="1000" material="arm"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.15 0.2 0.25" rgb2="0.2 0.25 0.3"
             width="256" height="256" mark="edge" markrgb="0.3 0.35 0.4"/>
    <material name="grid" texture="grid" texrepeat="6 6"/>
    <material name="arm" rgba="0.7 0.5 0.3 1"/>
    <material name="finger" rgba="0.9 0.6 0.3 1"/>
    <material name="target" rgba="0.6 0.3 0.3 0.8"/>
  </asset>

  <worldbody>
    <light name="top" pos="0 0 1.5" dir="0 0 -1"/>
    <camera name="fixed" pos="0 0 0.75" xyaxes="1 0 0 0 1 0"/>
    <geom name="floor" type="plane" pos="0 0 -0.02" size="0.4 0.4 0.1" material="grid"/>
    <geom name="root" type="cylinder" fromto="0 0 -0.02 0 0 0.01" size="0.02"/>

    <body name="link1">
      <joint name="shoulder"/>
      <geom name="link1" fromto="0 0 0 0.1 0 0"/>
      <body name="link2" pos="0.1 0 0">
        <joint name="elbow" limited="true" range="-160 160"/>
        <geom name="link2" fromto="0 0 0 0.08 0 0"/>
        <body name="link3" pos="0.08 0 0">
          <joint name="wrist" limited="true" range="-160 160"/>
          <geom name="link3" fromto="0 0 0 0.06 0 0"/>
          <geom name="finger" type="sphere" pos="0.06 0 0" size="0.01" material="finger"
                contype="0" conaffinity="0"/>
          <site name="fingertip" pos="0.06 0 0" size="0.005"/>
        </body>
      </body>
    </body>

    <!-- The target is a mocap body: the task places it, and it exerts no force. -->
    <body name="target" mocap="true" pos="0.15 0 0">
      <geom name="target" type="sphere" size="0.02" material="target" contype="0"
            conaffinity="0"/>
      <site name="target" size="0.005"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="shoulder" joint="shoulder" gear="0.05"/>
    <motor name="elbow" joint="elbow" gear="0.03"/>
    <motor name="wrist" joint="wrist" gear="0.015"/>
  </actuator>
</mujoco>
