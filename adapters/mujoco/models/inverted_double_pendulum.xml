<!-- inverted_double_pendulum: a cart on a rail (slide joint limited to
     +-1 m) carrying two hinged 0.6 m poles; the task keeps the tip of the
     second pole up. Written for lfd after the Gymnasium
     InvertedDoublePendulum-v4 model: same capsules (density 1000), joint
     damping 0.05, no collisions, the v4 gravity with its tiny x component
     (1e-5, kept as in v4),
     gear 500, RK4 at 10 ms. Visuals (sky,
     checker floor, a light, the 'side' camera) change only what lfd_env_render draws.
     qpos: cart x, pole hinge, pole2 hinge (relative to pole). Site "tip":
     the end of the second pole, 1.2 m above the cart when upright. -->
<mujoco model="lfd_inverted_double_pendulum">
  <compiler inertiafromgeom="true"/>
  <option timestep="0.01" integrator="RK4" gravity="1e-5 0 -9.81"/>
  <default>
    <joint damping="0.05"/>
    <geom type="capsule" contype="0" friction="1 0.1 0.1"/>
  </default>
  <!-- Visuals only (lfd_env_render): sky, checker floor, light, camera. -->
  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.45 0.6 0.8" rgb2="0.1 0.1 0.15"
             width="64" height="64"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.15 0.2 0.25" rgb2="0.25 0.3 0.35"
             width="128" height="128" mark="edge" markrgb="0.6 0.6 0.6"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0.3 -1" directional="true" castshadow="false"
           diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" pos="0 0 -3" size="40 40 40" material="grid"/>
    <geom name="rail" pos="0 0 0" quat="0.707 0 0.707 0" size="0.02 1"/>
    <camera name="side" pos="0 -4 0.6" xyaxes="1 0 0 0 0 1"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" limited="true" range="-1 1" margin="0.01"/>
      <geom name="cart" quat="0.707 0 0.707 0" size="0.1 0.1"/>
      <body name="pole">
        <joint name="hinge" type="hinge" axis="0 1 0"/>
        <geom name="cpole" fromto="0 0 0 0 0 0.6" size="0.045"/>
        <body name="pole2" pos="0 0 0.6">
          <joint name="hinge2" type="hinge" axis="0 1 0"/>
          <geom name="cpole2" fromto="0 0 0 0 0 0.6" size="0.045"/>
          <site name="tip" pos="0 0 0.6" size="0.01"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="slide" joint="slider" ctrllimited="true" ctrlrange="-1 1" gear="500"/>
  </actuator>
</mujoco>
