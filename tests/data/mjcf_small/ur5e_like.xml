<!-- The MJCF twin of generated/robots/ur5e.urdf, written by make_ur5e_like.py:
     the same frames, inertias and position limits (velocity and effort limits
     have no MJCF joint attribute symdyn reads). -->
<mujoco model="ur5e">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <body name="base_link">
      <body name="base" pos="0.0 0.0 0.0" quat="6.123233995736766e-17 0.0 0.0 1.0">
      </body>
      <body name="shoulder_link" pos="0.0 0.0 0.1625" quat="6.123233995736766e-17 0.0 0.0 1.0">
        <joint name="shoulder_pan_joint" type="hinge" axis="0.0 0.0 1.0" range="-6.283185307179586 6.283185307179586"/>
        <inertial pos="0.0 -0.00193 -0.02561" quat="0.7071067811865476 0.7071067811865475 0.0 0.0" mass="3.761" fullinertia="0.0070021 0.00648091 0.00657286 7.3e-07 -1.053e-05 0.00049994"/>
        <body name="upper_arm_link" pos="0.0 0.0 0.0" quat="0.7071067811865476 0.7071067811865475 0.0 0.0">
          <joint name="shoulder_lift_joint" type="hinge" axis="0.0 0.0 1.0" range="-6.283185307179586 6.283185307179586"/>
          <inertial pos="-0.2125 0.0 0.11336" quat="1.0 0.0 0.0 0.0" mass="8.058" fullinertia="0.01505885 0.33388086 0.33247207 -5.4e-05 5.63e-06 -1.81e-06"/>
          <body name="forearm_link" pos="-0.425 0.0 0.0" quat="1.0 0.0 0.0 0.0">
            <joint name="elbow_joint" type="hinge" axis="0.0 0.0 1.0" range="-3.141592653589793 3.141592653589793"/>
            <inertial pos="-0.2422 0.0 0.0265" quat="1.0 0.0 0.0 0.0" mass="2.846" fullinertia="0.00399632 0.07879254 0.0784851 -1.365e-05 0.00137272 -6.6e-06"/>
            <body name="wrist_1_link" pos="-0.3922 0.0 0.1333" quat="1.0 0.0 0.0 0.0">
              <joint name="wrist_1_joint" type="hinge" axis="0.0 0.0 1.0" range="-6.283185307179586 6.283185307179586"/>
              <inertial pos="0.0 -0.01634 -0.0018" quat="0.7071067811865476 0.7071067811865475 0.0 0.0" mass="1.37" fullinertia="0.00165491 0.00135962 0.00126279 -2.82e-06 -4.38e-06 0.00010157"/>
              <body name="wrist_2_link" pos="0.0 -0.0997 0.0" quat="0.7071067811865476 0.7071067811865475 0.0 0.0">
                <joint name="wrist_2_joint" type="hinge" axis="0.0 0.0 1.0" range="-6.283185307179586 6.283185307179586"/>
                <inertial pos="0.0 0.01634 -0.0018" quat="0.7071067811865476 -0.7071067811865475 0.0 0.0" mass="1.3" fullinertia="0.00135617 0.00127827 0.00096614 -2.74e-06 4.44e-06 -5.048e-05"/>
                <body name="wrist_3_link" pos="0.0 0.0996 0.0" quat="0.7071067811865476 -0.7071067811865475 0.0 0.0">
                  <joint name="wrist_3_joint" type="hinge" axis="0.0 0.0 1.0" range="-6.283185307179586 6.283185307179586"/>
                  <inertial pos="0.0 0.0 -0.001159" quat="1.0 0.0 0.0 0.0" mass="0.365" fullinertia="0.00018694 0.00018908 0.00025756 6e-08 -1.7e-07 -9.2e-07"/>
                  <body name="flange" pos="0.0 0.0 0.0" quat="0.5000000000000001 -0.4999999999999999 -0.5 -0.5">
                    <body name="tool0" pos="0.0 0.0 0.0" quat="0.5000000000000001 0.5 0.4999999999999999 0.5">
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
