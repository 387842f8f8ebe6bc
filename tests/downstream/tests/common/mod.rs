//! Helpers shared by the oracle tests: a seeded xorshift generator, random states near each
//! model's initial state, central finite differences, error measures, the closed form of a chain
//! of uniform rods, the detection of switches of the non-smooth elements (contacts, belts), and
//! (in [`reference`]) an independent geometric model of the reference model.
#![allow(dead_code)]

pub mod reference;

use occupant_generated::{CoordinateKind, Model, ModelInfo};

/// xorshift64* (Vigna): small, seeded, reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        // Any nonzero state works; mix the seed so that small seeds differ in every bit.
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// `n` values uniform in [-r, r).
    pub fn vector(&mut self, n: usize, r: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-r, r)).collect()
    }
}

/// The default value of parameter `name`.
pub fn param(info: &ModelInfo, name: &str) -> f64 {
    info.parameters
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("{} has no parameter {name}", info.name))
        .default
}

/// All parameter defaults, in INFO order.
pub fn defaults(model: &dyn Model) -> Vec<f64> {
    model.info().parameters.iter().map(|p| p.default).collect()
}

pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// Where random states are drawn: q = q0 + U(q_lo, q_hi), qd = qd0 + U(-qd_r, qd_r), u in
/// [u_lo, u_hi], qdd in [-qdd_r, qdd_r], per coordinate; where qd_min > 0, qd - qd0 is instead
/// uniform in qd_min <= |qd - qd0| < qd_r, either sign.
pub struct Sampling {
    pub q_lo: Vec<f64>,
    pub q_hi: Vec<f64>,
    pub qd_r: Vec<f64>,
    pub qd_min: Vec<f64>,
    pub u_lo: f64,
    pub u_hi: f64,
    pub qdd_r: f64,
}

impl Sampling {
    /// Sets (q_lo, q_hi, qd_r) of every coordinate of `model`, in its order.
    fn set(&mut self, model: &str, ranges: &[(f64, f64, f64)]) {
        let nq = self.q_lo.len();
        assert_eq!(ranges.len(), nq, "{model} has {nq} coordinates");
        for (i, &(lo, hi, v)) in ranges.iter().enumerate() {
            (self.q_lo[i], self.q_hi[i], self.qd_r[i]) = (lo, hi, v);
        }
    }

    /// Keeps the rates of the slip coordinates `names` at least 1e-3 m/s from zero (see the
    /// reference model's sampling for why).
    fn slip_rates_off_zero(&mut self, info: &ModelInfo, names: &[&str]) {
        for name in names {
            let i = info
                .coordinates
                .iter()
                .position(|c| c.name == *name)
                .unwrap_or_else(|| panic!("{}: no coordinate {name}", info.name));
            self.qd_min[i] = 1e-3;
        }
    }
}

/// The design model's sampling ranges (q_lo, q_hi, qd_r) per coordinate, in its order (see
/// [`sampling`]); design_elastic's begin with them.
const DESIGN_RANGES: [(f64, f64, f64); 11] = [
    (-0.01, 0.01, 0.05),  // x_pelvis (m, m/s)
    (-0.01, 0.005, 0.05), // z_pelvis
    (-0.03, 0.03, 0.2),   // pitch_pelvis (rad, rad/s)
    (-0.03, 0.03, 0.2),   // lumbar
    (-0.03, 0.03, 0.2),   // thoracic
    (-0.05, 0.05, 0.5),   // neck_base
    (-0.05, 0.05, 0.5),   // head_nod
    (-0.05, 0.05, 0.5),   // shoulder
    (-0.02, 0.02, 0.2),   // hip
    (-0.03, 0.03, 0.2),   // knee
    (-0.01, 0.01, 0.05),  // belt_payout
];

