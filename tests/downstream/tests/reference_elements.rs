//! Oracles of the reference model's two new force laws (model-spec/reference.yaml), computed
//! from the spec's geometry by the tests' own planar kinematics and forward-mode dual numbers
//! (common/reference.rs, shared with the Jacobian test's switch guard; so that penetration
//! rates, stretch rates and gradients are exact, not differenced), against the generated
//! `occupant_generated::reference` outputs and Q_nc.
//!
//! - Tabulated contacts with unloading: F = max0(f(d) h(d') + c d') step(d) step(xi) step(L - xi)
//!   with f piecewise linear through (0, 0) and the table (the last slope continued), h(d') =
//!   (1 + r)/2 + (1 - r)/2 d'/sqrt(d'^2 + eps^2), eps = 0.05 m/s (the default unloading
//!   velocity), and Q_nc -= F dd/dq; each contact driven into every table segment and beyond
//!   the last point, loading and unloading; the scale factors f_* scale the elastic part.
//! - The belt with every span elastic and webbing slipping through the D-ring and the buckle:
//!   e_0 = l_0 - (L_0 - s_0), e_1 = l_1 - (L_1 + s_0 - s_1), e_2 = l_2 - (L_2 + s_1),
//!   T_j = max0(EA/L_j e_j + CA/L_j e_j') step(e_j), Q_nc -= sum_j T_j de_j/dq, and at pulley j
//!   Q_nc[s_j] -= T_j (exp(beta_j phi_j sgn_eps(s_j')) - 1): against central differences of the
//!   elastic energy, the tension law, the power balance and the friction's direction.
//!
//! What enters Q_nc (model-spec/README.md): joint dampers (-c qd), contacts, the belt, the load
//! u and the field w; joint springs and gravity are in k. So with u = w = 0 and the joint
//! dampers set to 0, Q_nc is the contacts' and the belt's alone, and either can be switched off
//! by its parameters (f_* = c_* = 0: F = max0(0) = 0; ea_webbing = ca_webbing = 0: T = 0).

mod common;

use common::reference::{contacts, coord, lift, spans, turns, ContactSpec, D};
use common::{central_jacobian, max_abs, Rng};
use occupant_generated::reference::{Reference, INFO};
use occupant_generated::Model;

// ---------------------------------------------------------------------------------------------
// Helpers (the dual numbers, the kinematics and the elements' geometry are in
// common/reference.rs)

fn unit(i: usize) -> Vec<f64> {
    let mut e = vec![0.0; INFO.nq()];
    e[i] = 1.0;
    e
}

/// d f/dq of a dual-valued function of q, exactly (one pass per coordinate).
fn gradient(f: impl Fn(&[D]) -> D, q: &[f64]) -> Vec<f64> {
    (0..q.len()).map(|i| f(&lift(q, &unit(i))).d).collect()
}

fn max0(x: f64) -> f64 {
    if x > 0.0 {
        x
    } else {
        0.0
    }
}
fn step(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else {
        0.0
    }
}

fn pidx(name: &str) -> usize {
    INFO.parameters
        .iter()
        .position(|p| p.name == name)
        .unwrap_or_else(|| panic!("reference has no parameter {name}"))
}

fn oidx(name: &str) -> usize {
    INFO.outputs
        .iter()
        .position(|o| o.name == name)
        .unwrap_or_else(|| panic!("reference has no output {name}"))
}

fn q0() -> Vec<f64> {
    INFO.coordinates
        .iter()
        .map(|c| c.initial_position)
        .collect()
}

fn defaults() -> Vec<f64> {
    INFO.parameters.iter().map(|p| p.default).collect()
}

/// The joint dampers of reference.yaml.
const JOINT_DAMPERS: [&str; 12] = [
    "c_lumbar",
    "c_thoracic_lower",
    "c_thoracic_upper",
    "c_chest",
    "c_neck_lower",
    "c_neck_upper",
    "c_shoulder",
    "c_elbow",
    "c_wrist",
    "c_hip",
    "c_knee",
    "c_ankle",
];

fn generated_outputs(p: &[f64], q: &[f64], qd: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; INFO.ny()];
    Reference.outputs(
        p,
        q,
        qd,
        &vec![0.0; INFO.nq()],
        &vec![0.0; INFO.nu()],
        &mut y,
    );
    y
}

fn generated_qnc(p: &[f64], q: &[f64], qd: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; INFO.nq()];
    Reference.nonconservative_forces(p, q, qd, &vec![0.0; INFO.nu()], &mut f);
    f
}

// ---------------------------------------------------------------------------------------------
// Tabulated contacts

/// `unloading_velocity` is not given in reference.yaml: the default.
const UNLOADING_VELOCITY: f64 = 0.05;

/// The piecewise-linear characteristic through (0, 0) and `points`, by locating d's segment
/// and interpolating; beyond the last point, the last segment's line continued.
fn characteristic(points: &[(f64, f64)], d: f64) -> f64 {
    let mut prev = (0.0, 0.0);
    for &(di, fi) in points {
        if d <= di {
            return prev.1 + (fi - prev.1) * (d - prev.0) / (di - prev.0);
        }
        prev = (di, fi);
    }
    let n = points.len();
    let before = if n >= 2 { points[n - 2] } else { (0.0, 0.0) };
    let last = points[n - 1];
    last.1 + (last.1 - before.1) / (last.0 - before.0) * (d - last.0)
}

