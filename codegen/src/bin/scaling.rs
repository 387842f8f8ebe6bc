//! `cargo run --release -p occupant-codegen --bin scaling -- [--links 2,5,10,20,30]
//! [--formulation expanded|recursive|both] [--space planar|spatial|both] [--out DIR]
//! [--no-eval]`: how generation scales. For chains of n uniform rods (in the chosen formulations,
//! recursive by default; planar by default, or spatial: 3D chains whose hinges alternate between
//! the x and y axes) and for the bundled occupant models it reports the generation time, the operation counts and the lines of
//! the emitted module, then compiles each model's code in its own scratch crate (release; one
//! crate per model keeps rustc's memory to the largest model's) and times the compilation and one
//! evaluation of `dynamics` (M and f) and of `force_jacobians`. Prints a Markdown table.
//!
//! Runs Symbolica on this thread: never alongside another generator process.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

/// The root of the generated crate (hand-written: the `Model` trait, `ModelInfo`, the math
/// helpers), for the scratch crates.
const GENERATED_ROOT: &str = include_str!("../../../generated/src/lib.rs");

/// The occupant models measured besides the chains.
const OCCUPANT_SPECS: [&str; 2] = ["model-spec/design.yaml", "model-spec/reference.yaml"];

/// What one model's generation produced.
struct Row {
    name: String,
    nq: usize,
    seconds: f64,
    dynamics_ops: usize,
    total_ops: usize,
    lines: usize,
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let mut links = vec![2, 5, 10, 20, 30];
    let mut formulations = vec!["recursive"];
    let mut spaces = vec![Space::Planar];
    let mut out = PathBuf::from("target/scaling");
    let mut evaluate = true;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--links" => {
                let list = args.next().ok_or("--links needs a list, e.g. 2,5,10")?;
                links = list
                    .split(',')
                    .map(|n| {
                        n.trim()
                            .parse()
                            .map_err(|_| format!("--links: '{n}' is not a count"))
                    })
                    .collect::<Result<_, _>>()?;
            }
            "--formulation" => {
                formulations = match args.next().as_deref() {
                    Some("expanded") => vec!["expanded"],
                    Some("recursive") => vec!["recursive"],
                    Some("both") => vec!["expanded", "recursive"],
                    _ => return Err("--formulation needs expanded, recursive or both".into()),
                }
            }
            "--space" => {
                spaces = match args.next().as_deref() {
                    Some("planar") => vec![Space::Planar],
                    Some("spatial") => vec![Space::Spatial],
                    Some("both") => vec![Space::Planar, Space::Spatial],
                    _ => return Err("--space needs planar, spatial or both".into()),
                }
            }
            "--out" => out = args.next().ok_or("--out needs a directory")?.into(),
            "--no-eval" => evaluate = false,
            other => return Err(format!("unknown argument '{other}'")),
        }
    }
    let specs_dir = out.join("specs");
    std::fs::create_dir_all(&specs_dir).map_err(|e| format!("{}: {e}", specs_dir.display()))?;
    let mut specs: Vec<PathBuf> = Vec::new();
    for space in &spaces {
        for &n in &links {
            for formulation in &formulations {
                let (name, text) = chain_spec(*space, n, formulation);
                let path = specs_dir.join(format!("{name}.yaml"));
                std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
                specs.push(path);
            }
        }
    }
    specs.extend(OCCUPANT_SPECS.iter().map(PathBuf::from));

    let mut rows = Vec::new();
    for (k, spec) in specs.iter().enumerate() {
        let start = Instant::now();
        let generated = match occupant_codegen::generate(std::slice::from_ref(spec), &[]) {
            Ok(generated) => generated,
            // A chain beyond the generator's work budget (expanded chains of more than 12
            // links) is refused before any symbolic work: reported, and the study goes on.
            Err(occupant_codegen::Error::Spec(e)) => {
                eprintln!("[generate {}/{}] refused: {e}", k + 1, specs.len());
                continue;
            }
            Err(e) => return Err(e.to_string()),
        };
        let seconds = start.elapsed().as_secs_f64();
        let (name, stats) = generated.stats.first().ok_or("nothing generated")?;
        let module = generated
            .files
            .iter()
            .find(|f| f.path.ends_with(format!("{name}.rs")))
            .ok_or("no module emitted")?;
        let nq = occupant_codegen::spec::load(spec)
            .map_err(|e| e.to_string())?
            .coordinates
            .len();
        let crate_dir = out.join("generated").join(name);
        occupant_codegen::write(&crate_dir, &generated, occupant_codegen::WriteMode::Write)
            .map_err(|e| e.to_string())?;
        // The generated crate's hand-written root, as in the workspace.
        std::fs::write(crate_dir.join("src/lib.rs"), GENERATED_ROOT)
            .map_err(|e| format!("{}: {e}", crate_dir.display()))?;
        let row = Row {
            name: name.clone(),
            nq,
            seconds,
            dynamics_ops: stats.dynamics_ops,
            total_ops: stats.total_ops,
            lines: module.contents.lines().count(),
        };
        eprintln!(
            "[generate {}/{}] {}: {} coordinates, generated in {:.2} s, {} lines",
            k + 1,
            specs.len(),
            row.name,
            row.nq,
            row.seconds,
            row.lines
        );
        rows.push(row);
    }
    let mut table = String::from(
        "| model | coordinates | codegen [s] | operations, dynamics | operations, all | generated lines | rustc [s] | dynamics [us] | force Jacobians [us] |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for (k, row) in rows.iter().enumerate() {
        // Compiled one at a time after all generation: Symbolica is done by then.
        let timing = if evaluate {
            let step = format!("[compile {}/{}] {}", k + 1, rows.len(), row.name);
            evaluation_times(&out, &row.name, &step)?
        } else {
            None
        };
        let cell = |t: Option<f64>| t.map_or("-".to_owned(), |t| format!("{t:.2}"));
        let [compile, dynamics, jacobians] = [
            timing.as_ref().map(|t| t.compile),
            timing.as_ref().and_then(|t| t.dynamics),
            timing.as_ref().and_then(|t| t.jacobians),
        ]
        .map(cell);
        writeln!(
            table,
            "| {} | {} | {:.2} | {} | {} | {} | {compile} | {dynamics} | {jacobians} |",
            row.name, row.nq, row.seconds, row.dynamics_ops, row.total_ops, row.lines,
        )
        .map_err(|e| e.to_string())?;
    }
    print!("{table}");
    Ok(())
}

