//! Planar models before and after the spatial generator (issue 24), in one binary: the base
//! commit's generated crate and runtime (`old_generated`, `old_runtime`) against today's
//! (`new_generated`, `new_runtime`). For every planar model in both:
//!
//! - every array the runtime reads from the model, and the runtime's qdd and state Jacobian, at
//!   the same random states, as the largest |a - b| / max(1, |a|); the run fails above 1e-12;
//! - `forward_dynamics` timed in alternating rounds (old, new, then new, old, ...) over the same
//!   states, in the thread's CPU time: the median time per call of each side and their ratio.
//!
//! Built and run by `benches/planar_ab.sh` (not a workspace member: it links two versions).
//! Arguments: model names to run only those; `--once` for one untimed pass per side instead of
//! the rounds (to count instructions under callgrind).

use std::hint::black_box;

const STATES: usize = 1000;
const ROUNDS: usize = 20;
/// CPU seconds per round and side.
const ROUND_SECONDS: f64 = 0.2;
const TOLERANCE: f64 = 1e-12;

/// One random state.
pub struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    u: Vec<f64>,
}

/// What both versions must agree on before their numbers are compared: names, kinds, initial
/// positions, ranges, parameter defaults.
#[derive(Debug, PartialEq)]
pub struct Layout {
    /// Name, whether a rotation, initial position, range.
    coordinates: Vec<(&'static str, bool, f64, [f64; 2])>,
    parameters: Vec<(&'static str, f64)>,
    /// Name, whether a force (else the acceleration field).
    inputs: Vec<(&'static str, bool)>,
    outputs: Vec<&'static str>,
    drawing: usize,
}

/// Named arrays, each the concatenation over the states.
#[derive(Default)]
pub struct Arrays(Vec<(&'static str, Vec<f64>)>);

impl Arrays {
    fn add(&mut self, name: &'static str, values: &[f64]) {
        match self.0.iter_mut().find(|(n, _)| *n == name) {
            Some((_, all)) => all.extend_from_slice(values),
            None => self.0.push((name, values.to_vec())),
        }
    }
}

/// One version's model functions and runtime, behind the same names.
macro_rules! version {
    ($side:ident, $generated:ident, $runtime:ident) => {
        mod $side {
            use super::{black_box, cpu_seconds, Arrays, Layout, State};
            use $generated::{CoordinateKind, InputKind, Model};
            use $runtime::{forward_dynamics, state_jacobian, System, Workspace};

            fn model(name: &str) -> &'static (dyn Model + Sync) {
                $generated::model(name).expect("a bundled model")
            }

            pub fn names() -> Vec<&'static str> {
                $generated::MODELS.iter().map(|m| m.info().name).collect()
            }

            pub fn layout(name: &str) -> Layout {
                let info = model(name).info();
                Layout {
                    coordinates: info
                        .coordinates
                        .iter()
                        .map(|c| {
                            let rotation = c.kind == CoordinateKind::Rotation;
                            (c.name, rotation, c.initial_position, c.range)
                        })
                        .collect(),
                    parameters: info
                        .parameters
                        .iter()
                        .map(|p| (p.name, p.default))
                        .collect(),
                    inputs: info
                        .inputs
                        .iter()
                        .map(|i| (i.name, i.kind == InputKind::Force))
                        .collect(),
                    outputs: info.outputs.iter().map(|o| o.name).collect(),
                    drawing: info.drawing.entries,
                }
            }

            /// Every function of the model at each state (default parameters), and the
            /// runtime's qdd and state Jacobian.
            pub fn evaluate(name: &str, states: &[State], outputs: usize) -> Arrays {
                let model = model(name);
                let info = model.info();
                let system = System::new(model);
                let p = system.params();
                let mut ws = Workspace::new(info);
                let (nq, nu, ny) = (info.nq(), info.nu(), info.ny());
                let zeros = |n: usize| vec![0.0; n];
                let mut out = Arrays::default();
                for State { q, qd, u } in states {
                    let mut m = zeros(nq * nq);
                    model.mass_matrix(p, q, &mut m);
                    out.add("M", &m);
                    let mut k = zeros(nq);
                    model.bias_forces(p, q, qd, &mut k);
                    out.add("k", &k);
                    let mut qnc = zeros(nq);
                    model.nonconservative_forces(p, q, qd, u, &mut qnc);
                    out.add("Q_nc", &qnc);
                    let mut f = zeros(nq);
                    model.dynamics(p, q, qd, u, &mut m, &mut f);
                    out.add("dynamics M", &m);
                    out.add("dynamics f", &f);
                    let mut qdd = zeros(nq);
                    forward_dynamics(&system, &mut ws, 0.0, q, qd, u, &mut qdd).expect("qdd");
                    out.add("qdd", &qdd);
                    let (mut fq, mut fqd, mut fu) =
                        (zeros(nq * nq), zeros(nq * nq), zeros(nq * nu));
                    model.force_jacobians(p, q, qd, u, &mut fq, &mut fqd, &mut fu);
                    out.add("df/dq", &fq);
                    out.add("df/dqd", &fqd);
                    out.add("df/du", &fu);
                    let mut dma = zeros(nq * nq);
                    model.mass_matrix_derivative(p, q, &qdd, &mut dma);
                    out.add("d(M qdd)/dq", &dma);
                    let mut y = zeros(ny);
                    model.outputs(p, q, qd, &qdd, u, &mut y);
                    out.add("y", &y[..outputs]);
                    let (mut yq, mut yqd) = (zeros(ny * nq), zeros(ny * nq));
                    let (mut yqdd, mut yu) = (zeros(ny * nq), zeros(ny * nu));
                    model
                        .output_jacobians(p, q, qd, &qdd, u, &mut yq, &mut yqd, &mut yqdd, &mut yu);
                    out.add("dy/dq", &yq[..outputs * nq]);
                    out.add("dy/dqd", &yqd[..outputs * nq]);
                    out.add("dy/dqdd", &yqdd[..outputs * nq]);
                    out.add("dy/du", &yu[..outputs * nu]);
                    let jacobian = state_jacobian(&system, &mut ws, 0.0, q, qd, u).expect("A");
                    out.add("A", jacobian.a.as_slice());
                    out.add("B", jacobian.b.as_slice());
                    out.add("T, V", &model.energy(p, q, qd));
                    let mut g = zeros(info.drawing.entries);
                    model.drawing(p, q, qd, u, &mut g);
                    out.add("drawing", &g);
                }
                out
            }

            /// `forward_dynamics` of one model with its buffers.
            pub struct Bench {
                system: System<'static>,
                ws: Workspace,
                qdd: Vec<f64>,
            }

            impl Bench {
                pub fn new(name: &str) -> Self {
                    let model = model(name);
                    Self {
                        system: System::new(model),
                        ws: Workspace::new(model.info()),
                        qdd: vec![0.0; model.info().nq()],
                    }
                }

                /// CPU seconds per call over `passes` passes over `states`.
                pub fn run(&mut self, states: &[State], passes: usize) -> f64 {
                    let start = cpu_seconds();
                    for _ in 0..passes {
                        for State { q, qd, u } in states {
                            forward_dynamics(
                                &self.system,
                                &mut self.ws,
                                0.0,
                                q,
                                qd,
                                u,
                                &mut self.qdd,
                            )
                            .expect("qdd");
                            black_box(&mut self.qdd);
                        }
                    }
                    (cpu_seconds() - start) / (passes * states.len()) as f64
                }
            }
        }
    };
}

version!(old, old_generated, old_runtime);
version!(new, new_generated, new_runtime);

/// This thread's CPU time (s): on a shared machine, the time other processes take the core
/// from it is not counted, as wall-clock time would.
fn cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec for the call to write.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(status, 0, "clock_gettime");
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// SplitMix64: a fixed, dependency-free sequence in [0, 1).
struct Random(u64);

impl Random {
    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        let unit = (z ^ (z >> 31)) as f64 / 2f64.powi(64);
        low + (high - low) * unit
    }
}

/// Positions uniform over the declared range, else the initial one +- 0.5 rad or 0.05 m;
/// velocities +- 2 rad/s or 1 m/s; forces 0-2000 N, the acceleration field 0-300 m/s^2.
fn random_states(layout: &Layout, random: &mut Random) -> Vec<State> {
    let mut state = || State {
        q: (layout.coordinates.iter())
            .map(|&(_, rotation, initial, [min, max])| {
                if min.is_finite() && max.is_finite() {
                    random.uniform(min, max)
                } else {
                    let spread = if rotation { 0.5 } else { 0.05 };
                    random.uniform(initial - spread, initial + spread)
                }
            })
            .collect(),
        qd: (layout.coordinates.iter())
            .map(|&(_, rotation, ..)| {
                let spread = if rotation { 2.0 } else { 1.0 };
                random.uniform(-spread, spread)
            })
            .collect(),
        u: (layout.inputs.iter())
            .map(|&(_, force)| random.uniform(0.0, if force { 2000.0 } else { 300.0 }))
            .collect(),
    };
    (0..STATES).map(|_| state()).collect()
}

/// The largest |a - b| / max(1, |a|) over all arrays, and the array it is in.
fn difference(old: &Arrays, new: &Arrays) -> (f64, &'static str) {
    assert_eq!(old.0.len(), new.0.len());
    let mut worst = (0.0, "-");
    for ((name, a), (other, b)) in old.0.iter().zip(&new.0) {
        assert_eq!((name, a.len()), (other, b.len()), "the same arrays");
        for (a, b) in a.iter().zip(b) {
            let d = if a.to_bits() == b.to_bits() {
                0.0
            } else {
                (a - b).abs() / a.abs().max(1.0)
            };
            // A NaN on one side only is the largest difference.
            let d = if d.is_nan() { f64::INFINITY } else { d };
            if d > worst.0 {
                worst = (d, *name);
            }
        }
    }
    worst
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    let n = x.len();
    (x[(n - 1) / 2] + x[n / 2]) / 2.0
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let once = args.iter().any(|a| a == "--once");
    let only: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let new_names = new::names();
    let planar = |name: &str| {
        new_generated::model(name)
            .is_some_and(|m| m.info().drawing.dimensions == 2 && m.info().singularities.is_empty())
    };
    let models: Vec<_> = (old::names().into_iter())
        .filter(|n| new_names.contains(n) && planar(n))
        .filter(|n| only.is_empty() || only.iter().any(|o| o == n))
        .collect();
    if !once {
        println!(
            "{STATES} random states per model; {ROUNDS} alternating rounds of about \
             {ROUND_SECONDS} s of CPU time a side; old and new: the median over the rounds of \
             the CPU time per forward_dynamics call; each round's new / old: its median, min and max.\n"
        );
        println!("| model | nq | old [ns] | new [ns] | new / old | each round's new / old | max equation difference |");
        println!("|---|---|---|---|---|---|---|");
    }
    let mut largest = 0.0f64;
    for (index, name) in models.iter().enumerate() {
        // A spec may have gained outputs since the base (double_pendulum's rod2_angle): the
        // outputs both versions have are compared, the rest must be the same.
        let (layout, mut base) = (new::layout(name), old::layout(name));
        let shared = base.outputs.len();
        base.outputs
            .extend_from_slice(&layout.outputs[shared.min(layout.outputs.len())..]);
        assert!(
            base == layout,
            "{name}: the versions' names, defaults and ranges differ"
        );
        let states = random_states(&layout, &mut Random(24 + index as u64));
        let (old_arrays, new_arrays) = (
            old::evaluate(name, &states, shared),
            new::evaluate(name, &states, shared),
        );
        let (diff, array) = difference(&old_arrays, &new_arrays);
        largest = largest.max(diff);
        let diff = if diff == 0.0 {
            "0".to_owned()
        } else {
            format!("{diff:.1e} ({array})")
        };

        let (mut a, mut b) = (old::Bench::new(name), new::Bench::new(name));
        let pass = (a.run(&states, 1) + b.run(&states, 1)) / 2.0 * STATES as f64;
        if once {
            println!("{name}: max equation difference {diff}");
            continue;
        }
        let passes = ((ROUND_SECONDS / pass).round() as usize).max(1);
        let (mut olds, mut news, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        for round in 0..ROUNDS {
            let (t_old, t_new) = if round % 2 == 0 {
                let t_old = a.run(&states, passes);
                (t_old, b.run(&states, passes))
            } else {
                let t_new = b.run(&states, passes);
                (a.run(&states, passes), t_new)
            };
            olds.push(t_old);
            news.push(t_new);
            ratios.push(t_new / t_old);
        }
        let (lo, hi) =
            (ratios.iter()).fold((f64::INFINITY, 0.0f64), |(l, h), &r| (l.min(r), h.max(r)));
        let (old_ns, new_ns) = (median(olds) * 1e9, median(news) * 1e9);
        println!(
            "| {name} | {} | {old_ns:.1} | {new_ns:.1} | {:.3} | {:.3} ({lo:.3}-{hi:.3}) | {diff} |",
            layout.coordinates.len(),
            new_ns / old_ns,
            median(ratios),
        );
    }
    println!("\nlargest equation difference: {largest:.1e} (tolerance {TOLERANCE:.0e})");
    if largest > TOLERANCE {
        eprintln!("error: an equation differs by more than {TOLERANCE:.0e}");
        std::process::exit(1);
    }
}
