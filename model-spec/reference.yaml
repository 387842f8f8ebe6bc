# The reference model: a higher-fidelity planar occupant and restraint from which the design
# model (design.yaml) is derived and to which its uncertain parameters are fitted (van der Laan
# et al., ACC 2007, sections I-D and III). A seated 50th percentile Hybrid III-like occupant in
# its symmetry plane with 18 coordinates: pelvis (3), a spine of three segments (lumbar, lower
# and upper thorax), a sternum that deflects, a neck of two joints and the head, upper arms,
# forearms and hands, thighs, shanks and feet, the belt-actuator body, and the webbing slipping
# through the D-ring and the buckle. Every belt span is elastic; contacts have tabulated,
# progressive force-penetration characteristics with unloading (hysteresis).
#
# Frame and posture as in design.yaml: x forward, z up, origin at the initial H-point; every
# body frame has its origin at the joint to its parent and is aligned with ground in the seated
# posture, so the joints' coordinates are 0 there, and the points shared with the design model
# (H-point, T12, T1, shoulder, clavicle, sternum, knee, heel, toe, accelerometer) are where the
# design model has them. Sources: ../shared/reference/occupant-and-crash-facts.md ("facts");
# "approx." marks engineering values no source confirms.
name: reference
formulation: recursive
description: Seated 50th percentile occupant with segmented spine, arms and legs, deflecting sternum, slipping elastic three-point belt and hysteretic contacts (reference model).
gravity: [0.0, -9.81]

