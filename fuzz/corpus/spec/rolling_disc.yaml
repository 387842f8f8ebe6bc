# Coulomb friction at a contact: a uniform disc launched sliding without spin along a floor
# slows and spins up until it rolls, at 2/3 of its launch speed whatever the friction
# coefficient (I = m r^2 / 2); while it slides it decelerates at mu g.
name: rolling_disc
description: A disc sliding on a floor with contact friction until it rolls.
gravity: [0.0, -9.81]
parameters:
  - {name: m, value: 2.0, unit: kg}
  - {name: k_floor, value: 1.0e6, unit: N/m}
  - {name: c_floor, value: 2.0e3, unit: N s/m}
  - {name: mu, value: 0.5, unit: "1", min: 0.0, max: 2.0}
ground:
  points:
    - {name: floor_a, at: [-5.0, 0.0]}
    - {name: floor_b, at: [50.0, 0.0]}
bodies:
  - name: disc
    mass: m
    inertia: 0.01   # m r^2 / 2 with r = 0.1 m
    points:
      - {name: hub, at: [0.0, 0.0]}
joints:
  - name: free
    type: planar
    parent: ground
    child: disc
    coordinates: [x, z, spin]
    initial_position: [0.0, 0.09998, 0.0]
    initial_velocity: [3.0, 0.0, 0.0]
contacts:
  - name: disc_floor
    body: disc
    center: hub
    radius: 0.1
    surface: [ground.floor_a, ground.floor_b]
    stiffness: k_floor
    damping: c_floor
    friction: mu
    friction_velocity: 1.0e-3
outputs:
  - {name: normal_force, kind: force, element: disc_floor}
  - {name: friction_power, kind: friction_power, element: disc_floor}
  - {name: hub_vx, kind: velocity, point: disc.hub, component: x}
