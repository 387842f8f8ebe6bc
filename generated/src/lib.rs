//! Generated multibody dynamics: one module per spec in model-spec/ (in `models/`, written by
//! the generator: never edit them by hand), and the interface they share (this file, written by
//! hand, with [`tree_ldl`], the general form of the factorization of M the models emit).
//!
//! Every model implements [`Model`]: M(q) qdd = k(q, qd) + Q_nc(q, qd, u), with parameters passed at
//! run time (defaults from the spec in [`ModelInfo::parameters`]). Arrays are row-major; SI units.
//! Usable from `no_std` code: nothing here allocates.
#![no_std]

/// The `Model` implementation of a generated model module: slices checked into the fixed-size
/// arrays of the module's functions.
macro_rules! impl_model {
    ($model:ident) => {
        impl $crate::Model for $model {
            fn info(&self) -> &'static $crate::ModelInfo {
                &INFO
            }
            fn mass_matrix(&self, p: &[f64], q: &[f64], m: &mut [f64]) {
                mass_matrix($crate::fixed(p), $crate::fixed(q), $crate::fixed_mut(m))
            }
            fn bias_forces(&self, p: &[f64], q: &[f64], qd: &[f64], k: &mut [f64]) {
                bias_forces(
                    $crate::fixed(p),
                    $crate::fixed(q),
                    $crate::fixed(qd),
                    $crate::fixed_mut(k),
                )
            }
            fn nonconservative_forces(
                &self,
                p: &[f64],
                q: &[f64],
                qd: &[f64],
                u: &[f64],
                qnc: &mut [f64],
            ) {
                nonconservative_forces(
                    $crate::fixed(p),
                    $crate::fixed(q),
                    $crate::fixed(qd),
                    $crate::fixed(u),
                    $crate::fixed_mut(qnc),
                )
            }
            fn dynamics(
                &self,
                p: &[f64],
                q: &[f64],
                qd: &[f64],
                u: &[f64],
                m: &mut [f64],
                f: &mut [f64],
            ) {
                dynamics(
                    $crate::fixed(p),
                    $crate::fixed(q),
                    $crate::fixed(qd),
                    $crate::fixed(u),
                    $crate::fixed_mut(m),
                    $crate::fixed_mut(f),
                )
            }
            fn force_jacobians(
                &self,
                p: &[f64],
                q: &[f64],
                qd: &[f64],
                u: &[f64],
                df_dq: &mut [f64],
                df_dqd: &mut [f64],
                df_du: &mut [f64],
            ) {
                force_jacobians(
                    $crate::fixed(p),
                    $crate::fixed(q),
                    $crate::fixed(qd),
                    $crate::fixed(u),
                    $crate::fixed_mut(df_dq),
                    $crate::fixed_mut(df_dqd),
                    $crate::fixed_mut(df_du),
                )
            }
            fn mass_matrix_derivative(&self, p: &[f64], q: &[f64], a: &[f64], dma_dq: &mut [f64]) {
                mass_matrix_derivative(
                    $crate::fixed(p),
                    $crate::fixed(q),
                    $crate::fixed(a),
                    $crate::fixed_mut(dma_dq),
                )
            }
            fn outputs(
                &self,
                p: &[f64],
                q: &[f64],
                qd: &[f64],
                qdd: &[f64],
                u: &[f64],
                y: &mut [f64],
            ) {
                outputs(
                    $crate::fixed(p),
                    $crate::fixed(q),
                    $crate::fixed(qd),
                    $crate::fixed(qdd),
                    $crate::fixed(u),
                    $crate::fixed_mut(y),
                )
            }
            fn output_jacobians(
                &self,
                p: &[f64],
                q: &[f64],
                qd: &[f64],
                qdd: &[f64],
                u: &[f64],
                dy_dq: &mut [f64],
                dy_dqd: &mut [f64],
                dy_dqdd: &mut [f64],
                dy_du: &mut [f64],
            ) {
                output_jacobians(
                    $crate::fixed(p),
                    $crate::fixed(q),
                    $crate::fixed(qd),
                    $crate::fixed(qdd),
                    $crate::fixed(u),
                    $crate::fixed_mut(dy_dq),
                    $crate::fixed_mut(dy_dqd),
                    $crate::fixed_mut(dy_dqdd),
                    $crate::fixed_mut(dy_du),
                )
            }
            fn energy(&self, p: &[f64], q: &[f64], qd: &[f64]) -> [f64; 2] {
                energy($crate::fixed(p), $crate::fixed(q), $crate::fixed(qd))
            }
            fn factor_mass(&self, m: &mut [f64]) -> Result<(), usize> {
                factor_mass($crate::fixed_mut(m))
            }
            fn solve_mass(&self, l: &[f64], b: &mut [f64]) {
                solve_mass($crate::fixed(l), $crate::fixed_mut(b))
            }
            fn drawing(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], g: &mut [f64]) {
                g.copy_from_slice(&drawing(
                    $crate::fixed(p),
                    $crate::fixed(q),
                    $crate::fixed(qd),
                    $crate::fixed(u),
                ))
            }
        }
    };
}

