# Planar double pendulum: two uniform rods hinged at the ends, swinging under gravity.
# A validation model: its mass matrix and Coriolis/gravity terms have a textbook closed form.
name: double_pendulum
description: Two uniform rods in series, hinged to ground at the top, under gravity.
gravity: [0.0, -9.81]
parameters:
  - {name: m1, value: 1.0, unit: kg, description: mass of rod 1}
  - {name: m2, value: 0.8, unit: kg, description: mass of rod 2}
  - {name: l1, value: 1.0, unit: m, description: length of rod 1}
  - {name: l2, value: 0.7, unit: m, description: length of rod 2}
bodies:
  - name: rod1
    mass: m1
    inertia: m1*l1^2/12      # uniform rod about its centre
    com: [l1/2, 0]
    points:
      - {name: tip, at: [l1, 0]}
  - name: rod2
    mass: m2
    inertia: m2*l2^2/12
    com: [l2/2, 0]
    points:
      - {name: tip, at: [l2, 0]}
joints:
  - name: theta1              # angle of rod 1 from the ground x axis, counterclockwise
    type: revolute
    parent: ground
    child: rod1
    initial_position: -0.5
  - name: theta2              # angle of rod 2 relative to rod 1
    type: revolute
    parent: rod1
    child: rod2
    parent_point: tip
    initial_position: 0.8
outputs:
  - {name: tip_ax, kind: acceleration, point: rod2.tip, component: x}
  - {name: tip_a, kind: acceleration, point: rod2.tip, component: resultant}
  - {name: tip_z, kind: position, point: rod2.tip, component: z}
  - {name: elbow, kind: coordinate, coordinate: theta2}
  - {name: rod2_angle, kind: angle, body: rod2}
