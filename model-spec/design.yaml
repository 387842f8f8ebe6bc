# The design model of van der Laan et al. (ACC 2007), section III-B: a seated 50th percentile
# Hybrid III-like occupant in its symmetry plane, 8 bodies (arms and legs lumped), a belt-actuator
# body, 11 coordinates, hinges with linear springs and dampers, Kelvin contacts with the
# interior, a three-point belt with compliance only between retractor and D-ring and capstan
# friction at the D-ring and the buckle, the belt force u at the retractor and the crash pulse w
# as an acceleration field.
#
# Frame: the vehicle (ground), x forward, z up, origin at the initial H-point (hip joint).
# Every body frame has its origin at the joint to its parent and is aligned with ground in the
# seated posture, so all hinge angles are 0 in that posture and body points below are the
# seated offsets from the joint (m). Sources: ../shared/reference/occupant-and-crash-facts.md
# ("facts"); "approx." marks engineering values no source confirms, chosen as starting points
# and flagged uncertain for identification (issue: multi-fidelity fitting).
name: design
formulation: recursive
description: Seated 50th percentile occupant, three-point belt with force actuator, frontal crash (van der Laan et al. 2007).
gravity: [0.0, -9.81]

parameters:
  # Segment masses (facts: Hybrid III 50th approx. segment masses; total 78.2 kg).
  - {name: m_pelvis, value: 16.0, unit: kg, description: "pelvis; the lower torso's 23 kg split 16 + 7 (approx.)"}
  - {name: m_abdomen, value: 7.0, unit: kg, description: lumbar spine and abdomen (approx. split of the lower torso)}
  - {name: m_thorax, value: 17.0, unit: kg, description: upper torso (facts)}
  - {name: m_neck, value: 1.5, unit: kg, description: neck (facts)}
  - {name: m_head, value: 4.5, unit: kg, description: head (facts)}
  - {name: m_arms, value: 8.7, unit: kg, description: "both arms: upper 4 + lower with hands 4.7 (facts)"}
  - {name: m_thighs, value: 12.0, unit: kg, description: both upper legs (facts)}
  - {name: m_shanks, value: 11.0, unit: kg, description: both lower legs with feet (facts)}
  - {name: m_actuator, value: 0.1, unit: kg, description: "belt-actuator body: the paper's negligible mass at the retractor"}
  # Centroidal inertias about the lateral axis (approx., Hybrid III order of magnitude).
  - {name: i_pelvis, value: 0.16, unit: kg m^2}
  - {name: i_abdomen, value: 0.04, unit: kg m^2}
  - {name: i_thorax, value: 0.20, unit: kg m^2}
  - {name: i_neck, value: 0.003, unit: kg m^2}
  - {name: i_head, value: 0.022, unit: kg m^2, description: Hybrid III head Iyy is about 0.022 kg m^2}
  - {name: i_arms, value: 0.12, unit: kg m^2}
  - {name: i_thighs, value: 0.19, unit: kg m^2}
  - {name: i_shanks, value: 0.20, unit: kg m^2}
  # Hinge springs (N m/rad) and dampers (N m s/rad): approx., to be identified.
  - {name: k_lumbar, value: 400.0, unit: N m/rad, min: 50.0, max: 3000.0, uncertain: true}
  - {name: c_lumbar, value: 10.0, unit: N m s/rad, min: 0.5, max: 100.0, uncertain: true}
  - {name: k_thoracic, value: 800.0, unit: N m/rad, min: 100.0, max: 5000.0, uncertain: true}
  - {name: c_thoracic, value: 15.0, unit: N m s/rad, min: 0.5, max: 150.0}
  - {name: k_neck, value: 60.0, unit: N m/rad, min: 5.0, max: 500.0, uncertain: true}
  - {name: c_neck, value: 1.5, unit: N m s/rad, min: 0.05, max: 20.0}
  - {name: k_head, value: 20.0, unit: N m/rad, min: 2.0, max: 200.0}
  - {name: c_head, value: 0.5, unit: N m s/rad, min: 0.01, max: 10.0}
  - {name: k_shoulder, value: 30.0, unit: N m/rad, min: 1.0, max: 500.0}
  - {name: c_shoulder, value: 2.0, unit: N m s/rad, min: 0.05, max: 50.0}
  - {name: k_hip, value: 20.0, unit: N m/rad, min: 1.0, max: 500.0}
  - {name: c_hip, value: 30.0, unit: N m s/rad, min: 0.05, max: 50.0, description: "approx.: the hip resists the torso jackknifing over the lap belt; 2 let the pelvis lift off the seat"}
  - {name: k_knee, value: 20.0, unit: N m/rad, min: 1.0, max: 500.0}
  - {name: c_knee, value: 2.0, unit: N m s/rad, min: 0.05, max: 50.0}
  # Kelvin contacts (facts: cushion k 5e4-1e5 N/m, c 1-2e3 N s/m; bolster and floor 1e5-5e5 N/m).
  - {name: k_seat, value: 7.5e4, unit: N/m, min: 2.0e4, max: 3.0e5, uncertain: true}
  - {name: c_seat, value: 1.5e3, unit: N s/m, min: 100.0, max: 5.0e3}
  - {name: k_back, value: 5.0e4, unit: N/m, min: 1.0e4, max: 3.0e5}
  - {name: c_back, value: 1.0e3, unit: N s/m, min: 100.0, max: 5.0e3}
  - {name: mu_seat, value: 0.4, unit: "1", min: 0.0, max: 1.0}   # seat friction: fabric on clothing (approx., README)
  - {name: k_floor, value: 2.0e5, unit: N/m, min: 5.0e4, max: 1.0e6}
  - {name: c_floor, value: 2.0e3, unit: N s/m, min: 100.0, max: 1.0e4}
  - {name: k_bolster, value: 3.0e5, unit: N/m, min: 5.0e4, max: 1.0e6, uncertain: true}
  - {name: c_bolster, value: 3.0e3, unit: N s/m, min: 100.0, max: 1.0e4}
  # Belt (facts: webbing about 1e5 N per unit strain, so the 0.67 m retractor to D-ring span is
  # about 1.5e5 N/m; D-ring friction 0.1-0.3 with a 2.5-3 rad wrap).
  - {name: k_belt, value: 1.5e5, unit: N/m, min: 5.0e4, max: 5.0e5, uncertain: true}
  - {name: c_belt, value: 500.0, unit: N s/m, min: 10.0, max: 5.0e3, uncertain: true}
  - {name: beta_dring, value: 0.2, unit: "1", min: 0.0, max: 0.5, uncertain: true}
  - {name: beta_buckle, value: 0.15, unit: "1", min: 0.0, max: 0.5, uncertain: true}

