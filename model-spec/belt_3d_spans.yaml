# belt_3d with every span elastic: the webbing slips through the D-ring along the coordinate of a
# light body on a prismatic joint there (as reference.yaml's webbing_dring), each span
# stretching from its own rest length (measured in the initial state). A validation model for
# elastic spans in 3D (tests/downstream/tests/spatial_contacts.rs): without damping,
# T + V + sum_j (1/2) (EA / L_j) stretch_j^2 changes only by the power the D-ring's friction
# dissipates on the slip. The lumped belt's comment, for the geometry:
#
# A spherical pendulum held by a belt that runs from the bob up through a D-ring with friction
# and back down to an anchor on the arm: a validation model for belts over a 3D path (tests/downstream/tests/
# spatial_contacts.rs). The wrap angle at the D-ring is the angle between the two segments'
# directions, which turns out of any one plane as the bob swings; while the webbing slips, the
# anchor span's tension is the bob span's times exp(+-beta phi) (the capstan law), and without
# damping T + V + (1/2) k stretch^2 changes only by the power the D-ring's friction dissipates.
name: belt_3d_spans
description: A spherical pendulum held by a belt of elastic spans slipping through a D-ring with friction.
space: spatial
gravity: [0.0, 0.0, -9.81]
parameters:
  - {name: m_bob, value: 1.5, unit: kg, description: mass of the bob}
  - {name: ea_belt, value: 1500.0, unit: N, description: the webbing's force per unit strain}
  - {name: beta_ring, value: 0.3, unit: "1", description: friction coefficient at the D-ring}
ground:
  points:
    - {name: dring, at: [0.1, 0.3, 0.6]}
bodies:
  - name: arm
    mass: m_bob
    inertia: {xx: 0.01, yy: 0.012, zz: 0.004, xy: 0.001}
    com: [0.0, 0.0, -0.5]
    points:
      - {name: bob, at: [0.0, 0.0, -0.5]}
      - {name: anchor, at: [0.15, 0.0, -0.3]}
  - name: webbing
    mass: 0.02
    inertia: {xx: 1.0e-6, yy: 1.0e-6, zz: 1.0e-6}
joints:
  - name: pivot
    type: spherical
    sequence: zxy              # singular at the x angle +-pi/2
    parent: ground
    child: arm
    coordinates: [turn, swing, twist]
    initial_position: [0.2, 0.6, 0.1]
    initial_velocity: [2.0, -1.0, 1.5]
  - name: ring_slip
    type: prismatic
    axis: [0, 0, 1]
    parent: ground
    child: webbing
    parent_point: dring
    coordinates: [slip_ring]
belts:
  - name: belt
    path:
      - {point: arm.bob}
      - {point: ground.dring, friction: beta_ring, slip: slip_ring}
      - {point: arm.anchor}
    strain_stiffness: ea_belt
    strain_damping: 0.0
    slip_velocity: 0.01       # the friction's regularization: wide enough for central differences to resolve its slope at the webbing's slip rates
outputs:
  - {name: bob_x, kind: position, point: arm.bob, component: x}
  - {name: bob_y, kind: position, point: arm.bob, component: y}
  - {name: bob_z, kind: position, point: arm.bob, component: z}
  - {name: bob_span_tension, kind: force, element: belt, span: 0}
  - {name: anchor_span_tension, kind: force, element: belt, span: 1}
  - {name: ring_friction_power, kind: friction_power, element: belt}
