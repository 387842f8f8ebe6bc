//! The validated spec: names resolved to indices, joints in tree order, values as expressions
//! over the run-time parameters. Everything downstream (kinematics, Lagrange, emission) reads
//! only this.

use super::expr::Expr;

/// A vector of expressions in the model's space: `[x, z]` in a planar model, `[x, y, z]` in a
/// spatial one ([`Space`]).
pub type Vector = Vec<Expr>;

/// Where a model lives: the x-z plane (the default) or space.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// Points `[x, z]`, one angle per body, a scalar inertia about the axis normal to the plane.
    Planar,
    /// Points `[x, y, z]`, a rotation matrix per body, a full inertia tensor.
    Spatial,
}

impl Space {
    /// The number of components of a point or vector.
    pub fn dimension(self) -> usize {
        match self {
            Space::Planar => 2,
            Space::Spatial => 3,
        }
    }
}

#[derive(Debug, Clone)]
pub struct Spec {
    /// Model name: a lower-case identifier, also the generated module's name.
    pub name: String,
    pub description: String,
    /// The plane or space.
    pub space: Space,
    /// How the kinematics enter the equations.
    pub formulation: Formulation,
    /// SHA-256 of the spec file, hex.
    pub hash: String,
    /// Gravity in ground axes, m/s^2.
    pub gravity: Vector,
    /// Run-time parameters, in the order of the generated parameter array.
    pub parameters: Vec<Parameter>,
    pub inputs: Vec<Input>,
    pub field: Option<Field>,
    pub bodies: Vec<Body>,
    /// Joints in tree order: a joint's parent body is placed by an earlier joint (or is ground).
    pub joints: Vec<Joint>,
    /// Generalized coordinates in the order of the generated arrays.
    pub coordinates: Vec<Coordinate>,
    pub springs: Vec<Spring>,
    pub contacts: Vec<Contact>,
    pub loads: Vec<Load>,
    pub belts: Vec<Belt>,
    pub outputs: Vec<Output>,
    /// What the analyses read of the model.
    pub roles: Roles,
}

/// The channels and bodies the analyses (crash, estimation, identification, robustness) read,
/// as declared in the spec's `roles:` section; `None` (or an empty list) where the spec declares
/// none, so that an analysis that needs one can say so.
#[derive(Debug, Clone, Default)]
pub struct Roles {
    /// Index into [`Spec::inputs`] (kind force): the force the belt-force controller sets (N).
    pub belt_force: Option<usize>,
    /// Index into [`Spec::inputs`] (kind field): the vehicle's deceleration (m/s^2).
    pub crash_pulse: Option<usize>,
    /// Index into [`Spec::coordinates`] (a translation): webbing paid out of the retractor (m),
    /// which the locked retractor holds.
    pub belt_payout: Option<usize>,
    /// Indices into [`Spec::outputs`]: the belt displacement the retractor's sensor measures
    /// (m), the estimators' measurement.
    pub belt_displacement: Option<usize>,
    /// The chest's forward acceleration (m/s^2, inertial): what the controller tracks and the
    /// estimators estimate.
    pub chest_acceleration: Option<usize>,
    /// The chest's vertical acceleration (m/s^2, inertial): with the forward one, the axes the
    /// injury criteria filter before forming the resultant (SAE J211).
    pub chest_vertical_acceleration: Option<usize>,
    /// The chest's lateral acceleration (m/s^2, inertial, y to the left): in a spatial model,
    /// the third axis of the criteria's resultant.
    pub chest_lateral_acceleration: Option<usize>,
    /// The chest's resultant acceleration (m/s^2, inertial, unfiltered): what the estimators
    /// are scored on.
    pub chest_resultant: Option<usize>,
    /// The chest's forward position in the vehicle (m): the excursion.
    pub chest_position: Option<usize>,
    /// The pelvis's height in the vehicle (m): the plausibility check of the seated posture.
    pub pelvis_height: Option<usize>,
    /// The head's forward acceleration (m/s^2, inertial), written with the crash's results (ISO-MME `11HEAD`).
    pub head_acceleration: Option<usize>,
    /// The head's vertical acceleration (m/s^2, inertial, z up).
    pub head_vertical_acceleration: Option<usize>,
    /// The pelvis's forward acceleration (m/s^2, inertial), written with the crash's results (ISO-MME `11PELV`).
    pub pelvis_acceleration: Option<usize>,
    /// The pelvis's vertical acceleration (m/s^2, inertial, z up).
    pub pelvis_vertical_acceleration: Option<usize>,
    /// The head's lateral position in the vehicle (m, y to the left): the head's lateral
    /// excursion.
    pub head_lateral_position: Option<usize>,
    /// Index into [`Spec::parameters`] (rad): the angle of the crash pulse's direction from x
    /// towards y, which the field's direction is written in (an oblique crash).
    pub pulse_angle: Option<usize>,
    /// Index into [`Spec::coordinates`] (a translation with a declared range): where the
    /// diagonal belt lies across the shoulder (m); its range is the shoulder's extent, beyond
    /// which the webbing has slipped off.
    pub shoulder_belt: Option<usize>,
    /// The seat-cushion contact forces (N), summed by the plausibility check.
    pub seat_forces: Option<Vec<usize>>,
    /// Indices into [`Spec::bodies`]: the occupant's bodies, whose masses and inertias an
    /// analysis scales with the occupant's size.
    pub occupant: Option<Vec<usize>>,
}