/// The sampling ranges of a model: small perturbations of the spec's initial state with plausible
/// velocities, widened for contact_block and belt_pulley along the coordinates that bring the
/// block to the floor and the wall, and the belt taut, and narrowed for design and reference to
/// the settled seated posture, so that those elements are sometimes active.
pub fn sampling(info: &ModelInfo) -> Sampling {
    let nq = info.nq();
    let mut s = Sampling {
        q_lo: Vec::with_capacity(nq),
        q_hi: Vec::with_capacity(nq),
        qd_r: Vec::with_capacity(nq),
        qd_min: vec![0.0; nq],
        u_lo: -20.0,
        u_hi: 20.0,
        qdd_r: 10.0,
    };
    for c in info.coordinates {
        let (r, v) = match c.kind {
            CoordinateKind::Rotation => (0.5, 2.0),
            CoordinateKind::Translation => (0.1, 1.0),
        };
        s.q_lo.push(-r);
        s.q_hi.push(r);
        s.qd_r.push(v);
    }
    match info.name {
        "contact_block" => {
            // x: the nose meets the wall from x ~ 0.6 m; z: the foot meets the floor below
            // z ~ 0.17 m (q0 = [0, 0.25, 0.1]).
            s.q_lo[0] = -0.3;
            s.q_hi[0] = 0.8;
            s.q_lo[1] = -0.12;
            s.q_hi[1] = 0.1;
        }
        "heavy_top" => {
            // Nutation 0.5 +- 0.3 rad: clear of its singular value 0 (the sequence zxz), near
            // which M is ill-conditioned and finite differences at the top's spin of 100 rad/s
            // lose their digits.
            s.q_lo[1] = -0.3;
            s.q_hi[1] = 0.3;
        }
        "tumbling_ellipsoid" => {
            // z: the ellipsoid reaches 0.05 to 0.15 m below its centre, by its orientation.
            s.q_lo[2] = -0.17;
            s.q_hi[2] = -0.05;
        }
        "belt_pulley" => {
            // At q0 the belt is slack by ~0.38 m: pulling the actuator out (x_act > 0) and
            // lowering the load (z_load < 0.2 m) take the slack up. Pulls are positive.
            s.q_lo[0] = -0.1;
            s.q_hi[0] = 0.5;
            s.q_lo[1] = -0.3;
            s.q_hi[1] = 0.3;
            s.q_lo[2] = -0.4;
            s.q_hi[2] = 0.1;
            s.u_lo = 0.0;
            s.u_hi = 100.0;
        }
        // ontwerp.yaml is design.yaml with other names.
        "design" | "ontwerp" => {
            // q0 = 0 is the settled seated posture (design.yaml): the buttock and the thighs just
            // touch the cushion, the thorax is 4.5 mm off the seat back, the toe presses 2.5 mm
            // into the toeboard, and the belt's rest length is the initial path length, so that
            // it is exactly taut. Small perturbations therefore put the seat, back and toe
            // contacts and the belt on either side of their switches: z_pelvis < 0 compresses
            // the seat, payout < 0 (the actuator pulled into the retractor) or the occupant
            // moving forward tightens the belt. The heels rest on the floor (their centres one
            // radius above it), so flexing the knee presses them in; the knee bolster (6 cm
            // ahead of the knees) stays out of reach.
            s.set(info.name, &DESIGN_RANGES);
            s.u_lo = 0.0;
            s.u_hi = 200.0;
        }
        // design_elastic.yaml is design.yaml with every belt span elastic and the webbing's
        // slip through the D-ring and the buckle as two more coordinates: design's ranges, and
        // the slips' as the reference's (the stretches e_0 = slip_dring - belt_payout, e_1 and
        // e_2 as in the reference; slip rates from 0.1 to 5 slip_velocity, as there).
        "design_elastic" => {
            let slips = [
                (-0.01, 0.01, 0.05), // slip_dring (m, m/s)
                (-0.01, 0.01, 0.05), // slip_buckle
            ];
            let ranges: Vec<_> = DESIGN_RANGES.into_iter().chain(slips).collect();
            s.set(info.name, &ranges);
            for name in ["slip_dring", "slip_buckle"] {
                let i = info
                    .coordinates
                    .iter()
                    .position(|c| c.name == name)
                    .unwrap();
                s.qd_min[i] = 1e-3;
            }
            s.u_lo = 0.0;
            s.u_hi = 200.0;
        }
        "reference" => {
            // q0 = 0 is design's seated posture (reference.yaml): the buttock and the thighs
            // just touch the cushion and the heels the floor, the lower thorax presses 6.6 mm
            // into the seat back and the upper thorax is 4.1 mm off it, the toe presses 1.5 mm
            // into the toeboard, and every belt span's rest length is its initial length, so
            // that at zero slip the belt is exactly taut. Ranges as design's therefore put six
            // of the seven contacts and each elastic span on either side of their switches
            // (and the contacts in the first two or three pieces of their characteristics):
            // z_pelvis < 0 presses the buttock, the thighs and the heels (the legs hang from
            // the hip) in, x_pelvis and the spine's angles move the thorax to and from the seat
            // back, and the stretches are e_0 = slip_dring - belt_payout, e_1 = (the chest's
            // forward motion) - slip_dring + slip_buckle and e_2 = (the pelvis's) -
            // slip_buckle. The knee bolster, 6 cm ahead of the kneecaps, stays out of reach
            // (the Jacobian test's forward excursion reaches it).
            let ranges = [
                (-0.01, 0.01, 0.05),   // x_pelvis (m, m/s)
                (-0.01, 0.005, 0.05),  // z_pelvis
                (-0.03, 0.03, 0.2),    // pitch_pelvis (rad, rad/s)
                (-0.03, 0.03, 0.2),    // lumbar
                (-0.03, 0.03, 0.2),    // thoracic_lower
                (-0.03, 0.03, 0.2),    // thoracic_upper
                (-0.005, 0.005, 0.05), // chest_deflection (m, m/s)
                (-0.05, 0.05, 0.5),    // neck_lower
                (-0.05, 0.05, 0.5),    // neck_upper
                (-0.05, 0.05, 0.5),    // shoulder
                (-0.05, 0.05, 0.5),    // elbow
                (-0.05, 0.05, 0.5),    // wrist
                (-0.02, 0.02, 0.2),    // hip
                (-0.03, 0.03, 0.2),    // knee
                (-0.03, 0.03, 0.2),    // ankle
                (-0.01, 0.01, 0.05),   // belt_payout (m, m/s)
                (-0.01, 0.01, 0.05),   // slip_dring
                (-0.01, 0.01, 0.05),   // slip_buckle
            ];
            s.set(info.name, &ranges);
            // Slip rates v from 0.1 to 5 slip_velocity (eps = 0.01 m/s), either sign, cover the
            // friction's steep middle (sticking) and its saturated sides (sliding), but not v
            // near 0: there the friction power F_j v ~ T_j beta_j phi_j v^2 / eps has a
            // gradient ~ v, while the central difference's error, h^2/6 times its third
            // derivative, does not shrink with v; relative to the gradient it is about
            // h^2 beta_j phi_j / (4 eps v), over 1e-6 for v < 2e-5 m/s at h = 1e-6 (seen at
            // v = 3e-6 m/s with uniform rates) and 1.6e-8 at v = 1e-3 m/s.
            s.slip_rates_off_zero(info, &["slip_dring", "slip_buckle"]);
            // u: belt force at the retractor (N), pulling; w: crash pulse (m/s^2), frontal.
            s.u_lo = 0.0;
            s.u_hi = 200.0;
        }
        // design_3d.yaml: design's posture and ranges, with the lateral freedoms (the pelvis's y,
        // roll and yaw, the spine's and the neck's bending and twist) as small as the others:
        // its contacts are design's circles seen from the side, so the same contacts and the
        // belt switch on either side.
        // design_3d_harness.yaml: design_3d's coordinates and ranges, the straps instead of the
        // belt.
        "design_3d" | "design_3d_harness" => {
            let ranges = [
                (-0.01, 0.01, 0.05),  // x_pelvis (m, m/s)
                (-0.01, 0.01, 0.05),  // y_pelvis
                (-0.01, 0.005, 0.05), // z_pelvis
                (-0.03, 0.03, 0.2),   // pitch_pelvis (rad, rad/s)
                (-0.03, 0.03, 0.2),   // roll_pelvis
                (-0.03, 0.03, 0.2),   // yaw_pelvis
                (-0.03, 0.03, 0.2),   // lumbar_flexion
                (-0.03, 0.03, 0.2),   // lumbar_bending
                (-0.03, 0.03, 0.2),   // lumbar_twist
                (-0.03, 0.03, 0.2),   // thoracic
                (-0.05, 0.05, 0.5),   // neck_flexion
                (-0.05, 0.05, 0.5),   // neck_bending
                (-0.05, 0.05, 0.5),   // neck_twist
                (-0.05, 0.05, 0.5),   // head_nod
                (-0.05, 0.05, 0.5),   // shoulder
                (-0.02, 0.02, 0.2),   // hip
                (-0.03, 0.03, 0.2),   // knee
                (-0.01, 0.01, 0.05),  // belt_payout
            ];
            s.set(info.name, &ranges);
            s.u_lo = 0.0;
            s.u_hi = 200.0;
        }
        // reference_3d.yaml: reference's posture and ranges (the same contacts and elastic spans
        // switch on either side), with the lateral freedoms as small as the others and the belt
        // across the shoulder moving a few millimetres.
        "reference_3d" => {
            let ranges = [
                (-0.01, 0.01, 0.05),   // x_pelvis (m, m/s)
                (-0.01, 0.01, 0.05),   // y_pelvis
                (-0.01, 0.005, 0.05),  // z_pelvis
                (-0.03, 0.03, 0.2),    // pitch_pelvis (rad, rad/s)
                (-0.03, 0.03, 0.2),    // roll_pelvis
                (-0.03, 0.03, 0.2),    // yaw_pelvis
                (-0.03, 0.03, 0.2),    // lumbar_flexion
                (-0.03, 0.03, 0.2),    // lumbar_bending
                (-0.03, 0.03, 0.2),    // lumbar_twist
                (-0.03, 0.03, 0.2),    // thoracic_lower
                (-0.03, 0.03, 0.2),    // thoracic_upper
                (-0.005, 0.005, 0.05), // chest_deflection (m, m/s)
                (-0.005, 0.005, 0.05), // shoulder_belt_y
                (-0.05, 0.05, 0.5),    // neck_flexion
                (-0.05, 0.05, 0.5),    // neck_bending
                (-0.05, 0.05, 0.5),    // neck_twist
                (-0.05, 0.05, 0.5),    // neck_upper
                (-0.05, 0.05, 0.5),    // shoulder
                (-0.05, 0.05, 0.5),    // elbow
                (-0.05, 0.05, 0.5),    // wrist
                (-0.02, 0.02, 0.2),    // hip
                (-0.03, 0.03, 0.2),    // knee
                (-0.03, 0.03, 0.2),    // ankle
                (-0.01, 0.01, 0.05),   // belt_payout (m, m/s)
                (-0.01, 0.01, 0.05),   // slip_dring
                (-0.01, 0.01, 0.05),   // slip_buckle
            ];
            s.set(info.name, &ranges);
            // The slip rates away from 0, as for reference.
            s.slip_rates_off_zero(info, &["slip_dring", "slip_buckle"]);
            s.u_lo = 0.0;
            s.u_hi = 200.0;
        }
        _ => {}
    }
    s
}

