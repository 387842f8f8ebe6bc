# The reference model (reference.yaml) in space: its higher-fidelity occupant and restraint with
# the lateral freedoms of design_3d.yaml, the spatial design model derived from it, and a belt
# that can slide across the shoulder. The multi-fidelity pair for oblique crashes: the spatial
# design model's estimator and controller, and the planar ones, are judged on it.
#
# Frame, posture and belt geometry as in design_3d.yaml (a left-hand-drive driver: D-ring,
# retractor and lap anchor outboard at +y, buckle inboard at -y; x forward, y left, z up, origin
# at the initial H-point; every body frame at its joint and aligned with ground in the seated
# posture). reference.yaml's points, masses, inertias about the lateral axis, springs, dampers,
# tabulated contacts and elastic belt, with y = 0 on the midline (sources there). Its planar
# hinge angles run about -y, these about +y: the ranges appear with their signs and ends
# swapped. What the plane does not give is marked approx.:
#   - the pelvis on a free joint; the lumbar spine and the lower neck spherical (flexion,
#     lateral bending, twist, y-x-z), their lateral and twist stiffness, the inertias about x
#     and z;
#   - the contacts' lateral extent (ellipsoids [r, b, r] against design_3d.yaml's patches);
#   - the belt on the shoulder: the diagonal passes over a light body sliding across the upper
#     thorax at the left clavicle (coordinate shoulder_belt_y, m, + outboard), held by the
#     shoulder's slopes (a spring) and its friction (a damper). Its range is where the webbing
#     still lies on the shoulder: 4 cm inboard (the neck) to 8 cm outboard (the acromion, 0.18 m
#     from the midline; Hybrid III 50th biacromial breadth about 0.40 m). A run that leaves it
#     is flagged: the belt has slipped off the shoulder, which this model no longer follows.
name: reference_3d
formulation: recursive
space: spatial
description: Seated 50th percentile occupant in 3D with segmented spine, arms and legs, deflecting sternum, slipping elastic three-point belt over the left shoulder that can slide across it, and hysteretic contacts (spatial reference model).
gravity: [0.0, 0.0, -9.81]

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
  # About the longitudinal (x) and vertical (z) axes: approx. (design_3d.yaml's where the body is
  # the same; a split body's in proportion to its inertia about y; the lumped arms and legs
  # carry their two sides at +-0.20 m and +-0.09 m from the midline).
  - {name: ixx_pelvis, value: 0.12, unit: kg m^2}
  - {name: izz_pelvis, value: 0.15, unit: kg m^2}
  - {name: ixx_lumbar, value: 0.05, unit: kg m^2}
  - {name: izz_lumbar, value: 0.06, unit: kg m^2}
  - {name: ixx_thorax_lower, value: 0.065, unit: kg m^2}
  - {name: izz_thorax_lower, value: 0.055, unit: kg m^2}
  - {name: ixx_thorax_upper, value: 0.095, unit: kg m^2}
  - {name: izz_thorax_upper, value: 0.08, unit: kg m^2}
  - {name: ixx_head, value: 0.016, unit: kg m^2, description: Hybrid III head Ixx is about 0.016 kg m^2}
  - {name: izz_head, value: 0.017, unit: kg m^2, description: Hybrid III head Izz is about 0.017 kg m^2}
  - {name: ixx_upper_arms, value: 0.185, unit: kg m^2, description: "0.025 plus both upper arms' 4 kg at 0.20 m from the midline"}
  - {name: izz_upper_arms, value: 0.163, unit: kg m^2}
  - {name: ixx_forearms, value: 0.142, unit: kg m^2}
  - {name: izz_forearms, value: 0.16, unit: kg m^2}
  - {name: ixx_hands, value: 0.049, unit: kg m^2}
  - {name: izz_hands, value: 0.05, unit: kg m^2}
  - {name: ixx_thighs, value: 0.20, unit: kg m^2, description: "0.10 plus both thighs' 12 kg at 0.09 m from the midline"}
  - {name: izz_thighs, value: 0.29, unit: kg m^2}
  - {name: ixx_shanks, value: 0.19, unit: kg m^2}
  - {name: izz_shanks, value: 0.08, unit: kg m^2}
  - {name: ixx_feet, value: 0.02, unit: kg m^2}
  - {name: izz_feet, value: 0.027, unit: kg m^2}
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
  # The lateral bending and twist of the lumbar spine and the lower neck: approx., in the ratio
  # of design_3d.yaml's (bending as flexion, twist half of it).
  - {name: k_lumbar_lateral, value: 450.0, unit: N m/rad}
  - {name: k_lumbar_twist, value: 225.0, unit: N m/rad}
  - {name: k_neck_lower_lateral, value: 80.0, unit: N m/rad}
  - {name: k_neck_lower_twist, value: 40.0, unit: N m/rad}
  # The belt on the shoulder (approx.): the slopes of the shoulder between the neck and the
  # acromion hold the webbing like a spring, its clothing's friction like a damper.
  - {name: k_shoulder_belt, value: 2.0e4, unit: N/m}
  - {name: c_shoulder_belt, value: 100.0, unit: N s/m}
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
  # The crash pulse's direction, as in design_3d.yaml.
  - {name: pulse_angle, value: 0.0, unit: rad, min: -0.6, max: 0.6, description: "direction of the crash pulse from the x axis towards y: the occupant is thrown along (cos, sin, 0) of it"}