/// The unloading factor: 1 loading fast, r unloading fast.
fn unloading_factor(r: f64, rate: f64) -> f64 {
    let s = rate / (rate * rate + UNLOADING_VELOCITY * UNLOADING_VELOCITY).sqrt();
    (1.0 + r) / 2.0 + (1.0 - r) / 2.0 * s
}

#[derive(Debug, Clone, Copy)]
struct ContactEval {
    d: f64,
    rate: f64,
    inside: bool,
    force: f64,
    /// |f(d) h(d')| + |c d'|: the size of the terms the force is made of.
    scale: f64,
}

fn contact_oracle(c: &ContactSpec, p: &[f64], q: &[f64], qd: &[f64]) -> ContactEval {
    let (d, xi, len) = c.geometry(&lift(q, qd));
    let (d, rate) = (d.v, d.d);
    let elastic = characteristic(&c.points(p[pidx(c.scale)]), d)
        * unloading_factor(p[pidx(c.unloading)], rate);
    let damper = p[pidx(c.damping)] * rate;
    ContactEval {
        d,
        rate,
        inside: xi.v > 0.0 && xi.v < len,
        force: max0(elastic + damper) * step(d) * step(xi.v) * step(len - xi.v),
        scale: elastic.abs() + damper.abs(),
    }
}

/// Parameters with the belt, the joint dampers and the seat's friction off: Q_nc (u = w = 0) is
/// the contacts' normal forces.
fn contact_parameters(rng: &mut Rng) -> Vec<f64> {
    let mut p = defaults();
    for name in JOINT_DAMPERS {
        p[pidx(name)] = 0.0;
    }
    p[pidx("ea_webbing")] = 0.0;
    p[pidx("ca_webbing")] = 0.0;
    // The oracle is of the normal forces (contact_friction.rs checks the friction).
    p[pidx("mu_seat")] = 0.0;
    // Random law parameters, each contact its own, so that a contact reading another's is seen.
    for c in contacts() {
        p[pidx(c.scale)] = rng.uniform(0.5, 2.0);
        p[pidx(c.damping)] = p[pidx(c.damping)] * rng.uniform(0.5, 1.5);
    }
    p[pidx("r_foam")] = rng.uniform(0.1, 0.6);
    p[pidx("r_trim")] = rng.uniform(0.6, 1.0);
    p
}

/// A state near q0 with contact `c` penetrating by `target` (by Newton's method on its drive
/// coordinate) at rate `rate`, or None if its centre does not project onto its surface.
fn contact_state(
    c: &ContactSpec,
    target: f64,
    rate: f64,
    rng: &mut Rng,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let mut q = q0();
    for (i, ci) in INFO.coordinates.iter().enumerate() {
        q[i] += match ci.kind {
            occupant_generated::CoordinateKind::Rotation => rng.uniform(-0.03, 0.03),
            occupant_generated::CoordinateKind::Translation => rng.uniform(-0.005, 0.005),
        };
    }
    let j = coord(c.drive);
    for _ in 0..50 {
        let d = c.penetration(&lift(&q, &unit(j)));
        if (d.v - target).abs() <= 1e-13 {
            break;
        }
        q[j] -= (d.v - target) / d.d;
    }
    let (d, xi, len) = c.geometry(&lift(&q, &unit(j)));
    assert!(
        (d.v - target).abs() <= 1e-12,
        "{}: Newton on {} reached d = {} instead of {target}",
        c.output,
        c.drive,
        d.v
    );
    if !(xi.v > 1e-3 && xi.v < len - 1e-3) {
        return None;
    }
    // Velocities: random, then the component along dd/dq set so that d' = rate.
    let mut qd = rng.vector(INFO.nq(), 0.3);
    let g = gradient(|x| c.penetration(x), &q);
    let (gg, gv): (f64, f64) = (
        g.iter().map(|x| x * x).sum(),
        g.iter().zip(&qd).map(|(a, b)| a * b).sum(),
    );
    for (v, gi) in qd.iter_mut().zip(&g) {
        *v += (rate - gv) * gi / gg;
    }
    let check = c.penetration(&lift(&q, &qd)).d;
    assert!((check - rate).abs() <= 1e-12 * rate.abs().max(1.0));
    Some((q, qd))
}

