# A model built to test the sensitivity analysis: a driven cart on a stiff spring, and a second
# cart tied to it by a spring a hundred thousand times softer. The first cart's motion depends on
# its own spring and hardly at all on the tie or the second cart, which the analysis must show.
name: sensitivity_probe
description: Driven cart on a stiff spring with a second cart on a negligible tie.
gravity: [0.0, -9.81]
parameters:
  - {name: m_driven, value: 1.0, unit: kg}
  - {name: m_tied, value: 1.0, unit: kg}
  - {name: k_driven, value: 100.0, unit: N/m}
  - {name: c_driven, value: 2.0, unit: N s/m}
  - {name: k_tie, value: 1.0e-3, unit: N/m}
inputs:
  - {name: push, kind: force, unit: N, description: "force on the driven cart, positive along +x"}
ground:
  points:
    - {name: rail, at: [0.0, 0.0]}
bodies:
  - {name: driven, mass: m_driven, inertia: 0.01}
  - {name: tied, mass: m_tied, inertia: 0.01}
joints:
  - {name: x_driven, type: prismatic, parent: ground, child: driven, axis: [1, 0], spring: {stiffness: k_driven}, damping: c_driven}
  - {name: x_tied, type: prismatic, parent: ground, child: tied, parent_point: [1.0, 0.0], axis: [1, 0]}
springs:
  - {name: tie, from: driven.origin, to: tied.origin, stiffness: k_tie}
loads:
  - {name: push_force, input: push, point: driven.origin, direction: [1, 0]}
outputs:
  - {name: a_driven, kind: acceleration, point: driven.origin, component: x}
  - {name: x_driven_out, kind: coordinate, coordinate: x_driven}
