# Heavy symmetric top on a fixed point: one body on a spherical joint whose Euler angles zxz are
# the textbook's precession, nutation and spin. A validation model: steady precession has a
# closed form (tests/downstream/tests/spatial.rs), and T + V is conserved.
name: heavy_top
description: A symmetric top spinning on a fixed point at the ground origin, under gravity.
space: spatial
gravity: [0.0, 0.0, -9.81]
parameters:
  - {name: m_top, value: 0.5, unit: kg, description: mass of the top}
  - {name: l_top, value: 0.04, unit: m, description: distance from the fixed point to the centre of mass}
  - {name: i_axial, value: 4.0e-4, unit: kg m^2, description: moment about the symmetry axis}
  - {name: i_transverse, value: 2.5e-4, unit: kg m^2, description: moment about a transverse axis through the centre of mass}
bodies:
  - name: top
    mass: m_top
    inertia: {xx: i_transverse, yy: i_transverse, zz: i_axial}
    com: [0, 0, l_top]
    points:
      - {name: tip, at: [0, 0, 0.08]}
joints:
  - name: pivot               # R = Rz(precession) Rx(nutation) Rz(spin); singular at nutation 0 and pi
    type: spherical
    sequence: zxz
    parent: ground
    child: top
    coordinates: [precession, nutation, spin]
    initial_position: [0.0, 0.5, 0.0]
    initial_velocity: [4.0, 0.0, 100.0]
outputs:
  - {name: tip_x, kind: position, point: top.tip, component: x}
  - {name: tip_y, kind: position, point: top.tip, component: y}
  - {name: tip_z, kind: position, point: top.tip, component: z}
  - {name: tip_speed, kind: velocity, point: top.tip, component: resultant}
