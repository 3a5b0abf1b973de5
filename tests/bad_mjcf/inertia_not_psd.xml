<mujoco model="arm">
  <worldbody>
    <body name="link">
      <joint name="j" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" fullinertia="0.01 0.01 0.01 0.05 0 0"/>
    </body>
  </worldbody>
</mujoco>