/// One random point (q, qd, qdd, u).
#[derive(Debug, Clone)]
pub struct Point {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    pub u: Vec<f64>,
}

pub fn random_point(info: &ModelInfo, s: &Sampling, rng: &mut Rng) -> Point {
    let c = info.coordinates;
    Point {
        q: c.iter()
            .enumerate()
            .map(|(i, c)| c.initial_position + rng.uniform(s.q_lo[i], s.q_hi[i]))
            .collect(),
        qd: c
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let (r, min) = (s.qd_r[i], s.qd_min[i]);
                let v = rng.uniform(-r, r);
                // One draw either way, so that qd_min changes no other coordinate's draws.
                let v = if min > 0.0 {
                    v.signum() * (min + v.abs() * (1.0 - min / r))
                } else {
                    v
                };
                c.initial_velocity + v
            })
            .collect(),
        qdd: rng.vector(info.nq(), s.qdd_r),
        u: (0..info.nu())
            .map(|_| rng.uniform(s.u_lo, s.u_hi))
            .collect(),
    }
}

/// Finite-difference step for a variable of value `x`: 1e-6, scaled by |x| past 1.
pub fn fd_step(x: f64) -> f64 {
    1e-6 * x.abs().max(1.0)
}

/// A finite-difference Jacobian with a bound on the rounding noise of each entry.
pub struct FdJacobian {
    /// rows x cols, row-major.
    pub jac: Vec<f64>,
    /// Per entry, the larger of 10 eps max(|f_i(x + h e_j)|, |f_i(x - h e_j)|) / (2 h), ten times
    /// the rounding error that the difference of two values of that size can carry (0 when the
    /// two values are equal), and the difference between the central differences at steps h
    /// and 2 h, which is where f_i is a small sum of larger terms (its rounding is then the
    /// terms', not its own) and, for a smooth f_i, a quarter of the truncation error at 2 h. A
    /// Jacobian error below it cannot be told from the differences' own error.
    pub noise: Vec<f64>,
    pub rows: usize,
    pub cols: usize,
}

