# An ellipsoid dropped tumbling onto a rough floor: a validation model for the ellipsoid-plane
# contact (tests/downstream/tests/spatial_contacts.rs). The floor has no damping, so the normal
# force k d is the gradient of (1/2) k d^2 and T + V + (1/2) k d^2 changes only by the power the
# friction dissipates; its support point, which wanders over the surface as the body turns, is
# also checked against a search over the ellipsoid's surface.
name: tumbling_ellipsoid
description: A tumbling ellipsoid bouncing and sliding on a rough floor without damping.
space: spatial
gravity: [0.0, 0.0, -9.81]
parameters:
  - {name: m_body, value: 2.0, unit: kg, description: mass of the ellipsoid}
  - {name: a_body, value: 0.15, unit: m, description: semi-axis along the body's x}
  - {name: b_body, value: 0.1, unit: m, description: semi-axis along the body's y}
  - {name: c_body, value: 0.05, unit: m, description: semi-axis along the body's z}
  - {name: k_floor, value: 1.0e5, unit: N/m, description: contact stiffness of the floor}
  - {name: mu_floor, value: 0.4, unit: "1", description: friction coefficient against the floor}
ground:
  points:
    - {name: corner, at: [-2.0, -2.0, 0.0]}
    - {name: far_x, at: [2.0, -2.0, 0.0]}
    - {name: far_y, at: [-2.0, 2.0, 0.0]}
bodies:
  - name: body
    mass: m_body
    inertia:   # a solid ellipsoid's: m/5 (b^2 + c^2), ...
      xx: 0.2 * m_body * (b_body^2 + c_body^2)
      yy: 0.2 * m_body * (a_body^2 + c_body^2)
      zz: 0.2 * m_body * (a_body^2 + b_body^2)
joints:
  - name: float
    type: free
    sequence: zyx              # singular at the y angle +-pi/2
    parent: ground
    child: body
    coordinates: [x, y, z, yaw, pitch, roll]
    initial_position: [0.0, 0.0, 0.2, 0.3, 0.4, -0.5]
    initial_velocity: [0.8, -0.4, 0.0, 1.0, -2.0, 3.0]
contacts:
  - name: body_floor
    body: body
    center: [0.0, 0.0, 0.0]
    semi_axes: [a_body, b_body, c_body]
    surface: [ground.corner, ground.far_x, ground.far_y]
    stiffness: k_floor
    damping: 0.0
    friction: mu_floor
outputs:
  - {name: floor_force, kind: force, element: body_floor}
  - {name: floor_friction_power, kind: friction_power, element: body_floor}
  - {name: body_wx, kind: angular_velocity, body: body, component: x, frame: body}
