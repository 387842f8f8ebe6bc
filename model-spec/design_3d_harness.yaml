# design_3d.yaml with a symmetric restraint: a belt over each shoulder (a four-point harness)
# instead of the three-point belt that crosses the chest. Its only use is the spatial
# formulation's symmetry check (tests/downstream/tests/spatial_occupant.rs): under a frontal
# pulse a mirror-symmetric occupant in a mirror-symmetric restraint must stay in its plane.
# Everything but the restraint is design_3d.yaml's (see its header for the frame, the sources
# and what is approx.). The harness (approx.): one retractor on the midline behind the seat,
# whose actuator body both straps leave; each strap runs up to its D-ring 0.15 m from the
# midline, over its clavicle 0.10 m out, down to the lap at 0.12 m and to its anchor 0.25 m out.
# Each strap has half the three-point belt's stiffness and damping, so that the two together
# restrain the chest about as the one belt does.
name: design_3d_harness
formulation: recursive
space: spatial
description: "The spatial design model with a four-point harness (a belt over each shoulder from one retractor): the symmetric variant for the symmetry check."
gravity: [0.0, 0.0, -9.81]

parameters:
  # design.yaml's masses (facts: Hybrid III 50th approx. segment masses; total 78.2 kg).
  - {name: m_pelvis, value: 16.0, unit: kg, description: "pelvis; the lower torso's 23 kg split 16 + 7 (approx.)"}
  - {name: m_abdomen, value: 7.0, unit: kg, description: lumbar spine and abdomen (approx. split of the lower torso)}
  - {name: m_thorax, value: 17.0, unit: kg, description: upper torso (facts)}
  - {name: m_neck, value: 1.5, unit: kg, description: neck (facts)}
  - {name: m_head, value: 4.5, unit: kg, description: head (facts)}
  - {name: m_arms, value: 8.7, unit: kg, description: "both arms: upper 4 + lower with hands 4.7 (facts)"}
  - {name: m_thighs, value: 12.0, unit: kg, description: both upper legs (facts)}
  - {name: m_shanks, value: 11.0, unit: kg, description: both lower legs with feet (facts)}
  - {name: m_actuator, value: 0.1, unit: kg, description: "belt-actuator body: the paper's negligible mass at the retractor"}
  # Centroidal inertias about the lateral axis y: design.yaml's (approx.).
  - {name: i_pelvis, value: 0.16, unit: kg m^2}
  - {name: i_abdomen, value: 0.04, unit: kg m^2}
  - {name: i_thorax, value: 0.20, unit: kg m^2}
  - {name: i_neck, value: 0.003, unit: kg m^2}
  - {name: i_head, value: 0.022, unit: kg m^2, description: Hybrid III head Iyy is about 0.022 kg m^2}
  - {name: i_arms, value: 0.12, unit: kg m^2}
  - {name: i_thighs, value: 0.19, unit: kg m^2}
  - {name: i_shanks, value: 0.20, unit: kg m^2}
  # About the longitudinal (x) and vertical (z) axes: approx.
  - {name: ixx_pelvis, value: 0.12, unit: kg m^2}
  - {name: izz_pelvis, value: 0.15, unit: kg m^2}
  - {name: ixx_abdomen, value: 0.05, unit: kg m^2}
  - {name: izz_abdomen, value: 0.06, unit: kg m^2}
  - {name: ixx_thorax, value: 0.21, unit: kg m^2}
  - {name: izz_thorax, value: 0.18, unit: kg m^2}
  - {name: ixx_head, value: 0.016, unit: kg m^2, description: Hybrid III head Ixx is about 0.016 kg m^2}
  - {name: izz_head, value: 0.017, unit: kg m^2, description: Hybrid III head Izz is about 0.017 kg m^2}
  - {name: ixx_arms, value: 0.47, unit: kg m^2, description: "0.12 plus both arms' 8.7 kg at 0.20 m from the midline"}
  - {name: izz_arms, value: 0.40, unit: kg m^2}
  - {name: ixx_thighs, value: 0.20, unit: kg m^2, description: "0.10 plus both thighs' 12 kg at 0.09 m from the midline"}
  - {name: izz_thighs, value: 0.29, unit: kg m^2}
  - {name: ixx_shanks, value: 0.29, unit: kg m^2}
  - {name: izz_shanks, value: 0.18, unit: kg m^2}
  # Joint springs (N m/rad) and dampers (N m s/rad): flexion design.yaml's, the rest approx.
  - {name: k_lumbar, value: 400.0, unit: N m/rad, min: 50.0, max: 3000.0, uncertain: true}
  - {name: c_lumbar, value: 10.0, unit: N m s/rad, min: 0.5, max: 100.0, uncertain: true}
  - {name: k_lumbar_lateral, value: 400.0, unit: N m/rad, min: 50.0, max: 3000.0, uncertain: true}
  - {name: k_lumbar_twist, value: 200.0, unit: N m/rad, min: 20.0, max: 2000.0}
  - {name: k_thoracic, value: 800.0, unit: N m/rad, min: 100.0, max: 5000.0, uncertain: true}
  - {name: c_thoracic, value: 15.0, unit: N m s/rad, min: 0.5, max: 150.0}
  - {name: k_neck, value: 60.0, unit: N m/rad, min: 5.0, max: 500.0, uncertain: true}
  - {name: c_neck, value: 1.5, unit: N m s/rad, min: 0.05, max: 20.0}
  - {name: k_neck_lateral, value: 60.0, unit: N m/rad, min: 5.0, max: 500.0, uncertain: true}
  - {name: k_neck_twist, value: 30.0, unit: N m/rad, min: 3.0, max: 300.0}
  - {name: k_head, value: 20.0, unit: N m/rad, min: 2.0, max: 200.0}
  - {name: c_head, value: 0.5, unit: N m s/rad, min: 0.01, max: 10.0}
  - {name: k_shoulder, value: 30.0, unit: N m/rad, min: 1.0, max: 500.0}
  - {name: c_shoulder, value: 2.0, unit: N m s/rad, min: 0.05, max: 50.0}
  - {name: k_hip, value: 20.0, unit: N m/rad, min: 1.0, max: 500.0}
  - {name: c_hip, value: 30.0, unit: N m s/rad, min: 0.05, max: 50.0}
  - {name: k_knee, value: 20.0, unit: N m/rad, min: 1.0, max: 500.0}
  - {name: c_knee, value: 2.0, unit: N m s/rad, min: 0.05, max: 50.0}
  # Kelvin contacts and belt: design.yaml's.
  - {name: k_seat, value: 7.5e4, unit: N/m, min: 2.0e4, max: 3.0e5, uncertain: true}
  - {name: c_seat, value: 1.5e3, unit: N s/m, min: 100.0, max: 5.0e3}
  - {name: k_back, value: 5.0e4, unit: N/m, min: 1.0e4, max: 3.0e5}
  - {name: c_back, value: 1.0e3, unit: N s/m, min: 100.0, max: 5.0e3}
  - {name: mu_seat, value: 0.4, unit: "1", min: 0.0, max: 1.0}
  - {name: k_floor, value: 2.0e5, unit: N/m, min: 5.0e4, max: 1.0e6}
  - {name: c_floor, value: 2.0e3, unit: N s/m, min: 100.0, max: 1.0e4}
  - {name: k_bolster, value: 3.0e5, unit: N/m, min: 5.0e4, max: 1.0e6, uncertain: true}
  - {name: c_bolster, value: 3.0e3, unit: N s/m, min: 100.0, max: 1.0e4}
  - {name: beta_dring, value: 0.2, unit: "1", min: 0.0, max: 0.5, uncertain: true}
  - {name: k_strap, value: 7.5e4, unit: N/m, min: 2.5e4, max: 2.5e5, description: "each strap: half of k_belt"}
  - {name: c_strap, value: 250.0, unit: N s/m, min: 5.0, max: 2.5e3, description: "each strap: half of c_belt"}
  # The crash pulse's direction: 0 is frontal, positive throws the occupant to the left (towards
  # the D-ring, a near-side oblique impact for this driver), negative to the right (far side).
  - {name: pulse_angle, value: 0.0, unit: rad, min: -0.6, max: 0.6, description: "direction of the crash pulse from the x axis towards y: the occupant is thrown along (cos, sin, 0) of it"}

