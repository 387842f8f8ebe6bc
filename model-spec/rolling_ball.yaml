# A ball launched across a floor with side spin: friction at the contact point turns sliding
# into rolling, the 3D counterpart of rolling_disc. A validation model for spatial contacts
# (tests/downstream/tests/spatial_contacts.rs): Coulomb friction decelerates the slip at a
# constant 7/2 mu g along its first direction, so the ball rolls from t_s = 2 |v_s0| / (7 mu g)
# on, at v = 5/7 v0 + 2/7 r (omega0 x n) (the angular momentum about the contact point is
# conserved); the spin about the vertical meets no torque and stays; the kinetic energy lost
# is the friction's dissipated power integrated. The ball starts at its static penetration
# m g / k, so the normal force carries its weight from the start and nothing bounces.
name: rolling_ball
description: A sphere launched sliding and spinning on a floor until it rolls.
space: spatial
gravity: [0.0, 0.0, -9.81]
parameters:
  - {name: m_ball, value: 1.0, unit: kg, description: mass of the ball}
  - {name: r_ball, value: 0.1, unit: m, description: radius of the ball}
  - {name: k_floor, value: 1.0e6, unit: N/m, description: contact stiffness of the floor}
  - {name: c_floor, value: 200.0, unit: N s/m, description: contact damping of the floor (10 % of critical)}
  - {name: mu_floor, value: 0.3, unit: "1", description: friction coefficient between ball and floor}
ground:
  points:
    - {name: corner, at: [-1.0, -2.0, 0.0]}
    - {name: far_x, at: [5.0, -2.0, 0.0]}     # the patch's edges run along x and y: its free side is +z
    - {name: far_y, at: [-1.0, 2.0, 0.0]}
bodies:
  - name: ball
    mass: m_ball
    inertia: {xx: 0.4 * m_ball * r_ball^2, yy: 0.4 * m_ball * r_ball^2, zz: 0.4 * m_ball * r_ball^2}
joints:
  - name: float
    type: free
    sequence: yxz              # rolling along x turns the first angle; singular at x-angle +-pi/2
    parent: ground
    child: ball
    coordinates: [x, y, z, roll, tilt, yaw]
    initial_position: [0.0, 0.0, 0.09999019, 0.0, 0.0, 0.0]
    initial_velocity: [2.0, 0.0, 0.0, 0.0, 5.0, 3.0]
contacts:
  - name: ball_floor
    body: ball
    center: [0.0, 0.0, 0.0]
    radius: r_ball
    surface: [ground.corner, ground.far_x, ground.far_y]
    stiffness: k_floor
    damping: c_floor
    friction: mu_floor
outputs:
  - {name: ball_vx, kind: velocity, point: ball.com, component: x}
  - {name: ball_vy, kind: velocity, point: ball.com, component: y}
  - {name: ball_vz, kind: velocity, point: ball.com, component: z}
  - {name: ball_wx, kind: angular_velocity, body: ball, component: x}
  - {name: ball_wy, kind: angular_velocity, body: ball, component: y}
  - {name: ball_wz, kind: angular_velocity, body: ball, component: z}
  - {name: ball_spin, kind: angular_velocity, body: ball, component: resultant, frame: body}
  - {name: floor_force, kind: force, element: ball_floor}
  - {name: floor_friction_power, kind: friction_power, element: ball_floor}