/// Which chains are measured.
#[derive(Clone, Copy)]
enum Space {
    /// Rods in the x-z plane, each hinged to the one before about the normal to the plane.
    Planar,
    /// Rods hanging along -z, each hinged to the one before about the x axis (odd links) or
    /// the y axis (even ones): a 3D chain of alternating hinges, as MuJoCo's hinges represent it.
    Spatial,
}

/// The name and text of a spec of a chain of `n` uniform rods hinged end to end under gravity,
/// masses and lengths varying along it, every joint at 0.1 rad, in the given formulation.
fn chain_spec(space: Space, n: usize, formulation: &str) -> (String, String) {
    let (name, head) = match space {
        Space::Planar => (format!("chain{n}_{formulation}"), "gravity: [0.0, -9.81]"),
        Space::Spatial => (
            format!("spatial_chain{n}_{formulation}"),
            "space: spatial\ngravity: [0.0, 0.0, -9.81]",
        ),
    };
    let mut s = format!("name: {name}\nformulation: {formulation}\ndescription: {n} uniform rods in series.\n{head}\nparameters:\n");
    for i in 1..=n {
        let (m, l) = (1.0 + 0.1 * i as f64, 0.5 + 0.05 * i as f64);
        let _ = writeln!(s, "  - {{name: m{i}, value: {m:.2}, unit: kg}}");
        let _ = writeln!(s, "  - {{name: l{i}, value: {l:.2}, unit: m}}");
    }
    s += "bodies:\n";
    for i in 1..=n {
        // A rod about its centre: m l^2/12 about the transverse axes, a thin rod's small
        // axial moment in space.
        let (inertia, com, tip) = match space {
            Space::Planar => (
                format!("m{i}*l{i}^2/12"),
                format!("[l{i}/2, 0]"),
                format!("[l{i}, 0]"),
            ),
            Space::Spatial => (
                format!("{{xx: m{i}*l{i}^2/12, yy: m{i}*l{i}^2/12, zz: m{i}*l{i}^2/600}}"),
                format!("[0, 0, -l{i}/2]"),
                format!("[0, 0, -l{i}]"),
            ),
        };
        let _ = writeln!(
            s,
            "  - {{name: rod{i}, mass: m{i}, inertia: {inertia}, com: {com}, points: [{{name: tip, at: {tip}}}]}}"
        );
    }
    s += "joints:\n";
    for i in 1..=n {
        let parent = if i == 1 {
            "ground".to_owned()
        } else {
            format!("rod{}, parent_point: tip", i - 1)
        };
        let axis = match space {
            Space::Planar => "",
            Space::Spatial if i % 2 == 1 => ", axis: [1, 0, 0]",
            Space::Spatial => ", axis: [0, 1, 0]",
        };
        let _ = writeln!(
            s,
            "  - {{name: theta{i}, type: revolute{axis}, parent: {parent}, child: rod{i}, initial_position: 0.1}}"
        );
    }
    (name, s)
}

/// Compile time (s) of one model's scratch crate and the time per call (us) of `dynamics`
/// and `force_jacobians`; those are `None` when rustc did not finish.
struct Timing {
    compile: f64,
    dynamics: Option<f64>,
    jacobians: Option<f64>,
}

