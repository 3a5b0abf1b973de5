<?xml version="1.0"?>
<!-- An arm with a two-finger gripper: a mimic finger, a chain of two mimics (with offset and a multiplier of 0.5), and a <mimic> inside a fixed joint. Written for symdyn's tests. -->
<robot name="gripper_arm">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.00833333" ixy="0" ixz="0" iyy="0.00833333" iyz="0" izz="0.0133333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="shoulder">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0208333" ixy="0" ixz="0" iyy="0.0208333" iyz="0" izz="0.00416667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.00192" ixy="0" ixz="0" iyy="0.02496" iyz="0" izz="0.02496"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.00066" ixy="0" ixz="0" iyy="0.00858" iyz="0" izz="0.00858"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="hand">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0009" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.00104"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="finger_left">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.08333e-05" ixy="0" ixz="0" iyy="1.20833e-05" iyz="0" izz="2.08333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="finger_right">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.08333e-05" ixy="0" ixz="0" iyy="1.20833e-05" iyz="0" izz="2.08333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="knuckle">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="6.66667e-07" ixy="0" ixz="0" iyy="5.66667e-06" iyz="0" izz="5.66667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="inner_knuckle">
    <inertial>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5e-07" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="2.5e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="inner_finger">
    <inertial>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="3.33333e-07" ixy="0" ixz="0" iyy="1.66667e-06" iyz="0" izz="1.66667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="camera">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="6.08333e-05" ixy="0" ixz="0" iyy="1.5e-05" iyz="0" izz="6.08333e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="tool"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="shoulder"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="shoulder"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="0.3 0 0" rpy="0 1.5707963267949 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="finger_joint1" type="prismatic">
    <parent link="hand"/>
    <child link="finger_left"/>
    <origin xyz="0 0.02 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="80" velocity="2.5"/>
  </joint>
  <joint name="finger_joint2" type="prismatic">
    <parent link="hand"/>
    <child link="finger_right"/>
    <origin xyz="0 -0.02 0.06" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="80" velocity="2.5"/>
    <mimic joint="finger_joint1" multiplier="1" offset="0"/>
  </joint>
  <joint name="knuckle_joint" type="revolute">
    <parent link="hand"/>
    <child link="knuckle"/>
    <origin xyz="0.03 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.8" effort="80" velocity="2.5"/>
  </joint>
  <joint name="inner_knuckle_joint" type="revolute">
    <parent link="knuckle"/>
    <child link="inner_knuckle"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0" effort="80" velocity="2.5"/>
    <mimic joint="knuckle_joint" multiplier="-1" offset="0.1"/>
  </joint>
  <joint name="inner_finger_joint" type="revolute">
    <parent link="inner_knuckle"/>
    <child link="inner_finger"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="80" velocity="2.5"/>
    <mimic joint="inner_knuckle_joint" multiplier="0.5"/>
  </joint>
  <joint name="camera_fix" type="fixed">
    <parent link="hand"/>
    <child link="camera"/>
    <origin xyz="0 0.06 0.02" rpy="0 0 0"/>
    <mimic joint="j4"/>
  </joint>
  <joint name="tool_fix" type="fixed">
    <parent link="hand"/>
    <child link="tool"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
</robot>
