<!-- Planar biped of the paper's walker2d task (our own model): a 0.5 m torso on two legs of
     thigh (0.45 m), leg (0.5 m) and foot, 22 kg in all, in the x-z plane on a root of two slides
     (x, z) and a hinge (pitch) at the torso's centre, which stands 1.25 m high. Hip and knee
     angles grow as the leg swings forward and as the knee bends. Only body-floor pairs collide
     (body geoms have conaffinity 0), so the legs pass each other. -->
<mujoco model="ddpg_walker">
  <compiler angle="degree"/>
  <option timestep="0.0025"/>

  <visual>
    <global offwidth="1280" offheight="1280"/>
    <quality shadowsize="2048"/>
  </visual>

  <default>
    <joint type="hinge" axis="0 -1 0" limited="true" damping="0.1" armature="0.01"/>
    <geom type="capsule" contype="1" conaffinity="0" condim="3" friction="0.7 0.1 0.1"
          material="right"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
             width="256" height="256" mark="edge" markrgb="0.3 0.4 0.5"/>
    <material name="grid" texture="grid" texrepeat="60 60" reflectance="0.1"/>
    <material name="torso" rgba="0.75 0.55 0.35 1"/>
    <material name="right" rgba="0.7 0.5 0.3 1"/>
    <material name="left" rgba="0.5 0.35 0.2 1"/>
  </asset>

  <worldbody>
    <light name="top" pos="0 0 5" dir="0 0 -1" mode="trackcom"/>
    <geom name="floor" type="plane" size="100 5 0.1" contype="1" conaffinity="1"
          material="grid"/>

    <body name="torso" pos="0 0 1.25">
      <camera name="side" pos="0 -4 0" xyaxes="1 0 0 0 0 1" mode="trackcom"/>
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" damping="0" armature="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" damping="0" armature="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" damping="0" armature="0"/>
      <geom name="torso" fromto="0 0 -0.25 0 0 0.25" size="0.05" material="torso"/>

      <body name="right_thigh" pos="0 0 -0.25">
        <joint name="right_hip" range="-30 100"/>
        <geom name="right_thigh" fromto="0 0 0 0 0 -0.45" size="0.05"/>
        <body name="right_leg" pos="0 0 -0.45">
          <joint name="right_knee" range="-150 0"/>
          <geom name="right_leg" fromto="0 0 0 0 0 -0.5" size="0.04"/>
          <body name="right_foot" pos="0 0 -0.5">
            <joint name="right_ankle" range="-45 45"/>
            <geom name="right_foot" fromto="-0.05 0 0 0.15 0 0" size="0.05"/>
          </body>
        </body>
      </body>

      <body name="left_thigh" pos="0 0 -0.25">
        <joint name="left_hip" range="-30 100"/>
        <geom name="left_thigh" fromto="0 0 0 0 0 -0.45" size="0.05" material="left"/>
        <body name="left_leg" pos="0 0 -0.45">
          <joint name="left_knee" range="-150 0"/>
          <geom name="left_leg" fromto="0 0 0 0 0 -0.5" size="0.04" material="left"/>
          <body name="left_foot" pos="0 0 -0.5">
            <joint name="left_ankle" range="-45 45"/>
            <geom name="left_foot" fromto="-0.05 0 0 0.15 0 0" size="0.05" material="left"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="right_hip" joint="right_hip" gear="100"/>
    <motor name="right_knee" joint="right_knee" gear="60"/>
    <motor name="right_ankle" joint="right_ankle" gear="30"/>
    <motor name="left_hip" joint="left_hip" gear="100"/>
    <motor name="left_knee" joint="left_knee" gear="60"/>
    <motor name="left_ankle" joint="left_ankle" gear="30"/>
  </actuator>
</mujoco>