#[test]
fn tabulated_contacts_match_the_oracle_in_every_segment() {
    let all = contacts();
    let mut rng = Rng::new(0x7AB1E);
    let (mut worst_f, mut worst_q) = (0.0f64, 0.0f64);
    let mut states = 0;
    let mut skipped = 0;
    for (ci, c) in all.iter().enumerate() {
        let n = c.table.len();
        // Segment k in 0..n lies between table points k - 1 and k; k = n is beyond the last.
        let mut loading = vec![0usize; n + 1];
        let mut unloading = vec![0usize; n + 1];
        let mut separating = 0usize;
        for k in 0..=n {
            let lo = if k == 0 { 0.0 } else { c.table[k - 1].0 };
            let (lo, hi) = if k < n {
                let hi = c.table[k].0;
                (lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo))
            } else {
                (1.05 * lo, 1.5 * lo)
            };
            let mut drawn = 0;
            while drawn < 24 {
                let target = rng.uniform(lo, hi);
                // Slow and fast, loading and unloading: |d'| log-uniform in [0.002, 2] m/s.
                let sign = if drawn % 2 == 0 { 1.0 } else { -1.0 };
                let rate = sign * 10f64.powf(rng.uniform(-2.7, 0.3));
                let Some((q, qd)) = contact_state(c, target, rate, &mut rng) else {
                    skipped += 1;
                    assert!(skipped < 100, "too many states off the surfaces");
                    continue;
                };
                drawn += 1;
                states += 1;
                let p = contact_parameters(&mut rng);
                let y = generated_outputs(&p, &q, &qd);
                let evals: Vec<ContactEval> =
                    all.iter().map(|c| contact_oracle(c, &p, &q, &qd)).collect();
                // Every contact's output at this state, the driven one and the others.
                for (c2, e) in all.iter().zip(&evals) {
                    let generated = y[oidx(c2.output)];
                    let err = (generated - e.force).abs();
                    let tol = 1e-9 * e.scale.max(1.0);
                    worst_f = worst_f.max(err / e.scale.max(1.0));
                    assert!(
                        err <= tol,
                        "{} (driving {} to d = {target}, d' = {rate}): generated {generated} N, \
                         oracle {} N ({e:?}) at q = {q:?}, qd = {qd:?}",
                        c2.output,
                        c.output,
                        e.force
                    );
                }
                let e = evals[ci];
                assert!(e.inside && (e.d - target).abs() < 1e-12);
                if e.force > 0.0 && e.rate > 0.0 {
                    loading[k] += 1;
                } else if e.force > 0.0 {
                    unloading[k] += 1;
                } else {
                    separating += 1;
                }
                // Q_nc: the contacts push along -dd/dq.
                let mut q_ref = vec![0.0; INFO.nq()];
                let mut q_scale = 0.0;
                for (c2, e) in all.iter().zip(&evals) {
                    if e.force == 0.0 {
                        continue;
                    }
                    let g = gradient(|x| c2.penetration(x), &q);
                    for (qi, gi) in q_ref.iter_mut().zip(&g) {
                        *qi -= e.force * gi;
                    }
                    q_scale += e.scale.max(1.0) * max_abs(&g);
                }
                let q_gen = generated_qnc(&p, &q, &qd);
                let err = common::max_abs_diff(&q_gen, &q_ref);
                worst_q = worst_q.max(if err > 0.0 { err / q_scale } else { 0.0 });
                assert!(
                    err <= 1e-9 * q_scale.max(1.0),
                    "Q_nc driving {} to d = {target}, d' = {rate}: generated {q_gen:?}, oracle \
                     {q_ref:?}",
                    c.output
                );
            }
        }
        println!(
            "{}: F > 0 loading per segment {loading:?}, unloading {unloading:?}, separating \
             fast (F = 0) {separating}",
            c.output
        );
        for k in 0..=n {
            assert!(
                loading[k] >= 5 && unloading[k] >= 3,
                "{} segment {k}: loading {} unloading {}",
                c.output,
                loading[k],
                unloading[k]
            );
        }
    }
    println!(
        "tabulated contacts vs oracle at {states} states ({skipped} off the surfaces redrawn): \
         forces {worst_f:.1e}, Q_nc {worst_q:.1e}"
    );
}

#[test]
fn contact_scale_factors_scale_the_elastic_part_and_unloading_the_table() {
    let all = contacts();
    let mut rng = Rng::new(0x5CA1E);
    let mut checked = 0;
    for c in &all {
        let n = c.table.len();
        for k in 0..=n {
            // A penetration in the middle of segment k (k = n: beyond the last point).
            let lo = if k == 0 { 0.0 } else { c.table[k - 1].0 };
            let target = if k < n {
                0.5 * (lo + c.table[k].0)
            } else {
                1.3 * lo
            };
            let mut p = contact_parameters(&mut rng);
            let r = p[pidx(c.unloading)];
            let (sf, cf) = (pidx(c.scale), pidx(c.damping));
            let base = characteristic(&c.points(1.0), target);
            for rate in [0.3, 0.01, -0.01, -0.3] {
                let Some((q, qd)) = contact_state(c, target, rate, &mut rng) else {
                    continue;
                };
                let force = |p: &[f64]| generated_outputs(p, &q, &qd)[oidx(c.output)];
                let others = |p: &[f64]| {
                    let y = generated_outputs(p, &q, &qd);
                    all.iter()
                        .filter(|o| o.output != c.output)
                        .map(|o| y[oidx(o.output)])
                        .collect::<Vec<_>>()
                };
                // Without damping: F = f * F_table(d) * h(d'), linear in f.
                p[cf] = 0.0;
                p[sf] = 1.0;
                let f1 = force(&p);
                let expected = base * unloading_factor(r, rate);
                assert!(
                    (f1 - expected).abs() <= 1e-9 * expected,
                    "{} at d = {target}, d' = {rate}: {f1} N, table x h = {expected} N",
                    c.output
                );
                let o1 = others(&p);
                p[sf] = 2.0;
                let f2 = force(&p);
                assert!(
                    (f2 - 2.0 * f1).abs() <= 1e-12 * f2,
                    "{}: doubling {} gives {f2} N from {f1} N",
                    c.output,
                    c.scale
                );
                assert_eq!(others(&p), o1, "{} changes other contacts", c.scale);
                // With damping, loading (d' > 0, nothing clamped): the elastic part
                // F(f) - F(0), with F(0) = c d', doubles.
                if rate > 0.0 {
                    p[cf] = INFO.parameters[cf].default;
                    let at = |f: f64, p: &mut Vec<f64>| {
                        p[sf] = f;
                        force(p)
                    };
                    let (g0, g1, g2) = (at(0.0, &mut p), at(1.0, &mut p), at(2.0, &mut p));
                    assert!(
                        (g0 - p[cf] * rate).abs() <= 1e-9 * g0,
                        "{}: F(f = 0) = {g0} N, c d' = {} N",
                        c.output,
                        p[cf] * rate
                    );
                    assert!(
                        ((g2 - g0) - 2.0 * (g1 - g0)).abs() <= 1e-9 * g2,
                        "{}: elastic part {} N at f = 2, {} N at f = 1",
                        c.output,
                        g2 - g0,
                        g1 - g0
                    );
                }
                checked += 1;
            }
            // h's limits: at d' = 0 the mean (1 + r) / 2, loading fast 1, unloading fast r.
            for (rate, h) in [(0.0, (1.0 + r) / 2.0), (50.0, 1.0), (-50.0, r)] {
                let Some((q, qd)) = contact_state(c, target, rate, &mut rng) else {
                    continue;
                };
                p[cf] = 0.0;
                p[sf] = 1.0;
                let f = generated_outputs(&p, &q, &qd)[oidx(c.output)];
                assert!(
                    (f / base - h).abs() <= 1e-6,
                    "{} at d' = {rate}: F / F_table = {}, expected {h}",
                    c.output,
                    f / base
                );
            }
        }
    }
    println!("contact scale factors and unloading factor checked at {checked} states");
    assert!(checked >= 80);
}