parameters:
  # Segment masses (facts: Hybrid III 50th approx. segment masses; total 78.2 kg).
  - {name: m_pelvis, value: 16.0, unit: kg, description: "pelvis; the lower torso's 23 kg split 16 + 7 (approx.)"}
  - {name: m_lumbar, value: 7.0, unit: kg, description: lumbar spine and abdomen}
  - {name: m_thorax_lower, value: 7.0, unit: kg, description: "lower thorax (T12-T6); the upper torso's 17 kg split 7 + 9 + 1 (approx.)"}
  - {name: m_thorax_upper, value: 9.0, unit: kg, description: upper thorax (T6-T1) with the spine box}
  - {name: m_sternum, value: 1.0, unit: kg, description: "effective mass of the sternum and anterior ribs (approx.)"}
  - {name: m_neck, value: 1.5, unit: kg, description: neck (facts)}
  - {name: m_head, value: 4.5, unit: kg, description: head (facts)}
  - {name: m_upper_arms, value: 4.0, unit: kg, description: both upper arms (facts)}
  - {name: m_forearms, value: 3.5, unit: kg, description: "both lower arms; lower arms with hands 4.7 (facts), split 3.5 + 1.2 (approx.)"}
  - {name: m_hands, value: 1.2, unit: kg, description: both hands}
  - {name: m_thighs, value: 12.0, unit: kg, description: both upper legs (facts)}
  - {name: m_shanks, value: 8.6, unit: kg, description: "both lower legs; with feet 11 (facts), split 8.6 + 2.4 (approx.)"}
  - {name: m_feet, value: 2.4, unit: kg, description: both feet}
  - {name: m_actuator, value: 0.1, unit: kg, description: "belt-actuator body at the retractor, as in the design model"}
  - {name: m_webbing, value: 0.02, unit: kg, description: "webbing moving with the slip at a pulley (approx.: about 0.3 m of 60 g/m webbing)"}
  # Centroidal inertias about the lateral axis (approx., Hybrid III order of magnitude).
  - {name: i_pelvis, value: 0.16, unit: kg m^2}
  - {name: i_lumbar, value: 0.04, unit: kg m^2}
  - {name: i_thorax_lower, value: 0.06, unit: kg m^2}
  - {name: i_thorax_upper, value: 0.09, unit: kg m^2}
  - {name: i_sternum, value: 0.002, unit: kg m^2}
  - {name: i_neck, value: 0.003, unit: kg m^2}
  - {name: i_head, value: 0.022, unit: kg m^2, description: Hybrid III head Iyy is about 0.022 kg m^2}
  - {name: i_upper_arms, value: 0.025, unit: kg m^2}
  - {name: i_forearms, value: 0.02, unit: kg m^2}
  - {name: i_hands, value: 0.002, unit: kg m^2}
  - {name: i_thighs, value: 0.19, unit: kg m^2}
  - {name: i_shanks, value: 0.12, unit: kg m^2}
  - {name: i_feet, value: 0.008, unit: kg m^2}
  # Joint springs (N m/rad, N/m) and dampers (N m s/rad, N s/m): approx.
  - {name: k_lumbar, value: 450.0, unit: N m/rad}
  - {name: c_lumbar, value: 12.0, unit: N m s/rad}
  - {name: k_thoracic_lower, value: 1500.0, unit: N m/rad}
  - {name: c_thoracic_lower, value: 20.0, unit: N m s/rad}
  - {name: k_thoracic_upper, value: 2500.0, unit: N m/rad}
  - {name: c_thoracic_upper, value: 25.0, unit: N m s/rad}
  - {name: k_chest, value: 1.0e5, unit: N/m, description: "sternum against the spine (approx.: 30-40 mm under a belt load of a few kN)"}
  - {name: c_chest, value: 400.0, unit: N s/m}
  - {name: k_neck_lower, value: 80.0, unit: N m/rad}
  - {name: c_neck_lower, value: 1.5, unit: N m s/rad}
  - {name: k_neck_upper, value: 25.0, unit: N m/rad}
  - {name: c_neck_upper, value: 0.5, unit: N m s/rad}
  - {name: k_shoulder, value: 60.0, unit: N m/rad}
  - {name: c_shoulder, value: 2.0, unit: N m s/rad}
  - {name: k_elbow, value: 20.0, unit: N m/rad}
  - {name: c_elbow, value: 1.0, unit: N m s/rad}
  - {name: k_wrist, value: 5.0, unit: N m/rad}
  - {name: c_wrist, value: 0.2, unit: N m s/rad}
  - {name: k_hip, value: 20.0, unit: N m/rad}
  - {name: c_hip, value: 30.0, unit: N m s/rad, description: "as in the design model: resists the torso jackknifing over the lap belt"}
  - {name: k_knee, value: 20.0, unit: N m/rad}
  - {name: c_knee, value: 2.0, unit: N m s/rad}
  - {name: k_ankle, value: 40.0, unit: N m/rad}
  - {name: c_ankle, value: 1.0, unit: N m s/rad}
  # Contacts: scale factors of the tabulated characteristics below (1: as tabulated) and
  # dampers. The tables are progressive (foam and trim stiffen as they compress; facts: cushion
  # 5e4-1e5 N/m, knee bolster and floor 1e5-5e5 N/m initially).
  - {name: f_seat_pelvis, value: 1.0, unit: "1"}
  - {name: c_seat_pelvis, value: 800.0, unit: N s/m}
  - {name: f_seat_thighs, value: 1.0, unit: "1"}
  - {name: c_seat_thighs, value: 800.0, unit: N s/m}
  - {name: f_back_lower, value: 1.0, unit: "1"}
  - {name: c_back_lower, value: 500.0, unit: N s/m}
  - {name: f_back_upper, value: 1.0, unit: "1"}
  - {name: c_back_upper, value: 500.0, unit: N s/m}
  - {name: mu_seat, value: 0.4, unit: "1", min: 0.0, max: 1.0}   # seat friction: fabric on clothing (approx., README)
  - {name: f_knee_bolster, value: 1.0, unit: "1"}
  - {name: c_knee_bolster, value: 1500.0, unit: N s/m}
  - {name: f_heel, value: 1.0, unit: "1"}
  - {name: c_heel, value: 1000.0, unit: N s/m}
  - {name: f_toe, value: 1.0, unit: "1"}
  - {name: c_toe, value: 1000.0, unit: N s/m}
  - {name: r_foam, value: 0.3, unit: "1", description: "unloading ratio of the seat foam (approx.: foam returns about a third of its energy)"}
  - {name: r_trim, value: 0.2, unit: "1", description: "unloading ratio of the knee bolster, floor and toe board (approx.)"}
  # Belt (facts: webbing about 1e5 N per unit strain; D-ring friction 0.1-0.3).
  - {name: ea_webbing, value: 1.0e5, unit: N, description: webbing force per unit strain}
  - {name: ca_webbing, value: 300.0, unit: N s, description: "webbing damping per unit strain rate (approx.: 450 N s/m on the 0.67 m retractor span)"}
  - {name: beta_dring, value: 0.2, unit: "1"}
  - {name: beta_buckle, value: 0.15, unit: "1"}

inputs:
  - {name: u, kind: force, unit: N}   # F_belt; its description (and w's) derived: sign from the load and the roles
  - {name: w, kind: field, unit: m/s^2}   # a_veh, the vehicle's deceleration

