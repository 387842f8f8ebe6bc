# A 3D chain of 10 links, each hinged to the tip of the one before about an axis that
# alternates between the link's x and y axes (a chain of universal joints split into hinges):
# the spatial chain of issue 24, with full inertia tensors (products of inertia) and centres of
# mass off the links' axes. Generated in the recursive formulation. A validation and scaling
# model: tests/mujoco_cli.rs compares M, qdd and the last tip's position with MuJoCo's at random
# states and a 1 s trajectory with MuJoCo's RK4 (tests/mujoco/spatial_chain10.xml: one hinge per
# link), and T + V is conserved (tests/downstream/tests/spatial.rs).
name: spatial_chain10
description: Ten links hanging from a ground pivot, hinged about alternating x and y axes.
space: spatial
formulation: recursive
gravity: [0.0, 0.0, -g]
parameters:
  - {name: g, value: 9.81, unit: m/s^2, description: gravitational acceleration}
bodies:
  - name: link1
    mass: 1.15
    inertia: {xx: 0.009813, yy: 0.008832, zz: 0.001472, xy: 0.0001963, xz: -0.0002944, yz: 9.81e-05}
    com: [0.01, 0.005, -0.16]
    points:
      - {name: tip, at: [0, 0, -0.32]}
  - name: link2
    mass: 1.1
    inertia: {xx: 0.010597, yy: 0.009537, zz: 0.00159, xy: 0.0002119, xz: -0.0003179, yz: 0.000106}
    com: [-0.01, 0.005, -0.17]
    points:
      - {name: tip, at: [0, 0, -0.34]}
  - name: link3
    mass: 1.05
    inertia: {xx: 0.01134, yy: 0.010206, zz: 0.001701, xy: 0.0002268, xz: -0.0003402, yz: 0.0001134}
    com: [0.01, -0.005, -0.18]
    points:
      - {name: tip, at: [0, 0, -0.36]}
  - name: link4
    mass: 1.0
    inertia: {xx: 0.012033, yy: 0.01083, zz: 0.001805, xy: 0.0002407, xz: -0.000361, yz: 0.0001203}
    com: [-0.01, 0.005, -0.19]
    points:
      - {name: tip, at: [0, 0, -0.38]}
  - name: link5
    mass: 0.95
    inertia: {xx: 0.012667, yy: 0.0114, zz: 0.0019, xy: 0.0002533, xz: -0.00038, yz: 0.0001267}
    com: [0.01, 0.005, -0.2]
    points:
      - {name: tip, at: [0, 0, -0.4]}
  - name: link6
    mass: 0.9
    inertia: {xx: 0.01323, yy: 0.011907, zz: 0.001984, xy: 0.0002646, xz: -0.0003969, yz: 0.0001323}
    com: [-0.01, -0.005, -0.21]
    points:
      - {name: tip, at: [0, 0, -0.42]}
  - name: link7
    mass: 0.85
    inertia: {xx: 0.013713, yy: 0.012342, zz: 0.002057, xy: 0.0002743, xz: -0.0004114, yz: 0.0001371}
    com: [0.01, 0.005, -0.22]
    points:
      - {name: tip, at: [0, 0, -0.44]}
  - name: link8
    mass: 0.8
    inertia: {xx: 0.014107, yy: 0.012696, zz: 0.002116, xy: 0.0002821, xz: -0.0004232, yz: 0.0001411}
    com: [-0.01, 0.005, -0.23]
    points:
      - {name: tip, at: [0, 0, -0.46]}
  - name: link9
    mass: 0.75
    inertia: {xx: 0.0144, yy: 0.01296, zz: 0.00216, xy: 0.000288, xz: -0.000432, yz: 0.000144}
    com: [0.01, -0.005, -0.24]
    points:
      - {name: tip, at: [0, 0, -0.48]}
  - name: link10
    mass: 0.7
    inertia: {xx: 0.014583, yy: 0.013125, zz: 0.002187, xy: 0.0002917, xz: -0.0004375, yz: 0.0001458}
    com: [-0.01, 0.005, -0.25]
    points:
      - {name: tip, at: [0, 0, -0.5]}
joints:
  - {name: hinge1, type: revolute, axis: [1, 0, 0], parent: ground, child: link1, initial_position: -0.33}
  - {name: hinge2, type: revolute, axis: [0, 1, 0], parent: link1, parent_point: tip, child: link2, initial_position: 0.36}
  - {name: hinge3, type: revolute, axis: [1, 0, 0], parent: link2, parent_point: tip, child: link3, initial_position: -0.39}
  - {name: hinge4, type: revolute, axis: [0, 1, 0], parent: link3, parent_point: tip, child: link4, initial_position: 0.42}
  - {name: hinge5, type: revolute, axis: [1, 0, 0], parent: link4, parent_point: tip, child: link5, initial_position: -0.45}
  - {name: hinge6, type: revolute, axis: [0, 1, 0], parent: link5, parent_point: tip, child: link6, initial_position: 0.48}
  - {name: hinge7, type: revolute, axis: [1, 0, 0], parent: link6, parent_point: tip, child: link7, initial_position: -0.51}
  - {name: hinge8, type: revolute, axis: [0, 1, 0], parent: link7, parent_point: tip, child: link8, initial_position: 0.54}
  - {name: hinge9, type: revolute, axis: [1, 0, 0], parent: link8, parent_point: tip, child: link9, initial_position: -0.57}
  - {name: hinge10, type: revolute, axis: [0, 1, 0], parent: link9, parent_point: tip, child: link10, initial_position: 0.6}
outputs:
  - {name: tip_x, kind: position, point: link10.tip, component: x}
  - {name: tip_y, kind: position, point: link10.tip, component: y}
  - {name: tip_z, kind: position, point: link10.tip, component: z}
