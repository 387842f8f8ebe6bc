<!-- model-spec/spatial_slider_arm.yaml in MuJoCo, for tests/mujoco_cli.rs. The free joint is three
     slides along the parent's axes (the first joints of the body, so in ground axes) and then
     three hinges z, y, x (the spec's sequence, composed in order as MuJoCo does): qpos is the
     spec's q, joint by joint. The hinge's spring and damper are MuJoCo's joint stiffness
     (springref the spec's rest) and damping. -->
<mujoco model="spatial_slider_arm">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="base" pos="0 0 0">
      <joint name="float_x" type="slide" axis="1 0 0"/>
      <joint name="float_y" type="slide" axis="0 1 0"/>
      <joint name="float_z" type="slide" axis="0 0 1"/>
      <joint name="float_rz" type="hinge" axis="0 0 1"/>
      <joint name="float_ry" type="hinge" axis="0 1 0"/>
      <joint name="float_rx" type="hinge" axis="1 0 0"/>
      <inertial pos="0.01 0.02 -0.03" mass="2" fullinertia="0.05 0.04 0.03 0.002 -0.001 0.003"/>
      <body name="arm" pos="0.1 0 0.2">
        <joint name="hinge" type="hinge" axis="0 1 1" stiffness="5" springref="0.1" damping="0.2"/>
        <inertial pos="0 0.01 -0.15" mass="0.6" fullinertia="0.01 0.012 0.004 0.0005 0 -0.0004"/>
        <body name="slider" pos="0 0 -0.3">
          <joint name="slide" type="slide" axis="1 0 1"/>
          <inertial pos="0.02 0 0" mass="0.3" fullinertia="0.001 0.0012 0.0008 0 0 0"/>
          <site name="com" pos="0.02 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