/// Central differences of `f: R^cols -> R^rows` at `x`, with steps [`fd_step`].
pub fn central_jacobian(
    x: &[f64],
    rows: usize,
    mut f: impl FnMut(&[f64], &mut [f64]),
) -> FdJacobian {
    let cols = x.len();
    let mut jac = vec![0.0; rows * cols];
    let mut noise = vec![0.0; rows * cols];
    let (mut fp, mut fm) = (vec![0.0; rows], vec![0.0; rows]);
    let mut xp = x.to_vec();
    // The central difference of column j at step h, and the step actually taken (exact in
    // floating point); fp and fm hold f(x +- h e_j).
    let mut difference = |j: usize, h: f64, fp: &mut [f64], fm: &mut [f64]| {
        xp[j] = x[j] + h;
        f(&xp, fp);
        xp[j] = x[j] - h;
        f(&xp, fm);
        xp[j] = x[j];
        (x[j] + h) - (x[j] - h)
    };
    let (mut wide_p, mut wide_m) = (vec![0.0; rows], vec![0.0; rows]);
    for j in 0..cols {
        let h = fd_step(x[j]);
        let wide = difference(j, 2.0 * h, &mut wide_p, &mut wide_m);
        let dx = difference(j, h, &mut fp, &mut fm);
        for i in 0..rows {
            let d = (fp[i] - fm[i]) / dx;
            jac[i * cols + j] = d;
            // Equal values carry no rounding noise in their difference: the entry is then
            // compared with an exact zero.
            noise[i * cols + j] = if fp[i] == fm[i] {
                0.0
            } else {
                let rounding = 10.0 * f64::EPSILON * fp[i].abs().max(fm[i].abs()) / dx;
                rounding.max((d - (wide_p[i] - wide_m[i]) / wide).abs())
            };
        }
    }
    FdJacobian {
        jac,
        noise,
        rows,
        cols,
    }
}

