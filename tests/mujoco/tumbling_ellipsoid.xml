<!-- model-spec/tumbling_ellipsoid.yaml in MuJoCo, for tests/mujoco_cli.rs: the free joint as
     three slides and three hinges (z, y, x: the spec's zyx sequence), the solid ellipsoid's
     inertia about its centre. MuJoCo's own contacts are not used (no geoms): the floor's force,
     by the spec's law, is applied at the support point by tests/mujoco/contact.py, so MuJoCo
     maps it into generalized forces and solves for qacc independently. -->
<mujoco model="tumbling_ellipsoid">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="body" pos="0 0 0">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <joint name="roll" type="hinge" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="2.0" diaginertia="0.005 0.01 0.013"/>
      <site name="center" pos="0 0 0"/>
    </body>
  </worldbody>
</mujoco>
