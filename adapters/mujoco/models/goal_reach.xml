<!-- lfd mujoco:reach. A two-finger gripper moved by a mocap body (welded
     to it) above a table, and a goal site (no object). World frame: table
     top at z = 0.4. The gripper body's origin is the grip point (the centre of the
     finger pads); three slide joints carry it, so it never rotates. Fetch
     timing: 0.002 s timestep, 20 substeps per env step (0.04 s). -->
<mujoco model="lfd_goal_reach">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" cone="elliptic" impratio="4"/>
  <default>
    <geom friction="1 0.005 0.0001" solref="0.01 1" density="1000"/>
    <joint armature="0.001"/>
  </default>
  <worldbody>
    <light pos="1.3 0.75 2" dir="0 0 -1"/>
    <camera name="front" pos="2.2 0.75 1.1" xyaxes="0 1 0 -0.585 0 0.81"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.8 0.8 0.8 1"/>
    <geom name="table" type="box" pos="1.3 0.75 0.2" size="0.25 0.35 0.2"
          friction="0.5 0.005 0.0001" rgba="0.6 0.45 0.3 1"/>
    <site name="target" pos="1.34 0.75 0.425" size="0.02" rgba="1 0 0 0.5"/>
    <body name="mocap" mocap="true" pos="1.34 0.75 0.625"/>
    <body name="gripper" pos="1.34 0.75 0.625">
      <joint name="grip_x" type="slide" axis="1 0 0" damping="1"/>
      <joint name="grip_y" type="slide" axis="0 1 0" damping="1"/>
      <joint name="grip_z" type="slide" axis="0 0 1" damping="1"/>
      <site name="grip" pos="0 0 0" size="0.005" rgba="0 0 1 1"/>
      <geom name="palm" type="box" pos="0 0 0.035" size="0.02 0.065 0.01" mass="0.5"/>
      <body name="finger_left" pos="0 0.005 0">
        <joint name="finger_left" type="slide" axis="0 1 0" range="0 0.05" damping="10"/>
        <geom name="finger_left" type="box" size="0.015 0.005 0.025" mass="0.1"
              solref="0.005 1" condim="4" friction="1.5 0.02 0.0001"/>
      </body>
      <body name="finger_right" pos="0 -0.005 0">
        <joint name="finger_right" type="slide" axis="0 -1 0" range="0 0.05" damping="10"/>
        <geom name="finger_right" type="box" size="0.015 0.005 0.025" mass="0.1"
              solref="0.005 1" condim="4" friction="1.5 0.02 0.0001"/>
      </body>
    </body>
  </worldbody>
  <contact>
    <exclude body1="finger_left" body2="finger_right"/>
  </contact>
  <equality>
    <weld name="mocap_weld" body1="mocap" body2="gripper" solref="0.02 1"/>
    <!-- The fingers move as one (symmetric), so a held object stays centred. -->
    <joint name="finger_sync" joint1="finger_left" joint2="finger_right" polycoef="0 1 0 0 0"/>
  </equality>
  <actuator>
    <!-- Finger targets in metres of opening per finger (0 = closed). -->
    <position name="finger_left" joint="finger_left" kp="1000" ctrlrange="0 0.05"/>
    <position name="finger_right" joint="finger_right" kp="1000" ctrlrange="0 0.05"/>
  </actuator>
</mujoco>