/// The generated model modules and [`MODELS`], their list. Formatted by the generator, so
/// rustfmt leaves them alone; the lints relaxed here are those that long generated equations
/// trip without being wrong: literals that happen to be close to a constant (0.3183 is not
/// 1/pi), spec names that are not snake case (`F_seat`) nor upper case (the named indices
/// `output::a_chest`, `coordinate::lumbar`), and long functions.
#[rustfmt::skip]
#[allow(
    non_snake_case,
    non_upper_case_globals,
    clippy::approx_constant,
    clippy::too_many_lines
)]
mod models;
pub mod tree_ldl;

pub use models::*;

/// The generated model called `name` (the spec's `name`).
pub fn model(name: &str) -> Option<&'static (dyn Model + Sync)> {
    MODELS.iter().copied().find(|m| m.info().name == name)
}

/// What a generalized coordinate measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateKind {
    /// A translation in m.
    Translation,
    /// A rotation in rad.
    Rotation,
}

/// One generalized coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coordinate {
    pub name: &'static str,
    pub kind: CoordinateKind,
    /// Initial position from the spec (m or rad).
    pub initial_position: f64,
    /// Initial velocity from the spec (m/s or rad/s).
    pub initial_velocity: f64,
    /// The range `[min, max]` (m or rad) the model is meant for, as the spec declares it
    /// (a joint's `range` or `ranges`): a run that leaves it is outside the model's validity
    /// (a joint bent beyond the occupant's range of motion). `[-inf, +inf]` when undeclared.
    pub range: [f64; 2],
}

/// One run-time parameter with the spec's default value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameter {
    pub name: &'static str,
    pub unit: &'static str,
    pub default: f64,
    pub min: f64,
    pub max: f64,
    /// Marked uncertain in the spec: a candidate for identification.
    pub uncertain: bool,
}

/// How an input enters the equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// A force (N) applied by a load element, e.g. the belt force u.
    Force,
    /// The magnitude (m/s^2) of the acceleration field acting on every body, e.g. the crash pulse w.
    Field,
}

/// One input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    pub name: &'static str,
    pub unit: &'static str,
    pub kind: InputKind,
    /// What the input is and its sign convention, one sentence: the spec's `description`, or
    /// derived by the generator from the load or field it drives and its role (the belt force
    /// "positive retracts webbing into the retractor", the crash pulse "positive while the
    /// vehicle decelerates").
    pub description: &'static str,
}

/// One output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    pub name: &'static str,
    pub unit: &'static str,
    /// What the output measures and its sign convention, one sentence: the spec's
    /// `description`, or derived by the generator from its kind, point, component, frame or
    /// element and its role (the chest's forward acceleration "negative while the point slows
    /// down moving along +x").
    pub description: &'static str,
}