inputs:
  - {name: u, kind: force, unit: N}   # F_belt; its description (and w's) derived: sign from the load and the roles
  - {name: w, kind: field, unit: m/s^2}   # a_veh, the vehicle's deceleration

# The vehicle decelerates by w, so in the vehicle frame every body feels m w forward.
field: {input: w, direction: [1.0, 0.0]}

ground:
  points:
    - {name: retractor, at: [-0.32, 0.05]}   # B-pillar, below the D-ring (approx.)
    - {name: dring, at: [-0.32, 0.72]}       # D-ring, behind and above the shoulder (approx.)
    - {name: buckle, at: [-0.05, -0.08]}     # inboard, beside and below the H-point
    - {name: anchor, at: [-0.10, -0.10]}     # outboard lap anchor
    - {name: cushion_rear, at: [-0.40, -0.10]}   # seat cushion surface: H-point about 0.1 m above it (facts)
    - {name: cushion_front, at: [0.35, -0.10]}
    - {name: back_top, at: [-0.424, 0.672]}  # seat back, 20 deg from vertical (approx.)
    - {name: back_bottom, at: [-0.15, -0.08]}
    - {name: floor_rear, at: [0.20, -0.38]}
    - {name: floor_front, at: [0.90, -0.38]}
    - {name: toeboard_low, at: [0.72, -0.38]}
    - {name: toeboard_high, at: [0.94, -0.04]}
    - {name: bolster_low, at: [0.56, -0.10]}     # knee bolster about 5 cm ahead of the knees (approx.)
    - {name: bolster_high, at: [0.58, 0.25]}

