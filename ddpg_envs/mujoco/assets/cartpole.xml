<!-- Cart-pole of the DDPG paper's task family, our own model with the physical facts of the
     Control Suite's task: a 1 m pole of 0.1 kg on a 1 kg cart, a rail of +-1.8 m, a motor of
     gear 10 (control in [-1, 1] is a force in [-10, 10] N) and a 0.01 s RK4 step. -->
<mujoco model="ddpg_cartpole">
  <option timestep="0.01" integrator="RK4">
    <flag contact="disable"/>
  </option>

  <visual>
    <global offwidth="1280" offheight="1280"/>
    <quality shadowsize="4096"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
             width="256" height="256"/>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.2 0.3"
             width="256" height="256" mark="edge" markrgb="0.2 0.3 0.4"/>
    <material name="floor" texture="checker" texrepeat="4 4" reflectance="0.2"/>
    <material name="cart" rgba="0.7 0.5 0.3 1"/>
    <material name="pole" rgba="0.8 0.6 0.4 1"/>
    <material name="rail" rgba="0.3 0.5 0.7 1"/>
  </asset>

  <worldbody>
    <light name="top" pos="0 0 6" dir="0 0 -1"/>
    <!-- Sees the whole rail and the pole in every pose: the default render camera. -->
    <camera name="fixed" pos="0 -5.6 1" xyaxes="1 0 0 0 0 1"/>
    <camera name="track" mode="targetbody" target="cart" pos="0 -2.5 1.8"/>
    <geom name="floor" type="plane" pos="0 0 -0.05" size="4 4 0.2" material="floor"/>
    <geom name="rail_front" type="capsule" fromto="-2 -0.07 1 2 -0.07 1" size="0.02"
          material="rail"/>
    <geom name="rail_back" type="capsule" fromto="-2 0.07 1 2 0.07 1" size="0.02" material="rail"/>

    <body name="cart" pos="0 0 1">
      <joint name="slider" type="slide" axis="1 0 0" limited="true" range="-1.8 1.8"
             solreflimit="0.08 1" damping="5e-4"/>
      <geom name="cart" type="box" size="0.2 0.15 0.1" material="cart" mass="1"/>
      <!-- hinge angle 0 is upright; the angle grows when the pole tips toward +x -->
      <body name="pole">
        <joint name="hinge" type="hinge" axis="0 1 0" damping="2e-6"/>
        <geom name="pole" type="capsule" fromto="0 0 0 0 0 1" size="0.045" material="pole"
              mass="0.1"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="slide" joint="slider" gear="10" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
