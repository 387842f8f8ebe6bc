//! Oracle 3: every analytic Jacobian of every model equals central finite differences of the
//! function it differentiates (force_jacobians against bias_forces + nonconservative_forces,
//! mass_matrix_derivative against mass_matrix times a, output_jacobians against outputs), at
//! random states near the initial state that lie on one smooth piece of the non-smooth elements
//! (contacts, belts) together with all their finite-difference neighbours.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};

use common::{
    belt_path, central_jacobian, defaults, jacobian_error, max_abs, param, random_point, reference,
    sampling, smooth_around, switch_outputs, switch_signature, JacobianError, Rng, Sampling,
};
use occupant_generated::reference::Reference;
use occupant_generated::{contact_block::ContactBlock, Model, ModelInfo, MODELS};

/// Accepted (smooth) states per model.
const STATES: usize = 200;
/// Draws per model before giving up on finding smooth states.
const MAX_DRAWS: usize = 20 * STATES;
const TOLERANCE: f64 = 1e-6;
/// States in which every switch output must be seen active, and inactive, per model.
const MIN_ACTIVE: usize = 10;

const NAMES: [&str; 8] = [
    "df/dq", "df/dqd", "df/du", "d(Ma)/dq", "dy/dq", "dy/dqd", "dy/dqdd", "dy/du",
];

struct Report {
    worst: [JacobianError; 8],
    /// States where the Jacobian is not identically zero.
    nonzero: [usize; 8],
    /// Of those, the states where finite differences resolve errors of TOLERANCE.
    resolved: [usize; 8],
    rejected: usize,
    /// Per switch output, the states where it is positive.
    active: Vec<usize>,
}

/// Compares all eight Jacobians with finite differences at `STATES` smooth random states drawn
/// from `s`; the first mismatch beyond `TOLERANCE` is an error naming the Jacobian, the errors
/// and the state.
fn check_model(model: &dyn Model, s: &Sampling, seed: u64) -> Result<Report, String> {
    let info = model.info();
    let (nq, nu, ny) = (info.nq(), info.nu(), info.ny());
    let p = defaults(model);
    let mut rng = Rng::new(seed);
    let switches = switch_outputs(info.name);
    let mut report = Report {
        worst: [JacobianError::default(); 8],
        nonzero: [0; 8],
        resolved: [0; 8],
        rejected: 0,
        active: vec![0; switches.len()],
    };
    let force = |q: &[f64], qd: &[f64], u: &[f64], f: &mut [f64]| {
        let (mut k, mut qnc) = (vec![0.0; nq], vec![0.0; nq]);
        model.bias_forces(&p, q, qd, &mut k);
        model.nonconservative_forces(&p, q, qd, u, &mut qnc);
        for i in 0..nq {
            f[i] = k[i] + qnc[i];
        }
    };
    let (mut df_dq, mut df_dqd, mut df_du) =
        (vec![0.0; nq * nq], vec![0.0; nq * nq], vec![0.0; nq * nu]);
    let mut dma_dq = vec![0.0; nq * nq];
    let (mut dy_dq, mut dy_dqd, mut dy_dqdd, mut dy_du) = (
        vec![0.0; ny * nq],
        vec![0.0; ny * nq],
        vec![0.0; ny * nq],
        vec![0.0; ny * nu],
    );
    let (mut accepted, mut draws) = (0, 0);
    while accepted < STATES {
        draws += 1;
        if draws > MAX_DRAWS {
            return Err(format!(
                "{}: only {accepted} smooth states in {MAX_DRAWS} draws",
                info.name
            ));
        }
        let x = random_point(info, s, &mut rng);
        if !smooth_around(model, &p, &x.q, &x.qd) {
            report.rejected += 1;
            continue;
        }
        accepted += 1;
        if !switches.is_empty() {
            let mut y = vec![0.0; ny];
            model.outputs(&p, &x.q, &x.qd, &x.qdd, &x.u, &mut y);
            for (n, name) in switches.iter().enumerate() {
                if y[output_index(info, name)] > 0.0 {
                    report.active[n] += 1;
                }
            }
        }
        let a: Vec<f64> = rng.vector(nq, 10.0);

        model.force_jacobians(&p, &x.q, &x.qd, &x.u, &mut df_dq, &mut df_dqd, &mut df_du);
        model.mass_matrix_derivative(&p, &x.q, &a, &mut dma_dq);
        model.output_jacobians(
            &p,
            &x.q,
            &x.qd,
            &x.qdd,
            &x.u,
            &mut dy_dq,
            &mut dy_dqd,
            &mut dy_dqdd,
            &mut dy_du,
        );
        let fd = [
            central_jacobian(&x.q, nq, |v, f| force(v, &x.qd, &x.u, f)),
            central_jacobian(&x.qd, nq, |v, f| force(&x.q, v, &x.u, f)),
            central_jacobian(&x.u, nq, |v, f| force(&x.q, &x.qd, v, f)),
            central_jacobian(&x.q, nq, |v, ma| {
                let mut m = vec![0.0; nq * nq];
                model.mass_matrix(&p, v, &mut m);
                for i in 0..nq {
                    ma[i] = (0..nq).map(|j| m[i * nq + j] * a[j]).sum();
                }
            }),
            central_jacobian(&x.q, ny, |v, y| {
                model.outputs(&p, v, &x.qd, &x.qdd, &x.u, y)
            }),
            central_jacobian(&x.qd, ny, |v, y| {
                model.outputs(&p, &x.q, v, &x.qdd, &x.u, y)
            }),
            central_jacobian(&x.qdd, ny, |v, y| {
                model.outputs(&p, &x.q, &x.qd, v, &x.u, y)
            }),
            central_jacobian(&x.u, ny, |v, y| {
                model.outputs(&p, &x.q, &x.qd, &x.qdd, v, y)
            }),
        ];
        let analytic: [&[f64]; 8] = [
            &df_dq, &df_dqd, &df_du, &dma_dq, &dy_dq, &dy_dqd, &dy_dqdd, &dy_du,
        ];
        for k in 0..8 {
            let e = jacobian_error(analytic[k], &fd[k]);
            if e.norm_relative > TOLERANCE || e.row_relative > TOLERANCE {
                return Err(format!(
                    "{}: {} differs from finite differences: norm-relative error {:e}, \
                     row-relative {:e}\n at {x:?}, a = {a:?}\n analytic {:?}\n fd       {:?}",
                    info.name, NAMES[k], e.norm_relative, e.row_relative, analytic[k], fd[k].jac
                ));
            }
            // Where a Jacobian is small next to its function's values (e.g. df/dqd at small
            // velocities under gravity) rounding hides small errors: count the states where
            // the comparison resolves errors at the tolerance.
            if max_abs(analytic[k]) > 0.0 || max_abs(&fd[k].jac) > 0.0 {
                report.nonzero[k] += 1;
                if e.resolution <= TOLERANCE {
                    report.resolved[k] += 1;
                }
            }
            report.worst[k] = report.worst[k].max(e);
        }
    }
    Ok(report)
}