bodies:
  - name: pelvis
    mass: m_pelvis
    inertia: i_pelvis
    com: [-0.03, 0.05]
    points:
      - {name: lumbar, at: [-0.08, 0.12]}     # L5-S1
      - {name: lap, at: [0.08, 0.05]}         # lap belt over the front of the pelvis
      - {name: buttock, at: [-0.04, -0.01]}
  - name: abdomen
    mass: m_abdomen
    inertia: i_abdomen
    com: [-0.02, 0.08]
    points:
      - {name: top, at: [-0.05, 0.15]}        # T12-L1, the spine parallel to the seat back
  - name: thorax
    mass: m_thorax
    inertia: i_thorax
    com: [0.02, 0.13]
    points:
      - {name: accelerometer, at: [0.02, 0.13]}  # upper thorax centre of gravity (facts: a3ms)
      - {name: t1, at: [-0.09, 0.28]}
      - {name: shoulder, at: [-0.06, 0.24]}
      - {name: back, at: [-0.08, 0.12]}
      - {name: clavicle, at: [0.0, 0.25]}     # shoulder belt over the clavicle
      - {name: sternum, at: [0.17, 0.08]}     # and across the chest
  - name: neck
    mass: m_neck
    inertia: i_neck
    com: [0.01, 0.055]
    points:
      - {name: top, at: [0.02, 0.11]}         # occipital condyle
  - name: head
    mass: m_head
    inertia: i_head
    com: [0.03, 0.06]
  - name: arms
    mass: m_arms
    inertia: i_arms
    com: [0.12, -0.18]                       # reaching forward and down to the wheel
  - name: thighs
    mass: m_thighs
    inertia: i_thighs
    com: [0.20, 0.02]
    points:
      - {name: knee, at: [0.43, 0.06]}
      - {name: kneecap, at: [0.46, 0.07]}
      - {name: seat, at: [0.20, -0.03]}
  - name: shanks
    mass: m_shanks
    inertia: i_shanks
    com: [0.07, -0.22]
    points:
      - {name: heel, at: [0.12, -0.40]}
      - {name: toe, at: [0.27, -0.40]}
  - name: actuator
    mass: m_actuator
    inertia: 1.0e-5
    points:
      - {name: belt, at: [0.0, 0.0]}

joints:
  - name: pelvis_free
    type: planar
    parent: ground
    child: pelvis
    coordinates: [x_pelvis, z_pelvis, pitch_pelvis]
    # Declared ranges (rad, m from the seated posture, where every hinge angle is 0; + is
    # counterclockwise: extension of the spine, neck and knee, flexion of the shoulder and hip).
    # Beyond them the model is not meant to hold: analyses flag a run that leaves them. The
    # default crash stays within them with margin (README). Pelvis: engineering values, the
    # H-point within the seat (from 0.15 m back, at the seat back, to 0.30 m forward, near the
    # cushion's front edge at 0.35 m; down by the cushion's compression, about 0.15 m with the
    # H-point 0.1 m above the compressed surface (facts); up 0.2 m off the seat) and tilted at
    # most 40 deg either way.
    ranges: {x_pelvis: [-0.15, 0.30], z_pelvis: [-0.15, 0.20], pitch_pelvis: [-0.7, 0.7]}
  - name: lumbar
    type: revolute
    parent: pelvis
    child: abdomen
    parent_point: lumbar
    spring: {stiffness: k_lumbar}
    damping: c_lumbar
    # approx.: human lumbar flexion 60 deg, extension 25 deg (clinical range-of-motion norms), plus 10 deg
    range: [-1.2, 0.6]
  - name: thoracic
    type: revolute
    parent: abdomen
    child: thorax
    parent_point: top
    spring: {stiffness: k_thoracic}
    damping: c_thoracic
    # approx.: human thoracic flexion 45 deg, extension 25 deg (clinical norms), plus 10 deg
    range: [-0.96, 0.61]
  - name: neck_base
    type: revolute
    parent: thorax
    child: neck
    parent_point: t1
    spring: {stiffness: k_neck}
    damping: c_neck
    # approx.: lower cervical flexion 45 deg, extension 60 deg (clinical norms), plus 15 deg
    range: [-1.05, 1.31]
  - name: head_nod
    type: revolute
    parent: neck
    child: head
    parent_point: top
    spring: {stiffness: k_head}
    damping: c_head
    # approx.: upper cervical (head on C1) flexion and extension 25 deg (clinical norms), plus 10 deg
    range: [-0.61, 0.61]
  - name: shoulder
    type: revolute
    parent: thorax
    child: arms
    parent_point: shoulder
    spring: {stiffness: k_shoulder}
    damping: c_shoulder
    # approx.: shoulder flexion 180 deg and extension 60 deg from the arm hanging (clinical norms), which
    # is 34 deg behind the seated arm (its com at [0.12, -0.18]), plus 15 deg
    range: [-1.9, 2.82]
  - name: hip
    type: revolute
    parent: pelvis
    child: thighs
    spring: {stiffness: k_hip}
    damping: c_hip
    # approx.: from the seated hip flexion of about 90 deg to the human 120 deg (clinical norms) and back
    # to 20 deg of extension, plus 15 deg
    range: [-2.2, 0.79]
  - name: knee
    type: revolute
    parent: thighs
    child: shanks
    parent_point: knee
    spring: {stiffness: k_knee}
    damping: c_knee
    # approx.: from the seated knee flexion of about 100 deg (thigh and shank points) to the human
    # 140 deg (clinical norms) and to straight, plus 10 deg either way
    range: [-0.87, 1.92]
  - name: retractor                         # belt paid out of the retractor (m)
    type: prismatic
    parent: ground
    child: actuator
    parent_point: retractor
    axis: [0.0, 1.0]
    coordinates: [belt_payout]

