# A conservative model: a floating block tied to ground by a point-to-point spring, carrying a
# pendulum on a torsion spring, under gravity. No dampers, contacts, friction or inputs, so
# T + V is conserved: the energy test's oracle.
name: spring_pendulum
description: Free-floating block on a spring to ground, with a pendulum on a torsion spring.
gravity: [0.0, -9.81]
parameters:
  - {name: m_block, value: 1.5, unit: kg}
  - {name: i_block, value: 0.02, unit: kg m^2}
  - {name: m_bob, value: 0.4, unit: kg}
  - {name: l_arm, value: 0.5, unit: m}
  - {name: k_tie, value: 300.0, unit: N/m}
  - {name: k_hinge, value: 2.0, unit: N m/rad}
ground:
  points:
    - {name: anchor, at: [0.0, 1.0]}
bodies:
  - name: block
    mass: m_block
    inertia: i_block
    points:
      - {name: eye, at: [0.05, 0.1]}
      - {name: hinge, at: [0.1, -0.05]}
  - name: arm
    mass: m_bob
    inertia: m_bob*l_arm^2/12
    com: [l_arm/2, 0]
joints:
  - name: block_free
    type: planar
    parent: ground
    child: block
    coordinates: [xb, zb, pitch]
    initial_position: [0.1, 0.4, 0.2]
    initial_velocity: [0.3, 0.0, -1.0]
  - name: swing
    type: revolute
    parent: block
    child: arm
    parent_point: hinge
    spring: {stiffness: k_hinge, rest: -1.2}
    initial_position: -0.6
    initial_velocity: 2.0
springs:
  - {name: tie, from: ground.anchor, to: block.eye, stiffness: k_tie, rest_length: 0.5}
outputs:
  - {name: tie_force, kind: force, element: tie}
