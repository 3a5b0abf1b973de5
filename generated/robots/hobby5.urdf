<?xml version="1.0"?>
<!--
  hobby5: a 5-joint desktop arm with a gripper jaw, in the style of the
  popular hobby and research arms (SO-ARM100 / LeRobot SO-100, WidowX class)
  =========================================================================

  PLAUSIBLE PARAMETERS, NOT A VENDOR'S MODEL. The layout is that of those
  arms: base yaw, three pitch joints (shoulder, elbow, wrist) and a wrist roll
  on the tip path, plus a gripper jaw on a side branch (a sixth joint that
  does not move the tool frame). Lengths, masses and limits were chosen by
  symdyn to match the class (about 0.4 m reach, under 1 kg moving, hobby
  servos of about 3 N m stall torque such as the Feetech STS3215 at 12 V),
  not measured on any one product:
    base yaw about z; shoulder 0.10 m above the base;
    upper arm 0.12 m (up at q = 0), forearm 0.14 m (forward, +x, at q = 0),
    wrist pitch to roll 0.05 m, roll to the tool frame 0.09 m;
    limits: yaw and roll +-2.6 rad, shoulder -1.8..1.8, elbow -1.6..2.4,
    wrist pitch -1.9..1.9 rad; jaw 0..0.9 rad;
    effort 3 N m (yaw, shoulder, elbow), 1.5 N m (wrist pitch, roll, jaw);
    every link a solid box of the stated mass (inertia about the CoM from the
    box formula, in link axes).
  Tool frame "tool": z along the approach (roll) axis, base +x at q = 0, and
  x pointing down there: at q = 0 its orientation is ZYZ (0, 90, 0) degrees.
  A 5-joint tool path cannot meet a general 6-D pose: ask for the position,
  or the position and the tool axis (symdyn ik, option task axis).
-->
<robot name="hobby5">
  <link name="base"/>

  <joint name="base_yaw" type="revolute">
    <parent link="base"/><child link="turret"/>
    <origin xyz="0 0 0.05"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="3" velocity="5"/>
  </joint>
  <link name="turret">
    <!-- 0.15 kg, box 0.06 x 0.06 x 0.05 -->
    <inertial>
      <origin xyz="0 0 0.025"/>
      <mass value="0.15"/>
      <inertia ixx="7.625e-5" ixy="0" ixz="0" iyy="7.625e-5" iyz="0" izz="9.0e-5"/>
    </inertial>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="turret"/><child link="upper_arm"/>
    <origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="1.8" effort="3" velocity="5"/>
  </joint>
  <link name="upper_arm">
    <!-- 0.12 kg, box 0.03 x 0.03 x 0.12 -->
    <inertial>
      <origin xyz="0 0 0.06"/>
      <mass value="0.12"/>
      <inertia ixx="1.53e-4" ixy="0" ixz="0" iyy="1.53e-4" iyz="0" izz="1.8e-5"/>
    </inertial>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0 0 0.12"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="2.4" effort="3" velocity="5"/>
  </joint>
  <link name="forearm">
    <!-- 0.10 kg, box 0.14 x 0.03 x 0.03 -->
    <inertial>
      <origin xyz="0.07 0 0"/>
      <mass value="0.10"/>
      <inertia ixx="1.5e-5" ixy="0" ixz="0" iyy="1.70833e-4" iyz="0" izz="1.70833e-4"/>
    </inertial>
  </link>

  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm"/><child link="wrist"/>
    <origin xyz="0.14 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9" upper="1.9" effort="1.5" velocity="5"/>
  </joint>
  <link name="wrist">
    <!-- 0.06 kg, box 0.05 x 0.03 x 0.03 -->
    <inertial>
      <origin xyz="0.025 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.0e-6" ixy="0" ixz="0" iyy="1.7e-5" iyz="0" izz="1.7e-5"/>
    </inertial>
  </link>

  <joint name="wrist_roll" type="revolute">
    <parent link="wrist"/><child link="hand"/>
    <origin xyz="0.05 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.6" upper="2.6" effort="1.5" velocity="5"/>
  </joint>
  <link name="hand">
    <!-- 0.08 kg, box 0.06 x 0.05 x 0.03 -->
    <inertial>
      <origin xyz="0.03 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.26667e-5" ixy="0" ixz="0" iyy="3.0e-5" iyz="0" izz="4.06667e-5"/>
    </inertial>
  </link>

  <joint name="tool_mount" type="fixed">
    <parent link="hand"/><child link="tool"/>
    <origin xyz="0.09 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="tool"/>

  <joint name="gripper" type="revolute">
    <parent link="hand"/><child link="jaw"/>
    <origin xyz="0.06 0.02 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.9" effort="1.5" velocity="5"/>
  </joint>
  <link name="jaw">
    <!-- 0.03 kg, box 0.05 x 0.01 x 0.01 -->
    <inertial>
      <origin xyz="0.025 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5.0e-7" ixy="0" ixz="0" iyy="6.5e-6" iyz="0" izz="6.5e-6"/>
    </inertial>
  </link>
</robot>