// ---------------------------------------------------------------------------------------------
// The belt

/// reference.yaml: `slip_velocity: 0.01`.
const SLIP_VELOCITY: f64 = 0.01;

/// Wrap angles, measured on the side of the initial turn and clamped at 0.
fn wraps(q: &[f64]) -> [f64; 2] {
    let zero = vec![0.0; INFO.nq()];
    let initial = turns(&lift(&q0(), &zero));
    let now = turns(&lift(q, &zero));
    [0, 1].map(|j| {
        let sigma = if initial[j].0.v < 0.0 { -1.0 } else { 1.0 };
        max0((now[j].0.v * sigma).atan2(now[j].1.v))
    })
}

fn rest_lengths(p: &[f64]) -> [f64; 3] {
    [0, 1, 2].map(|j| p[pidx(&format!("belt_span{j}_rest_length"))])
}

/// Stretches e_j of the three spans, the slip coordinates included.
fn stretches(p: &[f64], q: &[D]) -> [D; 3] {
    let l = spans(q);
    let rest = rest_lengths(p);
    let (s0, s1) = (q[coord("slip_dring")], q[coord("slip_buckle")]);
    [
        l[0] - (s0 * -1.0 + rest[0]),
        l[1] - (s0 - s1 + rest[1]),
        l[2] - (s1 + rest[2]),
    ]
}

#[derive(Debug, Clone)]
struct BeltEval {
    /// The stretches e_j.
    e: [f64; 3],
    tension: [f64; 3],
    /// |EA/L e| + |CA/L e'|.
    tension_scale: [f64; 3],
    wrap: [f64; 2],
    slip_rate: [f64; 2],
    /// T_j (exp(beta_j phi_j sgn(s_j')) - 1) at the D-ring and the buckle.
    friction: [f64; 2],
    qnc: Vec<f64>,
    friction_power: f64,
}

fn belt_oracle(p: &[f64], q: &[f64], qd: &[f64]) -> BeltEval {
    let (ea, ca) = (p[pidx("ea_webbing")], p[pidx("ca_webbing")]);
    let beta = [p[pidx("beta_dring")], p[pidx("beta_buckle")]];
    let rest = rest_lengths(p);
    let ed = stretches(p, &lift(q, qd));
    let (mut e, mut e_rate, mut tension, mut tension_scale) =
        ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    for j in 0..3 {
        (e[j], e_rate[j]) = (ed[j].v, ed[j].d);
        let (elastic, damper) = (ea / rest[j] * e[j], ca / rest[j] * e_rate[j]);
        tension[j] = max0(elastic + damper) * step(e[j]);
        tension_scale[j] = elastic.abs() + damper.abs();
    }
    let mut qnc = vec![0.0; INFO.nq()];
    for (i, qi) in qnc.iter_mut().enumerate() {
        let de = stretches(p, &lift(q, &unit(i)));
        for j in 0..3 {
            *qi -= tension[j] * de[j].d;
        }
    }
    let wrap = wraps(q);
    let slips = [coord("slip_dring"), coord("slip_buckle")];
    let slip_rate = slips.map(|i| qd[i]);
    let mut friction = [0.0; 2];
    let mut friction_power = 0.0;
    for j in 0..2 {
        let v = slip_rate[j];
        let sgn = v / (v * v + SLIP_VELOCITY * SLIP_VELOCITY).sqrt();
        friction[j] = tension[j] * ((beta[j] * wrap[j] * sgn).exp() - 1.0);
        qnc[slips[j]] -= friction[j];
        friction_power += friction[j] * v;
    }
    BeltEval {
        e,
        tension,
        tension_scale,
        wrap,
        slip_rate,
        friction,
        qnc,
        friction_power,
    }
}

/// Parameters with the contacts and the joint dampers off: Q_nc (u = w = 0) is the belt's.
fn belt_parameters(overrides: &[(&str, f64)]) -> Vec<f64> {
    let mut p = defaults();
    for name in JOINT_DAMPERS {
        p[pidx(name)] = 0.0;
    }
    for c in contacts() {
        p[pidx(c.scale)] = 0.0;
        p[pidx(c.damping)] = 0.0;
    }
    for (name, value) in overrides {
        p[pidx(name)] = *value;
    }
    p
}