contacts:
  - {name: seat_pelvis, body: pelvis, center: buttock, radius: 0.09, surface: [ground.cushion_rear, ground.cushion_front], stiffness: k_seat, damping: c_seat, friction: mu_seat}
  - {name: seat_thighs, body: thighs, center: seat, radius: 0.07, surface: [ground.cushion_rear, ground.cushion_front], stiffness: k_seat, damping: c_seat, friction: mu_seat}
  - {name: seat_back, body: thorax, center: back, radius: 0.10, surface: [ground.back_top, ground.back_bottom], stiffness: k_back, damping: c_back, friction: mu_seat}
  - {name: knee_bolster, body: thighs, center: kneecap, radius: 0.05, surface: [ground.bolster_low, ground.bolster_high], stiffness: k_bolster, damping: c_bolster}
  - {name: floor_heel, body: shanks, center: heel, radius: 0.04, surface: [ground.floor_rear, ground.floor_front], stiffness: k_floor, damping: c_floor}
  - {name: toeboard, body: shanks, center: toe, radius: 0.04, surface: [ground.toeboard_low, ground.toeboard_high], stiffness: k_floor, damping: c_floor}

loads:
  # The actuator pulls the belt back into the retractor with force u.
  - {name: belt_actuator, input: u, point: actuator.belt, direction: [0.0, -1.0]}

belts:
  - name: belt
    path:
      - {point: actuator.belt}
      - {point: ground.dring, friction: beta_dring}
      - {point: thorax.clavicle}
      - {point: thorax.sternum}
      - {point: ground.buckle, friction: beta_buckle}
      - {point: pelvis.lap}
      - {point: ground.anchor}
    stiffness: k_belt
    damping: c_belt
    slip_velocity: 0.01

outputs:
  - {name: a_chest, kind: acceleration, point: thorax.accelerometer, component: resultant}
  - {name: a_chest_x, kind: acceleration, point: thorax.accelerometer, component: x}
  - {name: a_chest_z, kind: acceleration, point: thorax.accelerometer, component: z}
  - {name: x_belt, kind: coordinate, coordinate: belt_payout}
  - {name: F_retractor, kind: force, element: belt, span: 0}
  - {name: F_shoulder, kind: force, element: belt, span: 1}
  - {name: F_lap, kind: force, element: belt, span: 2}
  - {name: chest_x, kind: position, point: thorax.accelerometer, component: x}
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
  - {name: P_friction, kind: friction_power, element: belt}
  - {name: P_seat_friction, kind: friction_power, element: seat_pelvis}

# What the analyses read of this model (model-spec/README.md, `roles`).
roles:
  belt_force: u
  crash_pulse: w
  belt_payout: belt_payout
  belt_displacement: x_belt
  chest_acceleration: a_chest_x
  chest_vertical_acceleration: a_chest_z
  chest_resultant: a_chest
  chest_position: chest_x
  pelvis_height: pelvis_z
  head_acceleration: a_head_x
  head_vertical_acceleration: a_head_z
  pelvis_acceleration: a_pelvis_x
  pelvis_vertical_acceleration: a_pelvis_z
  seat_forces: [F_seat, F_seat_thighs]
  occupant: [pelvis, abdomen, thorax, neck, head, arms, thighs, shanks]
