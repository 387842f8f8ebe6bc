# A head on a spherical neck joint with a rotational spring and damper on each of its three
# angles (yaw, pitch, roll): the joint springs per coordinate of a multi-coordinate joint that a
# spatial occupant's neck and spine need. A validation model (tests/downstream/tests/
# joint_springs.rs): upright and at rest, each angle is a damped oscillator, and the state
# Jacobian's eigenvalues are the closed form's roots of I s^2 + c s + k - m g l (pitch and roll,
# the head's weight at its centre's height l above the joint softening them) and I s^2 + c s + k
# (yaw), with I the moments about the joint. Its angle outputs (the body-fixed x-y-z and y-x-z
# angles and the single rotation's angle) are checked against the joint's z-y-x angles
# (tests/downstream/tests/body_angles.rs).
name: neck_bushing
description: A head on a spherical neck joint with a spring and damper on each angle.
space: spatial
gravity: [0.0, 0.0, -9.81]
parameters:
  - {name: m_head, value: 4.5, unit: kg, description: mass of the head}
  - {name: l_head, value: 0.1, unit: m, description: height of the head's centre of mass above the neck joint}
  - {name: k_yaw, value: 20.0, unit: N m/rad, description: stiffness of the neck in yaw}
  - {name: k_pitch, value: 30.0, unit: N m/rad, description: stiffness of the neck in pitch}
  - {name: k_roll, value: 25.0, unit: N m/rad, description: stiffness of the neck in roll}
  - {name: c_yaw, value: 0.5, unit: N m s/rad, description: damping of the neck in yaw}
  - {name: c_pitch, value: 0.6, unit: N m s/rad, description: damping of the neck in pitch}
  - {name: c_roll, value: 0.4, unit: N m s/rad, description: damping of the neck in roll}
bodies:
  - name: head
    mass: m_head
    inertia: {xx: 0.022, yy: 0.024, zz: 0.016}
    com: [0.0, 0.0, l_head]
joints:
  - name: neck
    type: spherical
    sequence: zyx            # yaw, pitch, roll; singular at pitch +-pi/2
    parent: ground
    child: head
    coordinates: [yaw, pitch, roll]
    spring: {stiffness: [k_yaw, k_pitch, k_roll], rest: [0.0, 0.0, 0.0]}
    damping: [c_yaw, c_pitch, c_roll]
    initial_position: [0.2, -0.1, 0.15]
outputs:
  - {name: head_wx, kind: angular_velocity, body: head, component: x, frame: body}
  - {name: head_roll, kind: angle, body: head, component: x, sequence: xyz}
  - {name: head_pitch, kind: angle, body: head, component: y, sequence: xyz}
  - {name: head_yaw, kind: angle, body: head, component: z, sequence: xyz}
  - {name: head_flexion, kind: angle, body: head, component: y, sequence: yxz}
  - {name: head_bending, kind: angle, body: head, component: x, sequence: yxz}
  - {name: head_twist, kind: angle, body: head, component: z, sequence: yxz}
  - {name: head_rotation, kind: angle, body: head, component: resultant}