/// A posture near q0 pushed so that the belt tightens: the pelvis forward, the spine leaning
/// forward, the chest pressed in, the actuator pulled into the retractor (payout < 0) and the
/// webbing slipped either way at both pulleys. Spans end up taut or slack in every combination.
fn belt_posture(rng: &mut Rng) -> Vec<f64> {
    let mut q = q0();
    for (i, ci) in INFO.coordinates.iter().enumerate() {
        q[i] += match ci.kind {
            occupant_generated::CoordinateKind::Rotation => rng.uniform(-0.03, 0.03),
            occupant_generated::CoordinateKind::Translation => rng.uniform(-0.005, 0.005),
        };
    }
    let mut add = |name: &str, lo: f64, hi: f64| q[coord(name)] += rng.uniform(lo, hi);
    add("x_pelvis", -0.005, 0.05);
    add("lumbar", -0.12, 0.03);
    add("thoracic_lower", -0.1, 0.03);
    add("thoracic_upper", -0.1, 0.03);
    add("chest_deflection", -0.02, 0.005);
    add("belt_payout", -0.03, 0.01);
    add("slip_dring", -0.02, 0.02);
    add("slip_buckle", -0.02, 0.02);
    q
}

/// Velocities: joints random, the slip rates log-uniform in [1e-4, 1] m/s with random signs,
/// so that the slips are slow and fast compared with the slip velocity 0.01 m/s.
fn belt_velocities(rng: &mut Rng) -> Vec<f64> {
    let mut qd = rng.vector(INFO.nq(), 0.5);
    for name in ["slip_dring", "slip_buckle"] {
        let sign = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
        qd[coord(name)] = sign * 10f64.powf(rng.uniform(-4.0, 0.0));
    }
    qd
}

fn relative_error(a: f64, b: f64, scale: f64) -> f64 {
    let d = (a - b).abs();
    if d == 0.0 {
        0.0
    } else {
        d / scale.max(a.abs()).max(b.abs())
    }
}

const SPAN_OUTPUTS: [&str; 3] = ["F_retractor", "F_shoulder", "F_lap"];

#[test]
fn belt_geometry_matches_the_generated_rest_lengths() {
    // The generated rest lengths are the initial span lengths: checks this file's path.
    let zero = vec![0.0; INFO.nq()];
    let l = spans(&lift(&q0(), &zero)).map(|l| l.v);
    let rest = rest_lengths(&defaults());
    let wrap = wraps(&q0());
    println!("reference belt at q0: spans {l:?} m, rest lengths {rest:?} m, wraps {wrap:?} rad");
    for j in 0..3 {
        assert!(
            (l[j] - rest[j]).abs() <= 1e-14,
            "span {j}: {} vs {}",
            l[j],
            rest[j]
        );
    }
    assert!(
        wrap[0] > 2.0 && wrap[1] > 2.0,
        "the belt wraps both pulleys"
    );
}

#[test]
fn belt_tensions_and_forces_match_the_oracle() {
    // The full law at default and random parameters, taut and slack, slipping either way.
    let mut rng = Rng::new(0xBE17);
    let mut worst = [0.0f64; 3];
    let mut taut = [0usize; 3];
    let (mut all_taut, mut clamped) = (0, 0);
    let mut wrap_range = [(f64::INFINITY, 0.0f64); 2];
    let n = 2000;
    for i in 0..n {
        let overrides = if i % 2 == 0 {
            vec![]
        } else {
            vec![
                ("ea_webbing", rng.uniform(5e4, 2e5)),
                ("ca_webbing", rng.uniform(0.0, 600.0)),
                ("beta_dring", rng.uniform(0.0, 0.5)),
                ("beta_buckle", rng.uniform(0.0, 0.5)),
            ]
        };
        let p = belt_parameters(&overrides);
        let q = belt_posture(&mut rng);
        let qd = belt_velocities(&mut rng);
        let o = belt_oracle(&p, &q, &qd);
        let y = generated_outputs(&p, &q, &qd);
        for j in 0..3 {
            let t = y[oidx(SPAN_OUTPUTS[j])];
            let err = relative_error(t, o.tension[j], o.tension_scale[j]);
            worst[0] = worst[0].max(err);
            assert!(
                err <= 1e-9,
                "{}: generated {t} N, oracle {} N ({o:?}) at q = {q:?}, qd = {qd:?}",
                SPAN_OUTPUTS[j],
                o.tension[j]
            );
            taut[j] += usize::from(o.tension[j] > 0.0);
            // Stretched but shortening fast: the damper cancels the elastic force.
            clamped += usize::from(o.e[j] > 0.0 && o.tension[j] == 0.0);
        }
        all_taut += usize::from(o.tension.iter().all(|&t| t > 0.0));
        for (range, wrap) in wrap_range.iter_mut().zip(o.wrap) {
            *range = (range.0.min(wrap), range.1.max(wrap));
        }
        let q_gen = generated_qnc(&p, &q, &qd);
        let scale = max_abs(&o.qnc).max(o.tension_scale.iter().cloned().fold(0.0, f64::max));
        let err = common::max_abs_diff(&q_gen, &o.qnc);
        let err = if err > 0.0 { err / scale.max(1.0) } else { 0.0 };
        worst[1] = worst[1].max(err);
        assert!(
            err <= 1e-9,
            "Q_nc: generated {q_gen:?}, oracle {:?} ({o:?}) at q = {q:?}, qd = {qd:?}",
            o.qnc
        );
        let fp = y[oidx("P_friction")];
        let fp_scale: f64 = (0..2)
            .map(|j| (o.tension[j] + o.friction[j].abs()) * o.slip_rate[j].abs())
            .sum();
        let err = relative_error(fp, o.friction_power, fp_scale);
        worst[2] = worst[2].max(err);
        assert!(
            err <= 1e-9,
            "P_friction: generated {fp} W, oracle {} W at q = {q:?}, qd = {qd:?}",
            o.friction_power
        );
    }
    println!(
        "reference belt vs oracle at {n} states: tensions {:.1e}, Q_nc {:.1e}, P_friction \
         {:.1e}; taut per span {taut:?}, all three {all_taut}, stretched but clamped by the \
         damper {clamped}; wraps (D-ring, buckle) within {wrap_range:?} rad",
        worst[0], worst[1], worst[2]
    );
    assert!(taut.iter().all(|&t| t >= n / 5) && all_taut >= n / 10 && clamped >= 10);
}