fn output_index(info: &ModelInfo, name: &str) -> usize {
    info.outputs
        .iter()
        .position(|o| o.name == name)
        .unwrap_or_else(|| panic!("{} has no output {name}", info.name))
}

fn model_named(name: &str) -> (usize, &'static (dyn Model + Sync)) {
    MODELS
        .iter()
        .copied()
        .enumerate()
        .find(|(_, m)| m.info().name == name)
        .unwrap_or_else(|| panic!("no model {name}"))
}

/// Switch outputs that the model's [`sampling`] cannot reach, with the reason: they are
/// reported but need not be seen active. Every other switch output must be seen on both sides.
fn out_of_reach(model_name: &str) -> &'static [(&'static str, &'static str)] {
    match model_name {
        "design" | "design_elastic" | "design_3d" | "design_3d_harness" => {
            &[("F_knee", "the bolster is 6 cm ahead of the kneecaps at q0")]
        }
        "ontwerp" => &[("F_knie", "the bolster is 6 cm ahead of the kneecaps at q0")],
        // reference_forward_excursion reaches it.
        "reference" | "reference_3d" => {
            &[("F_knee", "the bolster is 6 cm ahead of the kneecaps at q0")]
        }
        _ => &[],
    }
}

/// Runs the check on the model called `name` at its [`sampling`].
fn check(name: &str) {
    let (index, model) = model_named(name);
    check_with(
        name,
        name,
        &sampling(model.info()),
        1000 + index as u64,
        out_of_reach(name),
    );
}