/// What kind of force element an [`Element`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementKind {
    /// The spring and damper on a joint's coordinate.
    JointSpring,
    /// A point-to-point spring-damper.
    Spring,
    /// A Kelvin contact with the interior: its normal force.
    Contact,
    /// A contact's tangential (regularized Coulomb) friction: its coefficient. Its force vanishes
    /// at rest, where its slope, mu F_n / eps, is the regularization's and no motion's: the
    /// analyses that work at rest (the settling's equilibrium, the linearizations at zero
    /// velocity) leave it out.
    ContactFriction,
    /// A belt's elasticity (and damping).
    Belt,
    /// The capstan friction of one of a belt's pulleys.
    Pulley,
}

/// A force element and the run-time parameters of its force law (stiffness, damping, table
/// forces, friction; not its geometry): with all of them zero the element exerts no force, which
/// is how a sensitivity analysis switches it off. Elements may share parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Element {
    pub name: &'static str,
    pub kind: ElementKind,
    /// Indices into [`ModelInfo::parameters`].
    pub parameters: &'static [usize],
}

/// Dimensions and names of a model, in the order of every array the model reads or writes.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    pub name: &'static str,
    /// SHA-256 of the spec file the model was generated from.
    pub spec_hash: &'static str,
    /// Name and version of the generator.
    pub generator: &'static str,
    pub coordinates: &'static [Coordinate],
    pub parameters: &'static [Parameter],
    pub inputs: &'static [Input],
    pub outputs: &'static [Output],
    /// The force elements, in spec order: joint springs, springs, contacts (each contact, then
    /// its friction if it has one), belts (each belt's elasticity, then its pulleys).
    pub elements: &'static [Element],
    /// The spec's file name (`design.yaml`), for messages that point into it.
    pub spec_file: &'static str,
    /// What the analyses read of the model.
    pub roles: Roles,
    /// What a drawing of the model shows, and where [`Model::drawing`] writes it.
    pub drawing: Drawing,
    /// Where the rotation sequences of the spherical and free joints are singular, in spec
    /// order (empty for a planar model).
    pub singularities: &'static [Singularity],
    /// For each coordinate k, its path to the root of the tree along which M(q) factors
    /// without fill-in, root first and k excluded: every nonzero M_ki below the diagonal, and
    /// every one the factorization fills in, has i on it. From M's symbolic sparsity; on a
    /// kinematic tree listed parents first it is the coordinates' tree (the arms, legs and head
    /// are branches off the spine). [`Model::factor_mass`] works along it.
    pub mass_paths: &'static [&'static [usize]],
}

/// Where a spherical or free joint's three successive rotations are singular: there its first
/// and third axes line up, the angles' rates are not determined by the angular velocity and M
/// is singular. That is where the middle angle's cosine is zero for a Tait-Bryan sequence
/// (`zyx`: pitch +-pi/2), its sine for a proper Euler one (`zxz`: nutation 0 or pi).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Singularity {
    pub joint: &'static str,
    /// The rotation sequence, e.g. `zyx`.
    pub sequence: &'static str,
    /// Into [`ModelInfo::coordinates`]: the middle angle.
    pub coordinate: usize,
}

impl Singularity {
    /// Whether the first and third axes are the same (`zxz`), else all three differ (`zyx`).
    pub fn proper_euler(&self) -> bool {
        let axes = self.sequence.as_bytes();
        axes[0] == axes[2]
    }

    /// |cos| (Tait-Bryan) or |sin| (proper Euler) of the middle angle in `q`: 0 at the
    /// singular configuration, 1 farthest from it.
    pub fn clearance(&self, q: &[f64]) -> f64 {
        let angle = q[self.coordinate];
        let clearance = if self.proper_euler() {
            math::sin(angle)
        } else {
            math::cos(angle)
        };
        clearance.abs()
    }
}