/// How far an analytic Jacobian A is from its finite-difference estimate F. Differences are
/// counted beyond the rounding noise of F (see [`FdJacobian::noise`]), so that zero and tiny
/// entries (and whole zero matrices) are compared without dividing by zero and without
/// mistaking noise for an error; a zero A against a zero F is an error of 0.
#[derive(Debug, Clone, Copy, Default)]
pub struct JacobianError {
    /// max_ij (|A - F| - noise)+ / max(max|A|, max|F|): relative to the whole matrix.
    pub norm_relative: f64,
    /// The same per row, relative to the row's max-norm, maximized over rows: stricter for rows
    /// much smaller than the rest. A row below what central differences resolve in the whole
    /// matrix (its entries at most [`UNRESOLVED_ROW`] times the matrix's max-norm: a row that is
    /// zero analytically, computed through cancelling terms, as the spatial top's `d(Ma)/dq`
    /// row of its nutation, where both sides are rounding) is left to the norm-relative measure.
    pub row_relative: f64,
    /// max noise / max(max|A|, max|F|): the smallest norm-relative error the comparison can see.
    pub resolution: f64,
}

impl JacobianError {
    pub fn max(self, other: Self) -> Self {
        Self {
            norm_relative: self.norm_relative.max(other.norm_relative),
            row_relative: self.row_relative.max(other.row_relative),
            resolution: self.resolution.max(other.resolution),
        }
    }
}

/// The size, relative to a Jacobian's max-norm, below which central differences do not resolve
/// a row: their rounding error is about eps / h of the matrix's scale, 1e-11 at h = 1e-5, and
/// measured up to 3e-11 in an analytically zero row (heavy_top).
pub const UNRESOLVED_ROW: f64 = 1e-9;

pub fn jacobian_error(analytic: &[f64], fd: &FdJacobian) -> JacobianError {
    assert_eq!(analytic.len(), fd.jac.len());
    let excess: Vec<f64> = (0..analytic.len())
        .map(|k| ((analytic[k] - fd.jac[k]).abs() - fd.noise[k]).max(0.0))
        .collect();
    let ratio = |excess: f64, scale: f64| if excess > 0.0 { excess / scale } else { 0.0 };
    let scale = max_abs(analytic).max(max_abs(&fd.jac));
    let norm_relative = ratio(max_abs(&excess), scale);
    // A matrix that is zero in A and F alike is compared exactly.
    let resolution = if scale > 0.0 {
        max_abs(&fd.noise) / scale
    } else {
        0.0
    };
    let mut row_relative: f64 = 0.0;
    for i in 0..fd.rows {
        let r = i * fd.cols..(i + 1) * fd.cols;
        let row_scale = max_abs(&analytic[r.clone()]).max(max_abs(&fd.jac[r.clone()]));
        if row_scale <= UNRESOLVED_ROW * scale {
            continue;
        }
        let scale = row_scale;
        row_relative = row_relative.max(ratio(max_abs(&excess[r]), scale));
    }
    JacobianError {
        norm_relative,
        row_relative,
        resolution,
    }
}