/// Runs the check on the model called `model_name` at states drawn from `s`, prints the
/// measured errors under `name` and asserts that the finite differences could resolve the
/// tolerance and that the sampling exercised both sides of every switch but those `excused`
/// (output, reason).
fn check_with(model_name: &str, name: &str, s: &Sampling, seed: u64, excused: &[(&str, &str)]) {
    let (_, model) = model_named(model_name);
    let report = check_model(model, s, seed).unwrap_or_else(|e| panic!("{e}"));
    let line: Vec<String> = NAMES
        .iter()
        .zip(&report.worst)
        .enumerate()
        .map(|(k, (n, e))| {
            format!(
                "{n} {:.1e} (row {:.1e}, resolved in {}/{})",
                e.norm_relative, e.row_relative, report.resolved[k], report.nonzero[k]
            )
        })
        .collect();
    println!(
        "{name}: {STATES} states ({} rejected near switches): {}",
        report.rejected,
        line.join(", ")
    );
    for (jacobian, (&resolved, &nonzero)) in NAMES
        .iter()
        .zip(report.resolved.iter().zip(&report.nonzero))
    {
        assert!(
            10 * resolved >= 9 * nonzero,
            "{name}: {jacobian}: finite differences resolve the tolerance in only {resolved} of \
             {nonzero} states"
        );
    }
    let outputs = switch_outputs(model_name);
    for (output, &active) in outputs.iter().zip(&report.active) {
        match excused.iter().find(|(o, _)| o == output) {
            Some((_, why)) => {
                println!("  {output} active in {active} of {STATES} states (not required: {why})")
            }
            None => println!("  {output} active in {active} of {STATES} states"),
        }
    }
    for (output, _) in excused {
        assert!(
            outputs.contains(output),
            "{name}: {output} is excused but is no switch output"
        );
    }
    for (output, &active) in outputs.iter().zip(&report.active) {
        if excused.iter().any(|(o, _)| o == output) {
            continue;
        }
        assert!(
            active >= MIN_ACTIVE && STATES - active >= MIN_ACTIVE,
            "{name}: {output} active in {active} of {STATES} states: \
             the sampling does not exercise both sides"
        );
    }
}

macro_rules! jacobian_tests {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                check(stringify!($name));
            }
        )*

        /// Every generated model has its test above.
        #[test]
        fn every_model_is_checked() {
            let tested = [$(stringify!($name)),*];
            for model in MODELS {
                let name = model.info().name;
                assert!(tested.contains(&name), "{name} has no Jacobian test");
            }
        }
    };
}

jacobian_tests!(
    belt_3d,
    belt_3d_spans,
    belt_pulley,
    cart_pole,
    chain10,
    chain3,
    contact_block,
    design,
    design_3d,
    design_3d_harness,
    design_elastic,
    double_pendulum,
    heavy_top,
    neck_bushing,
    ontwerp,
    reference,
    reference_3d,
    rolling_ball,
    rolling_disc,
    sensitivity_probe,
    spatial_chain10,
    spatial_double_pendulum,
    spatial_double_pendulum_expanded,
    spatial_slider_arm,
    spring_pendulum,
    tennis_racket,
    tumbling_ellipsoid,
    universal_pendulum,
);

/// design in the forward excursion of a frontal crash, which brings the knees to the bolster
/// (6 cm ahead of the kneecaps at q0, so out of reach of design's sampling): the pelvis 4 to
/// 8 cm forward, with 8 to 20 cm of belt paid out since moving forward lengthens the belt's
/// path by about 2.4 m per m, so that the bolster and the belt are each sometimes active (and
/// the seat, as at q0).
#[test]
fn design_forward_excursion() {
    let (index, model) = model_named("design");
    let info = model.info();
    let coordinate = |name: &str| {
        info.coordinates
            .iter()
            .position(|c| c.name == name)
            .unwrap_or_else(|| panic!("design has no coordinate {name}"))
    };
    let mut s = sampling(info);
    let (x, payout) = (coordinate("x_pelvis"), coordinate("belt_payout"));
    (s.q_lo[x], s.q_hi[x]) = (0.04, 0.08);
    (s.q_lo[payout], s.q_hi[payout]) = (0.08, 0.2);
    check_with(
        "design",
        "design (forward excursion)",
        &s,
        2000 + index as u64,
        &[
            ("F_back", "the thorax has left the seat back"),
            ("F_toe", "the toes are pressed into the toeboard"),
        ],
    );
}

