<?xml version="1.0"?>
<!-- A SCARA-like arm for the Builder example: two revolute joints about z
     (links 0.35 m and 0.25 m), a prismatic quill along -z and a tool roll
     about z at the quill's end, so any (x, y, z, yaw) in reach is a pose. -->
<robot name="scara">
  <link name="base"/>
  <link name="arm1">
    <inertial><origin xyz="0.175 0 0"/><mass value="2.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.0215" iyz="0" izz="0.0215"/></inertial>
  </link>
  <link name="arm2">
    <inertial><origin xyz="0.125 0 0"/><mass value="1.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0068" iyz="0" izz="0.0068"/></inertial>
  </link>
  <link name="quill">
    <inertial><origin xyz="0 0 0.1"/><mass value="0.4"/>
      <inertia ixx="0.0014" ixy="0" ixz="0" iyy="0.0014" iyz="0" izz="0.0001"/></inertial>
  </link>
  <link name="tool">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/>
      <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.00005" iyz="0" izz="0.00008"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm1"/><origin xyz="0 0 0.4"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="40" velocity="3"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="arm1"/><child link="arm2"/><origin xyz="0.35 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3"/>
  </joint>
  <joint name="quill" type="prismatic">
    <parent link="arm2"/><child link="quill"/><origin xyz="0.25 0 0"/><axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="quill"/><child link="tool"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="5" velocity="6"/>
  </joint>
</robot>
