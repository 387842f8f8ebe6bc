# Spatial double pendulum: two rigid links with full inertia tensors (products of inertia and
# off-axis centres of mass) on spherical joints of different sequences, with a bungee spring from
# ground to the tip. A validation model: tests/mujoco_cli.rs compares M, qdd and the tip's
# position with MuJoCo's (tests/mujoco/spatial_double_pendulum.xml, the spring switched off), and
# T + V is conserved. Generated in the recursive formulation (Kane's form of k: half the lines of
# the expanded one); spatial_double_pendulum_expanded.yaml is the same model in the expanded
# formulation, and tests/downstream/tests/spatial.rs checks that the two agree.
name: spatial_double_pendulum
description: Two links on spherical joints hanging from a ground pivot, with a spring to the tip.
space: spatial
formulation: recursive
gravity: [0.0, 0.0, -9.81]
parameters:
  - {name: m1, value: 1.2, unit: kg, description: mass of link 1}
  - {name: m2, value: 0.8, unit: kg, description: mass of link 2}
  - {name: k_bungee, value: 20.0, unit: N/m, description: stiffness of the bungee spring}
ground:
  points:
    - {name: anchor, at: [0.3, 0.2, 0.1]}
bodies:
  - name: link1
    mass: m1
    inertia: {xx: 0.03, yy: 0.025, zz: 0.008, xy: 0.001, xz: -0.002, yz: 0.0015}
    com: [0.02, -0.01, -0.25]
    points:
      - {name: elbow, at: [0.01, 0.0, -0.5]}
  - name: link2
    mass: m2
    inertia: {xx: 0.012, yy: 0.014, zz: 0.004, xy: -0.0008, xz: 0.0005, yz: 0.001}
    com: [0.0, 0.015, -0.2]
    points:
      - {name: tip, at: [0.0, 0.0, -0.4]}
joints:
  - name: shoulder            # R = Rz Ry Rx: yaw, pitch, roll; singular at pitch +-pi/2
    type: spherical
    sequence: zyx
    parent: ground
    child: link1
    initial_position: [0.3, 0.5, -0.4]
    initial_velocity: [0.5, -1.0, 0.8]
  - name: elbow               # R = Rx Ry Rz; singular at the y angle +-pi/2
    type: spherical
    sequence: xyz
    parent: link1
    child: link2
    parent_point: elbow
    initial_position: [0.6, -0.3, 0.2]
    initial_velocity: [1.5, 0.3, -0.7]
springs:
  - {name: bungee, from: ground.anchor, to: link2.tip, stiffness: k_bungee}
outputs:
  - {name: tip_x, kind: position, point: link2.tip, component: x}
  - {name: tip_y, kind: position, point: link2.tip, component: y}
  - {name: tip_z, kind: position, point: link2.tip, component: z}
  - {name: tip_vy, kind: velocity, point: link2.tip, component: y}
  - {name: tip_a_body_z, kind: acceleration, point: link2.tip, component: z, frame: body}
  - {name: bungee_force, kind: force, element: bungee}