inputs:
  - {name: u, kind: force, unit: N}
  - {name: w, kind: field, unit: m/s^2}

field: {input: w, direction: [cos(pulse_angle), sin(pulse_angle), 0.0]}

ground:
  points:
    - {name: retractor, at: [-0.32, 0.25, 0.05]}
    - {name: dring, at: [-0.32, 0.25, 0.72]}
    - {name: buckle, at: [-0.05, -0.20, -0.08]}
    - {name: anchor, at: [-0.10, 0.25, -0.10]}
    # design_3d.yaml's patches: a corner and the ends of two edges.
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
    mass: m_lumbar
    inertia: {xx: ixx_lumbar, yy: i_lumbar, zz: izz_lumbar}
    com: [-0.02, 0.0, 0.08]
    points:
      - {name: top, at: [-0.05, 0.0, 0.15]}
  - name: thorax_lower
    mass: m_thorax_lower
    inertia: {xx: ixx_thorax_lower, yy: i_thorax_lower, zz: izz_thorax_lower}
    com: [0.04, 0.0, 0.07]
    points:
      - {name: top, at: [-0.045, 0.0, 0.14]}
      - {name: back, at: [-0.07, 0.0, 0.06]}
  - name: thorax_upper
    mass: m_thorax_upper
    inertia: {xx: ixx_thorax_upper, yy: i_thorax_upper, zz: izz_thorax_upper}
    com: [0.06, 0.0, 0.03]
    points:
      - {name: accelerometer, at: [0.065, 0.0, -0.01]}
      - {name: t1, at: [-0.045, 0.0, 0.14]}
      - {name: shoulder, at: [-0.015, 0.0, 0.10]}
      - {name: clavicle, at: [0.045, 0.10, 0.11]}   # where the diagonal rests on the left shoulder
      - {name: sternum, at: [0.215, 0.0, -0.06]}
      - {name: back, at: [-0.05, 0.0, 0.02]}
  - name: sternum
    mass: m_sternum
    inertia: {xx: i_sternum, yy: i_sternum, zz: i_sternum}
    points:
      - {name: belt, at: [0.0, 0.0, 0.0]}
  - name: shoulder_belt
    mass: m_webbing
    inertia: {xx: 1.0e-6, yy: 1.0e-6, zz: 1.0e-6}
    points:
      - {name: belt, at: [0.0, 0.0, 0.0]}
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
  - name: upper_arms
    mass: m_upper_arms
    inertia: {xx: ixx_upper_arms, yy: i_upper_arms, zz: izz_upper_arms}
    com: [0.05, 0.0, -0.13]
    points:
      - {name: elbow, at: [0.10, 0.0, -0.26]}
  - name: forearms
    mass: m_forearms
    inertia: {xx: ixx_forearms, yy: i_forearms, zz: izz_forearms}
    com: [0.12, 0.0, -0.02]
    points:
      - {name: wrist, at: [0.25, 0.0, -0.04]}
  - name: hands
    mass: m_hands
    inertia: {xx: ixx_hands, yy: i_hands, zz: izz_hands}
    com: [0.05, 0.0, 0.0]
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
    com: [0.06, 0.0, -0.20]
    points:
      - {name: ankle, at: [0.10, 0.0, -0.36]}
  - name: feet
    mass: m_feet
    inertia: {xx: ixx_feet, yy: i_feet, zz: izz_feet}
    com: [0.05, 0.0, -0.03]
    points:
      - {name: heel, at: [0.02, 0.0, -0.04]}
      - {name: toe, at: [0.17, 0.0, -0.04]}
  - name: actuator
    mass: m_actuator
    inertia: {xx: 1.0e-5, yy: 1.0e-5, zz: 1.0e-5}
    points:
      - {name: belt, at: [0.0, 0.0, 0.0]}
  # Webbing at the pulleys: point masses sliding along the belt's direction as it slips.
  - name: webbing_dring
    mass: m_webbing
    inertia: {xx: 1.0e-6, yy: 1.0e-6, zz: 1.0e-6}
  - name: webbing_buckle
    mass: m_webbing
    inertia: {xx: 1.0e-6, yy: 1.0e-6, zz: 1.0e-6}

