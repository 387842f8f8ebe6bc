# A floating body carrying an arm on a revolute joint about a tilted axis (with a joint spring
# and damper) and a slider on a prismatic joint along a tilted axis: the spatial joints that the
# pendulum and the top leave out. A validation model: tests/mujoco_cli.rs compares M, qdd (the
# spring and damper included) and the slider's position with MuJoCo's
# (tests/mujoco/spatial_slider_arm.xml: the free joint as three slides and three hinges).
# Generated in the recursive formulation (Kane's form of k: half the lines of the expanded one).
name: spatial_slider_arm
description: A free-floating base with an arm on a tilted hinge and a slider on the arm.
space: spatial
formulation: recursive
gravity: [0.0, 0.0, -9.81]
parameters:
  - {name: k_arm, value: 5.0, unit: N m/rad, description: stiffness of the arm's hinge}
  - {name: c_arm, value: 0.2, unit: N m s/rad, description: damping of the arm's hinge}
bodies:
  - name: base
    mass: 2.0
    inertia: {xx: 0.05, yy: 0.04, zz: 0.03, xy: 0.002, xz: -0.001, yz: 0.003}
    com: [0.01, 0.02, -0.03]
    points:
      - {name: shoulder, at: [0.1, 0.0, 0.2]}
  - name: arm
    mass: 0.6
    inertia: {xx: 0.01, yy: 0.012, zz: 0.004, xy: 0.0005, yz: -0.0004}
    com: [0.0, 0.01, -0.15]
    points:
      - {name: rail, at: [0.0, 0.0, -0.3]}
  - name: slider
    mass: 0.3
    inertia: {xx: 0.001, yy: 0.0012, zz: 0.0008}
    com: [0.02, 0.0, 0.0]
joints:
  - name: float
    type: free
    sequence: zyx
    parent: ground
    child: base
    initial_position: [0.0, 0.0, 1.0, 0.2, -0.3, 0.4]
    initial_velocity: [0.1, -0.2, 0.5, 1.0, 0.5, -0.8]
  - name: hinge
    type: revolute
    axis: [0, 1, 1]
    parent: base
    child: arm
    parent_point: shoulder
    spring: {stiffness: k_arm, rest: 0.1}
    damping: c_arm
    initial_position: 0.4
    initial_velocity: -1.0
  - name: slide
    type: prismatic
    axis: [1, 0, 1]
    parent: arm
    child: slider
    parent_point: rail
    initial_position: 0.05
    initial_velocity: 0.3
outputs:
  - {name: slider_x, kind: position, point: slider.com, component: x}
  - {name: slider_y, kind: position, point: slider.com, component: y}
  - {name: slider_z, kind: position, point: slider.com, component: z}
