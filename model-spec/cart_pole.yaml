# Cart-pole: a cart on a horizontal slider with a pendulum hinged to it, pushed by a force input.
# Exercises a prismatic joint with spring and damper, a revolute joint and a force input, in the
# recursive formulation (positions and velocities as intermediates).
name: cart_pole
formulation: recursive
description: A cart on a spring-damped horizontal slider carrying a hinged uniform pole.
gravity: [0.0, -9.81]
parameters:
  - {name: m_cart, value: 2.0, unit: kg}
  - {name: m_pole, value: 0.5, unit: kg}
  - {name: l_pole, value: 0.8, unit: m}
  - {name: k_cart, value: 40.0, unit: N/m, min: 0.0, max: 1000.0, uncertain: true}
  - {name: c_cart, value: 1.5, unit: N s/m}
  - {name: c_pole, value: 0.05, unit: N m s/rad}
inputs:
  - {name: push, kind: force, unit: N, description: "horizontal force on the cart, positive along +x"}
bodies:
  - name: cart
    mass: m_cart
    inertia: 0.05
    points:
      - {name: pivot, at: [0.0, 0.1]}
  - name: pole
    mass: m_pole
    inertia: m_pole*l_pole^2/12
    com: [0, l_pole/2]
    points:
      - {name: tip, at: [0, l_pole]}
joints:
  - name: x_cart
    type: prismatic
    parent: ground
    child: cart
    axis: [1, 0]
    spring: {stiffness: k_cart, rest: 0.0}
    damping: c_cart
    initial_position: 0.1
  - name: phi
    type: revolute
    parent: cart
    child: pole
    parent_point: pivot
    damping: c_pole
    initial_position: 0.3
    initial_velocity: -0.5
loads:
  - {name: push_force, input: push, point: cart.origin, direction: [1, 0]}
outputs:
  - {name: cart_x, kind: coordinate, coordinate: x_cart}
  - {name: tip_ax, kind: acceleration, point: pole.tip, component: x}
  - {name: tip_speed, kind: velocity, point: pole.tip, component: resultant}