/// Closed form of a chain of uniform rods hinged end to end (rod i: mass m_i, length l_i, com at
/// l_i/2, inertia m_i l_i^2/12), relative joint angles q, gravity (0, -g): M(q) (row-major) and
/// k(q, qd), derived in absolute angles phi = S q and mapped back with S.
pub fn chain_closed_form(
    m: &[f64],
    l: &[f64],
    g: f64,
    q: &[f64],
    qd: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let n = m.len();
    // Absolute angles and rates: cumulative sums.
    let mut phi = vec![0.0; n];
    let mut phid = vec![0.0; n];
    let (mut a, mut ad) = (0.0, 0.0);
    for i in 0..n {
        a += q[i];
        ad += qd[i];
        phi[i] = a;
        phid[i] = ad;
    }
    // L[b][a]: the lever of rod a in the com position of body b.
    let lever = |b: usize, a: usize| -> f64 {
        if a < b {
            l[a]
        } else if a == b {
            l[b] / 2.0
        } else {
            0.0
        }
    };
    let mut h = vec![0.0; n * n];
    for a in 0..n {
        for c in 0..n {
            let mut s: f64 = (0..n).map(|b| m[b] * lever(b, a) * lever(b, c)).sum();
            if a == c {
                s += m[a] * l[a] * l[a] / 12.0;
            }
            h[a * n + c] = s;
        }
    }
    let mut big_h = vec![0.0; n * n];
    let mut f_abs = vec![0.0; n];
    for a in 0..n {
        let mut coriolis = 0.0;
        for c in 0..n {
            big_h[a * n + c] = h[a * n + c] * (phi[a] - phi[c]).cos();
            coriolis += h[a * n + c] * (phi[a] - phi[c]).sin() * phid[c] * phid[c];
        }
        let dv: f64 = g * (0..n).map(|b| m[b] * lever(b, a)).sum::<f64>() * phi[a].cos();
        f_abs[a] = -coriolis - dv;
    }
    // S[a][i] = 1 for i <= a: M_q = S^T H S, k_q = S^T f.
    let mut mq = vec![0.0; n * n];
    let mut kq = vec![0.0; n];
    for i in 0..n {
        for j in 0..n {
            let mut s = 0.0;
            for a in i..n {
                for c in j..n {
                    s += big_h[a * n + c];
                }
            }
            mq[i * n + j] = s;
        }
        kq[i] = (i..n).map(|a| f_abs[a]).sum();
    }
    (mq, kq)
}

/// The outputs that are the forces of non-smooth elements (contacts, belts), by model; every
/// model in MODELS must appear here, so that a new model is classified on purpose (and a model
/// with a belt must also give [`belt_path`] its path).
pub fn switch_outputs(model_name: &str) -> &'static [&'static str] {
    match model_name {
        "contact_block" => &["floor_force", "wall_force"],
        "rolling_disc" => &["normal_force"],
        "belt_pulley" => &["tension_elastic", "tension_load"],
        "design" | "design_elastic" | "design_3d" => &[
            // The belt's spans: retractor to D-ring, D-ring to buckle, buckle to anchor.
            "F_retractor",
            "F_shoulder",
            "F_lap",
            // The contacts.
            "F_knee",
            "F_seat",
            "F_seat_thighs",
            "F_back",
            "F_heel",
            "F_toe",
        ],
        "design_3d_harness" => &[
            // Each strap's spans: retractor to D-ring, D-ring to its anchor.
            "F_retractor_left",
            "F_retractor_right",
            "F_strap_left",
            "F_strap_right",
            // The contacts.
            "F_knee",
            "F_seat",
            "F_seat_thighs",
            "F_back",
            "F_heel",
            "F_toe",
        ],
        "ontwerp" => &[
            "F_oproller",
            "F_schouder",
            "F_schoot",
            "F_knie",
            "F_zitting",
            "F_zitting_dijen",
            "F_leuning",
            "F_hiel",
            "F_teen",
        ],
        "reference" | "reference_3d" => &[
            // The belt's spans, each elastic: retractor to D-ring, D-ring to buckle, buckle to
            // anchor.
            "F_retractor",
            "F_shoulder",
            "F_lap",
            // The contacts.
            "F_seat",
            "F_seat_thighs",
            "F_back",
            "F_back_lower",
            "F_knee",
            "F_heel",
            "F_toe",
        ],
        "double_pendulum"
        | "chain3"
        | "chain10"
        | "cart_pole"
        | "spring_pendulum"
        | "sensitivity_probe"
        | "heavy_top"
        | "spatial_double_pendulum"
        | "spatial_slider_arm"
        | "neck_bushing"
        | "spatial_chain10"
        | "spatial_double_pendulum_expanded"
        | "tennis_racket"
        | "universal_pendulum" => &[],
        "rolling_ball" | "tumbling_ellipsoid" => &["floor_force"],
        "belt_3d" | "belt_3d_spans" => &["bob_span_tension", "anchor_span_tension"],
        other => panic!("model {other} is not classified in switch_outputs"),
    }
}

/// A planar body frame: the ground position of its origin and its absolute angle,
/// counterclockwise in the x-z plane, so that a body point p is at origin + R(angle) p. This is
/// the generator's convention (e.g. design's M[x_pelvis, pitch_pelvis] holds
/// m_pelvis (0.03 sin - 0.05 cos) for the pelvis com (-0.03, 0.05)).
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    pub origin: [f64; 2],
    pub angle: f64,
}

impl Frame {
    pub fn new(origin: [f64; 2], angle: f64) -> Self {
        Self { origin, angle }
    }

    /// The ground position of the body point `p`.
    pub fn point(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.angle.sin_cos();
        [
            self.origin[0] + c * p[0] - s * p[1],
            self.origin[1] + s * p[0] + c * p[1],
        ]
    }

