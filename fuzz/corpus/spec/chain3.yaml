# Planar chain of 3 uniform rods hinged end to end, hanging from ground under gravity.
# A validation and scaling model: its equations have a closed form in absolute angles.
name: chain3
description: 3 uniform rods in series, each hinged to the tip of the previous one.
gravity: [0.0, -9.81]
parameters:
  - {name: m1, value: 1.1, unit: kg, description: mass of rod 1}
  - {name: l1, value: 0.55, unit: m, description: length of rod 1}
  - {name: m2, value: 1.2, unit: kg, description: mass of rod 2}
  - {name: l2, value: 0.60, unit: m, description: length of rod 2}
  - {name: m3, value: 1.3, unit: kg, description: mass of rod 3}
  - {name: l3, value: 0.65, unit: m, description: length of rod 3}
bodies:
  - name: rod1
    mass: m1
    inertia: m1*l1^2/12
    com: [l1/2, 0]
    points:
      - {name: tip, at: [l1, 0]}
  - name: rod2
    mass: m2
    inertia: m2*l2^2/12
    com: [l2/2, 0]
    points:
      - {name: tip, at: [l2, 0]}
  - name: rod3
    mass: m3
    inertia: m3*l3^2/12
    com: [l3/2, 0]
    points:
      - {name: tip, at: [l3, 0]}
joints:
  - name: q1
    type: revolute
    parent: ground
    child: rod1
    initial_position: -1.2
  - name: q2
    type: revolute
    parent: rod1
    child: rod2
    parent_point: tip
    initial_position: 0.2
  - name: q3
    type: revolute
    parent: rod2
    child: rod3
    parent_point: tip
    initial_position: 0.3
outputs:
  - {name: tip_z, kind: position, point: rod3.tip, component: z}
