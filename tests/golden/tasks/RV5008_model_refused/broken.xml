<mujoco>
  <worldbody>
    <body name="a">
      <geom type="sphere"/>
    </body>
  </worldbody>
  <actuator>
    <motor joint="nowhere"/>
  </actuator>
</mujoco>