inputs:
  - {name: u, kind: force, unit: N}
  - {name: w, kind: field, unit: m/s^2}

field: {input: w, direction: [cos(pulse_angle), sin(pulse_angle), 0.0]}

ground:
  points:
    - {name: retractor, at: [-0.32, 0.0, 0.05]}
    - {name: dring_left, at: [-0.32, 0.15, 0.72]}
    - {name: dring_right, at: [-0.32, -0.15, 0.72]}
    - {name: anchor_left, at: [-0.10, 0.25, -0.10]}
    - {name: anchor_right, at: [-0.10, -0.25, -0.10]}
    # Patches: a corner and the ends of two edges; the free side is along the first edge's
    # cross product with the second.
    - {name: cushion_rear_right, at: [-0.40, -0.30, -0.10]}
    - {name: cushion_front_right, at: [0.35, -0.30, -0.10]}
    - {name: cushion_rear_left, at: [-0.40, 0.30, -0.10]}
    - {name: back_bottom_right, at: [-0.15, -0.30, -0.08]}
    - {name: back_bottom_left, at: [-0.15, 0.30, -0.08]}
    - {name: back_top_right, at: [-0.424, -0.30, 0.672]}
    - {name: floor_rear_right, at: [0.20, -0.30, -0.38]}
    - {name: floor_front_right, at: [0.90, -0.30, -0.38]}
    - {name: floor_rear_left, at: [0.20, 0.30, -0.38]}
    - {name: toeboard_low_right, at: [0.72, -0.30, -0.38]}
    - {name: toeboard_low_left, at: [0.72, 0.30, -0.38]}
    - {name: toeboard_high_right, at: [0.94, -0.30, -0.04]}
    - {name: bolster_low_right, at: [0.56, -0.30, -0.10]}
    - {name: bolster_high_right, at: [0.58, -0.30, 0.25]}
    - {name: bolster_low_left, at: [0.56, 0.30, -0.10]}

