<mujoco model="arm">
  <asset>
    <mesh name="shell" file="no_such_mesh.stl"/>
  </asset>
  <worldbody>
    <body name="link">
      <joint name="j" axis="0 0 1"/>
      <geom type="mesh" mesh="shell"/>
    </body>
  </worldbody>
</mujoco>