field: {input: w, direction: [1.0, 0.0]}

ground:
  points:
    - {name: retractor, at: [-0.32, 0.05]}
    - {name: dring, at: [-0.32, 0.72]}
    - {name: buckle, at: [-0.05, -0.08]}
    - {name: anchor, at: [-0.10, -0.10]}
    - {name: cushion_rear, at: [-0.40, -0.10]}
    - {name: cushion_front, at: [0.35, -0.10]}
    - {name: back_top, at: [-0.424, 0.672]}
    - {name: back_bottom, at: [-0.15, -0.08]}
    - {name: floor_rear, at: [0.20, -0.38]}
    - {name: floor_front, at: [0.90, -0.38]}
    - {name: toeboard_low, at: [0.72, -0.38]}
    - {name: toeboard_high, at: [0.94, -0.04]}
    - {name: bolster_low, at: [0.56, -0.10]}
    - {name: bolster_high, at: [0.58, 0.25]}

bodies:
  - name: pelvis
    mass: m_pelvis
    inertia: i_pelvis
    com: [-0.03, 0.05]
    points:
      - {name: lumbar, at: [-0.08, 0.12]}     # L5-S1
      - {name: lap, at: [0.08, 0.05]}
      - {name: buttock, at: [-0.04, -0.01]}
  - name: abdomen
    mass: m_lumbar
    inertia: i_lumbar
    com: [-0.02, 0.08]
    points:
      - {name: top, at: [-0.05, 0.15]}        # T12-L1
  - name: thorax_lower
    mass: m_thorax_lower
    inertia: i_thorax_lower
    com: [0.04, 0.07]
    points:
      - {name: top, at: [-0.045, 0.14]}       # T6
      - {name: back, at: [-0.07, 0.06]}
  - name: thorax_upper
    mass: m_thorax_upper
    inertia: i_thorax_upper
    com: [0.06, 0.03]
    points:
      - {name: accelerometer, at: [0.065, -0.01]}   # the design model's upper-thorax c.g.
      - {name: t1, at: [-0.045, 0.14]}
      - {name: shoulder, at: [-0.015, 0.10]}
      - {name: clavicle, at: [0.045, 0.11]}
      - {name: sternum, at: [0.215, -0.06]}         # the sternum's rest position
      - {name: back, at: [-0.05, 0.02]}
  - name: sternum
    mass: m_sternum
    inertia: i_sternum
    points:
      - {name: belt, at: [0.0, 0.0]}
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
  - name: upper_arms
    mass: m_upper_arms
    inertia: i_upper_arms
    com: [0.05, -0.13]
    points:
      - {name: elbow, at: [0.10, -0.26]}
  - name: forearms
    mass: m_forearms
    inertia: i_forearms
    com: [0.12, -0.02]
    points:
      - {name: wrist, at: [0.25, -0.04]}
  - name: hands
    mass: m_hands
    inertia: i_hands
    com: [0.05, 0.0]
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
    com: [0.06, -0.20]
    points:
      - {name: ankle, at: [0.10, -0.36]}
  - name: feet
    mass: m_feet
    inertia: i_feet
    com: [0.05, -0.03]
    points:
      - {name: heel, at: [0.02, -0.04]}
      - {name: toe, at: [0.17, -0.04]}
  - name: actuator
    mass: m_actuator
    inertia: 1.0e-5
    points:
      - {name: belt, at: [0.0, 0.0]}
  # Webbing at the pulleys: point masses sliding along the belt's direction as it slips.
  - name: webbing_dring
    mass: m_webbing
    inertia: 1.0e-6
  - name: webbing_buckle
    mass: m_webbing
    inertia: 1.0e-6

