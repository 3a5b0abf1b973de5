<?xml version="1.0"?>
<!-- A torso with two arms and a pan-tilt head: three leaves. Written for symdyn's tests. -->
<robot name="torso_two_arms">
  <link name="pedestal">
    <inertial>
      <origin xyz="0 0 0.4" rpy="0 0 0"/>
      <mass value="20.0"/>
      <inertia ixx="1.33333" ixy="0" ixz="0" iyy="1.33333" iyz="0" izz="0.533333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.273333" ixy="0" ixz="0" iyy="0.226667" iyz="0" izz="0.166667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="neck">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000416667" ixy="0" ixz="0" iyy="0.000416667" iyz="0" izz="0.000166667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="head">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0045" ixy="0" ixz="0" iyy="0.0045" iyz="0" izz="0.0045"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="head_camera"/>
  <joint name="torso_yaw" type="revolute">
    <parent link="pedestal"/>
    <child link="torso"/>
    <origin xyz="0 0 0.8" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="head_pan" type="revolute">
    <parent link="torso"/>
    <child link="neck"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="80" velocity="2.5"/>
  </joint>
  <joint name="head_tilt" type="revolute">
    <parent link="neck"/>
    <child link="head"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="camera_fix" type="fixed">
    <parent link="head"/>
    <child link="head_camera"/>
    <origin xyz="0.08 0 0.02" rpy="-1.5707963 0 -1.5707963"/>
  </joint>
  <link name="left_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0118625" ixy="0" ixz="0" iyy="0.0118625" iyz="0" izz="0.001225"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="left_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="left_forearm">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0.05 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.004875" ixy="0" ixz="0" iyy="0.004875" iyz="0" izz="0.000375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="left_hand">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00029" ixy="0" ixz="0" iyy="0.00041" iyz="0" izz="0.0002"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="left_shoulder"/>
    <origin xyz="0 0.25 0.45" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="left_shoulder_roll" type="revolute">
    <parent link="left_shoulder"/>
    <child link="left_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="2.5" effort="80" velocity="2.5"/>
  </joint>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/>
    <child link="left_forearm"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0" effort="80" velocity="2.5"/>
  </joint>
  <joint name="left_wrist_fixed" type="fixed">
    <parent link="left_forearm"/>
    <child link="left_hand"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <link name="right_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0118625" ixy="0" ixz="0" iyy="0.0118625" iyz="0" izz="0.001225"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="right_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="right_forearm">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0.05 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.004875" ixy="0" ixz="0" iyy="0.004875" iyz="0" izz="0.000375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="right_hand">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00029" ixy="0" ixz="0" iyy="0.00041" iyz="0" izz="0.0002"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="right_shoulder"/>
    <origin xyz="0 -0.25 0.45" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="right_shoulder_roll" type="revolute">
    <parent link="right_shoulder"/>
    <child link="right_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.5" upper="0.2" effort="80" velocity="2.5"/>
  </joint>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/>
    <child link="right_forearm"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0" effort="80" velocity="2.5"/>
  </joint>
  <joint name="right_wrist_fixed" type="fixed">
    <parent link="right_forearm"/>
    <child link="right_hand"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
</robot>