/// The belt-touched coordinates: the pelvis, the spine, the chest, the retractor and the slips.
const BELT_COORDINATES: [&str; 10] = [
    "x_pelvis",
    "z_pelvis",
    "pitch_pelvis",
    "lumbar",
    "thoracic_lower",
    "thoracic_upper",
    "chest_deflection",
    "belt_payout",
    "slip_dring",
    "slip_buckle",
];

/// The belt's elastic energy sum_j EA / (2 L_j) max0(e_j)^2 at q.
fn elastic_energy(p: &[f64], q: &[f64]) -> f64 {
    let ea = p[pidx("ea_webbing")];
    let rest = rest_lengths(p);
    let e = stretches(p, &lift(q, &vec![0.0; INFO.nq()]));
    (0..3)
        .map(|j| ea / (2.0 * rest[j]) * max0(e[j].v).powi(2))
        .sum()
}

#[test]
fn belt_force_is_minus_gradient_of_elastic_energy() {
    // ca = 0, beta = 0, qd = 0, u = w = 0 and the contacts' scale factors 0: Q_nc is the belt's
    // elastic force (the contacts' dampers and the joint dampers act on qd = 0).
    let nq = INFO.nq();
    let mut p = belt_parameters(&[
        ("ca_webbing", 0.0),
        ("beta_dring", 0.0),
        ("beta_buckle", 0.0),
    ]);
    for name in JOINT_DAMPERS {
        p[pidx(name)] = INFO.parameters[pidx(name)].default;
    }
    for c in contacts() {
        p[pidx(c.damping)] = INFO.parameters[pidx(c.damping)].default;
    }
    // With the default friction coefficients the same: sgn_eps(0) = 0.
    let mut p_beta = p.clone();
    for name in ["beta_dring", "beta_buckle"] {
        p_beta[pidx(name)] = INFO.parameters[pidx(name)].default;
    }
    let zero = vec![0.0; nq];
    let mut rng = Rng::new(0xE1A5);
    let (mut checked, mut tries, mut partly_slack) = (0, 0, 0);
    let mut taut = [0usize; 3];
    let (mut worst, mut resolution) = (0.0f64, 0.0f64);
    let mut largest = vec![0.0f64; nq];
    while checked < 300 {
        tries += 1;
        assert!(tries < 100_000, "too few taut configurations");
        let q = belt_posture(&mut rng);
        let e = stretches(&p, &lift(&q, &zero)).map(|e| e.v);
        // Away from the slack switch by more than a difference step moves e.
        if e.iter().any(|e| e.abs() < 1e-5) || e.iter().all(|&e| e <= 0.0) {
            continue;
        }
        let f = generated_qnc(&p, &q, &zero);
        let f_beta = generated_qnc(&p_beta, &q, &zero);
        assert!(
            common::max_abs_diff(&f, &f_beta) <= 1e-12 * max_abs(&f),
            "friction at rest: {f:?} vs {f_beta:?}"
        );
        let grad = central_jacobian(&q, 1, |x, out| out[0] = elastic_energy(&p, x));
        let scale = max_abs(&f).max(max_abs(&grad.jac));
        let err = (0..nq)
            .map(|i| ((f[i] + grad.jac[i]).abs() - grad.noise[i]).max(0.0))
            .fold(0.0, f64::max)
            / scale;
        assert!(
            err <= 1e-8,
            "Q_nc = {f:?} but -grad E = {:?} at q = {q:?}, stretches {e:?} (relative error \
             {err:.2e})",
            grad.jac.iter().map(|g| -g).collect::<Vec<_>>()
        );
        worst = worst.max(err);
        resolution = resolution.max(max_abs(&grad.noise) / scale);
        for i in 0..nq {
            largest[i] = largest[i].max(f[i].abs());
        }
        for j in 0..3 {
            taut[j] += usize::from(e[j] > 0.0);
        }
        partly_slack += usize::from(e.iter().any(|&e| e < 0.0));
        checked += 1;
    }
    println!(
        "reference belt: Q_nc = -grad E at {checked} configurations ({tries} drawn): taut per \
         span {taut:?}, {partly_slack} with a slack span; worst relative error {worst:.2e} \
         (resolution {resolution:.1e}); max |Q_nc| per coordinate {largest:?}"
    );
    for (i, c) in INFO.coordinates.iter().enumerate() {
        if BELT_COORDINATES.contains(&c.name) {
            assert!(largest[i] > 1.0, "{} is not pulled: {}", c.name, largest[i]);
        } else {
            assert_eq!(largest[i], 0.0, "the belt pulls on {}", c.name);
        }
    }
    assert!(taut.iter().all(|&t| t >= 50) && partly_slack >= 30);
}