#[derive(Debug, Clone)]
pub struct Parameter {
    pub name: String,
    pub unit: String,
    pub default: f64,
    pub min: f64,
    pub max: f64,
    pub uncertain: bool,
    pub description: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    Force,
    Field,
}

#[derive(Debug, Clone)]
pub struct Input {
    pub name: String,
    pub unit: String,
    pub kind: InputKind,
    /// Physical meaning and sign convention: the spec's `description`, or derived from the
    /// input's use ([`super::describe`]).
    pub description: String,
}

/// The acceleration field: every body feels `m * w * direction` with `w` the input.
#[derive(Debug, Clone)]
pub struct Field {
    pub input: usize,
    pub direction: Vector,
}

#[derive(Debug, Clone)]
pub struct Body {
    pub name: String,
    pub mass: Expr,
    /// Inertia about the centre of mass, kg m^2: planar, `[I]` about the axis normal to the
    /// plane; spatial, the tensor's entries in body axes `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`
    /// (the matrix entries: `Ixy = -∫ x y dm`).
    pub inertia: Vec<Expr>,
    /// Centre of mass in the body frame, m.
    pub com: Vector,
    /// Named body-fixed points in the body frame, m.
    pub points: Vec<(String, Vector)>,
}

/// How body positions enter T, V and the element laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Formulation {
    /// Closed-form trees in the coordinates, T from angle differences: the textbook equations,
    /// compact for a few bodies, growing as about n^4 for a chain of n.
    Expanded,
    /// Each frame's cos and sin and each body's origin an intermediate defined from its parent's,
    /// velocities and their derivatives by the chain rule, and k in Kane's form (spatial models,
    /// whose frames are intermediates in both formulations, differ in k alone): about n^3 for a
    /// chain of n.
    Recursive,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisFrame {
    Parent,
    Ground,
}

#[derive(Debug, Clone)]
pub enum JointKind {
    /// One rotation coordinate: child frame = parent frame rotated by q, in a planar model about
    /// the plane's normal (`axis` None), in a spatial one about the unit `axis` (parent frame,
    /// which the rotation leaves fixed).
    Revolute { axis: Option<Vector> },
    /// One translation coordinate along a unit axis fixed in the parent frame or in ground.
    Prismatic { axis: Vector, frame: AxisFrame },
    /// Floating in the plane: x, z (ground axes) and pitch; only from ground.
    Planar,
    /// Spatial: three successive rotations about the axes `sequence` (0 x, 1 y, 2 z) of the
    /// frame turned by the rotations before, `R = E_a(q1) E_b(q2) E_c(q3)`.
    Spherical { sequence: [usize; 3] },
    /// Spatial: three translations along the parent's axes, then a [`JointKind::Spherical`].
    Free { sequence: [usize; 3] },
    /// Spatial: a universal (Hooke's) joint, two rotations about perpendicular unit axes, the
    /// first in the parent's axes, the second in the frame the first turned:
    /// `R = E(a1, q1) E(a2, q2)`.
    Universal { axes: [Vector; 2] },
}