joints:
  # Pelvis: design_3d.yaml's ranges.
  - name: pelvis_free
    type: free
    sequence: yxz
    parent: ground
    child: pelvis
    coordinates: [x_pelvis, y_pelvis, z_pelvis, pitch_pelvis, roll_pelvis, yaw_pelvis]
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
    ranges:
      lumbar_flexion: [-0.6, 1.2]
      lumbar_bending: [-0.7, 0.7]
      lumbar_twist: [-0.96, 0.96]
  - {name: thoracic_lower, type: revolute, axis: [0.0, 1.0, 0.0], parent: abdomen, child: thorax_lower, parent_point: top, spring: {stiffness: k_thoracic_lower}, damping: c_thoracic_lower, range: [-0.39, 0.57]}
  - {name: thoracic_upper, type: revolute, axis: [0.0, 1.0, 0.0], parent: thorax_lower, child: thorax_upper, parent_point: top, spring: {stiffness: k_thoracic_upper}, damping: c_thoracic_upper, range: [-0.39, 0.57]}
  # Chest deflection (m), positive outward: the sternum slides along the thorax's x axis.
  - {name: chest, type: prismatic, parent: thorax_upper, child: sternum, parent_point: sternum, axis: [1.0, 0.0, 0.0], spring: {stiffness: k_chest}, damping: c_chest, coordinates: [chest_deflection]}
  # The belt across the shoulder (m, + outboard, along the thorax's y axis).
  - {name: shoulder_slide, type: prismatic, parent: thorax_upper, child: shoulder_belt, parent_point: clavicle, axis: [0.0, 1.0, 0.0], spring: {stiffness: k_shoulder_belt}, damping: c_shoulder_belt, coordinates: [shoulder_belt_y], range: [-0.04, 0.08]}
  - name: neck_lower
    type: spherical
    sequence: yxz
    parent: thorax_upper
    child: neck
    parent_point: t1
    coordinates: [neck_flexion, neck_bending, neck_twist]
    spring: {stiffness: [k_neck_lower, k_neck_lower_lateral, k_neck_lower_twist]}
    damping: [c_neck_lower, c_neck_lower, c_neck_lower]
    ranges:
      neck_flexion: [-1.31, 1.05]
      neck_bending: [-1.05, 1.05]
      neck_twist: [-1.66, 1.66]
  - {name: neck_upper, type: revolute, axis: [0.0, 1.0, 0.0], parent: neck, child: head, parent_point: top, spring: {stiffness: k_neck_upper}, damping: c_neck_upper, range: [-0.61, 0.61]}
  - {name: shoulder, type: revolute, axis: [0.0, 1.0, 0.0], parent: thorax_upper, child: upper_arms, parent_point: shoulder, spring: {stiffness: k_shoulder}, damping: c_shoulder, range: [-3.04, 1.68]}
  - {name: elbow, type: revolute, axis: [0.0, 1.0, 0.0], parent: upper_arms, child: forearms, parent_point: elbow, spring: {stiffness: k_elbow}, damping: c_elbow, range: [-1.75, 1.22]}
  - {name: wrist, type: revolute, axis: [0.0, 1.0, 0.0], parent: forearms, child: hands, parent_point: wrist, spring: {stiffness: k_wrist}, damping: c_wrist, range: [-1.57, 1.57]}
  - {name: hip, type: revolute, axis: [0.0, 1.0, 0.0], parent: pelvis, child: thighs, spring: {stiffness: k_hip}, damping: c_hip, range: [-0.79, 2.2]}
  - {name: knee, type: revolute, axis: [0.0, 1.0, 0.0], parent: thighs, child: shanks, parent_point: knee, spring: {stiffness: k_knee}, damping: c_knee, range: [-1.92, 0.87]}
  - {name: ankle, type: revolute, axis: [0.0, 1.0, 0.0], parent: shanks, child: feet, parent_point: ankle, spring: {stiffness: k_ankle}, damping: c_ankle, range: [-1.13, 1.13]}
  - {name: retractor, type: prismatic, parent: ground, child: actuator, parent_point: retractor, axis: [0.0, 0.0, 1.0], coordinates: [belt_payout]}
  # Webbing slipped through the D-ring toward the shoulder, and through the buckle toward the lap (m).
  - {name: dring_slip, type: prismatic, parent: ground, child: webbing_dring, parent_point: dring, axis: [0.19, -0.15, -0.20], coordinates: [slip_dring]}
  - {name: buckle_slip, type: prismatic, parent: ground, child: webbing_buckle, parent_point: buckle, axis: [0.13, 0.08, 0.13], coordinates: [slip_buckle]}

