<!-- model-spec/universal_pendulum.yaml in MuJoCo, for tests/mujoco_cli.rs. Each universal joint
     is two hinges in one body: MuJoCo composes a body's joints in order, each about its axis in
     the frame the ones before it turned (R = E(a1, q1) E(a2, q2), the spec's), so qpos is the
     spec's q, joint by joint; MuJoCo normalizes the axes as the spec does. The inertials are the
     spec's (fullinertia: xx yy zz xy xz yz about the centre of mass, in body axes). -->
<mujoco model="universal_pendulum">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="upper" pos="0 0 0">
      <joint name="shoulder_r1" type="hinge" axis="1 0 0"/>
      <joint name="shoulder_r2" type="hinge" axis="0 1 0"/>
      <inertial pos="0.015 -0.01 -0.22" mass="1.1" fullinertia="0.024 0.021 0.006 0.0008 -0.0012 0.0005"/>
      <body name="lower" pos="0 0.02 -0.45">
        <joint name="elbow_r1" type="hinge" axis="1 1 0"/>
        <joint name="elbow_r2" type="hinge" axis="-1 1 1"/>
        <inertial pos="-0.01 0.012 -0.18" mass="0.7" fullinertia="0.011 0.012 0.003 -0.0006 0.0004 0.0007"/>
        <site name="tip" pos="0 0 -0.38"/>
      </body>
    </body>
  </worldbody>
</mujoco>