impl JointKind {
    /// The kind as the spec writes it (`revolute`, `spherical`, ...).
    pub fn label(&self) -> &'static str {
        match self {
            JointKind::Revolute { .. } => "revolute",
            JointKind::Prismatic { .. } => "prismatic",
            JointKind::Planar => "planar",
            JointKind::Spherical { .. } => "spherical",
            JointKind::Free { .. } => "free",
            JointKind::Universal { .. } => "universal",
        }
    }
}

#[derive(Debug, Clone)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    /// Parent body, `None` for ground.
    pub parent: Option<usize>,
    pub child: usize,
    /// Joint location in the parent frame (ground axes for ground), m.
    pub parent_at: Vector,
    /// Joint location in the child frame, m.
    pub child_at: Vector,
    /// Indices into [`Spec::coordinates`].
    pub coordinates: Vec<usize>,
    /// Linear springs on the joint's coordinates, one per coordinate in their order (empty:
    /// none): stiffness (N/m or N m/rad) and rest value.
    pub spring: Vec<(Expr, Expr)>,
    /// Linear dampers on the joint's coordinates, one per coordinate (empty: none), N s/m or
    /// N m s/rad.
    pub damping: Vec<Expr>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateKind {
    Translation,
    Rotation,
}

#[derive(Debug, Clone)]
pub struct Coordinate {
    pub name: String,
    pub kind: CoordinateKind,
    pub initial_position: f64,
    pub initial_velocity: f64,
    /// The range `[min, max]` (m or rad) the model is meant for, as the spec declares it
    /// (`range`, `ranges`); `[-inf, +inf]` when undeclared. Metadata for the analyses, which
    /// flag a run that leaves it; the equations do not use it.
    pub range: [f64; 2],
}

impl Coordinate {
    /// `m` for a translation, `rad` for a rotation.
    pub fn unit(&self) -> &'static str {
        match self.kind {
            CoordinateKind::Translation => "m",
            CoordinateKind::Rotation => "rad",
        }
    }
}

/// A point fixed in a body (or in ground), in that frame.
#[derive(Debug, Clone)]
pub struct PointRef {
    /// `body.point` as written, for messages and reports.
    pub label: String,
    /// `None` for ground.
    pub body: Option<usize>,
    pub local: Vector,
}

#[derive(Debug, Clone)]
pub struct Spring {
    pub name: String,
    pub from: PointRef,
    pub to: PointRef,
    pub stiffness: Expr,
    pub rest_length: Expr,
    pub damping: Expr,
}

/// A contact's shape on its body, m.
#[derive(Debug, Clone)]
pub enum Shape {
    /// Planar.
    Circle { radius: Expr },
    /// Planar: semi-axes along the ellipse's own x and z, rotated by `angle` (rad) in the body
    /// frame.
    Ellipse { a: Expr, b: Expr, angle: Expr },
    /// Spatial.
    Sphere { radius: Expr },
    /// Spatial: semi-axes along the body's x, y and z axes.
    Ellipsoid { semi_axes: [Expr; 3] },
}

/// The ground surface a contact's shape presses on.
#[derive(Debug, Clone)]
pub enum Surface {
    /// Planar: the segment from -> to; the free side is to its left (the normal is the
    /// direction turned by +90 degrees, from x towards z).
    Segment([PointRef; 2]),
    /// Spatial: the parallelogram with corner `c0` and edges `c0 -> c1` and `c0 -> c2`; the
    /// free side is along `(c1 - c0) x (c2 - c0)`.
    Patch([PointRef; 3]),
}

impl Surface {
    /// The points that define the surface, in spec order.
    pub fn points(&self) -> &[PointRef] {
        match self {
            Surface::Segment(p) => p,
            Surface::Patch(p) => p,
        }
    }
}