#[test]
fn taut_span_tensions_are_ea_strain_without_damping() {
    let nq = INFO.nq();
    let mut rng = Rng::new(0x7E45);
    let zero = vec![0.0; nq];
    let (slip_dring, slip_buckle, payout) = (
        coord("slip_dring"),
        coord("slip_buckle"),
        coord("belt_payout"),
    );
    let mut taut = [0usize; 3];
    let mut worst = 0.0f64;
    for _ in 0..1000 {
        let ea = rng.uniform(5e4, 2e5);
        let p = belt_parameters(&[("ca_webbing", 0.0), ("ea_webbing", ea)]);
        let q = belt_posture(&mut rng);
        let rest = rest_lengths(&p);
        let e = stretches(&p, &lift(&q, &zero)).map(|e| e.v);
        // At any velocity: without strain damping the tension is elastic only.
        let qd = belt_velocities(&mut rng);
        for v in [&qd, &zero] {
            let y = generated_outputs(&p, &q, v);
            for j in 0..3 {
                let expected = if e[j] > 0.0 { ea / rest[j] * e[j] } else { 0.0 };
                let t = y[oidx(SPAN_OUTPUTS[j])];
                let err = relative_error(t, expected, 0.0);
                worst = worst.max(err);
                assert!(
                    err <= 1e-9,
                    "{}: {t} N but EA/L e = {expected} N (e = {}) at q = {q:?}",
                    SPAN_OUTPUTS[j],
                    e[j]
                );
            }
        }
        // At rest (no friction): the slips feel the difference of the tensions on either side,
        // the retractor slider span 0's pull toward the D-ring (l_0 = 0.67 - payout).
        let y = generated_outputs(&p, &q, &zero);
        let t = SPAN_OUTPUTS.map(|n| y[oidx(n)]);
        let f = generated_qnc(&p, &q, &zero);
        let tmax = t.iter().cloned().fold(0.0, f64::max);
        for (i, expected) in [
            (slip_dring, t[1] - t[0]),
            (slip_buckle, t[2] - t[1]),
            (payout, t[0]),
        ] {
            assert!(
                (f[i] - expected).abs() <= 1e-9 * tmax.max(1.0),
                "Q_nc[{}] = {} N, expected {expected} N from the tensions {t:?}",
                INFO.coordinates[i].name,
                f[i]
            );
        }
        for j in 0..3 {
            taut[j] += usize::from(e[j] > 0.0);
        }
    }
    println!("reference belt: T_j = EA/L_j e_j, worst {worst:.1e}; taut per span {taut:?} of 1000");
    assert!(taut.iter().all(|&t| (200..=900).contains(&t)), "{taut:?}");
}

#[test]
fn friction_power_is_non_negative_and_closes_the_power_balance() {
    // Belt power into the bodies: Q_belt . qd = -sum_j T_j de_j/dq . qd - sum_j F_j s_j'
    //                                         = -sum_j T_j de_j/dt - P_friction,
    // F_j = T_j (exp(beta_j phi_j sgn(s_j')) - 1). e_j' from the dual geometry; with ca = 0
    // also -sum_j T_j e_j' = -dE/dt by a central difference of E along qd.
    let nq = INFO.nq();
    let mut rng = Rng::new(0xF41C);
    let (mut slipping, mut dissipating) = (0usize, 0usize);
    let (mut worst, mut worst_fd) = (0.0f64, 0.0f64);
    let n = 3000;
    for i in 0..n {
        let ca = if i % 2 == 0 {
            0.0
        } else {
            rng.uniform(0.0, 600.0)
        };
        let beta = [rng.uniform(0.0, 0.6), rng.uniform(0.0, 0.6)];
        let p = belt_parameters(&[
            ("ca_webbing", ca),
            ("beta_dring", beta[0]),
            ("beta_buckle", beta[1]),
        ]);
        let q = belt_posture(&mut rng);
        let qd = belt_velocities(&mut rng);
        let y = generated_outputs(&p, &q, &qd);
        let fp = y[oidx("P_friction")];
        let t = SPAN_OUTPUTS.map(|n| y[oidx(n)]);
        assert!(
            fp >= 0.0,
            "P_friction = {fp} W < 0 at q = {q:?}, qd = {qd:?}"
        );
        let f = generated_qnc(&p, &q, &qd);
        let power: f64 = (0..nq).map(|i| f[i] * qd[i]).sum();
        let e_rate = stretches(&p, &lift(&q, &qd)).map(|e| e.d);
        let elastic: f64 = (0..3).map(|j| t[j] * e_rate[j]).sum();
        let scale = (0..nq).map(|i| (f[i] * qd[i]).abs()).sum::<f64>()
            + (0..3).map(|j| (t[j] * e_rate[j]).abs()).sum::<f64>()
            + fp;
        if scale > 0.0 {
            let err = (power + elastic + fp).abs() / scale;
            worst = worst.max(err);
            assert!(
                err <= 1e-9,
                "belt power {power} W, -sum T_j e_j' - P_friction = {} W at q = {q:?}, qd = {qd:?}",
                -elastic - fp
            );
        }
        if ca == 0.0 {
            let h = 1e-6;
            let at = |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(q, v)| q + s * v).collect() };
            let de_dt = (elastic_energy(&p, &at(h)) - elastic_energy(&p, &at(-h))) / (2.0 * h);
            let near_switch = stretches(&p, &lift(&q, &qd))
                .iter()
                .any(|e| e.v.abs() <= 10.0 * h * e.d.abs());
            if !near_switch && scale > 0.0 {
                let err = (power + de_dt + fp).abs() / scale;
                worst_fd = worst_fd.max(err);
                assert!(
                    err <= 1e-6,
                    "belt power {power} W, -dE/dt - P_friction = {} W at q = {q:?}, qd = {qd:?}",
                    -de_dt - fp
                );
            }
        }
        // Slipping: a taut span feeding a wrapped pulley with friction, faster than eps.
        let wrap = wraps(&q);
        let slips = [coord("slip_dring"), coord("slip_buckle")];
        if (0..2).any(|j| {
            t[j] > 1.0 && wrap[j] > 0.5 && beta[j] > 0.05 && qd[slips[j]].abs() > SLIP_VELOCITY
        }) {
            slipping += 1;
            dissipating += usize::from(fp > 1e-3);
        }
    }
    println!(
        "reference belt: P_friction >= 0 at {n} states, > 0 at {dissipating} of {slipping} \
         slipping ones; power balance {worst:.1e} exact, {worst_fd:.1e} against dE/dt"
    );
    assert!(slipping >= n / 5 && dissipating == slipping);
}

