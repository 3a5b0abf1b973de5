<mujoco model="arm">
  <default>
    <default class="arm">
      <joint axis="0 0 1" range="-1 1"/>
    </default>
  </default>
  <worldbody>
    <body name="link">
      <joint name="j" class="amr"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
    </body>
  </worldbody>
</mujoco>