#[derive(Debug, Clone)]
pub struct Contact {
    pub name: String,
    pub body: usize,
    pub center: Vector,
    pub shape: Shape,
    pub surface: Surface,
    pub elastic: ContactElastic,
    pub damping: Expr,
    /// Hysteresis: while the penetration decreases the elastic force is scaled by `ratio`
    /// (0 < ratio <= 1), switched smoothly over the penetration rate `velocity` (m/s).
    pub unloading: Option<Unloading>,
    /// Tangential friction: regularized Coulomb, `-mu N v_t / sqrt(v_t^2 + eps^2)` at the
    /// contact point against its sliding velocity v_t along the surface.
    pub friction: Option<ContactFriction>,
}

/// The friction law of a contact: coefficient `coefficient` (mu, >= 0) regularized over the
/// sliding velocity `velocity` (eps, m/s, > 0).
#[derive(Debug, Clone)]
pub struct ContactFriction {
    pub coefficient: Expr,
    pub velocity: Expr,
}

/// The elastic part of a contact's force as a function of the penetration d (m).
#[derive(Debug, Clone)]
pub enum ContactElastic {
    /// k d, N/m.
    Linear(Expr),
    /// Piecewise linear through (0, 0) and the points (d_i m, F_i N), d_i strictly increasing,
    /// extended beyond the last point with the last slope.
    Table(Vec<(Expr, Expr)>),
}

#[derive(Debug, Clone)]
pub struct Unloading {
    pub ratio: Expr,
    pub velocity: Expr,
}

#[derive(Debug, Clone)]
pub struct Load {
    pub name: String,
    pub input: usize,
    pub point: PointRef,
    /// Direction in ground axes; the force is `input * direction`, N.
    pub direction: Vector,
}

#[derive(Debug, Clone)]
pub struct PathPoint {
    pub point: PointRef,
    /// Capstan friction coefficient of a fixed pulley; `None` for a frictionless guide or an end.
    pub friction: Option<Expr>,
    /// The coordinate (m) of the webbing that has slipped through this pulley downstream, in a
    /// belt with elastic spans.
    pub slip: Option<usize>,
}

#[derive(Debug, Clone)]
pub struct Belt {
    pub name: String,
    /// From the driven end to the anchor.
    pub path: Vec<PathPoint>,
    pub compliance: BeltCompliance,
    /// Slip speed at which the friction direction has reached 71 % of its full value, m/s.
    pub slip_velocity: Expr,
}

/// Where a belt stretches.
#[derive(Debug, Clone)]
pub enum BeltCompliance {
    /// Only span 0 (driven end to the first pulley) stretches, with stiffness (N/m) and damping
    /// (N s/m) on the whole belt's length; later spans are inextensible.
    Lumped {
        stiffness: Expr,
        damping: Expr,
        /// Belt length at zero tension, m.
        rest_length: Expr,
    },
    /// Every span stretches: webbing stiffness per unit strain (N) and damping per unit strain
    /// rate (N s), each span with its own unstretched length, the webbing slipping through the
    /// pulleys along their `slip` coordinates.
    Spans {
        strain_stiffness: Expr,
        strain_damping: Expr,
        /// Unstretched span lengths at zero slip, m.
        rest_lengths: Vec<Expr>,
    },
}

