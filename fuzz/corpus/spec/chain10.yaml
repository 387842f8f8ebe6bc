# Planar chain of 10 uniform rods hinged end to end, hanging from ground under gravity.
# A validation and scaling model: its equations have a closed form in absolute angles. Generated
# in the recursive formulation, which the closed-form test checks (chain3 checks the expanded one).
name: chain10
formulation: recursive
description: 10 uniform rods in series, each hinged to the tip of the previous one.
gravity: [0.0, -9.81]
parameters:
  - {name: m1, value: 1.1, unit: kg, description: mass of rod 1}
  - {name: l1, value: 0.55, unit: m, description: length of rod 1}
  - {name: m2, value: 1.2, unit: kg, description: mass of rod 2}
  - {name: l2, value: 0.60, unit: m, description: length of rod 2}
  - {name: m3, value: 1.3, unit: kg, description: mass of rod 3}
  - {name: l3, value: 0.65, unit: m, description: length of rod 3}
  - {name: m4, value: 1.4, unit: kg, description: mass of rod 4}
  - {name: l4, value: 0.70, unit: m, description: length of rod 4}
  - {name: m5, value: 1.5, unit: kg, description: mass of rod 5}
  - {name: l5, value: 0.75, unit: m, description: length of rod 5}
  - {name: m6, value: 1.6, unit: kg, description: mass of rod 6}
  - {name: l6, value: 0.80, unit: m, description: length of rod 6}
  - {name: m7, value: 1.7, unit: kg, description: mass of rod 7}
  - {name: l7, value: 0.85, unit: m, description: length of rod 7}
  - {name: m8, value: 1.8, unit: kg, description: mass of rod 8}
  - {name: l8, value: 0.90, unit: m, description: length of rod 8}
  - {name: m9, value: 1.9, unit: kg, description: mass of rod 9}
  - {name: l9, value: 0.95, unit: m, description: length of rod 9}
  - {name: m10, value: 2.0, unit: kg, description: mass of rod 10}
  - {name: l10, value: 1.00, unit: m, description: length of rod 10}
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
  - name: rod4
    mass: m4
    inertia: m4*l4^2/12
    com: [l4/2, 0]
    points:
      - {name: tip, at: [l4, 0]}
  - name: rod5
    mass: m5
    inertia: m5*l5^2/12
    com: [l5/2, 0]
    points:
      - {name: tip, at: [l5, 0]}
  - name: rod6
    mass: m6
    inertia: m6*l6^2/12
    com: [l6/2, 0]
    points:
      - {name: tip, at: [l6, 0]}
  - name: rod7
    mass: m7
    inertia: m7*l7^2/12
    com: [l7/2, 0]
    points:
      - {name: tip, at: [l7, 0]}
  - name: rod8
    mass: m8
    inertia: m8*l8^2/12
    com: [l8/2, 0]
    points:
      - {name: tip, at: [l8, 0]}
  - name: rod9
    mass: m9
    inertia: m9*l9^2/12
    com: [l9/2, 0]
    points:
      - {name: tip, at: [l9, 0]}
  - name: rod10
    mass: m10
    inertia: m10*l10^2/12
    com: [l10/2, 0]
    points:
      - {name: tip, at: [l10, 0]}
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
  - name: q4
    type: revolute
    parent: rod3
    child: rod4
    parent_point: tip
    initial_position: 0.4
  - name: q5
    type: revolute
    parent: rod4
    child: rod5
    parent_point: tip
    initial_position: 0.5
  - name: q6
    type: revolute
    parent: rod5
    child: rod6
    parent_point: tip
    initial_position: 0.6
  - name: q7
    type: revolute
    parent: rod6
    child: rod7
    parent_point: tip
    initial_position: 0.7
  - name: q8
    type: revolute
    parent: rod7
    child: rod8
    parent_point: tip
    initial_position: 0.8
  - name: q9
    type: revolute
    parent: rod8
    child: rod9
    parent_point: tip
    initial_position: 0.9
  - name: q10
    type: revolute
    parent: rod9
    child: rod10
    parent_point: tip
    initial_position: 1.0
outputs:
  - {name: tip_z, kind: position, point: rod10.tip, component: z}
