# Kelvin contacts: a free-floating block with an elliptical foot and a round nose, dropped onto
# a floor and sliding into a tilted wall. Exercises the planar joint and both contact shapes, in
# the recursive formulation (positions and velocities as intermediates).
name: contact_block
formulation: recursive
description: A floating block with an elliptical foot and a circular nose meeting a floor and a wall.
gravity: [0.0, -9.81]
parameters:
  - {name: m, value: 3.0, unit: kg}
  - {name: k_floor, value: 5.0e4, unit: N/m}
  - {name: c_floor, value: 150.0, unit: N s/m}
  - {name: k_wall, value: 2.0e4, unit: N/m}
  - {name: c_wall, value: 80.0, unit: N s/m}
ground:
  points:
    - {name: floor_a, at: [-2.0, 0.0]}
    - {name: floor_b, at: [2.0, 0.0]}
    - {name: wall_a, at: [1.0, 1.5]}   # the surface runs bottom to top: its free side (left) faces -x
    - {name: wall_b, at: [0.8, 0.0]}
bodies:
  - name: block
    mass: m
    inertia: 0.04
    points:
      - {name: foot, at: [0.0, -0.1]}
      - {name: nose, at: [0.2, 0.05]}
joints:
  - name: free
    type: planar
    parent: ground
    child: block
    coordinates: [x, z, pitch]
    initial_position: [0.0, 0.25, 0.1]
    initial_velocity: [1.5, 0.0, 0.5]
contacts:
  - name: foot_floor
    body: block
    center: foot
    semi_axes: [0.12, 0.06]
    angle: 0.2
    surface: [ground.floor_a, ground.floor_b]
    stiffness: k_floor
    damping: c_floor
  - name: nose_wall
    body: block
    center: nose
    radius: 0.05
    surface: [ground.wall_b, ground.wall_a]
    stiffness: k_wall
    damping: c_wall
outputs:
  - {name: floor_force, kind: force, element: foot_floor}
  - {name: wall_force, kind: force, element: nose_wall}
  - {name: block_az, kind: acceleration, point: block.origin, component: z}