/// reference in the forward excursion of a frontal crash, which brings the knees to the bolster
/// (6 cm ahead of the kneecaps at q0, so out of reach of reference's sampling): the pelvis 4 to
/// 8 cm forward, which lengthens the shoulder span by about 0.9 m and the lap span by about
/// 1.5 m per m of travel, with the webbing paid out of the retractor and slipped through the D-ring and
/// the buckle by amounts that leave each elastic span sometimes taut and sometimes slack: the
/// stretches are e_0 = slip_dring - belt_payout, e_1 = 0.9 x - slip_dring + slip_buckle and
/// e_2 = 1.5 x - slip_buckle to first order. The bolster is then sometimes active, and the
/// seat and the floor as at q0.
#[test]
fn reference_forward_excursion() {
    let (index, model) = model_named("reference");
    let info = model.info();
    let coordinate = |name: &str| {
        info.coordinates
            .iter()
            .position(|c| c.name == name)
            .unwrap_or_else(|| panic!("reference has no coordinate {name}"))
    };
    let mut s = sampling(info);
    for (name, lo, hi) in [
        ("x_pelvis", 0.04, 0.08),
        ("belt_payout", 0.09, 0.2),
        ("slip_dring", 0.09, 0.2),
        ("slip_buckle", 0.05, 0.13),
    ] {
        let i = coordinate(name);
        (s.q_lo[i], s.q_hi[i]) = (lo, hi);
    }
    check_with(
        "reference",
        "reference (forward excursion)",
        &s,
        2000 + index as u64,
        &[
            ("F_back", "the thorax has left the seat back"),
            ("F_back_lower", "the thorax has left the seat back"),
            ("F_toe", "the toes are pressed into the toeboard"),
        ],
    );
}

/// A model whose Jacobian number `which` (in NAMES order) is wrong by 1e-5 of its max-norm in
/// its largest entry (or by 1e-9 in entry 0 when it is zero): the check must catch it.
struct Mutant {
    inner: &'static (dyn Model + Sync),
    which: usize,
}

impl Mutant {
    fn spoil(&self, k: usize, j: &mut [f64]) {
        if k != self.which || j.is_empty() {
            return;
        }
        let scale = max_abs(j);
        let i = (0..j.len())
            .max_by(|&a, &b| j[a].abs().total_cmp(&j[b].abs()))
            .unwrap();
        j[i] += if scale > 0.0 { 1e-5 * scale } else { 1e-9 };
    }
}

impl Model for Mutant {
    fn info(&self) -> &'static ModelInfo {
        self.inner.info()
    }
    fn mass_matrix(&self, p: &[f64], q: &[f64], m: &mut [f64]) {
        self.inner.mass_matrix(p, q, m)
    }
    fn bias_forces(&self, p: &[f64], q: &[f64], qd: &[f64], k: &mut [f64]) {
        self.inner.bias_forces(p, q, qd, k)
    }
    fn nonconservative_forces(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], f: &mut [f64]) {
        self.inner.nonconservative_forces(p, q, qd, u, f)
    }
    fn dynamics(&self, p: &[f64], q: &[f64], qd: &[f64], u: &[f64], m: &mut [f64], f: &mut [f64]) {
        self.inner.dynamics(p, q, qd, u, m, f)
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
        self.inner
            .force_jacobians(p, q, qd, u, df_dq, df_dqd, df_du);
        self.spoil(0, df_dq);
        self.spoil(1, df_dqd);
        self.spoil(2, df_du);
    }
    fn mass_matrix_derivative(&self, p: &[f64], q: &[f64], a: &[f64], dma_dq: &mut [f64]) {
        self.inner.mass_matrix_derivative(p, q, a, dma_dq);
        self.spoil(3, dma_dq);
    }
    fn outputs(&self, p: &[f64], q: &[f64], qd: &[f64], qdd: &[f64], u: &[f64], y: &mut [f64]) {
        self.inner.outputs(p, q, qd, qdd, u, y)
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
        self.inner
            .output_jacobians(p, q, qd, qdd, u, dy_dq, dy_dqd, dy_dqdd, dy_du);
        self.spoil(4, dy_dq);
        self.spoil(5, dy_dqd);
        self.spoil(6, dy_dqdd);
        self.spoil(7, dy_du);
    }
    fn energy(&self, p: &[f64], q: &[f64], qd: &[f64]) -> [f64; 2] {
        self.inner.energy(p, q, qd)
    }
}