#[test]
fn pulley_friction_opposes_the_slip() {
    let nq = INFO.nq();
    let mut rng = Rng::new(0xD121);
    let zero = vec![0.0; nq];
    let slips = [coord("slip_dring"), coord("slip_buckle")];
    let rates = [
        -0.2, -0.05, -0.01, -1e-3, -1e-4, 0.0, 1e-4, 1e-3, 0.01, 0.05, 0.2,
    ];
    let mut states = 0;
    while states < 40 {
        let q = belt_posture(&mut rng);
        for beta in [0.2, 0.15, 0.5] {
            let p = belt_parameters(&[
                ("ca_webbing", 0.0),
                ("beta_dring", beta),
                ("beta_buckle", beta),
            ]);
            let y = generated_outputs(&p, &q, &zero);
            let t = SPAN_OUTPUTS.map(|n| y[oidx(n)]);
            let wrap = wraps(&q);
            // Pulley j is fed by span j (the D-ring by the retractor span, the buckle by the
            // shoulder span).
            for j in 0..2 {
                if t[j] < 100.0 || wrap[j] < 1.0 {
                    continue;
                }
                let rest = generated_qnc(&p, &q, &zero);
                let mut previous = f64::INFINITY;
                for &v in &rates {
                    let mut qd = zero.clone();
                    qd[slips[j]] = v;
                    let f = generated_qnc(&p, &q, &qd);
                    // With ca = 0 the tensions do not depend on qd: only the friction changes.
                    for i in 0..nq {
                        if i != slips[j] {
                            assert!((f[i] - rest[i]).abs() <= 1e-12 * t[j]);
                        }
                    }
                    let friction = f[slips[j]] - rest[slips[j]];
                    let sgn = v / (v * v + SLIP_VELOCITY * SLIP_VELOCITY).sqrt();
                    let expected = -t[j] * ((beta * wrap[j] * sgn).exp() - 1.0);
                    assert!(
                        (friction - expected).abs() <= 1e-9 * t[j],
                        "pulley {j}, s' = {v}: friction {friction} N, expected {expected} N"
                    );
                    if v == 0.0 {
                        assert!(friction.abs() <= 1e-12 * t[j]);
                    } else {
                        assert!(
                            friction * v < 0.0,
                            "pulley {j}: friction {friction} N at slip rate {v} m/s"
                        );
                    }
                    assert!(
                        f[slips[j]] < previous,
                        "pulley {j}: the force on the slip does not fall with the slip rate"
                    );
                    previous = f[slips[j]];
                    // Fast slip: the capstan's full ratio, T_out = T_in e^(+-beta phi).
                    if v.abs() >= 0.2 {
                        let full = -t[j] * ((beta * wrap[j] * v.signum()).exp() - 1.0);
                        // |sgn(0.2)| = 0.99875: within beta phi 0.00125 e^(beta phi) / (e^(beta phi) - 1) < 5e-3.
                        assert!((friction - full).abs() <= 5e-3 * full.abs());
                    }
                    let fp = generated_outputs(&p, &q, &qd)[oidx("P_friction")];
                    assert!((fp + friction * v).abs() <= 1e-9 * t[j] * v.abs().max(1e-12));
                }
                states += 1;
            }
        }
    }
    println!("reference belt: friction opposes the slip at {states} (state, beta, pulley) cases");
}

// ---------------------------------------------------------------------------------------------
// The initial state

/// The belt spans' rest lengths are measured so that the initial state is exactly slack: every
/// span carries exactly zero tension there, so its Jacobians are the slack branch's.
#[test]
fn the_initial_state_is_exactly_slack() {
    let p = defaults();
    let y = generated_outputs(&p, &q0(), &vec![0.0; INFO.nq()]);
    for name in ["F_retractor", "F_shoulder", "F_lap"] {
        assert_eq!(y[oidx(name)], 0.0, "{name}");
    }
    // And a stretch of 1e-12 of a rest length makes the first span taut.
    let mut p = p;
    p[pidx("belt_span0_rest_length")] *= 1.0 - 1e-12;
    let y = generated_outputs(&p, &q0(), &vec![0.0; INFO.nq()]);
    assert!(y[oidx("F_retractor")] > 0.0);
}