joints:
  # Declared ranges (rad, m from the seated posture, where every hinge angle is 0; + is
  # counterclockwise: extension of the spine, neck and knee, flexion of the shoulder, elbow and
  # hip), as in design.yaml, where the sources are; beyond them analyses flag the run.
  # Pelvis: engineering values, the H-point within the seat and tilted at most 40 deg.
  - {name: pelvis_free, type: planar, parent: ground, child: pelvis, coordinates: [x_pelvis, z_pelvis, pitch_pelvis], ranges: {x_pelvis: [-0.15, 0.30], z_pelvis: [-0.15, 0.20], pitch_pelvis: [-0.7, 0.7]}}
  # approx.: lumbar flexion 60 deg, extension 25 deg (clinical norms), plus 10 deg
  - {name: lumbar, type: revolute, parent: pelvis, child: abdomen, parent_point: lumbar, spring: {stiffness: k_lumbar}, damping: c_lumbar, range: [-1.2, 0.6]}
  # approx.: half the thoracic flexion 45 deg and extension 25 deg (clinical norms), plus 10 deg, each
  - {name: thoracic_lower, type: revolute, parent: abdomen, child: thorax_lower, parent_point: top, spring: {stiffness: k_thoracic_lower}, damping: c_thoracic_lower, range: [-0.57, 0.39]}
  - {name: thoracic_upper, type: revolute, parent: thorax_lower, child: thorax_upper, parent_point: top, spring: {stiffness: k_thoracic_upper}, damping: c_thoracic_upper, range: [-0.57, 0.39]}
  # Chest deflection (m), positive outward: the sternum slides along the thorax's x axis.
  - {name: chest, type: prismatic, parent: thorax_upper, child: sternum, parent_point: sternum, axis: [1.0, 0.0], spring: {stiffness: k_chest}, damping: c_chest, coordinates: [chest_deflection]}
  # approx.: lower cervical flexion 45 deg, extension 60 deg, plus 15; head on C1 25 deg, plus 10
  - {name: neck_lower, type: revolute, parent: thorax_upper, child: neck, parent_point: t1, spring: {stiffness: k_neck_lower}, damping: c_neck_lower, range: [-1.05, 1.31]}
  - {name: neck_upper, type: revolute, parent: neck, child: head, parent_point: top, spring: {stiffness: k_neck_upper}, damping: c_neck_upper, range: [-0.61, 0.61]}
  # approx.: shoulder flexion 180 deg, extension 60 deg from hanging (21 deg behind the seated
  # upper arm), plus 15 deg; elbow from the seated 60 deg to 145 deg and straight, plus 15 and 10;
  # wrist flexion 80, extension 70 deg (clinical norms), plus margin
  - {name: shoulder, type: revolute, parent: thorax_upper, child: upper_arms, parent_point: shoulder, spring: {stiffness: k_shoulder}, damping: c_shoulder, range: [-1.68, 3.04]}
  - {name: elbow, type: revolute, parent: upper_arms, child: forearms, parent_point: elbow, spring: {stiffness: k_elbow}, damping: c_elbow, range: [-1.22, 1.75]}
  - {name: wrist, type: revolute, parent: forearms, child: hands, parent_point: wrist, spring: {stiffness: k_wrist}, damping: c_wrist, range: [-1.57, 1.57]}
  # approx.: hip from the seated 90 deg to 120 deg of flexion and to 20 deg of extension, plus 15
  # deg; knee from the seated 100 deg to 140 deg and straight, plus 10; ankle dorsiflexion 20 and
  # plantarflexion 50 deg (clinical norms), plus 15
  - {name: hip, type: revolute, parent: pelvis, child: thighs, spring: {stiffness: k_hip}, damping: c_hip, range: [-2.2, 0.79]}
  - {name: knee, type: revolute, parent: thighs, child: shanks, parent_point: knee, spring: {stiffness: k_knee}, damping: c_knee, range: [-0.87, 1.92]}
  - {name: ankle, type: revolute, parent: shanks, child: feet, parent_point: ankle, spring: {stiffness: k_ankle}, damping: c_ankle, range: [-1.13, 1.13]}
  - {name: retractor, type: prismatic, parent: ground, child: actuator, parent_point: retractor, axis: [0.0, 1.0], coordinates: [belt_payout]}
  # Webbing slipped through the D-ring toward the chest, and through the buckle toward the lap (m).
  - {name: dring_slip, type: prismatic, parent: ground, child: webbing_dring, parent_point: dring, axis: [0.19, -0.20], coordinates: [slip_dring]}
  - {name: buckle_slip, type: prismatic, parent: ground, child: webbing_buckle, parent_point: buckle, axis: [0.13, 0.13], coordinates: [slip_buckle]}

