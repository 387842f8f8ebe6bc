//! The spatial models' forward dynamics and state Jacobian against MuJoCo's on the same model,
//! in one run on one machine: the generated code through the runtime (`forward_dynamics`: M, k,
//! Q_nc and the solve along M's tree; `state_jacobian`: the analytic 2nq x 2nq A) against MuJoCo's
//! `mj_forward` and its finite-difference `mjd_transitionFD`, timed by `benches/mujoco_timing.py`
//! on the MJCF the oracle tests compare with (`tests/mujoco/`). Ours are also split: the fused
//! M and f alone, and the forward dynamics with other factorizations in place of the model's
//! emitted L^T D L along its tree (`Model::factor_mass`): the same steps walked along
//! `ModelInfo::mass_paths` at run time (`tree_ldl`, the trait's default), and the dense Cholesky
//! (all in one run, interleaved). Prints a Markdown table (the
//! README's "Spatial models against MuJoCo"); the planar occupants and the spatial reference,
//! which have no MJCF, are timed on our side only. MuJoCo's Python is `OCCUPANT_PYTHON`, else
//! `target/python/bin/python` (made by tests/run); without it only our times are printed.
//!
//! `cargo bench --bench spatial`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use occupant_generated::tree_ldl;
use occupant_realtime::cholesky;
use occupant_runtime::{forward_dynamics, state_jacobian, System, Workspace};

/// The models timed: the spatial ones with their MJCF in tests/mujoco/ (design_3d's is its
/// rigid-body tree only: our times include its contacts, belt and joint springs, MuJoCo's do
/// not), then the planar occupants and the spatial reference, ours only.
const MODELS: [&str; 8] = [
    "spatial_double_pendulum",
    "spatial_slider_arm",
    "universal_pendulum",
    "spatial_chain10",
    "design_3d",
    "design",
    "reference",
    "reference_3d",
];
/// Calls per batch; the median of 7 batches is reported (the forward-dynamics variants in
/// interleaved rounds).
const CALLS: usize = 20_000;

/// The median over 7 batches of `calls` calls of `f`, s per call.
fn per_call(calls: usize, f: impl FnMut()) -> f64 {
    let [time] = interleaved(calls, [Box::new(f)]);
    time
}

/// The medians over 7 rounds, each a batch of `calls` calls of every one of `fs` in turn, s per
/// call: variants compared under the same conditions on a shared machine.
fn interleaved<const N: usize>(calls: usize, mut fs: [Box<dyn FnMut() + '_>; N]) -> [f64; N] {
    let mut times = [[0.0; 7]; N];
    for round in 0..7 {
        for (f, times) in fs.iter_mut().zip(&mut times) {
            let start = Instant::now();
            for _ in 0..calls {
                f();
            }
            times[round] = start.elapsed().as_secs_f64() / calls as f64;
        }
    }
    times.map(|mut t| {
        t.sort_by(f64::total_cmp);
        t[3]
    })
}

fn python() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let python = std::env::var_os("OCCUPANT_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target/python/bin/python"));
    python.exists().then_some(python)
}

/// MuJoCo's version and times (forward, Jacobian, call overhead; s) on `model`'s MJCF, if it
/// has one.
fn mujoco(python: &Path, model: &str) -> Option<(String, f64, f64, f64)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mjcf = root.join(format!("tests/mujoco/{model}.xml"));
    if !mjcf.exists() {
        return None;
    }
    let out = Command::new(python)
        .arg(root.join("benches/mujoco_timing.py"))
        .arg(mjcf)
        .arg(CALLS.to_string())
        .output()
        .ok()?;
    if !out.status.success() {
        eprintln!("{}", String::from_utf8_lossy(&out.stderr));
        return None;
    }
    let text = String::from_utf8_lossy(&out.stdout);
    // {"mujoco": "4.0.0", "nq": 6, "forward": ..., "jacobian": ..., "overhead": ...}
    let field = |name: &str| -> Option<&str> {
        let start = text.find(&format!("\"{name}\": "))? + name.len() + 4;
        let rest = &text[start..];
        Some(rest[..rest.find([',', '}'])?].trim().trim_matches('"'))
    };
    Some((
        field("mujoco")?.to_owned(),
        field("forward")?.parse().ok()?,
        field("jacobian")?.parse().ok()?,
        field("overhead")?.parse().ok()?,
    ))
}