    /// The frame of a child body hinged at this body's point `joint`, turned by `angle`
    /// relative to this body (a revolute joint: the child's origin is at the joint).
    pub fn hinge(&self, joint: [f64; 2], angle: f64) -> Self {
        Self::new(self.point(joint), self.angle + angle)
    }
}

/// A belt's path at some q: the ground positions of its points from the driven end to the
/// anchor, and the path indices of its friction pulleys (model-spec/README.md, `belts`).
#[derive(Debug, Clone)]
pub struct BeltPath {
    pub points: Vec<[f64; 2]>,
    pub pulleys: Vec<usize>,
}

impl BeltPath {
    /// `delta_in x delta_out` at each friction pulley (delta_in = P_i - P_{i-1}, delta_out =
    /// P_{i+1} - P_i). The wrap angle max0(atan2(sigma (delta_in x delta_out), delta_in .
    /// delta_out)) is smooth while this keeps its sign: it has a kink where the belt straightens
    /// past the pulley and a jump (pi to 0) where it folds back over it, both where the sign
    /// changes.
    pub fn turns(&self) -> Vec<f64> {
        let p = &self.points;
        self.pulleys
            .iter()
            .map(|&i| {
                let din = [p[i][0] - p[i - 1][0], p[i][1] - p[i - 1][1]];
                let dout = [p[i + 1][0] - p[i][0], p[i + 1][1] - p[i][1]];
                din[0] * dout[1] - din[1] * dout[0]
            })
            .collect()
    }

    /// The span lengths: span 0 from the driven end to the first pulley, span j from pulley
    /// j - 1 to pulley j, the last one to the anchor.
    pub fn spans(&self) -> Vec<f64> {
        let p = &self.points;
        let mut ends = vec![0];
        ends.extend(&self.pulleys);
        ends.push(p.len() - 1);
        ends.windows(2)
            .map(|w| {
                (w[0]..w[1])
                    .map(|i| (p[i + 1][0] - p[i][0]).hypot(p[i + 1][1] - p[i][1]))
                    .sum()
            })
            .collect()
    }
}

/// The path of the model's belt at q, from its spec, or None for a model without a belt.
pub fn belt_path(model_name: &str, q: &[f64]) -> Option<BeltPath> {
    match model_name {
        // belt_pulley.yaml: actuator end (-0.3 - x_act, 1), pulley (0, 1), guide
        // (0.05, 1) + 0.3 (cos swing, sin swing), hook (0.45, z_load).
        "belt_pulley" => {
            let (x, swing, z) = (q[0], q[1], q[2]);
            Some(BeltPath {
                points: vec![
                    [-0.3 - x, 1.0],
                    [0.0, 1.0],
                    [0.05 + 0.3 * swing.cos(), 1.0 + 0.3 * swing.sin()],
                    [0.45, z],
                ],
                pulleys: vec![1],
            })
        }
        // design.yaml: actuator.belt on the retractor slider ((-0.32, 0.05) + belt_payout
        // (0, 1)), ground.dring, thorax.clavicle, thorax.sternum, ground.buckle, pelvis.lap,
        // ground.anchor; the pelvis is free (x_pelvis, z_pelvis, pitch_pelvis), the abdomen
        // hinged at pelvis.lumbar, the thorax at abdomen.top.
        // design_elastic.yaml: design's path; its slip coordinates (q[11], q[12]) move webbing,
        // not path points.
        "design" | "ontwerp" | "design_elastic" => {
            let pelvis = Frame::new([q[0], q[1]], q[2]);
            let abdomen = pelvis.hinge([-0.08, 0.12], q[3]);
            let thorax = abdomen.hinge([-0.05, 0.15], q[4]);
            Some(BeltPath {
                points: vec![
                    [-0.32, 0.05 + q[10]],
                    [-0.32, 0.72],
                    thorax.point([0.0, 0.25]),
                    thorax.point([0.17, 0.08]),
                    [-0.05, -0.08],
                    pelvis.point([0.08, 0.05]),
                    [-0.10, -0.10],
                ],
                pulleys: vec![1, 4],
            })
        }
        // reference.yaml: the path of design's, the sternum on its own prismatic joint
        // ([`reference::belt_points`]); the slip coordinates move webbing, not path points.
        "reference" => {
            let x = reference::lift(q, &vec![0.0; q.len()]);
            Some(BeltPath {
                points: reference::belt_points(&x)
                    .iter()
                    .map(|p| [p[0].v, p[1].v])
                    .collect(),
                pulleys: vec![1, 4],
            })
        }
        "contact_block"
        | "rolling_disc"
        | "double_pendulum"
        | "chain3"
        | "chain10"
        | "cart_pole"
        | "spring_pendulum"
        | "sensitivity_probe"
        | "heavy_top"
        | "spatial_double_pendulum"
        | "rolling_ball"
        | "tumbling_ellipsoid" => None,
        // A spatial belt's wrap angle is unsigned (the angle between its segments'
        // directions): it has no side to switch, only the straight and the folded belt, which
        // random states do not meet.
        "belt_3d" | "belt_3d_spans" | "design_3d" | "design_3d_harness" | "reference_3d" => None,
        other => panic!("model {other} is not classified in belt_path"),
    }
}

