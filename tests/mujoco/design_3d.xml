<!-- model-spec/design_3d.yaml's rigid-body tree in MuJoCo, for tests/mujoco_cli.rs: its mass
     matrix and the chest accelerometer's position at random states (the contacts, the belt and
     the joint springs are not modelled here; M does not depend on them). The free joint is three
     slides and three hinges and each spherical joint three hinges, in the spec's sequence y, x,
     z: MuJoCo composes a body's joints in order, each about its axis in the frame the ones before
     it turned, so qpos is the spec's q, joint by joint, looked up by name. Each body's frame is at
     its joint on the parent, aligned with ground at q = 0, as in the spec; the inertials are the
     spec's masses, centres and principal moments about the body axes. -->
<mujoco model="design_3d">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="pelvis" pos="0 0 0">
      <joint name="x_pelvis" type="slide" axis="1 0 0"/>
      <joint name="y_pelvis" type="slide" axis="0 1 0"/>
      <joint name="z_pelvis" type="slide" axis="0 0 1"/>
      <joint name="pitch_pelvis" type="hinge" axis="0 1 0"/>
      <joint name="roll_pelvis" type="hinge" axis="1 0 0"/>
      <joint name="yaw_pelvis" type="hinge" axis="0 0 1"/>
      <inertial pos="-0.03 0 0.05" mass="16.0" diaginertia="0.12 0.16 0.15"/>
      <body name="abdomen" pos="-0.08 0 0.12">
        <joint name="lumbar_flexion" type="hinge" axis="0 1 0"/>
        <joint name="lumbar_bending" type="hinge" axis="1 0 0"/>
        <joint name="lumbar_twist" type="hinge" axis="0 0 1"/>
        <inertial pos="-0.02 0 0.08" mass="7.0" diaginertia="0.05 0.04 0.06"/>
        <body name="thorax" pos="-0.05 0 0.15">
          <joint name="thoracic" type="hinge" axis="0 1 0"/>
          <inertial pos="0.02 0 0.13" mass="17.0" diaginertia="0.21 0.20 0.18"/>
          <site name="accelerometer" pos="0.02 0 0.13"/>
          <body name="neck" pos="-0.09 0 0.28">
            <joint name="neck_flexion" type="hinge" axis="0 1 0"/>
            <joint name="neck_bending" type="hinge" axis="1 0 0"/>
            <joint name="neck_twist" type="hinge" axis="0 0 1"/>
            <inertial pos="0.01 0 0.055" mass="1.5" diaginertia="0.003 0.003 0.003"/>
            <body name="head" pos="0.02 0 0.11">
              <joint name="head_nod" type="hinge" axis="0 1 0"/>
              <inertial pos="0.03 0 0.06" mass="4.5" diaginertia="0.016 0.022 0.017"/>
            </body>
          </body>
          <body name="arms" pos="-0.06 0 0.24">
            <joint name="shoulder" type="hinge" axis="0 1 0"/>
            <inertial pos="0.12 0 -0.18" mass="8.7" diaginertia="0.47 0.12 0.40"/>
          </body>
        </body>
      </body>
      <body name="thighs" pos="0 0 0">
        <joint name="hip" type="hinge" axis="0 1 0"/>
        <inertial pos="0.20 0 0.02" mass="12.0" diaginertia="0.20 0.19 0.29"/>
        <body name="shanks" pos="0.43 0 0.06">
          <joint name="knee" type="hinge" axis="0 1 0"/>
          <inertial pos="0.07 0 -0.22" mass="11.0" diaginertia="0.29 0.20 0.18"/>
        </body>
      </body>
    </body>
    <body name="actuator" pos="-0.32 0.25 0.05">
      <joint name="belt_payout" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="0.1" diaginertia="1e-5 1e-5 1e-5"/>
    </body>
  </worldbody>
</mujoco>
