//! The reference model's geometry from model-spec/reference.yaml, computed independently of the
//! generated code: planar kinematics (model-spec/README.md, "Kinematic conventions") over
//! forward-mode dual numbers, so that rates and gradients along a direction are exact, the seven
//! tabulated contacts (surface, shape, table) and the belt's path. reference_elements.rs checks
//! the force laws on it; the Jacobian test's switch guard (super::switch_signature) reads the
//! belt's turns and the contacts' penetrations from it.

use occupant_generated::reference::INFO;
use std::ops::{Add, Mul, Neg, Sub};

// ---------------------------------------------------------------------------------------------
// Dual numbers: a value and one directional derivative.

#[derive(Debug, Clone, Copy)]
pub struct D {
    pub v: f64,
    pub d: f64,
}

impl D {
    pub fn c(v: f64) -> Self {
        Self { v, d: 0.0 }
    }
    pub fn sin(self) -> Self {
        Self {
            v: self.v.sin(),
            d: self.d * self.v.cos(),
        }
    }
    pub fn cos(self) -> Self {
        Self {
            v: self.v.cos(),
            d: -self.d * self.v.sin(),
        }
    }
    pub fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        Self {
            v: s,
            d: self.d / (2.0 * s),
        }
    }
}

impl Add for D {
    type Output = D;
    fn add(self, o: D) -> D {
        D {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}
impl Sub for D {
    type Output = D;
    fn sub(self, o: D) -> D {
        D {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}
impl Mul for D {
    type Output = D;
    fn mul(self, o: D) -> D {
        D {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}
impl Mul<f64> for D {
    type Output = D;
    fn mul(self, o: f64) -> D {
        D {
            v: self.v * o,
            d: self.d * o,
        }
    }
}
impl Add<f64> for D {
    type Output = D;
    fn add(self, o: f64) -> D {
        D {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl Neg for D {
    type Output = D;
    fn neg(self) -> D {
        D {
            v: -self.v,
            d: -self.d,
        }
    }
}

pub type V2 = [D; 2];

pub fn vsub(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}
pub fn vdot(a: V2, b: V2) -> D {
    a[0] * b[0] + a[1] * b[1]
}
pub fn vcross(a: V2, b: V2) -> D {
    a[0] * b[1] - a[1] * b[0]
}
pub fn vnorm(a: V2) -> D {
    vdot(a, a).sqrt()
}
pub fn fixed(p: [f64; 2]) -> V2 {
    [D::c(p[0]), D::c(p[1])]
}

/// q as dual numbers with the derivative direction `dir` (qd for d/dt, e_i for d/dq_i).
pub fn lift(q: &[f64], dir: &[f64]) -> Vec<D> {
    q.iter().zip(dir).map(|(&v, &d)| D { v, d }).collect()
}

// ---------------------------------------------------------------------------------------------
// The reference model's kinematics (model-spec/README.md, "Kinematic conventions"), from
// reference.yaml: every body frame has its origin at the joint to its parent.

pub fn coord(name: &str) -> usize {
    INFO.coordinates
        .iter()
        .position(|c| c.name == name)
        .unwrap_or_else(|| panic!("reference has no coordinate {name}"))
}

#[derive(Debug, Clone, Copy)]
pub struct Frame {
    pub origin: V2,
    pub angle: D,
}

impl Frame {
    pub fn point(&self, p: [f64; 2]) -> V2 {
        let (s, c) = (self.angle.sin(), self.angle.cos());
        [
            self.origin[0] + c * p[0] - s * p[1],
            self.origin[1] + s * p[0] + c * p[1],
        ]
    }
    /// A revolute child hinged at this body's point `joint` (child_point = origin).
    pub fn hinge(&self, joint: [f64; 2], q: D) -> Frame {
        Frame {
            origin: self.point(joint),
            angle: self.angle + q,
        }
    }
}

pub struct Pose {
    pub pelvis: Frame,
    pub thorax_lower: Frame,
    pub thorax_upper: Frame,
    /// sternum.belt, the sternum's origin.
    pub sternum: V2,
    pub thighs: Frame,
    pub feet: Frame,
    /// actuator.belt, the actuator's origin.
    pub actuator: V2,
}

impl Pose {
    pub fn new(q: &[D]) -> Self {
        assert_eq!(q.len(), 18);
        let x = |n: &str| q[coord(n)];
        // pelvis_free: planar from ground.
        let pelvis = Frame {
            origin: [x("x_pelvis"), x("z_pelvis")],
            angle: x("pitch_pelvis"),
        };
        let abdomen = pelvis.hinge([-0.08, 0.12], x("lumbar")); // pelvis.lumbar
        let thorax_lower = abdomen.hinge([-0.05, 0.15], x("thoracic_lower")); // abdomen.top
        let thorax_upper = thorax_lower.hinge([-0.045, 0.14], x("thoracic_upper")); // thorax_lower.top
                                                                                    // chest: prismatic at thorax_upper.sternum along the thorax's x axis.
        let hinge = thorax_upper.point([0.215, -0.06]);
        let (s, c) = (thorax_upper.angle.sin(), thorax_upper.angle.cos());
        let defl = x("chest_deflection");
        let sternum = [hinge[0] + defl * c, hinge[1] + defl * s];
        let thighs = pelvis.hinge([0.0, 0.0], x("hip"));
        let shanks = thighs.hinge([0.43, 0.06], x("knee")); // thighs.knee
        let feet = shanks.hinge([0.10, -0.36], x("ankle")); // shanks.ankle
                                                            // retractor: prismatic from ground.retractor along ground z.
        let actuator = [D::c(-0.32), x("belt_payout") + 0.05];
        Pose {
            pelvis,
            thorax_lower,
            thorax_upper,
            sternum,
            thighs,
            feet,
            actuator,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Tabulated contacts

pub struct ContactSpec {
    pub output: &'static str,
    pub body: fn(&Pose) -> Frame,
    pub center: [f64; 2],
    pub radius: f64,
    pub surface: ([f64; 2], [f64; 2]),
    /// (d, F) at scale factor 1.
    pub table: &'static [(f64, f64)],
    pub scale: &'static str,
    pub damping: &'static str,
    pub unloading: &'static str,
    /// The coordinate moved to set this contact's penetration.
    pub drive: &'static str,
}

pub const SEAT: &[(f64, f64)] = &[
    (0.01, 600.0),
    (0.03, 2400.0),
    (0.06, 6600.0),
    (0.10, 15000.0),
];
pub const BACK: &[(f64, f64)] = &[(0.01, 400.0), (0.04, 2500.0), (0.08, 8000.0)];
pub const KNEE: &[(f64, f64)] = &[(0.01, 1500.0), (0.03, 6000.0), (0.05, 14000.0)];
pub const FOOT: &[(f64, f64)] = &[(0.005, 1000.0), (0.02, 5000.0), (0.04, 13000.0)];

// Ground points of reference.yaml.
pub const CUSHION_REAR: [f64; 2] = [-0.40, -0.10];
pub const CUSHION_FRONT: [f64; 2] = [0.35, -0.10];
pub const BACK_TOP: [f64; 2] = [-0.424, 0.672];
pub const BACK_BOTTOM: [f64; 2] = [-0.15, -0.08];
pub const FLOOR_REAR: [f64; 2] = [0.20, -0.38];
pub const FLOOR_FRONT: [f64; 2] = [0.90, -0.38];
pub const TOEBOARD_LOW: [f64; 2] = [0.72, -0.38];
pub const TOEBOARD_HIGH: [f64; 2] = [0.94, -0.04];
pub const BOLSTER_LOW: [f64; 2] = [0.56, -0.10];
pub const BOLSTER_HIGH: [f64; 2] = [0.58, 0.25];

pub fn contacts() -> [ContactSpec; 7] {
    [
        ContactSpec {
            output: "F_seat",
            body: |p| p.pelvis,
            center: [-0.04, -0.01], // pelvis.buttock
            radius: 0.09,
            surface: (CUSHION_REAR, CUSHION_FRONT),
            table: SEAT,
            scale: "f_seat_pelvis",
            damping: "c_seat_pelvis",
            unloading: "r_foam",
            drive: "z_pelvis",
        },
        ContactSpec {
            output: "F_seat_thighs",
            body: |p| p.thighs,
            center: [0.20, -0.03], // thighs.seat
            radius: 0.07,
            surface: (CUSHION_REAR, CUSHION_FRONT),
            table: SEAT,
            scale: "f_seat_thighs",
            damping: "c_seat_thighs",
            unloading: "r_foam",
            drive: "hip",
        },
        ContactSpec {
            output: "F_back_lower",
            body: |p| p.thorax_lower,
            center: [-0.07, 0.06], // thorax_lower.back
            radius: 0.10,
            surface: (BACK_TOP, BACK_BOTTOM),
            table: BACK,
            scale: "f_back_lower",
            damping: "c_back_lower",
            unloading: "r_foam",
            drive: "lumbar",
        },
        ContactSpec {
            output: "F_back",
            body: |p| p.thorax_upper,
            center: [-0.05, 0.02], // thorax_upper.back
            radius: 0.10,
            surface: (BACK_TOP, BACK_BOTTOM),
            table: BACK,
            scale: "f_back_upper",
            damping: "c_back_upper",
            unloading: "r_foam",
            drive: "thoracic_lower",
        },
        ContactSpec {
            output: "F_knee",
            body: |p| p.thighs,
            center: [0.46, 0.07], // thighs.kneecap
            radius: 0.05,
            surface: (BOLSTER_LOW, BOLSTER_HIGH),
            table: KNEE,
            scale: "f_knee_bolster",
            damping: "c_knee_bolster",
            unloading: "r_trim",
            drive: "x_pelvis",
        },
        ContactSpec {
            output: "F_heel",
            body: |p| p.feet,
            center: [0.02, -0.04], // feet.heel
            radius: 0.04,
            surface: (FLOOR_REAR, FLOOR_FRONT),
            table: FOOT,
            scale: "f_heel",
            damping: "c_heel",
            unloading: "r_trim",
            // Rotating the shank about the knee lowers the heel by at most 18 mm.
            drive: "z_pelvis",
        },
        ContactSpec {
            output: "F_toe",
            body: |p| p.feet,
            center: [0.17, -0.04], // feet.toe
            radius: 0.04,
            surface: (TOEBOARD_LOW, TOEBOARD_HIGH),
            table: FOOT,
            scale: "f_toe",
            damping: "c_toe",
            unloading: "r_trim",
            drive: "x_pelvis",
        },
    ]
}

impl ContactSpec {
    /// Penetration d = radius - n.(centre - a), the projection xi = t.(centre - a) and the
    /// segment's length L, for the surface from a to b with n = t turned counterclockwise.
    pub fn geometry(&self, q: &[D]) -> (D, D, f64) {
        let pose = Pose::new(q);
        let centre = (self.body)(&pose).point(self.center);
        let (a, b) = self.surface;
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let t = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
        let n = [-t[1], t[0]];
        let rel = vsub(centre, fixed(a));
        let along = rel[0] * t[0] + rel[1] * t[1];
        let distance = rel[0] * n[0] + rel[1] * n[1];
        (-distance + self.radius, along, len)
    }

    pub fn penetration(&self, q: &[D]) -> D {
        self.geometry(q).0
    }

    /// The table's points at scale factor `scale`.
    pub fn points(&self, scale: f64) -> Vec<(f64, f64)> {
        self.table.iter().map(|&(d, f)| (d, scale * f)).collect()
    }
}

// ---------------------------------------------------------------------------------------------
// The belt

// Ground points of reference.yaml's belt path.
pub const DRING: [f64; 2] = [-0.32, 0.72];
pub const BUCKLE: [f64; 2] = [-0.05, -0.08];
pub const ANCHOR: [f64; 2] = [-0.10, -0.10];

/// The path actuator.belt, ground.dring, thorax_upper.clavicle, sternum.belt, ground.buckle,
/// pelvis.lap, ground.anchor.
pub fn belt_points(q: &[D]) -> [V2; 7] {
    let pose = Pose::new(q);
    [
        pose.actuator,
        fixed(DRING),
        pose.thorax_upper.point([0.045, 0.11]),
        pose.sternum,
        fixed(BUCKLE),
        pose.pelvis.point([0.08, 0.05]),
        fixed(ANCHOR),
    ]
}

/// Span lengths l_0 (actuator to D-ring), l_1 (D-ring over clavicle and sternum to the
/// buckle), l_2 (buckle over the lap point to the anchor).
pub fn spans(q: &[D]) -> [D; 3] {
    let p = belt_points(q);
    let seg = |i: usize| vnorm(vsub(p[i + 1], p[i]));
    [seg(0), seg(1) + seg(2) + seg(3), seg(4) + seg(5)]
}

/// delta_in x delta_out and delta_in . delta_out at the D-ring (path index 1) and the buckle
/// (path index 4).
pub fn turns(q: &[D]) -> [(D, D); 2] {
    let p = belt_points(q);
    [1, 4].map(|i| {
        let din = vsub(p[i], p[i - 1]);
        let dout = vsub(p[i + 1], p[i]);
        (vcross(din, dout), vdot(din, dout))
    })
}