/// The check can fail: a relative error of 1e-5 in any one Jacobian of any model is caught.
#[test]
fn check_catches_a_spoiled_jacobian() {
    for (index, model) in MODELS.iter().copied().enumerate() {
        let info = model.info();
        let (nq, nu, ny) = (info.nq(), info.nu(), info.ny());
        let sizes = [
            nq * nq,
            nq * nq,
            nq * nu,
            nq * nq,
            ny * nq,
            ny * nq,
            ny * nq,
            ny * nu,
        ];
        for (which, &size) in sizes.iter().enumerate() {
            if size == 0 {
                continue;
            }
            let mutant = Mutant {
                inner: model,
                which,
            };
            let result = catch_unwind(AssertUnwindSafe(|| {
                check_model(&mutant, &sampling(info), 1000 + index as u64)
            }));
            assert!(
                matches!(result, Ok(Err(_))),
                "{}: a spoiled {} went unnoticed",
                info.name,
                NAMES[which]
            );
        }
    }
}

/// The switch guard rejects a state on a switch: the block's foot exactly touching the floor
/// while moving down. Finite differences straddle the kink there and do disagree with the
/// one-sided analytic Jacobian, which is why such states are drawn again.
#[test]
fn switch_guard_rejects_a_touching_contact() {
    let model = &ContactBlock;
    let p = defaults(model);
    let pitch: f64 = 0.1;
    // Floor penetration -z + 0.1 cos(pitch) + sqrt(0.12^2 sin^2(pitch + 0.2)
    // + 0.06^2 cos^2(pitch + 0.2)) vanishes at this z (contact_block.yaml).
    let theta = pitch + 0.2;
    let reach = (0.0144 * theta.sin().powi(2) + 0.0036 * theta.cos().powi(2)).sqrt();
    let z = 0.1 * pitch.cos() + reach;
    let q = [-0.2, z, pitch];
    let qd = [0.0, -0.5, 0.0];
    assert!(
        !smooth_around(model, &p, &q, &qd),
        "touching state accepted"
    );
    // Just clear of the floor it is smooth, and (away from the wall) the floor force is zero.
    let q_clear = [-0.2, z + 1e-3, pitch];
    assert!(smooth_around(model, &p, &q_clear, &qd));
    // At the switch the central difference of f_z over z mixes the contact's two sides.
    let f_z = |z: f64| {
        let mut f = [0.0; 3];
        let mut k = [0.0; 3];
        model.bias_forces(&p, &[-0.2, z, pitch], &qd, &mut k);
        model.nonconservative_forces(&p, &[-0.2, z, pitch], &qd, &[], &mut f);
        f[1] + k[1]
    };
    let h = 1e-6;
    let fd = (f_z(z + h) - f_z(z - h)) / (2.0 * h);
    let (mut dq, mut dqd) = ([0.0; 9], [0.0; 9]);
    model.force_jacobians(&p, &q, &qd, &[], &mut dq, &mut dqd, &mut []);
    let analytic = dq[3 + 1];
    println!("at the floor switch: df_z/dz analytic {analytic:e}, central difference {fd:e}");
    assert!((fd - analytic).abs() > 1e-3 * (fd.abs() + analytic.abs()));
}

