# A double pendulum on universal (Hooke's) joints: each link turns about two perpendicular axes,
# the first in the parent's axes and the second in the frame the first turned; the elbow's axes
# are tilted off the link's. Full inertia tensors and centres of mass off the links' axes.
# Generated in the recursive formulation. A validation model: tests/mujoco_cli.rs compares M, qdd
# and the tip's position with MuJoCo's at random states (tests/mujoco/universal_pendulum.xml:
# each universal joint two hinges in one body), and T + V is conserved
# (tests/downstream/tests/spatial.rs).
name: universal_pendulum
description: Two links on universal joints hanging from a ground pivot.
space: spatial
formulation: recursive
gravity: [0.0, 0.0, -g]
parameters:
  - {name: g, value: 9.81, unit: m/s^2, description: gravitational acceleration}
bodies:
  - name: upper
    mass: 1.1
    inertia: {xx: 0.024, yy: 0.021, zz: 0.006, xy: 0.0008, xz: -0.0012, yz: 0.0005}
    com: [0.015, -0.01, -0.22]
    points:
      - {name: elbow, at: [0.0, 0.02, -0.45]}
  - name: lower
    mass: 0.7
    inertia: {xx: 0.011, yy: 0.012, zz: 0.003, xy: -0.0006, xz: 0.0004, yz: 0.0007}
    com: [-0.01, 0.012, -0.18]
    points:
      - {name: tip, at: [0.0, 0.0, -0.38]}
joints:
  - name: shoulder
    type: universal
    axes: [[1, 0, 0], [0, 1, 0]]
    parent: ground
    child: upper
    initial_position: [0.4, -0.3]
    initial_velocity: [1.0, 0.5]
  - name: elbow
    type: universal
    axes: [[1, 1, 0], [-1, 1, 1]]
    parent: upper
    child: lower
    parent_point: elbow
    initial_position: [-0.5, 0.6]
    initial_velocity: [-0.8, 1.2]
outputs:
  - {name: tip_x, kind: position, point: lower.tip, component: x}
  - {name: tip_y, kind: position, point: lower.tip, component: y}
  - {name: tip_z, kind: position, point: lower.tip, component: z}