/// For each contact with a tabulated characteristic, how many of its table's penetrations d_i
/// its penetration d exceeds, i.e. which of the ramps max0(d - d_i) of f(d) are on: the piece
/// of the piecewise-linear characteristic that d is on (model-spec/README.md, contacts), whose
/// breakpoints are kinks of the force that its sign does not show. Computed from the spec's
/// geometry; empty for models whose contacts are linear (`stiffness`) or that have none.
pub fn characteristic_segments(model_name: &str, q: &[f64]) -> Vec<i8> {
    match model_name {
        "reference" => {
            let x = reference::lift(q, &vec![0.0; q.len()]);
            reference::contacts()
                .iter()
                .map(|c| {
                    let d = c.penetration(&x).v;
                    c.table.iter().filter(|&&(di, _)| d > di).count() as i8
                })
                .collect()
        }
        "contact_block"
        | "rolling_disc"
        | "design"
        | "ontwerp"
        | "design_elastic"
        | "belt_pulley"
        | "double_pendulum"
        | "chain3"
        | "chain10"
        | "cart_pole"
        | "spring_pendulum"
        | "sensitivity_probe"
        | "heavy_top"
        | "spatial_double_pendulum"
        | "rolling_ball"
        | "tumbling_ellipsoid"
        | "belt_3d"
        | "belt_3d_spans"
        | "design_3d"
        | "design_3d_harness" => Vec::new(),
        // reference_3d.yaml's characteristics are reference.yaml's, but no oracle of its 3D
        // geometry gives their pieces: a state within the difference step (1e-6) of a
        // breakpoint (about 1e-4 of the states per contact) would fail the check, not pass it.
        "reference_3d" => Vec::new(),
        other => panic!("model {other} is not classified in characteristic_segments"),
    }
}

/// A vector of signs that is constant on each smooth piece of the model's equations: for every
/// non-smooth element force, whether it is zero or positive (a Kelvin contact is zero while
/// separated, outside its surface segment or pulling; a belt span while slack, which for an
/// elastic span is where its stretch e_j or its law's argument is not positive), for a belt
/// the side of the turn at each friction pulley ([`BeltPath::turns`]), and for a tabulated
/// contact the piece of its characteristic ([`characteristic_segments`]), computed from the
/// spec's geometry.
pub fn switch_signature(model: &dyn Model, p: &[f64], q: &[f64], qd: &[f64]) -> Vec<i8> {
    let info = model.info();
    let names = switch_outputs(info.name);
    let mut sig = Vec::new();
    if names.is_empty() {
        return sig;
    }
    let mut y = vec![0.0; info.ny()];
    let qdd = vec![0.0; info.nq()];
    let u = vec![0.0; info.nu()];
    model.outputs(p, q, qd, &qdd, &u, &mut y);
    for name in names {
        let i = info
            .outputs
            .iter()
            .position(|o| o.name == *name)
            .unwrap_or_else(|| panic!("{} has no output {name}", info.name));
        assert_eq!(info.outputs[i].unit, "N", "{name} is not a force");
        assert!(y[i] >= 0.0, "{name} = {} is negative", y[i]);
        sig.push(if y[i] > 0.0 { 1 } else { 0 });
    }
    if let Some(path) = belt_path(info.name, q) {
        sig.extend(path.turns().iter().map(|&t| if t < 0.0 { -1 } else { 1 }));
    }
    sig.extend(characteristic_segments(info.name, q));
    sig
}

/// Whether (q, qd) is on one smooth piece together with every central-difference neighbour
/// q +- h e_j, qd +- h e_j (steps [`fd_step`]).
pub fn smooth_around(model: &dyn Model, p: &[f64], q: &[f64], qd: &[f64]) -> bool {
    let base = switch_signature(model, p, q, qd);
    if base.is_empty() {
        return true;
    }
    let nq = q.len();
    let (mut qp, mut qdp) = (q.to_vec(), qd.to_vec());
    for j in 0..nq {
        for sign in [-1.0, 1.0] {
            qp[j] = q[j] + sign * fd_step(q[j]);
            if switch_signature(model, p, &qp, qd) != base {
                return false;
            }
            qp[j] = q[j];
            qdp[j] = qd[j] + sign * fd_step(qd[j]);
            if switch_signature(model, p, q, &qdp) != base {
                return false;
            }
            qdp[j] = qd[j];
        }
    }
    true
}