bodies:
  - name: pelvis
    mass: m_pelvis
    inertia: {xx: ixx_pelvis, yy: i_pelvis, zz: izz_pelvis}
    com: [-0.03, 0.0, 0.05]
    points:
      - {name: lumbar, at: [-0.08, 0.0, 0.12]}
      - {name: lap_right, at: [0.08, -0.12, 0.05]}
      - {name: lap_left, at: [0.08, 0.12, 0.05]}
      - {name: buttock, at: [-0.04, 0.0, -0.01]}
  - name: abdomen
    mass: m_abdomen
    inertia: {xx: ixx_abdomen, yy: i_abdomen, zz: izz_abdomen}
    com: [-0.02, 0.0, 0.08]
    points:
      - {name: top, at: [-0.05, 0.0, 0.15]}
  - name: thorax
    mass: m_thorax
    inertia: {xx: ixx_thorax, yy: i_thorax, zz: izz_thorax}
    com: [0.02, 0.0, 0.13]
    points:
      - {name: accelerometer, at: [0.02, 0.0, 0.13]}
      - {name: t1, at: [-0.09, 0.0, 0.28]}
      - {name: shoulder, at: [-0.06, 0.0, 0.24]}
      - {name: back, at: [-0.08, 0.0, 0.12]}
      - {name: clavicle_left, at: [0.0, 0.10, 0.25]}
      - {name: clavicle_right, at: [0.0, -0.10, 0.25]}
      - {name: chest_left, at: [0.17, 0.08, 0.08]}
      - {name: chest_right, at: [0.17, -0.08, 0.08]}
  - name: neck
    mass: m_neck
    inertia: {xx: i_neck, yy: i_neck, zz: i_neck}
    com: [0.01, 0.0, 0.055]
    points:
      - {name: top, at: [0.02, 0.0, 0.11]}
  - name: head
    mass: m_head
    inertia: {xx: ixx_head, yy: i_head, zz: izz_head}
    com: [0.03, 0.0, 0.06]
  - name: arms
    mass: m_arms
    inertia: {xx: ixx_arms, yy: i_arms, zz: izz_arms}
    com: [0.12, 0.0, -0.18]
  - name: thighs
    mass: m_thighs
    inertia: {xx: ixx_thighs, yy: i_thighs, zz: izz_thighs}
    com: [0.20, 0.0, 0.02]
    points:
      - {name: knee, at: [0.43, 0.0, 0.06]}
      - {name: kneecap, at: [0.46, 0.0, 0.07]}
      - {name: seat, at: [0.20, 0.0, -0.03]}
  - name: shanks
    mass: m_shanks
    inertia: {xx: ixx_shanks, yy: i_shanks, zz: izz_shanks}
    com: [0.07, 0.0, -0.22]
    points:
      - {name: heel, at: [0.12, 0.0, -0.40]}
      - {name: toe, at: [0.27, 0.0, -0.40]}
  - name: actuator
    mass: m_actuator
    inertia: {xx: 1.0e-5, yy: 1.0e-5, zz: 1.0e-5}
    points:
      - {name: belt, at: [0.0, 0.0, 0.0]}

