# A belt over a fixed pulley with capstan friction: a driven actuator slider pulls an elastic
# belt span to the pulley, from where an inextensible span runs through a frictionless guide on
# a swinging arm down to a hanging mass.
name: belt_pulley
description: An actuator pulls a belt over a friction pulley and a guide to lift a hanging mass.
gravity: [0.0, -9.81]
parameters:
  - {name: m_act, value: 0.2, unit: kg, description: actuator mass}
  - {name: m_load, value: 5.0, unit: kg}
  - {name: k_belt, value: 2.0e4, unit: N/m}
  - {name: c_belt, value: 50.0, unit: N s/m}
  - {name: beta, value: 0.2, unit: "1", min: 0.0, max: 1.0, uncertain: true}
ground:
  points:
    - {name: pulley, at: [0.0, 1.0]}
bodies:
  - name: actuator
    mass: m_act
    inertia: 1.0e-4
    points:
      - {name: end, at: [0.0, 0.0]}
  - name: arm
    mass: 0.5
    inertia: 0.01
    com: [0.15, 0]
    points:
      - {name: guide, at: [0.3, 0.0]}
  - name: load
    mass: m_load
    inertia: 0.01
    points:
      - {name: hook, at: [0.0, 0.0]}
joints:
  - name: x_act
    type: prismatic
    parent: ground
    child: actuator
    axis: [-1, 0]
    parent_point: [-0.3, 1.0]
    damping: 5.0
  - name: swing
    type: revolute
    parent: ground
    child: arm
    parent_point: [0.05, 1.0]
    spring: {stiffness: 50.0, rest: -1.3}
    damping: 0.5
    initial_position: -1.3
  - name: z_load
    type: prismatic
    parent: ground
    child: load
    axis: [0, 1]
    parent_point: [0.45, 0.0]
    initial_position: 0.2
inputs:
  - {name: pull, kind: force, unit: N}
loads:
  - {name: actuator_force, input: pull, point: actuator.end, direction: [-1, 0]}
belts:
  - name: belt
    path:
      - {point: actuator.end}
      - {point: ground.pulley, friction: beta}
      - {point: arm.guide}
      - {point: load.hook}
    stiffness: k_belt
    damping: c_belt
    rest_length: 1.6
    slip_velocity: 1.0e-3
outputs:
  - {name: x_belt, kind: coordinate, coordinate: x_act}
  - {name: tension_elastic, kind: force, element: belt, span: 0}
  - {name: tension_load, kind: force, element: belt, span: 1}
  - {name: friction_power, kind: friction_power, element: belt}