/// What a drawing of a model shows at a state (an animation of a crash, say), as the layout of
/// the array g that [`Model::drawing`] fills: first `scalars` values at the indices the bodies,
/// contacts and belts name, then every drawn point's position in the ground (for the occupant
/// models: vehicle) frame, x then z (planar) or x, y, z (spatial) in m, in the order of
/// `points` ([`Drawing::components`]).
/// Points are referred to by name. Generated from the spec's geometry, so it draws any model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drawing {
    /// The number of entries of g.
    pub entries: usize,
    /// The number of scalars before the points.
    pub scalars: usize,
    /// Each point's components: 2 (`[x, z]`, a planar model) or 3 (`[x, y, z]`, a spatial one).
    pub dimensions: usize,
    pub points: &'static [DrawnPoint],
    pub bodies: &'static [DrawnBody],
    pub contacts: &'static [DrawnContact],
    pub springs: &'static [DrawnSpring],
    pub belts: &'static [DrawnBelt],
}

impl Drawing {
    /// Nothing to draw (hand-written test models).
    pub const NONE: Drawing = Drawing {
        entries: 0,
        scalars: 0,
        dimensions: 2,
        points: &[],
        bodies: &[],
        contacts: &[],
        springs: &[],
        belts: &[],
    };

    /// The index in `points` of the point called `name`.
    pub fn point(&self, name: &str) -> Option<usize> {
        self.points.iter().position(|p| p.name == name)
    }

    /// The position [x, z] (m) in g of the point called `name` (a planar model's).
    pub fn position(&self, g: &[f64], name: &str) -> Option<[f64; 2]> {
        let i = self.scalars + 2 * self.point(name)?;
        Some([g[i], g[i + 1]])
    }

    /// The position (m) in g of the point called `name`: `[x, z]` or `[x, y, z]`.
    pub fn components<'g>(&self, g: &'g [f64], name: &str) -> Option<&'g [f64]> {
        let i = self.scalars + self.dimensions * self.point(name)?;
        Some(&g[i..i + self.dimensions])
    }
}

/// A drawn point: `body.point`, `body.com`, `joint.parent` or `joint.child` (the joint's location
/// on its parent and on its child), `contact.center` or `ground.point`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DrawnPoint {
    pub name: &'static str,
    /// Into [`Drawing::bodies`] (the spec's bodies); `None`: fixed to ground.
    pub body: Option<usize>,
}

/// A body: its centre of mass, named points and joints (its own first, then its children's: the
/// segments between them are its skeleton), by name, and the g index of its orientation: in a
/// planar model the cosine of its absolute angle (the sine follows), in a spatial one the nine
/// entries of its rotation matrix R (body axes to ground), row by row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DrawnBody {
    pub name: &'static str,
    pub com: &'static str,
    pub points: &'static [&'static str],
    pub joints: &'static [&'static str],
    pub orientation: usize,
}

/// A contact's shape: g indices of its sizes (m) and, for an ellipse, its angle in the body
/// frame (rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrawnShape {
    Circle {
        radius: usize,
    },
    Ellipse {
        a: usize,
        b: usize,
        angle: usize,
    },
    /// Spatial.
    Sphere {
        radius: usize,
    },
    /// Spatial: semi-axes along the body's x, y and z axes.
    Ellipsoid {
        a: usize,
        b: usize,
        c: usize,
    },
}

/// A contact: its body (into [`Drawing::bodies`]), centre and shape, and the two ground points of
/// its surface segment (the free side to the left of the first -> the second).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DrawnContact {
    pub name: &'static str,
    pub body: usize,
    pub center: &'static str,
    pub shape: DrawnShape,
    /// Planar: the segment's two points; spatial: the patch's corner and its two edges' ends.
    pub surface: &'static [&'static str],
}

/// A point-to-point spring between two drawn points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DrawnSpring {
    pub name: &'static str,
    pub ends: [&'static str; 2],
}