fn main() {
    let python = python();
    println!(
        "| model | nq | forward dynamics (ours) | M and f alone | with the run-time tree factor | with a dense Cholesky | mj_forward | state Jacobian (ours, analytic) | mjd_transitionFD |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut version = None;
    for name in MODELS {
        let model = occupant_generated::model(name).expect("a generated model");
        let system = System::new(model);
        let info = model.info();
        let mut ws = Workspace::new(info);
        let (mut q, mut qd) = system.initial_state();
        for (i, x) in q.iter_mut().enumerate() {
            *x += 0.1 * (i as f64 + 1.0).sin();
        }
        for (i, x) in qd.iter_mut().enumerate() {
            *x = 0.5 * (i as f64 + 2.0).cos();
        }
        let u = vec![0.0; info.nu()];
        let mut qdd = vec![0.0; info.nq()];
        let (nq, p) = (info.nq(), system.params());
        let (mut mass, mut force) = (vec![0.0; nq * nq], vec![0.0; nq]);
        let (mut dense_mass, mut dense_force, mut dense_qdd) =
            (vec![0.0; nq * nq], vec![0.0; nq], vec![0.0; nq]);
        let (mut tree_mass, mut tree_force, mut tree_qdd) =
            (vec![0.0; nq * nq], vec![0.0; nq], vec![0.0; nq]);
        let paths = info.mass_paths;
        let [forward, fused, tree, dense] = interleaved(
            CALLS,
            [
                Box::new(|| {
                    forward_dynamics(&system, &mut ws, 0.0, &q, &qd, &u, &mut qdd).expect("qdd");
                    std::hint::black_box(&qdd);
                }),
                Box::new(|| {
                    model.dynamics(p, &q, &qd, &u, &mut mass, &mut force);
                    std::hint::black_box((&mass, &force));
                }),
                Box::new(|| {
                    model.dynamics(p, &q, &qd, &u, &mut tree_mass, &mut tree_force);
                    tree_ldl::factor(&mut tree_mass, nq, paths).expect("M positive definite");
                    tree_qdd.copy_from_slice(&tree_force);
                    tree_ldl::solve(&tree_mass, nq, paths, &mut tree_qdd, 1);
                    std::hint::black_box(&tree_qdd);
                }),
                Box::new(|| {
                    model.dynamics(p, &q, &qd, &u, &mut dense_mass, &mut dense_force);
                    cholesky::factor(&mut dense_mass, nq).expect("M positive definite");
                    dense_qdd.copy_from_slice(&dense_force);
                    cholesky::solve(&dense_mass, nq, &mut dense_qdd, 1);
                    std::hint::black_box(&dense_qdd);
                }),
            ],
        );
        let jacobian = per_call(CALLS / 10, || {
            std::hint::black_box(state_jacobian(&system, &mut ws, 0.0, &q, &qd, &u).expect("A"));
        });
        let theirs = python.as_deref().and_then(|p| mujoco(p, name));
        let us = |s: f64| format!("{:.2} µs", s * 1e6);
        let (their_forward, their_jacobian) = match &theirs {
            Some((v, f, j, overhead)) => {
                version = Some((v.clone(), *overhead));
                (us(*f), us(*j))
            }
            None => ("—".to_owned(), "—".to_owned()),
        };
        println!(
            "| {name} | {nq} | {} | {} | {} | {} | {their_forward} | {} | {their_jacobian} |",
            us(forward),
            us(fused),
            us(tree),
            us(dense),
            us(jacobian)
        );
    }
    match version {
        Some((v, overhead)) => println!(
            "\nMuJoCo {v} from Python (each of its calls includes the binding's overhead, {:.2} µs for an empty model's mj_kinematics); medians of 7 batches of {CALLS} calls ({} for the Jacobians).",
            overhead * 1e6,
            CALLS / 10
        ),
        None => println!("\nMuJoCo not timed: no Python with mujoco (run tests/run once, or set OCCUPANT_PYTHON)."),
    }
}