contacts:
  # reference.yaml's tabulated laws; each circle of radius r an ellipsoid [r, b, r].
  - {name: seat_pelvis, body: pelvis, center: buttock, semi_axes: [0.09, 0.15, 0.09], surface: [ground.cushion_rear_right, ground.cushion_front_right, ground.cushion_rear_left],
     characteristic: [[0.01, "600*f_seat_pelvis"], [0.03, "2400*f_seat_pelvis"], [0.06, "6600*f_seat_pelvis"], [0.10, "15000*f_seat_pelvis"]],
     damping: c_seat_pelvis, unloading: r_foam, friction: mu_seat}
  - {name: seat_thighs, body: thighs, center: seat, semi_axes: [0.07, 0.16, 0.07], surface: [ground.cushion_rear_right, ground.cushion_front_right, ground.cushion_rear_left],
     characteristic: [[0.01, "600*f_seat_thighs"], [0.03, "2400*f_seat_thighs"], [0.06, "6600*f_seat_thighs"], [0.10, "15000*f_seat_thighs"]],
     damping: c_seat_thighs, unloading: r_foam, friction: mu_seat}
  - {name: back_lower, body: thorax_lower, center: back, semi_axes: [0.10, 0.17, 0.10], surface: [ground.back_bottom_right, ground.back_bottom_left, ground.back_top_right],
     characteristic: [[0.01, "400*f_back_lower"], [0.04, "2500*f_back_lower"], [0.08, "8000*f_back_lower"]],
     damping: c_back_lower, unloading: r_foam, friction: mu_seat}
  - {name: back_upper, body: thorax_upper, center: back, semi_axes: [0.10, 0.17, 0.10], surface: [ground.back_bottom_right, ground.back_bottom_left, ground.back_top_right],
     characteristic: [[0.01, "400*f_back_upper"], [0.04, "2500*f_back_upper"], [0.08, "8000*f_back_upper"]],
     damping: c_back_upper, unloading: r_foam, friction: mu_seat}
  - {name: knee_bolster, body: thighs, center: kneecap, semi_axes: [0.05, 0.15, 0.05], surface: [ground.bolster_low_right, ground.bolster_high_right, ground.bolster_low_left],
     characteristic: [[0.01, "1500*f_knee_bolster"], [0.03, "6000*f_knee_bolster"], [0.05, "14000*f_knee_bolster"]],
     damping: c_knee_bolster, unloading: r_trim}
  - {name: floor_heel, body: feet, center: heel, semi_axes: [0.04, 0.15, 0.04], surface: [ground.floor_rear_right, ground.floor_front_right, ground.floor_rear_left],
     characteristic: [[0.005, "1000*f_heel"], [0.02, "5000*f_heel"], [0.04, "13000*f_heel"]],
     damping: c_heel, unloading: r_trim}
  - {name: toeboard, body: feet, center: toe, semi_axes: [0.04, 0.15, 0.04], surface: [ground.toeboard_low_right, ground.toeboard_high_right, ground.toeboard_low_left],
     characteristic: [[0.005, "1000*f_toe"], [0.02, "5000*f_toe"], [0.04, "13000*f_toe"]],
     damping: c_toe, unloading: r_trim}