/// A belt: its path points (driven end to anchor), where along the path each span starts (a
/// span runs from the driven end or a friction pulley to the next pulley or the anchor, with one
/// tension), and the g index of span 0's tension (N); span k's is at `tensions + k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DrawnBelt {
    pub name: &'static str,
    pub path: &'static [&'static str],
    pub spans: &'static [usize],
    pub tensions: usize,
}

/// The channels and bodies that the analyses (crash, estimation, identification, robustness)
/// read, as the spec's `roles:` section declares them (model-spec/README.md): indices into the
/// arrays of [`ModelInfo`], `None` where the spec declares none. The generated equations never
/// read them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Roles {
    /// Into [`ModelInfo::inputs`] (kind force): the force the belt-force controller sets, N.
    pub belt_force: Option<usize>,
    /// Into [`ModelInfo::inputs`] (kind field): the vehicle's deceleration, m/s^2.
    pub crash_pulse: Option<usize>,
    /// Into [`ModelInfo::coordinates`] (a translation): webbing paid out of the retractor, m.
    pub belt_payout: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the belt displacement the retractor's sensor measures, m.
    pub belt_displacement: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the chest's forward acceleration (inertial), m/s^2.
    pub chest_acceleration: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the chest's vertical acceleration (inertial), m/s^2.
    pub chest_vertical_acceleration: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the chest's lateral acceleration (m/s^2, inertial, y to
    /// the left); a spatial model's third axis of the criteria's resultant.
    pub chest_lateral_acceleration: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the chest's resultant acceleration (inertial), m/s^2.
    pub chest_resultant: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the chest's forward position in the vehicle, m.
    pub chest_position: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the pelvis's height in the vehicle, m.
    pub pelvis_height: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the head's forward acceleration (m/s^2, inertial), written with the crash's results (ISO-MME `11HEAD`).
    pub head_acceleration: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the head's vertical acceleration (m/s^2, inertial, z up).
    pub head_vertical_acceleration: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the pelvis's forward acceleration (m/s^2, inertial), written with the crash's results (ISO-MME `11PELV`).
    pub pelvis_acceleration: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the pelvis's vertical acceleration (m/s^2, inertial, z up).
    pub pelvis_vertical_acceleration: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the head's lateral position in the vehicle (m, y to the
    /// left): its lateral excursion.
    pub head_lateral_position: Option<usize>,
    /// Into [`ModelInfo::parameters`] (rad): the angle of the crash pulse's direction from x
    /// towards y, which the field's direction is written in.
    pub pulse_angle: Option<usize>,
    /// Into [`ModelInfo::coordinates`] (a translation, m): where the diagonal belt lies across
    /// the shoulder; its declared range is the shoulder's extent, beyond which the webbing has
    /// slipped off.
    pub shoulder_belt: Option<usize>,
    /// Into [`ModelInfo::outputs`]: the seat-cushion contact forces, N.
    pub seat_forces: Option<&'static [usize]>,
    /// The occupant's bodies, by what scales with the occupant's size.
    pub occupant: Option<Occupant>,
}

impl Roles {
    /// No role declared: a model that no analysis reads (hand-written test models).
    pub const NONE: Roles = Roles {
        belt_force: None,
        crash_pulse: None,
        belt_payout: None,
        belt_displacement: None,
        chest_acceleration: None,
        chest_vertical_acceleration: None,
        chest_lateral_acceleration: None,
        chest_resultant: None,
        chest_position: None,
        pelvis_height: None,
        head_acceleration: None,
        head_vertical_acceleration: None,
        pelvis_acceleration: None,
        pelvis_vertical_acceleration: None,
        head_lateral_position: None,
        pulse_angle: None,
        shoulder_belt: None,
        seat_forces: None,
        occupant: None,
    };
}

/// The occupant's bodies and the parameters of their masses and inertias.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Occupant {
    pub bodies: &'static [&'static str],
    /// Into [`ModelInfo::parameters`]: the parameters the bodies' masses are written in (kg).
    pub masses: &'static [usize],
    /// Into [`ModelInfo::parameters`]: those of their inertias that are not masses (kg m^2).
    pub inertias: &'static [usize],
}