/// The switch guard also watches the belt's side of the turn at its friction pulleys: in design
/// with the clavicle straight below the D-ring (x_pelvis = -0.19 m) the belt folds back over
/// the D-ring, where the wrap angle drops from pi to 0 and F_shoulder jumps by the capstan
/// factor (here between F_retractor and e^(-0.2 pi) F_retractor, the belt sliding back over the
/// D-ring), though no force output changes sign.
#[test]
fn switch_guard_rejects_a_belt_folding_over_a_pulley() {
    let (_, model) = model_named("design");
    let info = model.info();
    let p = defaults(model);
    let (nq, ny) = (info.nq(), info.ny());
    // The pelvis at x_pelvis and 2 cm above the seat (q0 has the buttock on it), the rest at
    // q0, the belt stretched by 1 cm and sliding over the D-ring at 0.1 m/s.
    let state = |x: f64| {
        let mut q = vec![0.0; nq];
        (q[0], q[1]) = (x, 0.02);
        let length: f64 = belt_path("design", &q).unwrap().spans().iter().sum();
        q[10] = length - param(info, "belt_rest_length") - 0.01;
        q
    };
    let mut qd = vec![0.0; nq];
    qd[0] = 0.1;
    let q = state(-0.19);
    let turn = belt_path("design", &q).unwrap().turns()[0];
    assert!(turn.abs() < 1e-12, "the belt folds over the D-ring: {turn}");
    assert!(!smooth_around(model, &p, &q, &qd), "folding state accepted");
    let tensions = |x: f64| {
        let mut qx = q.clone();
        qx[0] = x;
        let mut y = vec![0.0; ny];
        model.outputs(&p, &qx, &qd, &vec![0.0; nq], &[0.0; 2], &mut y);
        (
            y[output_index(info, "F_retractor")],
            y[output_index(info, "F_shoulder")],
        )
    };
    let h = 1e-6;
    let ((r_minus, s_minus), (r_plus, s_plus)) = (tensions(q[0] - h), tensions(q[0] + h));
    println!(
        "folding over the D-ring: F_retractor {r_minus:.3} / {r_plus:.3} N, F_shoulder \
         {s_minus:.3} / {s_plus:.3} N at x_pelvis -+ 1e-6 m"
    );
    assert!(r_minus > 0.0 && (r_plus - r_minus).abs() < 1e-3 * r_minus);
    assert!((s_plus - s_minus).abs() > 0.3 * r_minus, "F_shoulder jumps");
    // Clear of the fold the state is smooth.
    assert!(smooth_around(model, &p, &state(-0.1), &qd));
}

/// The generalized force f = k + Q_nc of `model` at (q, qd) with u = 0.
fn generalized_force(model: &dyn Model, p: &[f64], q: &[f64], qd: &[f64]) -> Vec<f64> {
    let info = model.info();
    let (mut k, mut qnc) = (vec![0.0; info.nq()], vec![0.0; info.nq()]);
    model.bias_forces(p, q, qd, &mut k);
    model.nonconservative_forces(p, q, qd, &vec![0.0; info.nu()], &mut qnc);
    k.iter().zip(&qnc).map(|(a, b)| a + b).collect()
}

/// The switch guard also watches the breakpoints of tabulated characteristics, where the force
/// keeps its sign but its slope jumps: in reference with the buttock pressed exactly 1 cm into
/// the cushion (the seat table's first point, where the slope rises from 6e4 to 9e4 N/m), at
/// rest, F_seat is positive on both sides, yet central differences over z_pelvis straddle the
/// kink.
#[test]
fn switch_guard_rejects_a_contact_at_a_characteristic_breakpoint() {
    let model = &Reference;
    let info = model.info();
    let p = defaults(model);
    let (nq, ny) = (info.nq(), info.ny());
    let seat = &reference::contacts()[0];
    assert_eq!(seat.output, "F_seat");
    let (z, hip, payout) = (
        reference::coord("z_pelvis"),
        reference::coord("hip"),
        reference::coord("belt_payout"),
    );
    let zero = vec![0.0; nq];
    // The hip turned by 0.01 rad keeps the thighs (whose penetration is also -z_pelvis at q0)
    // off the breakpoint, and 1 mm of payout the belt off its switch (at q0 it is exactly
    // taut, and lowering the pelvis slackens the other spans); Newton's method on z_pelvis
    // puts the buttock on the breakpoint.
    let mut q = zero.clone();
    q[hip] = 0.01;
    q[payout] = 1e-3;
    let mut unit = zero.clone();
    unit[z] = 1.0;
    for _ in 0..20 {
        let d = seat.penetration(&reference::lift(&q, &unit));
        q[z] -= (d.v - seat.table[0].0) / d.d;
    }
    let d = seat.penetration(&reference::lift(&q, &zero)).v;
    assert!((d - seat.table[0].0).abs() < 1e-15, "d = {d}");
    let qd = zero.clone();
    assert!(
        !smooth_around(model, &p, &q, &qd),
        "state on a breakpoint accepted"
    );
    // The forces alone do not show it: every switch output keeps its sign at z -+ h.
    let h = 1e-6;
    let at = |dz: f64| {
        let mut qz = q.clone();
        qz[z] += dz;
        qz
    };
    let signs = |q: &[f64]| {
        let mut y = vec![0.0; ny];
        model.outputs(&p, q, &qd, &zero, &[0.0; 2], &mut y);
        switch_outputs("reference")
            .iter()
            .map(|name| y[output_index(info, name)] > 0.0)
            .collect::<Vec<_>>()
    };
    assert_eq!(signs(&at(-h)), signs(&at(h)));
    let f_seat = switch_outputs("reference")
        .iter()
        .position(|&name| name == "F_seat")
        .unwrap();
    assert!(signs(&q)[f_seat], "F_seat is active");
    // The characteristic's piece does.
    assert_ne!(
        switch_signature(model, &p, &at(-h), &qd),
        switch_signature(model, &p, &at(h), &qd)
    );
    let fd = (generalized_force(model, &p, &at(h), &qd)[z]
        - generalized_force(model, &p, &at(-h), &qd)[z])
        / (2.0 * h);
    let (mut dq, mut dqd, mut du) = (vec![0.0; nq * nq], vec![0.0; nq * nq], vec![0.0; nq * 2]);
    model.force_jacobians(&p, &q, &qd, &[0.0; 2], &mut dq, &mut dqd, &mut du);
    let analytic = dq[z * nq + z];
    // The difference straddles the slopes' jump, k_2 - k_1 scaled by the unloading factor at
    // rest, (1 + r)/2, and meets either one-sided slope half of it away.
    let (d1, f1) = seat.table[0];
    let (d2, f2) = seat.table[1];
    let jump = ((f2 - f1) / (d2 - d1) - f1 / d1) * (1.0 + param(info, seat.unloading)) / 2.0;
    println!(
        "at the seat's first breakpoint: df_z/dz analytic {analytic:e}, central difference \
         {fd:e}, half the slope's jump {:e}",
        jump / 2.0
    );
    assert!(((fd - analytic).abs() - jump / 2.0).abs() < 1e-3 * jump);
    // A millimetre off the breakpoint it is smooth.
    assert!(smooth_around(model, &p, &at(1e-3), &qd));
}

