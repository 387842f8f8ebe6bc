# The tennis-racket theorem (Dzhanibekov effect): a free rigid body with three distinct principal
# moments, no gravity, spun about its intermediate axis (body y) with a small rate about the
# other two. The spin is unstable: every second or so the body flips over, the body-axes rate
# about y reversing its sign, while T and the angular momentum in ground axes stay constant.
# The body is a solid box (a book rather than a racket). The angular momentum starts along
# ground z with the body's y axis (nutation pi/2); during a flip the body's z axis (the largest
# moment) comes within 27 degrees of it (over 3 s the nutation stays between 0.47 and 1.57 rad),
# clear of the zxz sequence's singular nutations 0 and pi. A real racket is close to a flat
# plate, I3 = I1 + I2, whose z axis would come within 6 degrees. A validation model:
# tests/downstream/tests/spatial.rs checks the flip and the conservation of T and of R I omega,
# reading R and omega from the outputs (the points one metre along each body axis and their
# velocities in body axes).
name: tennis_racket
description: A free box spun about its intermediate axis, flipping over periodically.
space: spatial
formulation: recursive
gravity: [0.0, 0.0, 0.0]
parameters:
  - {name: m_box, value: 0.5, unit: kg, description: mass of the box}
  - {name: a_box, value: 0.3, unit: m, description: length of the box along body x}
  - {name: b_box, value: 0.2, unit: m, description: width of the box along body y}
  - {name: c_box, value: 0.05, unit: m, description: thickness of the box along body z}
bodies:
  - name: block
    mass: m_box
    inertia: {xx: m_box*(b_box^2+c_box^2)/12, yy: m_box*(a_box^2+c_box^2)/12, zz: m_box*(a_box^2+b_box^2)/12}
    com: [0, 0, 0]
    points:
      - {name: ex, at: [1, 0, 0]}
      - {name: ey, at: [0, 1, 0]}
      - {name: ez, at: [0, 0, 1]}
joints:
  - name: float               # R = Rz(precession) Rx(nutation) Rz(spin); singular at nutation 0 and pi
    type: free
    sequence: zxz
    parent: ground
    child: block
    coordinates: [block_x, block_y, block_z, precession, nutation, spin]
    # Body y along ground z; omega in body axes (0.1, 10, 0.1) rad/s is (nutation', precession',
    # spin') at nutation pi/2 and spin 0.
    initial_position: [0, 0, 0, 0, 1.5707963267948966, 0]
    initial_velocity: [0, 0, 0, 10, 0.1, 0.1]
outputs:
  - {name: com_x, kind: position, point: block.com, component: x}
  - {name: com_y, kind: position, point: block.com, component: y}
  - {name: com_z, kind: position, point: block.com, component: z}
  - {name: ex_x, kind: position, point: block.ex, component: x}
  - {name: ex_y, kind: position, point: block.ex, component: y}
  - {name: ex_z, kind: position, point: block.ex, component: z}
  - {name: ey_x, kind: position, point: block.ey, component: x}
  - {name: ey_y, kind: position, point: block.ey, component: y}
  - {name: ey_z, kind: position, point: block.ey, component: z}
  - {name: ez_x, kind: position, point: block.ez, component: x}
  - {name: ez_y, kind: position, point: block.ez, component: y}
  - {name: ez_z, kind: position, point: block.ez, component: z}
  - {name: com_v_body_x, kind: velocity, point: block.com, component: x, frame: body}
  - {name: com_v_body_y, kind: velocity, point: block.com, component: y, frame: body}
  - {name: com_v_body_z, kind: velocity, point: block.com, component: z, frame: body}
  - {name: ex_v_body_y, kind: velocity, point: block.ex, component: y, frame: body}
  - {name: ey_v_body_z, kind: velocity, point: block.ey, component: z, frame: body}
  - {name: ez_v_body_x, kind: velocity, point: block.ez, component: x, frame: body}