impl ModelInfo {
    /// Number of generalized coordinates.
    pub const fn nq(&self) -> usize {
        self.coordinates.len()
    }
    /// Number of parameters.
    pub const fn np(&self) -> usize {
        self.parameters.len()
    }
    /// Number of inputs.
    pub const fn nu(&self) -> usize {
        self.inputs.len()
    }
    /// Number of outputs.
    pub const fn ny(&self) -> usize {
        self.outputs.len()
    }
}

/// The generated equations of one model. Slices must have the lengths given by [`ModelInfo`];
/// matrices are row-major (`m[i * nq + j]`).
pub trait Model {
    /// Dimensions, names and defaults.
    fn info(&self) -> &'static ModelInfo;
    /// M(q), nq x nq, symmetric positive definite.
    fn mass_matrix(&self, p: &[f64], q: &[f64], m: &mut [f64]);
    /// k(q, qd): Coriolis, centrifugal and conservative (gravity, spring) forces, nq.
    fn bias_forces(&self, p: &[f64], q: &[f64], qd: &[f64], k: &mut [f64]);
    /// Q_nc(q, qd, u): dampers, contacts, belts, loads and the acceleration field, nq.
    fn nonconservative_forces(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], qnc: &mut [f64]);
    /// M(q) and f = k + Q_nc in one pass sharing subexpressions.
    fn dynamics(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], m: &mut [f64], f: &mut [f64]);
    /// Jacobians of f = k + Q_nc: df/dq and df/dqd (nq x nq), df/du (nq x nu).
    #[allow(clippy::too_many_arguments)]
    fn force_jacobians(
        &self,
        p: &[f64],
        q: &[f64],
        qd: &[f64],
        u: &[f64],
        df_dq: &mut [f64],
        df_dqd: &mut [f64],
        df_du: &mut [f64],
    );
    /// d(M(q) a)/dq, nq x nq: the directional derivative of M along a.
    fn mass_matrix_derivative(&self, p: &[f64], q: &[f64], a: &[f64], dma_dq: &mut [f64]);
    /// Outputs y(q, qd, qdd, u), ny.
    fn outputs(&self, p: &[f64], q: &[f64], qd: &[f64], qdd: &[f64], u: &[f64], y: &mut [f64]);
    /// Jacobians of the outputs: dy/dq, dy/dqd, dy/dqdd (ny x nq), dy/du (ny x nu).
    #[allow(clippy::too_many_arguments)]
    fn output_jacobians(
        &self,
        p: &[f64],
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        u: &[f64],
        dy_dq: &mut [f64],
        dy_dqd: &mut [f64],
        dy_dqdd: &mut [f64],
        dy_du: &mut [f64],
    );
    /// Kinetic and potential energy [T, V] in J.
    fn energy(&self, p: &[f64], q: &[f64], qd: &[f64]) -> [f64; 2];
    /// Factors M (nq x nq, from [`mass_matrix`](Model::mass_matrix) or
    /// [`dynamics`](Model::dynamics)) in place as M = L^T D L along its tree
    /// ([`ModelInfo::mass_paths`]), in straight-line code for this model's tree. `Err(k)` names
    /// the first pivot, from the last coordinate, that is not positive and finite; its value is
    /// left at `m[k * nq + k]`.
    /// The default works along the tree given at run time ([`tree_ldl`]).
    fn factor_mass(&self, m: &mut [f64]) -> Result<(), usize> {
        let info = self.info();
        tree_ldl::factor(m, info.nq(), info.mass_paths)
    }
    /// Solves M x = b in place (nq) with the factor of [`factor_mass`](Model::factor_mass).
    fn solve_mass(&self, l: &[f64], b: &mut [f64]) {
        let info = self.info();
        tree_ldl::solve(l, info.nq(), info.mass_paths, b, 1)
    }
    /// Solves M X = B in place for the nq x (2 nq + nu) row-major B of a state Jacobian's
    /// right-hand sides, [df/dq - d(M qdd)/dq, df/dqd, df/du], with the same factor. Generated
    /// models keep this default, the tree walked at run time: over that many columns its compact
    /// loops are faster than straight-line code.
    fn solve_mass_state(&self, l: &[f64], b: &mut [f64]) {
        let info = self.info();
        let columns = 2 * info.nq() + info.nu();
        tree_ldl::solve(l, info.nq(), info.mass_paths, b, columns)
    }
    /// The drawing g(q, qd, u): [`ModelInfo::drawing`]'s `entries`, laid out as it says.
    /// The default, for a model with nothing to draw ([`Drawing::NONE`]), writes nothing.
    fn drawing(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], g: &mut [f64]) {
        let _ = (p, q, qd, u, g);
    }
}