impl Belt {
    /// Indices into `path` of the friction pulleys: they split the belt into spans.
    pub fn pulleys(&self) -> Vec<usize> {
        (0..self.path.len())
            .filter(|&i| self.path[i].friction.is_some())
            .collect()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Component {
    X,
    /// Spatial models only.
    Y,
    Z,
    Resultant,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    Ground,
    Body,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Element {
    Spring(usize),
    Contact(usize),
    Belt(usize),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Derivative {
    Position,
    Velocity,
    Acceleration,
}

#[derive(Debug, Clone)]
pub enum OutputKind {
    /// A point's position, velocity or acceleration. `inertial` adds the frame acceleration
    /// `-w * direction` of the field to accelerations (what an accelerometer on the body reads,
    /// gravity excluded).
    Point {
        point: PointRef,
        derivative: Derivative,
        component: Component,
        frame: Frame,
        inertial: bool,
    },
    Coordinate(usize),
    /// A body's orientation relative to ground's axes, rad.
    Angle {
        body: usize,
        angle: BodyAngle,
    },
    /// A body's angular velocity, rad/s: in the plane (`component` `None`) the rate of its angle,
    /// counterclockwise from x towards z; in space a component in ground or body axes, or the
    /// magnitude.
    AngularVelocity {
        body: usize,
        component: Option<Component>,
        frame: Frame,
    },
    /// Tension or normal force of an element (for a belt: of span `span`), N.
    Force {
        element: Element,
        span: usize,
    },
    /// Power dissipated by friction, W (never negative): by the capstan friction in all
    /// pulleys of a belt, or at a contact with friction.
    FrictionPower {
        element: Element,
    },
}

/// Which angle of a body's orientation an `angle` output is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyAngle {
    /// A planar body's angle, counterclockwise from x towards z.
    Planar,
    /// The angle about `sequence[step]` of the successive rotations about the body-fixed axes
    /// `sequence` (0 x, 1 y, 2 z; three different axes) that turn ground's axes into the body's.
    Successive { sequence: [usize; 3], step: usize },
    /// The angle of the single rotation that turns ground's axes into the body's, in [0, pi].
    Single,
}

#[derive(Debug, Clone)]
pub struct Output {
    pub name: String,
    pub unit: String,
    pub kind: OutputKind,
    /// Physical meaning and sign convention: the spec's `description`, or derived from the
    /// definition ([`super::describe`]).
    pub description: String,
}

/// A force element and the run-time parameters of its force law, for the generated metadata.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ElementParameters {
    pub name: String,
    /// The generated `ElementKind` variant.
    pub kind: &'static str,
    /// Sorted, without duplicates.
    pub parameters: Vec<usize>,
}

impl Spec {
    /// The force elements in spec order (joint springs, springs, contacts, belts with their
    /// pulleys) with the parameters of their force laws: zeroing them removes the force.
    pub fn elements(&self) -> Vec<ElementParameters> {
        let mut out = Vec::new();
        let mut push = |name: String, kind, exprs: Vec<&Expr>| {
            let mut parameters = Vec::new();
            for e in exprs {
                e.parameters(&mut parameters);
            }
            parameters.sort_unstable();
            parameters.dedup();
            out.push(ElementParameters {
                name,
                kind,
                parameters,
            });
        };
        for j in &self.joints {
            let mut exprs: Vec<&Expr> = j.spring.iter().map(|(k, _)| k).collect();
            exprs.extend(&j.damping);
            if !exprs.is_empty() {
                push(j.name.clone(), "JointSpring", exprs);
            }
        }
        for s in &self.springs {
            push(s.name.clone(), "Spring", vec![&s.stiffness, &s.damping]);
        }
        for c in &self.contacts {
            let mut exprs = vec![&c.damping];
            match &c.elastic {
                ContactElastic::Linear(k) => exprs.push(k),
                ContactElastic::Table(points) => exprs.extend(points.iter().map(|(_, f)| f)),
            }
            push(c.name.clone(), "Contact", exprs);
            if let Some(friction) = &c.friction {
                push(
                    format!("{}.friction", c.name),
                    "ContactFriction",
                    vec![&friction.coefficient],
                );
            }
        }
        for b in &self.belts {
            let exprs = match &b.compliance {
                BeltCompliance::Lumped {
                    stiffness, damping, ..
                } => vec![stiffness, damping],
                BeltCompliance::Spans {
                    strain_stiffness,
                    strain_damping,
                    ..
                } => vec![strain_stiffness, strain_damping],
            };
            push(b.name.clone(), "Belt", exprs);
            for p in &b.path {
                if let Some(friction) = &p.friction {
                    let point = p.point.label.rsplit('.').next().unwrap_or(&p.point.label);
                    push(format!("{}.{point}", b.name), "Pulley", vec![friction]);
                }
            }
        }
        out
    }
}