/// Builds a scratch crate that links the generated crate of model `name` (written under
/// `out/generated/name`) and times its `dynamics` and `force_jacobians`. A failed compilation
/// (rustc killed for memory, say) is reported and leaves the times empty. `step` heads its log
/// lines (`[compile 3/12] chain10`).
fn evaluation_times(out: &Path, name: &str, step: &str) -> Result<Option<Timing>, String> {
    let write = |path: PathBuf, text: &str| {
        std::fs::create_dir_all(path.parent().expect("a file in a directory"))
            .and_then(|()| std::fs::write(&path, text))
            .map_err(|e| format!("{}: {e}", path.display()))
    };
    let crate_dir = out.join("generated").join(name);
    write(
        crate_dir.join("Cargo.toml"),
        &format!("[package]\nname = \"scaling-{name}\"\nversion = \"0.0.0\"\nedition = \"2021\"\n\n[lib]\nname = \"scaling_generated\"\npath = \"src/lib.rs\"\n\n[dependencies]\nlibm = \"0.2\"\n\n[features]\ndefault = [\"std\"]\nstd = []\n\n[workspace]\n"),
    )?;
    let eval = out.join("eval").join(name);
    let generated = std::fs::canonicalize(&crate_dir).map_err(|e| e.to_string())?;
    write(
        eval.join("Cargo.toml"),
        &format!(
            "[package]\nname = \"scaling-eval-{name}\"\nversion = \"0.0.0\"\nedition = \"2021\"\n\n[[bin]]\nname = \"scaling-eval\"\npath = \"src/main.rs\"\n\n[dependencies]\nscaling-generated = {{ path = {:?}, package = \"scaling-{name}\" }}\n\n[profile.release]\ncodegen-units = 1\n\n[workspace]\n",
            generated.display().to_string()
        ),
    )?;
    write(eval.join("src/main.rs"), EVAL_MAIN)?;
    eprintln!("{step}: compiling the generated code (release)...");
    let target = out.join("target").join(name);
    let start = Instant::now();
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned()))
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(eval.join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .status()
        .map_err(|e| format!("cargo: {e}"))?;
    let compile = start.elapsed().as_secs_f64();
    if !status.success() {
        eprintln!("{step}: the generated code did not compile ({status}) after {compile:.0} s");
        return Ok(Some(Timing {
            compile,
            dynamics: None,
            jacobians: None,
        }));
    }
    eprintln!("{step}: compiled in {compile:.0} s");
    let output = Command::new(target.join("release/scaling-eval"))
        .output()
        .map_err(|e| format!("scaling-eval: {e}"))?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    let line = stdout.lines().next().unwrap_or_default();
    let f: Vec<&str> = line.split_whitespace().collect();
    let parse = |x: &str| {
        x.parse::<f64>()
            .map_err(|_| format!("scaling-eval printed '{line}'"))
    };
    match f.as_slice() {
        [_, a, b] => Ok(Some(Timing {
            compile,
            dynamics: Some(parse(a)?),
            jacobians: Some(parse(b)?),
        })),
        _ => Err(format!("scaling-eval printed '{line}'")),
    }
}

/// The timing program: for the crate's model, the median of 15 batches of calls at a fixed state.
const EVAL_MAIN: &str = r#"use std::hint::black_box;
use std::time::Instant;

fn median_us(mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    let mut calls = 0u64;
    while start.elapsed().as_secs_f64() < 0.05 { f(); calls += 1; }
    let batch = calls.max(1);
    let mut samples: Vec<f64> = (0..15).map(|_| {
        let t = Instant::now();
        for _ in 0..batch { f(); }
        t.elapsed().as_secs_f64() * 1e6 / batch as f64
    }).collect();
    samples.sort_by(|a, b| a.total_cmp(b));
    samples[7]
}

fn main() {
    for model in scaling_generated::MODELS {
        let info = model.info();
        let (nq, nu) = (info.nq(), info.nu());
        let p: Vec<f64> = info.parameters.iter().map(|p| p.default).collect();
        let q: Vec<f64> = (0..nq).map(|i| info.coordinates[i].initial_position + 0.01 * i as f64).collect();
        let qd: Vec<f64> = (0..nq).map(|i| 0.1 - 0.02 * i as f64).collect();
        let u = vec![0.0; nu];
        let (mut m, mut f) = (vec![0.0; nq * nq], vec![0.0; nq]);
        let (mut a, mut b, mut c) = (vec![0.0; nq * nq], vec![0.0; nq * nq], vec![0.0; nq * nu]);
        let dynamics = median_us(|| model.dynamics(black_box(&p), black_box(&q), black_box(&qd), &u, &mut m, &mut f));
        let jacobians = median_us(|| model.force_jacobians(black_box(&p), black_box(&q), black_box(&qd), &u, &mut a, &mut b, &mut c));
        println!("{} {dynamics} {jacobians}", info.name);
    }
}
"#;
