<?xml version="1.0"?>
<!-- A CAD export as vendors ship it: placeholder and rounded inertias, meshes without filenames, simulator tags. Written for symdyn's tests. -->
<robot name="cad_export_arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="scale" value="0.001"/>
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="-2.2e-22" ixy="0" ixz="0" iyy="0" iyz="0" izz="3e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 -0.02 0.08" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.0123333" ixy="0" ixz="0" iyy="0.0123333" iyz="0" izz="0.00888"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.2 0 0.06" rpy="0 1.5707963267949 0"/>
      <mass value="8.39"/>
      <inertia ixx="0.0312" ixy="1.2e-19" ixz="-3.4e-19" iyy="0.221" iyz="2.0e-20" izz="0.221"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.18 0 0.02" rpy="0.1 0.2 0.3"/>
      <mass value="2.3"/>
      <inertia ixx="0.00187833" ixy="0" ixz="0" iyy="0.0257792" iyz="0" izz="0.0257792"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00164" ixy="0" ixz="0" iyy="0.00164" iyz="0" izz="0.00128"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="sensor_mount">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="1.0e-3" ixy="0" ixz="0" iyy="1.0e-3" iyz="0" izz="1.0e-2"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
    <collision><geometry><mesh scale="0.001 0.001 0.001"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.163" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.138 0" rpy="0 1.5707963267949 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 -0.131 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="80" velocity="2.5"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.392 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.28" upper="6.28" effort="80" velocity="2.5"/>
  </joint>
  <joint name="sensor_fix" type="fixed">
    <parent link="link4"/>
    <child link="sensor_mount"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
  </joint>
  <joint name="tool_fix" type="fixed">
    <parent link="sensor_mount"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <transmission name="trans1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="motor1"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="link2"><material>Gazebo/Grey</material><mu1>0.2</mu1></gazebo>
  <gazebo><plugin name="ros_control" filename="libgazebo_ros_control.so"><robotNamespace>/arm</robotNamespace></plugin></gazebo>
  <ros2_control name="arm" type="system"><hardware><plugin>mock_components/GenericSystem</plugin></hardware></ros2_control>
</robot>