joints:
  - name: pelvis_free
    type: free
    sequence: yxz
    parent: ground
    child: pelvis
    coordinates: [x_pelvis, y_pelvis, z_pelvis, pitch_pelvis, roll_pelvis, yaw_pelvis]
    # design.yaml's ranges for x, z and pitch; laterally within the cushion's half-width less
    # the pelvis's (approx.), rolled and turned at most 30 deg (approx.).
    ranges:
      x_pelvis: [-0.15, 0.30]
      y_pelvis: [-0.15, 0.15]
      z_pelvis: [-0.15, 0.20]
      pitch_pelvis: [-0.7, 0.7]
      roll_pelvis: [-0.52, 0.52]
      yaw_pelvis: [-0.52, 0.52]
  - name: lumbar
    type: spherical
    sequence: yxz
    parent: pelvis
    child: abdomen
    parent_point: lumbar
    coordinates: [lumbar_flexion, lumbar_bending, lumbar_twist]
    spring: {stiffness: [k_lumbar, k_lumbar_lateral, k_lumbar_twist]}
    damping: [c_lumbar, c_lumbar, c_lumbar]
    # design.yaml's flexion range; approx.: lateral bending 30 deg and twist 45 deg (clinical
    # norms), plus 10 deg.
    ranges:
      lumbar_flexion: [-0.6, 1.2]
      lumbar_bending: [-0.7, 0.7]
      lumbar_twist: [-0.96, 0.96]
  - name: thoracic
    type: revolute
    axis: [0.0, 1.0, 0.0]
    parent: abdomen
    child: thorax
    parent_point: top
    spring: {stiffness: k_thoracic}
    damping: c_thoracic
    range: [-0.61, 0.96]
  - name: neck_base
    type: spherical
    sequence: yxz
    parent: thorax
    child: neck
    parent_point: t1
    coordinates: [neck_flexion, neck_bending, neck_twist]
    spring: {stiffness: [k_neck, k_neck_lateral, k_neck_twist]}
    damping: [c_neck, c_neck, c_neck]
    # design.yaml's flexion range; approx.: lateral bending 45 deg and twist 80 deg (clinical
    # norms), plus 15 deg.
    ranges:
      neck_flexion: [-1.31, 1.05]
      neck_bending: [-1.05, 1.05]
      neck_twist: [-1.66, 1.66]
  - name: head_nod
    type: revolute
    axis: [0.0, 1.0, 0.0]
    parent: neck
    child: head
    parent_point: top
    spring: {stiffness: k_head}
    damping: c_head
    range: [-0.61, 0.61]
  - name: shoulder
    type: revolute
    axis: [0.0, 1.0, 0.0]
    parent: thorax
    child: arms
    parent_point: shoulder
    spring: {stiffness: k_shoulder}
    damping: c_shoulder
    range: [-2.82, 1.9]
  - name: hip
    type: revolute
    axis: [0.0, 1.0, 0.0]
    parent: pelvis
    child: thighs
    spring: {stiffness: k_hip}
    damping: c_hip
    range: [-0.79, 2.2]
  - name: knee
    type: revolute
    axis: [0.0, 1.0, 0.0]
    parent: thighs
    child: shanks
    parent_point: knee
    spring: {stiffness: k_knee}
    damping: c_knee
    range: [-1.92, 0.87]
  - name: retractor
    type: prismatic
    parent: ground
    child: actuator
    parent_point: retractor
    axis: [0.0, 0.0, 1.0]
    coordinates: [belt_payout]

contacts:
  - {name: seat_pelvis, body: pelvis, center: buttock, semi_axes: [0.09, 0.15, 0.09], surface: [ground.cushion_rear_right, ground.cushion_front_right, ground.cushion_rear_left], stiffness: k_seat, damping: c_seat, friction: mu_seat}
  - {name: seat_thighs, body: thighs, center: seat, semi_axes: [0.07, 0.16, 0.07], surface: [ground.cushion_rear_right, ground.cushion_front_right, ground.cushion_rear_left], stiffness: k_seat, damping: c_seat, friction: mu_seat}
  - {name: seat_back, body: thorax, center: back, semi_axes: [0.10, 0.17, 0.10], surface: [ground.back_bottom_right, ground.back_bottom_left, ground.back_top_right], stiffness: k_back, damping: c_back, friction: mu_seat}
  - {name: knee_bolster, body: thighs, center: kneecap, semi_axes: [0.05, 0.15, 0.05], surface: [ground.bolster_low_right, ground.bolster_high_right, ground.bolster_low_left], stiffness: k_bolster, damping: c_bolster}
  - {name: floor_heel, body: shanks, center: heel, semi_axes: [0.04, 0.15, 0.04], surface: [ground.floor_rear_right, ground.floor_front_right, ground.floor_rear_left], stiffness: k_floor, damping: c_floor}
  - {name: toeboard, body: shanks, center: toe, semi_axes: [0.04, 0.15, 0.04], surface: [ground.toeboard_low_right, ground.toeboard_high_right, ground.toeboard_low_left], stiffness: k_floor, damping: c_floor}

