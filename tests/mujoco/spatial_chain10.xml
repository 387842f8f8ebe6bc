<!-- model-spec/spatial_chain10.yaml in MuJoCo, for tests/mujoco_cli.rs: each link one body with
     one hinge about the spec's axis (in the parent's axes, which the hinge leaves fixed), placed
     at the tip of the link before; the inertials are the spec's (fullinertia: xx yy zz xy xz
     yz about the centre of mass, in body axes). qpos is the spec's q. -->
<mujoco model="spatial_chain10">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="hinge1" type="hinge" axis="1 0 0"/>
      <inertial pos="0.01 0.005 -0.16" mass="1.15" fullinertia="0.009813 0.008832 0.001472 0.0001963 -0.0002944 9.81e-05"/>
      <body name="link2" pos="0 0 -0.32">
        <joint name="hinge2" type="hinge" axis="0 1 0"/>
        <inertial pos="-0.01 0.005 -0.17" mass="1.1" fullinertia="0.010597 0.009537 0.00159 0.0002119 -0.0003179 0.000106"/>
        <body name="link3" pos="0 0 -0.34">
          <joint name="hinge3" type="hinge" axis="1 0 0"/>
          <inertial pos="0.01 -0.005 -0.18" mass="1.05" fullinertia="0.01134 0.010206 0.001701 0.0002268 -0.0003402 0.0001134"/>
          <body name="link4" pos="0 0 -0.36">
            <joint name="hinge4" type="hinge" axis="0 1 0"/>
            <inertial pos="-0.01 0.005 -0.19" mass="1.0" fullinertia="0.012033 0.01083 0.001805 0.0002407 -0.000361 0.0001203"/>
            <body name="link5" pos="0 0 -0.38">
              <joint name="hinge5" type="hinge" axis="1 0 0"/>
              <inertial pos="0.01 0.005 -0.2" mass="0.95" fullinertia="0.012667 0.0114 0.0019 0.0002533 -0.00038 0.0001267"/>
              <body name="link6" pos="0 0 -0.4">
                <joint name="hinge6" type="hinge" axis="0 1 0"/>
                <inertial pos="-0.01 -0.005 -0.21" mass="0.9" fullinertia="0.01323 0.011907 0.001984 0.0002646 -0.0003969 0.0001323"/>
                <body name="link7" pos="0 0 -0.42">
                  <joint name="hinge7" type="hinge" axis="1 0 0"/>
                  <inertial pos="0.01 0.005 -0.22" mass="0.85" fullinertia="0.013713 0.012342 0.002057 0.0002743 -0.0004114 0.0001371"/>
                  <body name="link8" pos="0 0 -0.44">
                    <joint name="hinge8" type="hinge" axis="0 1 0"/>
                    <inertial pos="-0.01 0.005 -0.23" mass="0.8" fullinertia="0.014107 0.012696 0.002116 0.0002821 -0.0004232 0.0001411"/>
                    <body name="link9" pos="0 0 -0.46">
                      <joint name="hinge9" type="hinge" axis="1 0 0"/>
                      <inertial pos="0.01 -0.005 -0.24" mass="0.75" fullinertia="0.0144 0.01296 0.00216 0.000288 -0.000432 0.000144"/>
                      <body name="link10" pos="0 0 -0.48">
                        <joint name="hinge10" type="hinge" axis="0 1 0"/>
                        <inertial pos="-0.01 0.005 -0.25" mass="0.7" fullinertia="0.014583 0.013125 0.002187 0.0002917 -0.0004375 0.0001458"/>
                        <site name="tip" pos="0 0 -0.5"/>
                      </body>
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
