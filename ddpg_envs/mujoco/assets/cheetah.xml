<!-- Planar cheetah of the paper's cheetah and hardCheetah tasks (our own model): a 1 m torso
     with a back and a front leg of three segments each, moving in the x-z plane on a root of two
     slides and a hinge. Every leg joint has a spring (stiffness) that pulls it to its rest angle
     and so steadies the gait; HardCheetah sets those stiffnesses to zero on the compiled model.
     Only the body-floor pairs collide: body geoms have conaffinity 0, the floor has 1. -->
<mujoco model="ddpg_cheetah">
  <compiler angle="degree"/>
  <option timestep="0.01"/>

  <visual>
    <global offwidth="1280" offheight="1280"/>
    <quality shadowsize="2048"/>
  </visual>

  <default>
    <joint limited="true" armature="0.1"/>
    <geom type="capsule" size="0.046" contype="1" conaffinity="0" condim="3" friction="0.8 0.1 0.1"
          material="body"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
             width="256" height="256" mark="edge" markrgb="0.3 0.4 0.5"/>
    <material name="grid" texture="grid" texrepeat="60 60" reflectance="0.1"/>
    <material name="body" rgba="0.75 0.55 0.35 1"/>
  </asset>

  <worldbody>
    <light name="top" pos="0 0 5" dir="0 0 -1" mode="trackcom"/>
    <geom name="floor" type="plane" size="100 5 0.1" contype="1" conaffinity="1"
          material="grid"/>

    <body name="torso" pos="0 0 0.65">
      <camera name="side" pos="0 -3 0.3" xyaxes="1 0 0 0 0 1" mode="trackcom"/>
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0" damping="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" armature="0" damping="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" armature="0" damping="0"/>
      <geom name="torso" fromto="-0.5 0 0 0.5 0 0"/>
      <geom name="head" pos="0.6 0 0.1" axisangle="0 1 0 45" size="0.046 0.15"/>

      <body name="bthigh" pos="-0.5 0 0">
        <joint name="bthigh" type="hinge" axis="0 1 0" range="-30 60" stiffness="240"
               damping="6"/>
        <geom name="bthigh" fromto="0 0 0 0.1 0 -0.25"/>
        <body name="bshin" pos="0.1 0 -0.25">
          <joint name="bshin" type="hinge" axis="0 1 0" range="-45 45" stiffness="180"
                 damping="4.5"/>
          <geom name="bshin" fromto="0 0 0 -0.15 0 -0.2"/>
          <body name="bfoot" pos="-0.15 0 -0.2">
            <joint name="bfoot" type="hinge" axis="0 1 0" range="-45 45" stiffness="120"
                   damping="3"/>
            <geom name="bfoot" fromto="0 0 0 0.05 0 -0.15"/>
          </body>
        </body>
      </body>

      <body name="fthigh" pos="0.5 0 0">
        <joint name="fthigh" type="hinge" axis="0 1 0" range="-60 30" stiffness="180"
               damping="4.5"/>
        <geom name="fthigh" fromto="0 0 0 -0.07 0 -0.22"/>
        <body name="fshin" pos="-0.07 0 -0.22">
          <joint name="fshin" type="hinge" axis="0 1 0" range="-50 50" stiffness="120"
                 damping="3"/>
          <geom name="fshin" fromto="0 0 0 0.07 0 -0.2"/>
          <body name="ffoot" pos="0.07 0 -0.2">
            <joint name="ffoot" type="hinge" axis="0 1 0" range="-30 30" stiffness="60"
                   damping="1.5"/>
            <geom name="ffoot" fromto="0 0 0 0.05 0 -0.14"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="bthigh" joint="bthigh" gear="120"/>
    <motor name="bshin" joint="bshin" gear="90"/>
    <motor name="bfoot" joint="bfoot" gear="60"/>
    <motor name="fthigh" joint="fthigh" gear="120"/>
    <motor name="fshin" joint="fshin" gear="60"/>
    <motor name="ffoot" joint="ffoot" gear="30"/>
  </actuator>
</mujoco>