loads:
  - {name: belt_actuator, input: u, point: actuator.belt, direction: [0.0, 0.0, -1.0]}

belts:
  - name: belt
    path:
      - {point: actuator.belt}
      - {point: ground.dring, friction: beta_dring, slip: slip_dring}
      - {point: shoulder_belt.belt}
      - {point: sternum.belt}
      - {point: ground.buckle, friction: beta_buckle, slip: slip_buckle}
      - {point: pelvis.lap_right}
      - {point: pelvis.lap_left}
      - {point: ground.anchor}
    strain_stiffness: ea_webbing
    strain_damping: ca_webbing
    slip_velocity: 0.01

outputs:
  - {name: a_chest, kind: acceleration, point: thorax_upper.accelerometer, component: resultant}
  - {name: a_chest_x, kind: acceleration, point: thorax_upper.accelerometer, component: x}
  - {name: a_chest_y, kind: acceleration, point: thorax_upper.accelerometer, component: y}
  - {name: a_chest_z, kind: acceleration, point: thorax_upper.accelerometer, component: z}
  - {name: x_belt, kind: coordinate, coordinate: belt_payout}
  - {name: F_retractor, kind: force, element: belt, span: 0}
  - {name: F_shoulder, kind: force, element: belt, span: 1}
  - {name: F_lap, kind: force, element: belt, span: 2}
  - {name: chest_x, kind: position, point: thorax_upper.accelerometer, component: x}
  - {name: chest_y, kind: position, point: thorax_upper.accelerometer, component: y}
  - {name: head_y, kind: position, point: head.com, component: y}
  - {name: pelvis_z, kind: position, point: pelvis.origin, component: z}
  - {name: D_chest, kind: coordinate, coordinate: chest_deflection}
  - {name: belt_on_shoulder, kind: coordinate, coordinate: shoulder_belt_y}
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
  - {name: head_roll, kind: angle, body: head, component: x, sequence: yxz}
  - {name: torso_twist, kind: angle, body: thorax_upper, component: z, sequence: yxz}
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
  shoulder_belt: shoulder_belt_y
  seat_forces: [F_seat, F_seat_thighs]
  occupant: [pelvis, abdomen, thorax_lower, thorax_upper, sternum, neck, head, upper_arms, forearms, hands, thighs, shanks, feet]