contacts:
  # Seat foam: about 6e4 N/m at first, stiffening to 2e5 N/m; a third returned on unloading.
  - {name: seat_pelvis, body: pelvis, center: buttock, radius: 0.09, surface: [ground.cushion_rear, ground.cushion_front],
     characteristic: [[0.01, "600*f_seat_pelvis"], [0.03, "2400*f_seat_pelvis"], [0.06, "6600*f_seat_pelvis"], [0.10, "15000*f_seat_pelvis"]],
     damping: c_seat_pelvis, unloading: r_foam, friction: mu_seat}
  - {name: seat_thighs, body: thighs, center: seat, radius: 0.07, surface: [ground.cushion_rear, ground.cushion_front],
     characteristic: [[0.01, "600*f_seat_thighs"], [0.03, "2400*f_seat_thighs"], [0.06, "6600*f_seat_thighs"], [0.10, "15000*f_seat_thighs"]],
     damping: c_seat_thighs, unloading: r_foam, friction: mu_seat}
  - {name: back_lower, body: thorax_lower, center: back, radius: 0.10, surface: [ground.back_top, ground.back_bottom],
     characteristic: [[0.01, "400*f_back_lower"], [0.04, "2500*f_back_lower"], [0.08, "8000*f_back_lower"]],
     damping: c_back_lower, unloading: r_foam, friction: mu_seat}
  - {name: back_upper, body: thorax_upper, center: back, radius: 0.10, surface: [ground.back_top, ground.back_bottom],
     characteristic: [[0.01, "400*f_back_upper"], [0.04, "2500*f_back_upper"], [0.08, "8000*f_back_upper"]],
     damping: c_back_upper, unloading: r_foam, friction: mu_seat}
  # Knee bolster: trim and foam over a steel bracket, about 1.5e5 N/m rising to 4e5 N/m.
  - {name: knee_bolster, body: thighs, center: kneecap, radius: 0.05, surface: [ground.bolster_low, ground.bolster_high],
     characteristic: [[0.01, "1500*f_knee_bolster"], [0.03, "6000*f_knee_bolster"], [0.05, "14000*f_knee_bolster"]],
     damping: c_knee_bolster, unloading: r_trim}
  - {name: floor_heel, body: feet, center: heel, radius: 0.04, surface: [ground.floor_rear, ground.floor_front],
     characteristic: [[0.005, "1000*f_heel"], [0.02, "5000*f_heel"], [0.04, "13000*f_heel"]],
     damping: c_heel, unloading: r_trim}
  - {name: toeboard, body: feet, center: toe, radius: 0.04, surface: [ground.toeboard_low, ground.toeboard_high],
     characteristic: [[0.005, "1000*f_toe"], [0.02, "5000*f_toe"], [0.04, "13000*f_toe"]],
     damping: c_toe, unloading: r_trim}

loads:
  - {name: belt_actuator, input: u, point: actuator.belt, direction: [0.0, -1.0]}

belts:
  - name: belt
    path:
      - {point: actuator.belt}
      - {point: ground.dring, friction: beta_dring, slip: slip_dring}
      - {point: thorax_upper.clavicle}
      - {point: sternum.belt}
      - {point: ground.buckle, friction: beta_buckle, slip: slip_buckle}
      - {point: pelvis.lap}
      - {point: ground.anchor}
    strain_stiffness: ea_webbing
    strain_damping: ca_webbing
    slip_velocity: 0.01

outputs:
  - {name: a_chest, kind: acceleration, point: thorax_upper.accelerometer, component: resultant}
  - {name: a_chest_x, kind: acceleration, point: thorax_upper.accelerometer, component: x}
  - {name: a_chest_z, kind: acceleration, point: thorax_upper.accelerometer, component: z}
  - {name: x_belt, kind: coordinate, coordinate: belt_payout}
  - {name: F_retractor, kind: force, element: belt, span: 0}
  - {name: F_shoulder, kind: force, element: belt, span: 1}
  - {name: F_lap, kind: force, element: belt, span: 2}
  - {name: chest_x, kind: position, point: thorax_upper.accelerometer, component: x}
  - {name: pelvis_z, kind: position, point: pelvis.origin, component: z}
  - {name: D_chest, kind: coordinate, coordinate: chest_deflection}
  - {name: F_knee, kind: force, element: knee_bolster}
  - {name: F_seat, kind: force, element: seat_pelvis}
  - {name: F_seat_thighs, kind: force, element: seat_thighs}
  - {name: F_back, kind: force, element: back_upper}
  - {name: F_back_lower, kind: force, element: back_lower}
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
  occupant: [pelvis, abdomen, thorax_lower, thorax_upper, sternum, neck, head, upper_arms, forearms, hands, thighs, shanks, feet]