/// Length-checked views of slices as the fixed-size arrays the generated functions take.
fn fixed<const N: usize>(s: &[f64]) -> &[f64; N] {
    s.try_into().expect("slice length must match ModelInfo")
}

fn fixed_mut<const N: usize>(s: &mut [f64]) -> &mut [f64; N] {
    s.try_into().expect("slice length must match ModelInfo")
}

/// Elementary functions for the generated code: `std` when available, `libm` in `no_std` builds,
/// and the non-smooth helpers whose laws model-spec/README.md defines.
#[allow(dead_code)]
mod math {
    #[cfg(feature = "std")]
    extern crate std;

    #[cfg(feature = "std")]
    mod imp {
        pub fn sin(x: f64) -> f64 {
            x.sin()
        }
        pub fn cos(x: f64) -> f64 {
            x.cos()
        }
        pub fn sqrt(x: f64) -> f64 {
            x.sqrt()
        }
        pub fn exp(x: f64) -> f64 {
            x.exp()
        }
        pub fn ln(x: f64) -> f64 {
            x.ln()
        }
        pub fn powi(x: f64, n: i32) -> f64 {
            x.powi(n)
        }
        pub fn powf(x: f64, y: f64) -> f64 {
            x.powf(y)
        }
        pub fn atan2(y: f64, x: f64) -> f64 {
            y.atan2(x)
        }
    }

    #[cfg(not(feature = "std"))]
    mod imp {
        pub use libm::{atan2, cos, exp, sin, sqrt};
        pub fn ln(x: f64) -> f64 {
            libm::log(x)
        }
        pub fn powi(x: f64, n: i32) -> f64 {
            libm::pow(x, n as f64)
        }
        pub fn powf(x: f64, y: f64) -> f64 {
            libm::pow(x, y)
        }
    }

    pub use imp::*;

    pub fn abs(x: f64) -> f64 {
        if x < 0.0 {
            -x
        } else {
            x
        }
    }

    /// max(x, 0).
    pub fn max0(x: f64) -> f64 {
        if x > 0.0 {
            x
        } else {
            0.0
        }
    }

    /// 1 for x > 0, else 0 (so a law is off at exactly zero).
    pub fn step(x: f64) -> f64 {
        if x > 0.0 {
            1.0
        } else {
            0.0
        }
    }

    /// The length sqrt(x^2 + z^2) of the vector (x, z) (a segment's, a resultant's).
    pub fn norm(x: f64, z: f64) -> f64 {
        sqrt(x * x + z * z)
    }

    /// The length of a spatial vector (x, y, z), as `norm` is of a planar one.
    pub fn norm3(x: f64, y: f64, z: f64) -> f64 {
        sqrt(x * x + y * y + z * z)
    }

    /// a / b, and 0 where b = 0: a length's derivative a / |v| along a component a is the
    /// zero subgradient at v = 0 (model-spec/README.md), where a / b would be 0 / 0. A NaN
    /// stays a NaN.
    pub fn div0(a: f64, b: f64) -> f64 {
        if b == 0.0 {
            0.0
        } else {
            a / b
        }
    }
}