/// The switch guard rejects an elastic span going taut: in reference with the pelvis pressed
/// 4 mm into the seat (the shoulder and lap spans slack, every contact off its switches), span
/// 0 at zero stretch (payout and slips 0: e_0 = l_0 - L_0 = 0 up to rounding) and stretching at
/// 0.01 m/s (the actuator drawn in), so that F_retractor jumps from 0 to CA/L_0 e_0' = 4.5 N
/// across a difference step in belt_payout.
#[test]
fn switch_guard_rejects_an_elastic_span_going_taut() {
    let model = &Reference;
    let info = model.info();
    let p = defaults(model);
    let nq = info.nq();
    let (z, payout, slip) = (
        reference::coord("z_pelvis"),
        reference::coord("belt_payout"),
        reference::coord("slip_dring"),
    );
    let mut q = vec![0.0; nq];
    q[z] = -0.004;
    let mut qd = vec![0.0; nq];
    qd[payout] = -0.01;
    assert!(
        !smooth_around(model, &p, &q, &qd),
        "state going taut accepted"
    );
    let h = 1e-6;
    let at = |dx: f64| {
        let mut qx = q.clone();
        qx[payout] += dx;
        qx
    };
    let tension = |q: &[f64]| {
        let mut y = vec![0.0; info.ny()];
        model.outputs(&p, q, &qd, &vec![0.0; nq], &[0.0; 2], &mut y);
        y[output_index(info, "F_retractor")]
    };
    let (t_minus, t_plus) = (tension(&at(-h)), tension(&at(h)));
    println!("span 0 going taut: F_retractor {t_minus:.3} / {t_plus:.3} N at payout -+ 1e-6 m");
    assert!(t_minus > 4.0 && t_plus == 0.0);
    let fd = (generalized_force(model, &p, &at(h), &qd)[payout]
        - generalized_force(model, &p, &at(-h), &qd)[payout])
        / (2.0 * h);
    let (mut dq, mut dqd, mut du) = (vec![0.0; nq * nq], vec![0.0; nq * nq], vec![0.0; nq * 2]);
    model.force_jacobians(&p, &q, &qd, &[0.0; 2], &mut dq, &mut dqd, &mut du);
    let analytic = dq[payout * nq + payout];
    println!("span 0 going taut: df/dpayout analytic {analytic:e}, central difference {fd:e}");
    assert!((fd - analytic).abs() > 0.1 * (fd.abs() + analytic.abs()));
    // Stretched by a millimetre (webbing slipped toward the chest) it is smooth.
    let mut taut = q.clone();
    taut[slip] = 1e-3;
    assert!(smooth_around(model, &p, &taut, &qd));
}
