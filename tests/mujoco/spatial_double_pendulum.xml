<!-- model-spec/spatial_double_pendulum.yaml in MuJoCo, for tests/mujoco_cli.rs, without its
     bungee spring (the test sets k_bungee to 0). Each spherical joint is three hinges in one body:
     MuJoCo composes a body's joints in order, each about its axis in the frame the ones before it
     turned (R = E_a(q1) E_b(q2) E_c(q3), the spec's sequence), so qpos is the spec's q, joint by
     joint. The inertials are the spec's: mass, centre of mass and the tensor's entries about it
     in body axes (fullinertia: xx yy zz xy xz yz). -->
<mujoco model="spatial_double_pendulum">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="shoulder_rz" type="hinge" axis="0 0 1"/>
      <joint name="shoulder_ry" type="hinge" axis="0 1 0"/>
      <joint name="shoulder_rx" type="hinge" axis="1 0 0"/>
      <inertial pos="0.02 -0.01 -0.25" mass="1.2" fullinertia="0.03 0.025 0.008 0.001 -0.002 0.0015"/>
      <body name="link2" pos="0.01 0 -0.5">
        <joint name="elbow_rx" type="hinge" axis="1 0 0"/>
        <joint name="elbow_ry" type="hinge" axis="0 1 0"/>
        <joint name="elbow_rz" type="hinge" axis="0 0 1"/>
        <inertial pos="0 0.015 -0.2" mass="0.8" fullinertia="0.012 0.014 0.004 -0.0008 0.0005 0.001"/>
        <site name="tip" pos="0 0 -0.4"/>
      </body>
    </body>
  </worldbody>
</mujoco>
