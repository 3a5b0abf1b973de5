<?xml version="1.0"?>
<!--
  humanoid: Unitree H2, a full-size humanoid, 31 revolute joints, fixed pelvis
  ============================================================================

  Source
  - Every joint origin, axis, position/velocity/effort limit, mass, centre of
    mass and inertia tensor is Unitree Robotics' published description of the
    H2: github.com/unitreerobotics/unitree_ros, robots/h2_description/H2.urdf
    (commit fceefdfd21389778ebb42419d503c7e5eee4a1be, 2026-05-19, "update
    h2_description"), BSD 3-Clause License, Copyright (c) 2016-2022 HangZhou
    YuShu TECHNOLOGY CO., LTD. ("Unitree Robotics"). Numbers are copied
    unchanged (including the published left/right asymmetries, e.g. hip roll
    link 0.78507858 vs 0.75122 kg). Total mass 75.5875 kg (pelvis 8.5477 kg).
  - Left out: meshes (visual/collision geometry, not bundled), the MuJoCo
    compiler hint and the commented-out floating joint to the world.
  - Changed, without changing the bodies: the inertia tensors of torso_link,
    left_hip_yaw_link and right_hip_yaw_link are written in their principal
    axes, i.e. in an inertial frame rotated by the given rpy from the link
    frame (I' = R^T I R, rpy rounded to 1e-6 rad and the tensor computed for
    the rounded rotation, printed to 10 significant digits), so that the
    bundled robots exercise rotated inertia frames. Rotating back gives the
    published tensors to about 1e-10 kg m^2.

  Tree (31 moving joints, 5 leaves; the root is the pelvis, so the same file
  serves as the floating-base humanoid once the pelvis is given a free joint)

    pelvis
     |- left_hip_pitch - left_hip_roll - left_hip_yaw - left_knee
     |     - left_ankle_roll - left_ankle_pitch -> left_ankle_pitch_link   LEAF (left foot)
     |- right_hip_pitch - ... - right_ankle_pitch -> right_ankle_pitch_link LEAF (right foot)
     '- waist_yaw - waist_roll - waist_pitch -> torso_link                  <- branch point
          |- head_pitch - head_yaw -> head_yaw_link                          LEAF (head)
          |- left_shoulder_pitch - left_shoulder_roll - left_shoulder_yaw - left_elbow
          |     - left_wrist_roll - left_wrist_pitch - left_wrist_yaw
          |     - [fixed] left_hand_joint -> left_hand_link                   LEAF (left hand, 0.419 kg,
          |                                                                    lumped into the wrist)
          '- right_shoulder_pitch - ... - [fixed] right_hand_joint -> right_hand_link  LEAF (right hand)

  Depth: 6 joints to a foot, 5 to the head, 10 to a hand.
  Hip pitch and shoulder pitch/roll origins are rotated (rpy +-0.5236 and
  +-0.26914 rad about x), as published.

  Conventions
  - SI, radians; pelvis frame x forward, y left, z up (REP-103), as published.
  - Link frames are Unitree's: every joint origin places the child frame,
    and the joint turns about the child's axis given.
-->
<robot name="humanoid">
  <link name="pelvis">
    <inertial>
      <origin xyz="0.00027091 -0.00003310 -0.01452551" rpy="0 0 0"/>
      <mass value="8.5477"/>
      <inertia ixx="0.03527375" ixy="-0.00014759" ixz="0.0001177" iyy="0.02269029" iyz="8.42e-06" izz="0.02723664"/>
    </inertial>
  </link>

  <link name="left_hip_pitch_link">
    <inertial>
      <origin xyz="0.00294368 0.06110195 -0.01735095" rpy="0 0 0"/>
      <mass value="2.8737"/>
      <inertia ixx="0.00536755" ixy="-9.879e-05" ixz="1.138e-05" iyy="0.00387519" iyz="0.00024886" izz="0.00403077"/>
    </inertial>
  </link>
  <joint name="left_hip_pitch_joint" type="revolute">
    <parent link="pelvis"/>
    <child link="left_hip_pitch_link"/>
    <origin xyz="0 0.08038 -0.046407" rpy="-0.5236 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4525975" upper="2.7754225" effort="360" velocity="20"/>
  </joint>

  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="-0.01757892 -0.00607425 -0.04131500" rpy="0 0 0"/>
      <mass value="0.78507858"/>
      <inertia ixx="0.00157952" ixy="-2.654e-05" ixz="-0.00020864" iyy="0.00203649" iyz="-0.00012615" izz="0.00228152"/>
    </inertial>
  </link>
  <joint name="left_hip_roll_joint" type="revolute">
    <parent link="left_hip_pitch_link"/>
    <child link="left_hip_roll_link"/>
    <origin xyz="0.041774 0.0635 -0.019" rpy="0.5236 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.467441" upper="2.1688605" effort="360" velocity="20"/>
  </joint>

  <link name="left_hip_yaw_link">
    <inertial>
      <!-- principal axes: the published tensor (link axes) rotated by rpy; same body -->
      <origin xyz="0.00069408 -0.01086587 -0.11301456" rpy="-0.08831 -0.019438 0.227554"/>
      <mass value="7.0875"/>
      <inertia ixx="0.05059642446" ixy="-2.080428702e-11" ixz="-1.075184441e-08" iyy="0.05140131431" iyz="7.666708236e-09" izz="0.01300626123"/>
    </inertial>
  </link>
  <joint name="left_hip_yaw_joint" type="revolute">
    <parent link="left_hip_roll_link"/>
    <child link="left_hip_yaw_link"/>
    <origin xyz="-0.028187 -0.0095 -0.0737" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.827" upper="2.827" effort="360" velocity="20"/>
  </joint>

  <link name="left_knee_link">
    <inertial>
      <origin xyz="0.00461331 -0.022549 -0.16715459" rpy="0 0 0"/>
      <mass value="4.35340244"/>
      <inertia ixx="0.05108514" ixy="-7.2e-06" ixz="-0.00041631" iyy="0.05123842" iyz="1.339e-05" izz="0.00334361"/>
    </inertial>
  </link>
  <joint name="left_knee_joint" type="revolute">
    <parent link="left_hip_yaw_link"/>
    <child link="left_knee_link"/>
    <origin xyz="-0.010308 0.022549 -0.31959" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08725" upper="2.53025" effort="360" velocity="20"/>
  </joint>

  <link name="left_ankle_roll_link">
    <inertial>
      <origin xyz="-0.01740632 0.00006424 -0.00021460" rpy="0 0 0"/>
      <mass value="0.12318157"/>
      <inertia ixx="3.432e-05" ixy="1.2e-07" ixz="2e-08" iyy="1.45e-05" iyz="-2e-08" izz="4.005e-05"/>
    </inertial>
  </link>
  <joint name="left_ankle_roll_joint" type="revolute">
    <parent link="left_knee_link"/>
    <child link="left_ankle_roll_link"/>
    <origin xyz="0.032719 -0.023002 -0.49662" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3490658503" upper="0.296705972783" effort="19" velocity="100.7"/>
  </joint>

  <link name="left_ankle_pitch_link">
    <inertial>
      <origin xyz="0.03205900 0.03700531 -0.02882818" rpy="0 0 0"/>
      <mass value="0.89496747"/>
      <inertia ixx="0.00060825" ixy="4.6e-07" ixz="0.00017671" iyy="0.00410964" iyz="-1e-08" izz="0.0043749"/>
    </inertial>
  </link>
  <joint name="left_ankle_pitch_joint" type="revolute">
    <parent link="left_ankle_roll_link"/>
    <child link="left_ankle_pitch_link"/>
    <origin xyz="-0.014516 -0.0373 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.13446401358" upper="0.61086523808" effort="66.88" velocity="28.61"/>
  </joint>

  <link name="right_hip_pitch_link">
    <inertial>
      <origin xyz="0.00294368 -0.06110195 -0.01735095" rpy="0 0 0"/>
      <mass value="2.8737"/>
      <inertia ixx="0.00536755" ixy="9.879e-05" ixz="1.138e-05" iyy="0.00387519" iyz="-0.00024886" izz="0.00403077"/>
    </inertial>
  </link>
  <joint name="right_hip_pitch_joint" type="revolute">
    <parent link="pelvis"/>
    <child link="right_hip_pitch_link"/>
    <origin xyz="0 -0.08038 -0.046407" rpy="0.5236 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4525975" upper="2.7754225" effort="360" velocity="20"/>
  </joint>

  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="-0.01757892 0.00607425 -0.04131500" rpy="0 0 0"/>
      <mass value="0.75122"/>
      <inertia ixx="0.00157952" ixy="2.654e-05" ixz="-0.00020864" iyy="0.00203649" iyz="0.00012615" izz="0.00228152"/>
    </inertial>
  </link>
  <joint name="right_hip_roll_joint" type="revolute">
    <parent link="right_hip_pitch_link"/>
    <child link="right_hip_roll_link"/>
    <origin xyz="0.041774 -0.0635 -0.019" rpy="-0.5236 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.1688605" upper="0.467441" effort="360" velocity="20"/>
  </joint>

  <link name="right_hip_yaw_link">
    <inertial>
      <!-- principal axes: the published tensor (link axes) rotated by rpy; same body -->
      <origin xyz="0.00069408 0.01086587 -0.11301456" rpy="0.08831 -0.019438 -0.227554"/>
      <mass value="7.0875"/>
      <inertia ixx="0.05059642446" ixy="2.080428702e-11" ixz="-1.075184441e-08" iyy="0.05140131431" iyz="-7.666708236e-09" izz="0.01300626123"/>
    </inertial>
  </link>
  <joint name="right_hip_yaw_joint" type="revolute">
    <parent link="right_hip_roll_link"/>
    <child link="right_hip_yaw_link"/>
    <origin xyz="-0.028187 0.0095 -0.0737" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.827" upper="2.827" effort="360" velocity="20"/>
  </joint>

  <link name="right_knee_link">
    <inertial>
      <origin xyz="0.00461331 0.022549 -0.16715459" rpy="0 0 0"/>
      <mass value="4.35340244"/>
      <inertia ixx="0.05108514" ixy="7.2e-06" ixz="-0.00041631" iyy="0.05123842" iyz="-1.339e-05" izz="0.00334361"/>
    </inertial>
  </link>
  <joint name="right_knee_joint" type="revolute">
    <parent link="right_hip_yaw_link"/>
    <child link="right_knee_link"/>
    <origin xyz="-0.010308 -0.022549 -0.31959" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.08725" upper="2.53025" effort="360" velocity="20"/>
  </joint>

  <link name="right_ankle_roll_link">
    <inertial>
      <origin xyz="-0.01740632 -0.00006424 -0.00021460" rpy="0 0 0"/>
      <mass value="0.12318157"/>
      <inertia ixx="3.432e-05" ixy="-1.2e-07" ixz="2e-08" iyy="1.45e-05" iyz="2e-08" izz="4.005e-05"/>
    </inertial>
  </link>
  <joint name="right_ankle_roll_joint" type="revolute">
    <parent link="right_knee_link"/>
    <child link="right_ankle_roll_link"/>
    <origin xyz="0.032719 0.023002 -0.49662" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.296705972783" upper="0.3490658503" effort="19" velocity="100.7"/>
  </joint>

  <link name="right_ankle_pitch_link">
    <inertial>
      <origin xyz="0.03205900 -0.03700531 -0.02882818" rpy="0 0 0"/>
      <mass value="0.89496747"/>
      <inertia ixx="0.00060825" ixy="-4.6e-07" ixz="0.00017671" iyy="0.00410964" iyz="1e-08" izz="0.0043749"/>
    </inertial>
  </link>
  <joint name="right_ankle_pitch_joint" type="revolute">
    <parent link="right_ankle_roll_link"/>
    <child link="right_ankle_pitch_link"/>
    <origin xyz="-0.014516 0.0373 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.13446401358" upper="0.61086523808" effort="66.88" velocity="28.61"/>
  </joint>

  <link name="waist_yaw_link">
    <inertial>
      <origin xyz="0.00648295 0.00001018 0.01760634" rpy="0 0 0"/>
      <mass value="0.31293574"/>
      <inertia ixx="0.00012048" ixy="-3e-08" ixz="8.09e-06" iyy="0.00028436" iyz="3e-08" izz="0.00033861"/>
    </inertial>
  </link>
  <joint name="waist_yaw_joint" type="revolute">
    <parent link="pelvis"/>
    <child link="waist_yaw_link"/>
    <origin xyz="0 0 0.090537" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453" upper="1.7453" effort="120" velocity="28.375"/>
  </joint>

  <link name="waist_roll_link">
    <inertial>
      <origin xyz="0 0.00061119 0" rpy="0 0 0"/>
      <mass value="0.13841947"/>
      <inertia ixx="1.668e-05" ixy="0" ixz="0" iyy="1.509e-05" iyz="0" izz="2.304e-05"/>
    </inertial>
  </link>
  <joint name="waist_roll_joint" type="revolute">
    <parent link="waist_yaw_link"/>
    <child link="waist_roll_link"/>
    <origin xyz="0 0 0.0325" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5236" upper="0.5236" effort="180" velocity="28.375"/>
  </joint>

  <link name="torso_link">
    <inertial>
      <!-- principal axes: the published tensor (link axes) rotated by rpy; same body -->
      <origin xyz="0.00740421 0.00628045 0.21557476" rpy="-0.064593 -0.014447 0.033054"/>
      <mass value="18.532"/>
      <inertia ixx="0.2873214321" ixy="-3.50934906e-09" ixz="-4.291303845e-09" iyy="0.2627797419" iyz="3.042696151e-08" izz="0.09345250605"/>
    </inertial>
  </link>
  <joint name="waist_pitch_joint" type="revolute">
    <parent link="waist_roll_link"/>
    <child link="torso_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.43633" upper="0.5236" effort="180" velocity="28.375"/>
  </joint>

  <link name="head_pitch_link">
    <inertial>
      <origin xyz="0.000126 0.018817 0.052939" rpy="0 0 0"/>
      <mass value="1.82"/>
      <inertia ixx="0.005386858" ixy="-3.3e-08" ixz="2.0867e-05" iyy="0.005324406" iyz="-7.491e-06" izz="0.001409942"/>
    </inertial>
  </link>
  <joint name="head_pitch_joint" type="revolute">
    <parent link="torso_link"/>
    <child link="head_pitch_link"/>
    <origin xyz="-0.0001147 -0.0189 0.4218" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="0.83775" effort="50" velocity="10"/>
  </joint>

  <link name="head_yaw_link">
    <inertial>
      <origin xyz="0.023654 -0.000734 0.042315" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.004367405" ixy="-7.39e-06" ixz="0.000456883" iyy="0.005352667" iyz="7.463e-06" izz="0.004136928"/>
    </inertial>
  </link>
  <joint name="head_yaw_joint" type="revolute">
    <parent link="head_pitch_link"/>
    <child link="head_yaw_link"/>
    <origin xyz="0 0.0189 0.1335" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453" upper="1.7453" effort="50" velocity="10"/>
  </joint>

  <link name="left_shoulder_pitch_link">
    <inertial>
      <origin xyz="-0.0027817 0.050393 -0.023914" rpy="0 0 0"/>
      <mass value="1.1927"/>
      <inertia ixx="0.0017479" ixy="2.142e-05" ixz="-1.982e-05" iyy="0.0014061" iyz="0.0003514" izz="0.0010767"/>
    </inertial>
  </link>
  <joint name="left_shoulder_pitch_joint" type="revolute">
    <parent link="torso_link"/>
    <child link="left_shoulder_pitch_link"/>
    <origin xyz="0.0030848 0.11 0.36008" rpy="0.26914 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.618" upper="1.833" effort="130" velocity="21.9"/>
  </joint>

  <link name="left_shoulder_roll_link">
    <inertial>
      <origin xyz="-0.00126759 0.00399799 -0.06652669" rpy="0 0 0"/>
      <mass value="1.10982649"/>
      <inertia ixx="0.00176503" ixy="6.24e-06" ixz="-7.05e-06" iyy="0.00193755" iyz="2.293e-05" izz="0.00106446"/>
    </inertial>
  </link>
  <joint name="left_shoulder_roll_joint" type="revolute">
    <parent link="left_shoulder_pitch_link"/>
    <child link="left_shoulder_roll_link"/>
    <origin xyz="-0.0032074 0.059938 -0.039865" rpy="-0.26914 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.517" upper="2.494" effort="60" velocity="18.7"/>
  </joint>

  <link name="left_shoulder_yaw_link">
    <inertial>
      <origin xyz="0.00265957 0.01234537 -0.05962197" rpy="0 0 0"/>
      <mass value="0.35273875"/>
      <inertia ixx="0.00084582" ixy="-2.693e-05" ixz="6.664e-05" iyy="0.00084388" iyz="0.00017031" izz="0.00034964"/>
    </inertial>
  </link>
  <joint name="left_shoulder_yaw_joint" type="revolute">
    <parent link="left_shoulder_roll_link"/>
    <child link="left_shoulder_yaw_link"/>
    <origin xyz="-0.0025601 0.0036752 -0.10421" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="60" velocity="18.7"/>
  </joint>

  <link name="left_elbow_link">
    <inertial>
      <origin xyz="0.05067666 -0.02161732 -0.00672238" rpy="0 0 0"/>
      <mass value="1.70611556"/>
      <inertia ixx="0.00120435" ixy="-2.735e-05" ixz="0.00058516" iyy="0.00521721" iyz="9.64e-06" izz="0.00513912"/>
    </inertial>
  </link>
  <joint name="left_elbow_joint" type="revolute">
    <parent link="left_shoulder_yaw_link"/>
    <child link="left_elbow_link"/>
    <origin xyz="0.016655 0.02211 -0.12792" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.986" upper="3.071" effort="60" velocity="18.7"/>
  </joint>

  <link name="left_wrist_roll_link">
    <inertial>
      <origin xyz="0.03591503 -0.00154506 0.00012879" rpy="0 0 0"/>
      <mass value="0.77425984"/>
      <inertia ixx="0.00065434" ixy="1.222e-05" ixz="5.9e-07" iyy="0.00063941" iyz="-2.24e-06" izz="0.00071548"/>
    </inertial>
  </link>
  <joint name="left_wrist_roll_joint" type="revolute">
    <parent link="left_elbow_link"/>
    <child link="left_wrist_roll_link"/>
    <origin xyz="0.13119 -0.021497 -0.013769" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.618" upper="2.618" effort="60" velocity="18.7"/>
  </joint>

  <link name="left_wrist_pitch_link">
    <inertial>
      <origin xyz="0.06510927 -0.03176065 0.00235463" rpy="0 0 0"/>
      <mass value="0.61525753"/>
      <inertia ixx="0.00040102" ixy="-9.65e-06" ixz="3.88e-06" iyy="0.00041766" iyz="-9.3e-07" izz="0.000419"/>
    </inertial>
  </link>
  <joint name="left_wrist_pitch_joint" type="revolute">
    <parent link="left_wrist_roll_link"/>
    <child link="left_wrist_pitch_link"/>
    <origin xyz="0.037994 0.031144 0.00045104" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.576" upper="0.576" effort="10" velocity="37.7"/>
  </joint>

  <link name="left_wrist_yaw_link">
    <inertial>
      <origin xyz="0.02744548 -0.00000876 0.00236406" rpy="0 0 0"/>
      <mass value="0.19722487"/>
      <inertia ixx="0.00021241" ixy="-6e-08" ixz="7.19e-06" iyy="0.0002574" iyz="2e-07" izz="0.00016801"/>
    </inertial>
  </link>
  <joint name="left_wrist_yaw_joint" type="revolute">
    <parent link="left_wrist_pitch_link"/>
    <child link="left_wrist_yaw_link"/>
    <origin xyz="0.069283 -0.031045 -0.0006247" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.22" upper="1.22" effort="10" velocity="37.7"/>
  </joint>

  <link name="left_hand_link">
    <inertial>
      <origin xyz="0.04731758 -0.00706118 0.00403301" rpy="0 0 0"/>
      <mass value="0.41885723"/>
      <inertia ixx="0.0003266" ixy="9.631e-05" ixz="-3.8e-06" iyy="0.00079378" iyz="4.3e-05" izz="0.00068092"/>
    </inertial>
  </link>
  <joint name="left_hand_joint" type="fixed">
    <parent link="left_wrist_yaw_link"/>
    <child link="left_hand_link"/>
    <origin xyz="0.05771524 0 -0.00014865" rpy="0 0 0"/>
  </joint>

  <link name="right_shoulder_pitch_link">
    <inertial>
      <origin xyz="-0.0027814 -0.050393 -0.023914" rpy="0 0 0"/>
      <mass value="1.1927"/>
      <inertia ixx="0.0017479" ixy="-2.144e-05" ixz="-1.982e-05" iyy="0.0014061" iyz="-0.0003514" izz="0.0010767"/>
    </inertial>
  </link>
  <joint name="right_shoulder_pitch_joint" type="revolute">
    <parent link="torso_link"/>
    <child link="right_shoulder_pitch_link"/>
    <origin xyz="0.0030848 -0.11 0.36008" rpy="-0.26914 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.618" upper="1.833" effort="130" velocity="21.9"/>
  </joint>

  <link name="right_shoulder_roll_link">
    <inertial>
      <origin xyz="-0.00126782 -0.0039981 -0.06652608" rpy="0 0 0"/>
      <mass value="1.10982142"/>
      <inertia ixx="0.0017651" ixy="-6.25e-06" ixz="-7.02e-06" iyy="0.00193757" iyz="-2.292e-05" izz="0.00106446"/>
    </inertial>
  </link>
  <joint name="right_shoulder_roll_joint" type="revolute">
    <parent link="right_shoulder_pitch_link"/>
    <child link="right_shoulder_roll_link"/>
    <origin xyz="-0.0032074 -0.059938 -0.039865" rpy="0.26914 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.494" upper="0.517" effort="60" velocity="18.7"/>
  </joint>

  <link name="right_shoulder_yaw_link">
    <inertial>
      <origin xyz="0.00266059 -0.01234515 -0.05962337" rpy="0 0 0"/>
      <mass value="0.35274186"/>
      <inertia ixx="0.0008458" ixy="2.693e-05" ixz="6.664e-05" iyy="0.00084389" iyz="-0.0001703" izz="0.00034963"/>
    </inertial>
  </link>
  <joint name="right_shoulder_yaw_joint" type="revolute">
    <parent link="right_shoulder_roll_link"/>
    <child link="right_shoulder_yaw_link"/>
    <origin xyz="-0.0025601 -0.0036752 -0.10421" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="60" velocity="18.7"/>
  </joint>

  <link name="right_elbow_link">
    <inertial>
      <origin xyz="0.05067838 0.02161708 -0.00672338" rpy="0 0 0"/>
      <mass value="1.7061723"/>
      <inertia ixx="0.00120445" ixy="2.737e-05" ixz="0.00058525" iyy="0.00521744" iyz="-9.65e-06" izz="0.00513933"/>
    </inertial>
  </link>
  <joint name="right_elbow_joint" type="revolute">
    <parent link="right_shoulder_yaw_link"/>
    <child link="right_elbow_link"/>
    <origin xyz="0.016655 -0.02211 -0.12792" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.986" upper="3.071" effort="60" velocity="18.7"/>
  </joint>

  <link name="right_wrist_roll_link">
    <inertial>
      <origin xyz="0.03591366 0.00155865 0.00014187" rpy="0 0 0"/>
      <mass value="0.77426501"/>
      <inertia ixx="0.00065477" ixy="-1.231e-05" ixz="5.5e-07" iyy="0.00063944" iyz="2.62e-06" izz="0.00071586"/>
    </inertial>
  </link>
  <joint name="right_wrist_roll_joint" type="revolute">
    <parent link="right_elbow_link"/>
    <child link="right_wrist_roll_link"/>
    <origin xyz="0.13119 0.021497 -0.013769" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.618" upper="2.618" effort="60" velocity="18.7"/>
  </joint>

  <link name="right_wrist_pitch_link">
    <inertial>
      <origin xyz="0.06511306 0.03175232 0.00231986" rpy="0 0 0"/>
      <mass value="0.61583659"/>
      <inertia ixx="0.00040172" ixy="9.63e-06" ixz="4e-06" iyy="0.0004185" iyz="9.4e-07" izz="0.00041927"/>
    </inertial>
  </link>
  <joint name="right_wrist_pitch_joint" type="revolute">
    <parent link="right_wrist_roll_link"/>
    <child link="right_wrist_pitch_link"/>
    <origin xyz="0.037994 -0.031144 0.00045104" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.576" upper="0.576" effort="10" velocity="37.7"/>
  </joint>

  <link name="right_wrist_yaw_link">
    <inertial>
      <origin xyz="0.02744548 -0.00000876 0.00236406" rpy="0 0 0"/>
      <mass value="0.19722487"/>
      <inertia ixx="0.00021241" ixy="6e-08" ixz="7.21e-06" iyy="0.00025742" iyz="-1.9e-07" izz="0.00016802"/>
    </inertial>
  </link>
  <joint name="right_wrist_yaw_joint" type="revolute">
    <parent link="right_wrist_pitch_link"/>
    <child link="right_wrist_yaw_link"/>
    <origin xyz="0.069283 0.031045 -0.0006247" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.22" upper="1.22" effort="10" velocity="37.7"/>
  </joint>

  <link name="right_hand_link">
    <inertial>
      <origin xyz="0.04731758 0.00706118 0.00403301" rpy="0 0 0"/>
      <mass value="0.41885723"/>
      <inertia ixx="0.0003266" ixy="-9.631e-05" ixz="-3.8e-06" iyy="0.00079378" iyz="-4.3e-05" izz="0.00068092"/>
    </inertial>
  </link>
  <joint name="right_hand_joint" type="fixed">
    <parent link="right_wrist_yaw_link"/>
    <child link="right_hand_link"/>
    <origin xyz="0.05824125 0 -0.00017221" rpy="0 0 0"/>
  </joint>
</robot>