loads:
  - {name: belt_actuator, input: u, point: actuator.belt, direction: [0.0, 0.0, -1.0]}

belts:
  - name: strap_left
    path:
      - {point: actuator.belt}
      - {point: ground.dring_left, friction: beta_dring}
      - {point: thorax.clavicle_left}
      - {point: thorax.chest_left}
      - {point: pelvis.lap_left}
      - {point: ground.anchor_left}
    stiffness: k_strap
    damping: c_strap
    slip_velocity: 0.01
  - name: strap_right
    path:
      - {point: actuator.belt}
      - {point: ground.dring_right, friction: beta_dring}
      - {point: thorax.clavicle_right}
      - {point: thorax.chest_right}
      - {point: pelvis.lap_right}
      - {point: ground.anchor_right}
    stiffness: k_strap
    damping: c_strap
    slip_velocity: 0.01

outputs:
  - {name: a_chest, kind: acceleration, point: thorax.accelerometer, component: resultant}
  - {name: a_chest_x, kind: acceleration, point: thorax.accelerometer, component: x}
  - {name: a_chest_y, kind: acceleration, point: thorax.accelerometer, component: y}
  - {name: a_chest_z, kind: acceleration, point: thorax.accelerometer, component: z}
  - {name: x_belt, kind: coordinate, coordinate: belt_payout}
  - {name: F_retractor_left, kind: force, element: strap_left, span: 0}
  - {name: F_retractor_right, kind: force, element: strap_right, span: 0}
  - {name: F_strap_left, kind: force, element: strap_left, span: 1}
  - {name: F_strap_right, kind: force, element: strap_right, span: 1}
  - {name: chest_x, kind: position, point: thorax.accelerometer, component: x}
  - {name: chest_y, kind: position, point: thorax.accelerometer, component: y}
  - {name: head_y, kind: position, point: head.com, component: y}
  - {name: pelvis_z, kind: position, point: pelvis.origin, component: z}
  - {name: F_knee, kind: force, element: knee_bolster}
  - {name: F_seat, kind: force, element: seat_pelvis}
  - {name: F_seat_thighs, kind: force, element: seat_thighs}
  - {name: F_back, kind: force, element: seat_back}
  - {name: F_heel, kind: force, element: floor_heel}
  - {name: F_toe, kind: force, element: toeboard}
  - {name: a_head_x, kind: acceleration, point: head.com, component: x}
  - {name: a_head_z, kind: acceleration, point: head.com, component: z}
  - {name: a_pelvis_x, kind: acceleration, point: pelvis.com, component: x}
  - {name: a_pelvis_z, kind: acceleration, point: pelvis.com, component: z}
  - {name: head_roll, kind: angle, body: head, component: x, sequence: yxz}
  - {name: torso_twist, kind: angle, body: thorax, component: z, sequence: yxz}
  - {name: P_friction_left, kind: friction_power, element: strap_left}
  - {name: P_friction_right, kind: friction_power, element: strap_right}
  - {name: P_seat_friction, kind: friction_power, element: seat_pelvis}

roles:
  belt_force: u
  crash_pulse: w
  belt_payout: belt_payout
  belt_displacement: x_belt
  chest_acceleration: a_chest_x
  chest_vertical_acceleration: a_chest_z
  chest_lateral_acceleration: a_chest_y
  chest_resultant: a_chest
  chest_position: chest_x
  pelvis_height: pelvis_z
  head_acceleration: a_head_x
  head_vertical_acceleration: a_head_z
  pelvis_acceleration: a_pelvis_x
  pelvis_vertical_acceleration: a_pelvis_z
  head_lateral_position: head_y
  pulse_angle: pulse_angle
  seat_forces: [F_seat, F_seat_thighs]
  occupant: [pelvis, abdomen, thorax, neck, head, arms, thighs, shanks]
