//! `occupant fmu` through the binary: the FMUs of the design model and of the spatial one
//! loaded, validated and run by
//! FMPy (`tests/fmu/check_fmu.py`), as Model Exchange and as Co-Simulation, against the runtime's own simulation of the same model and
//! its analytic Jacobians, its inputs' and outputs' descriptions naming their signs; its
//! settled start against the crash command's, and a crash pulse fed to it held over each step
//! against the project's run (`tests/fmu/crash_start.py`); and bad
//! input refused with a message naming the option, a non-zero exit and the output left as it
//! was.
//!
//! Needs python3 with fmpy (`.ci/run` installs it): without them the test fails, so that it
//! cannot pass by not running.

use std::path::{Path, PathBuf};
use std::process::Command;

use occupant_analysis::crash::Pulse;
use occupant_fmu::layout::{Layout, Variable};
use occupant_generated::ModelInfo;
use occupant_runtime::linear::{linearize, LinearChannels};
use occupant_runtime::{
    simulate, AbsoluteTolerance, ConstantInputs, DormandPrince, Method, Signal, SimulationSettings,
    System, Trajectory, Workspace,
};
use serde_json::{json, Value};

mod common;
use common::{occupant, scratch};

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Relative (and absolute) tolerance of the runtime's Dormand-Prince for the reference runs.
const REFERENCE_RTOL: f64 = 1e-10;

/// Relative (and absolute) tolerance of the FMU's own Rosenbrock method in Co-Simulation.
const COSIMULATION_RTOL: f64 = 1e-10;

/// Relative tolerance of FMPy's CVode (its absolute tolerance is this times the states'
/// nominal values, 1). CVode steps through the contacts' switches without event indicators;
/// at 1e-9 and below its error test fails at the first one.
const FMPY_RTOL: f64 = 1e-8;

fn dormand_prince(duration: f64) -> SimulationSettings {
    SimulationSettings {
        duration,
        output_interval: 1e-3,
        method: Method::DormandPrince(DormandPrince {
            rtol: REFERENCE_RTOL,
            atol: AbsoluteTolerance::Uniform(REFERENCE_RTOL),
            ..DormandPrince::default()
        }),
    }
}

/// Samples of a run: times (s), and per sample x = [q; qd], the inputs and the outputs.
#[derive(Default)]
struct Samples {
    time: Vec<f64>,
    x: Vec<Vec<f64>>,
    u: Vec<Vec<f64>>,
    y: Vec<Vec<f64>>,
}

impl Samples {
    fn push(&mut self, t: f64, trajectory: &Trajectory, k: usize) {
        self.time.push(t);
        self.x.push(
            trajectory
                .q(k)
                .iter()
                .chain(trajectory.qd(k))
                .copied()
                .collect(),
        );
        self.u.push(trajectory.inputs(k).to_vec());
        self.y.push(trajectory.outputs(k).to_vec());
    }

    /// Every state and output under its FMU variable name, as check_fmu.py reads a reference.
    fn to_json(&self, info: &'static ModelInfo) -> Value {
        let layout = Layout::new(info);
        let mut variables = serde_json::Map::new();
        for i in 0..layout.nx() {
            let values: Vec<f64> = self.x.iter().map(|x| x[i]).collect();
            variables.insert(layout.name(Variable::State(i)), json!(values));
        }
        for j in 0..info.ny() {
            let values: Vec<f64> = self.y.iter().map(|y| y[j]).collect();
            variables.insert(layout.name(Variable::Output(j)), json!(values));
        }
        json!({ "time": self.time, "variables": variables })
    }
}

/// The runtime's simulation of `system` from its initial state over `duration` s with no
/// inputs, sampled every 1 ms.
fn settling(system: &System, duration: f64) -> Samples {
    let info = system.info();
    let zero = ConstantInputs::new(info, vec![0.0; info.nu()]).unwrap();
    let (q0, qd0) = system.initial_state();
    let trajectory = simulate(system, &zero, &q0, &qd0, &dormand_prince(duration)).unwrap();
    let mut samples = Samples::default();
    for (k, &t) in trajectory.times().iter().enumerate() {
        samples.push(t, &trajectory, k);
    }
    samples
}

/// The runtime's simulation of `system` driven by the table's inputs held from one 1 ms
/// sample to the next, as FMPy 0.3 applies inputs to a Model Exchange FMU (at each output
/// point; its CVode right-hand side does not interpolate them): one run of 1 ms per sample,
/// each from the state the one before ended in.
fn held_inputs(system: &System, times: &[f64], columns: &[Vec<f64>]) -> Samples {
    let info = system.info();
    let (mut q, mut qd) = system.initial_state();
    let mut samples = Samples::default();
    for (k, &t) in times.iter().enumerate() {
        let u: Vec<f64> = columns.iter().map(|c| c[k]).collect();
        let held = ConstantInputs::new(info, u).unwrap();
        let run = simulate(system, &held, &q, &qd, &dormand_prince(1e-3)).unwrap();
        samples.push(t, &run, 0);
        let end = run.len() - 1;
        (q, qd) = (run.q(end).to_vec(), run.qd(end).to_vec());
    }
    samples
}

/// A half-sine pulse of 3 m/s over 80 ms and a belt force of 100 N plus 30 kg times the pulse,
/// as a table every 1 ms over 150 ms (`t [s]` and one column per input, named as the model's).
fn pulse_table(info: &ModelInfo) -> (Vec<f64>, Vec<Vec<f64>>) {
    let times: Vec<f64> = (0..=150).map(|k| k as f64 * 1e-3).collect();
    let (pulse, belt) = (info.roles.crash_pulse, info.roles.belt_force);
    let columns = (0..info.nu())
        .map(|input| {
            times
                .iter()
                .map(|&t| {
                    let w = if t < 0.08 {
                        3.0 * std::f64::consts::PI / (2.0 * 0.08)
                            * (std::f64::consts::PI * t / 0.08).sin()
                    } else {
                        0.0
                    };
                    if Some(input) == pulse {
                        w
                    } else if Some(input) == belt {
                        100.0 + 30.0 * w
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    (times, columns)
}

/// The point of the derivative check: the state and inputs of sample `k`,
/// a seed over all states and inputs and one over the state derivatives and outputs, and what
/// the runtime's Jacobians make of them: the state Jacobian [A B] and, from `linearize`, the
/// outputs' [C D] with the accelerations chain-ruled through.
fn derivative_point(system: &System, samples: &Samples, k: usize) -> Value {
    let info = system.info();
    let layout = Layout::new(info);
    let (nq, nu, ny) = (info.nq(), info.nu(), info.ny());
    let (q, qd) = samples.x[k].split_at(nq);
    let u = samples.u[k].as_slice();
    let channels = LinearChannels {
        w: (0..nu).collect(),
        u: Vec::new(),
        z: (0..ny).collect(),
        y: Vec::new(),
    };
    let mut ws = Workspace::new(info);
    let t = samples.time[k];
    let linear = linearize(system, &mut ws, &channels, t, q, qd, u).expect("it linearizes");
    // J = [[A, B]; [C, D]] over knowns [x; u] and unknowns [der(x); y].
    let (nx, rows, columns) = (2 * nq, 2 * nq + ny, 2 * nq + nu);
    let jacobian = nalgebra::DMatrix::from_fn(rows, columns, |i, j| match (i < nx, j < nx) {
        (true, true) => linear.a[(i, j)],
        (true, false) => linear.b1[(i, j - nx)],
        (false, true) => linear.c1[(i - nx, j)],
        (false, false) => linear.d11[(i - nx, j - nx)],
    });
    let knowns: Vec<String> = (0..nx)
        .map(|i| layout.name(Variable::State(i)))
        .chain((0..nu).map(|k| layout.name(Variable::Input(k))))
        .collect();
    let unknowns: Vec<String> = (0..nx)
        .map(|i| layout.name(Variable::Derivative(i)))
        .chain((0..ny).map(|k| layout.name(Variable::Output(k))))
        .collect();
    let values: Vec<f64> = q.iter().chain(qd).chain(u).copied().collect();
    // Seeds of mixed signs and sizes in the knowns' units: 1 mm or mrad, 1 cm/s, 100 N.
    let seed = nalgebra::DVector::from_fn(columns, |j, _| {
        let sign = if j % 3 == 1 { -1.0 } else { 1.0 };
        let size = if j < nq {
            1e-3
        } else if j < nx {
            1e-2
        } else {
            1e2
        };
        sign * size * (1.0 + 0.1 * j as f64)
    });
    let adjoint_seed = nalgebra::DVector::from_fn(rows, |i, _| 1.0 - 0.05 * i as f64);
    json!({
        "time": t,
        "knowns": knowns,
        "unknowns": unknowns,
        "values": values,
        "seed": seed.as_slice(),
        "adjoint_seed": adjoint_seed.as_slice(),
        "expected_directional": (&jacobian * &seed).as_slice(),
        "expected_adjoint": (jacobian.transpose() * &adjoint_seed).as_slice(),
        "difference_step": 1e-4,
    })
}

/// Runs `script` of tests/fmu/ on `args` and parses the JSON it prints; fails with what to
/// install when python3 or fmpy is missing.
fn run_in_fmpy(script: &str, args: &[&Path]) -> Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fmu")
        .join(script);
    // The Python of tests/run's environment (FMPy installed), else python3.
    let python = std::env::var("OCCUPANT_PYTHON").unwrap_or_else(|_| "python3".to_owned());
    let run = Command::new(&python)
        .arg(&script)
        .args(args)
        .output()
        .unwrap_or_else(|e| {
            panic!("{python} is needed to load the FMU in FMPy ({e}): run the tests with tests/run, which provisions it")
        });
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        !stderr.contains("No module named 'fmpy'"),
        "fmpy is needed to load the FMU: run the tests with tests/run, which installs it into target/python\n{stderr}"
    );
    assert!(
        run.status.success(),
        "{} failed:\n{stderr}",
        script.display()
    );
    serde_json::from_slice(&run.stdout).unwrap_or_else(|e| {
        panic!(
            "{} printed no report ({e}):\n{}\n{stderr}",
            script.display(),
            String::from_utf8_lossy(&run.stdout)
        )
    })
}

/// The FMU of the model `name`, written by the CLI into `dir`.
fn model_fmu(dir: &Path, name: &str) -> PathBuf {
    let fmu = dir.join(format!("{name}.fmu"));
    let made = occupant(&["fmu", "--model", name, "--out", path(&fmu)]);
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    fmu
}

#[test]
fn fmpy_runs_the_design_fmu_as_the_runtime_does() {
    fmpy_runs_the_fmu_as_the_runtime_does("design");
}

/// The spatial design model (18 coordinates, the belt over one shoulder, the ellipsoid
/// contacts) through the same checks and bounds.
#[test]
fn fmpy_runs_the_spatial_design_fmu_as_the_runtime_does() {
    fmpy_runs_the_fmu_as_the_runtime_does("design_3d");
}

/// The FMU of the model `name` in FMPy against the runtime: its settling and a pulse in Model
/// Exchange and Co-Simulation, its description, and its directional and adjoint derivatives.
fn fmpy_runs_the_fmu_as_the_runtime_does(name: &str) {
    let dir = scratch(&format!("fmu_fmpy_{name}"));
    let fmu = model_fmu(&dir, name);

    let model = occupant_generated::model(name).unwrap();
    let system = System::new(model);
    let info = system.info();
    let settled = settling(&system, 0.3);
    let (times, columns) = pulse_table(info);
    let pulsed = held_inputs(&system, &times, &columns);
    let mut table = serde_json::Map::new();
    table.insert("time".to_owned(), json!(times));
    for (input, column) in info.inputs.iter().zip(&columns) {
        table.insert(input.name.to_owned(), json!(column));
    }
    let cases = json!({
        "relative_tolerance": FMPY_RTOL,
        "cosimulation_tolerance": COSIMULATION_RTOL,
        "cases": [
            {
                "name": "settling",
                "stop_time": 0.3,
                "output_interval": 1e-3,
                "inputs": null,
                "reference": settled.to_json(info),
            },
            {
                "name": "pulse",
                "stop_time": times[times.len() - 1],
                "output_interval": 1e-3,
                "inputs": table,
                "reference": pulsed.to_json(info),
            },
        ],
        // 60 ms into the pulse: belt loaded, occupant moving.
        "point": derivative_point(&system, &pulsed, 60),
    });
    let cases_json = dir.join("cases.json");
    std::fs::write(&cases_json, cases.to_string()).unwrap();

    let report = run_in_fmpy("check_fmu.py", &[&fmu, &cases_json]);
    // Python's zipfile reads the archive back and checks every entry's CRC.
    assert_eq!(report["archive_problem"], Value::Null, "zipfile.testzip");
    assert_eq!(
        report["archive_entries"],
        json!([
            "modelDescription.xml",
            format!("binaries/{}/{name}.so", occupant_fmu::platform_tuple())
        ])
    );
    assert_eq!(
        report["validation_problems"],
        json!([]),
        "FMPy's validation of the model description"
    );
    // The inputs and the main outputs say their sign conventions (README, "FMU export").
    for (name, words) in [
        (
            "w",
            &["crash pulse", "positive while the vehicle decelerates"][..],
        ),
        (
            "u",
            &["belt force", "positive retracts webbing into the retractor"],
        ),
        (
            "a_chest_x",
            &[
                "forward acceleration",
                "x forward",
                "negative while the point slows down",
            ],
        ),
        ("x_belt", &["belt payout", "positive as the belt comes out"]),
    ] {
        let text = report["descriptions"][name].as_str().unwrap_or_default();
        for word in words {
            assert!(text.contains(word), "{name}: {word:?} not in {text:?}");
        }
    }
    // Agreement to the integrators' tolerance: each variable's largest difference relative to
    // its magnitude (at least 1e-3, in m, rad, m/s, rad/s, N or m/s^2, for variables that stay
    // near 0). CVode at 1e-8 leaves about 1e-6 in the states; the belt's and the contacts'
    // forces multiply a state's error by their stiffness, hence the bound of 1e-4; while the
    // occupant settles, the seat's friction near sticking multiplies the sliding velocity's
    // error by mu N / eps (about 3e4 N s/m), so its friction power there gets 2e-3.
    // simulate_fmu applies a changing input up to one CVode step late: 2e-2. Co-Simulation
    // holds the inputs over each step as the reference does, at a tolerance of 1e-10: 1e-5.
    for (case, run, bound) in [
        ("settling", "model_exchange", 2e-3),
        ("settling", "cosimulation", 1e-5),
        ("pulse", "cosimulation", 1e-5),
        ("pulse", "held", 1e-4),
        ("pulse", "model_exchange", 2e-2),
    ] {
        let measured = &report["cases"][case];
        let mut worst = (0.0, String::new());
        let mut relatives = Vec::new();
        for (name, v) in measured[run].as_object().unwrap() {
            let error = v["max_abs_error"].as_f64().unwrap();
            let scale = v["max_abs_value"].as_f64().unwrap();
            let relative = error / scale.max(1e-3);
            relatives.push(relative);
            if relative > worst.0 {
                worst = (relative, name.clone());
            }
        }
        relatives.sort_by(f64::total_cmp);
        println!(
            "{name}: {case} ({run}): {} samples; difference relative to the magnitude: median {:.1e}, largest {:.1e} ({})",
            measured["samples"],
            relatives[relatives.len() / 2],
            worst.0,
            worst.1
        );
        assert!(
            worst.0 < bound,
            "{name}: {case} ({run}): FMPy and the runtime differ by {:.2e} relative in {}",
            worst.0,
            worst.1
        );
    }
    for (check, bound) in [
        ("directional", 1e-12),
        ("adjoint", 1e-12),
        ("central_difference", 1e-5),
    ] {
        let measured = &report["derivatives"][check];
        let relative = measured["max_abs_error"].as_f64().unwrap()
            / measured["max_abs_value"].as_f64().unwrap();
        println!("{name}: {check} derivative: difference {relative:.2e} of the largest entry");
        assert!(
            relative < bound,
            "{name}: {check} derivative differs by {relative:.2e} relative: {measured}"
        );
    }
}

/// The crash command's CSV of `case` written into `dir` for `args` (beside `--out`, `--case`).
fn crash_csv(dir: &Path, case: &str, args: &[&str]) -> Signal {
    let run = occupant(
        &[
            &[
                "crash",
                "--case",
                case,
                "--allow-invalid",
                "--out",
                path(dir),
            ],
            args,
        ]
        .concat(),
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    Signal::read_csv(dir.join(format!("{case}.csv"))).unwrap()
}

/// Column `name` of `csv` (the time column is `t`).
fn column(csv: &Signal, name: &str) -> Vec<f64> {
    if name == "t" {
        return csv.time().values().to_vec();
    }
    csv.columns()
        .iter()
        .find(|c| c.name() == name)
        .unwrap_or_else(|| panic!("the crash CSV has no column {name}"))
        .values()
        .to_vec()
}

/// The belt force (N) the pulse runs hold fixed: a load limiter's 4 kN, from t = 0.
const FIXED_BELT_FORCE: f64 = occupant_analysis::crash::TYPICAL_LOAD_LIMIT;

/// The project's run of `system` under the crash's pulse w(t) (`csv`'s `w` column, linear
/// between its rows, as the crash interpolates its pulse) with the belt force fixed at
/// [`FIXED_BELT_FORCE`], from the crash's settled state (the CSV's first row), by the runtime's
/// Dormand-Prince at 1e-10 with its steps bounded by the rows' 0.1 ms, recorded every 0.1 ms.
fn fixed_force_run(system: &System, csv: &Signal) -> Samples {
    let info = system.info();
    let layout = Layout::new(info);
    let times = column(csv, "t");
    let (t0, end) = (times[0], times[times.len() - 1]);
    let pulse = Pulse::from_table(times.clone(), column(csv, "w")).unwrap();
    let state: Vec<f64> = (0..layout.nx())
        .map(|i| column(csv, &layout.name(Variable::State(i)))[0])
        .collect();
    let (q0, qd0) = state.split_at(info.nq());
    let (belt, pulse_input) = (
        info.roles.belt_force.unwrap(),
        info.roles.crash_pulse.unwrap(),
    );
    let inputs = |t: f64, _: &[f64], _: &[f64], u: &mut [f64]| {
        u.fill(0.0);
        u[belt] = FIXED_BELT_FORCE;
        u[pulse_input] = pulse.w(t0 + t);
    };
    let mut settings = dormand_prince(end - t0);
    settings.output_interval = 1e-4;
    settings.method = settings.method.bounded_by(pulse.resolution());
    let run = simulate(system, &inputs, q0, qd0, &settings).unwrap();
    let mut samples = Samples::default();
    for (k, &t) in run.times().iter().enumerate() {
        samples.push(t0 + t, &run, k);
    }
    samples
}

/// The settled start (`start_settled`) and the pulse's feeding, through FMPy
/// (`tests/fmu/crash_start.py`) against the crash command's own results.
///
/// Settled start: with `start_settled` and a changed tunable parameter (k_seat = 5e4 N/m, the
/// default 7.5e4) the FMU's states, state derivatives and outputs after initialization, fed
/// its own `u_settled` and the crash's w at t = 0, are the first row of the crash command's CSV
/// for that parameter (the settled state, which a changed parameter changes), in Co-Simulation
/// and Model Exchange; and from there, held at `u_settled` with w = 0, the occupant stays at
/// rest.
///
/// Pulse: on the bundled pulses with the belt force fixed at 4 kN, the FMU in Co-Simulation at
/// 1 ms and 0.1 ms steps with w held over each step at its value at the step's start, at its
/// midpoint and as the step's mean, against the project's run with w continuous in time
/// ([`fixed_force_run`]). The measure is the chest's forward acceleration (role
/// `chest_acceleration`, what the paper's controller tracks): its RMS difference over the step
/// ends relative to its peak.
#[test]
fn the_fmu_starts_where_the_crash_settles_and_follows_a_pulse_held_at_step_midpoints() {
    let dir = scratch("fmu_crash_start");
    let fmu = model_fmu(&dir, "design");
    let model = occupant_generated::model("design").unwrap();
    let info = model.info();
    let layout = Layout::new(info);

    // The settled state for k_seat = 5e4 N/m: the crash's first row (a short pulse: only the
    // start matters).
    let changed = dir.join("k_seat");
    let settled = crash_csv(
        &changed,
        "uncontrolled",
        &["--param", "k_seat=5e4", "--pulse", "half-sine:2:0.01"],
    );
    let row = |name: &str| column(&settled, name)[0];

    let pulses: Vec<(&str, Signal)> = [
        ("frontal_15ms", "model-spec/pulses/frontal_15ms.csv"),
        ("nhtsa10146_camry", "model-spec/pulses/nhtsa10146_camry.csv"),
    ]
    .into_iter()
    .map(|(name, file)| {
        let pulse = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        (
            name,
            crash_csv(&dir.join(name), "uncontrolled", &["--pulse", path(&pulse)]),
        )
    })
    .collect();
    let system = System::new(model);
    let velocities: Vec<String> = (info.nq()..layout.nx())
        .map(|i| layout.name(Variable::State(i)))
        .collect();
    let pulse_input = &info.inputs[info.roles.crash_pulse.unwrap()];
    let cases = json!({
        "tolerance": COSIMULATION_RTOL,
        "inputs": {
            "belt": info.inputs[info.roles.belt_force.unwrap()].name,
            "pulse": pulse_input.name,
            "settled_belt": layout.name(Variable::SettledBeltForce),
        },
        "settled": {
            "parameters": { "k_seat": 5e4 },
            "w": row(pulse_input.name),
        },
        "at_rest": { "stop_time": 0.05, "velocities": velocities },
        "pulses": pulses.iter().map(|(name, csv)| json!({
            "name": name,
            "parameters": {},
            "belt_force": FIXED_BELT_FORCE,
            "steps": [1e-3, 1e-4],
            "pulse_time": column(csv, "t"),
            "pulse": column(csv, "w"),
            "reference": fixed_force_run(&system, csv).to_json(info),
        })).collect::<Vec<_>>(),
    });
    let cases_json = dir.join("cases.json");
    std::fs::write(&cases_json, cases.to_string()).unwrap();
    let report = run_in_fmpy("crash_start.py", &[&fmu, &cases_json]);

    // The settled start: the crash's first row, to the last digits (the same settling, the same
    // equations; the crash's belt force is its restraint's law at the settled payout).
    let belt = &info.inputs[info.roles.belt_force.unwrap()];
    for interface in ["cs", "me"] {
        let got = &report["settled"][interface];
        assert_eq!(got["start_settled_default"], json!(false));
        let u_settled = got["u_settled"].as_f64().unwrap();
        let u_crash = row(belt.name);
        assert!(
            (u_settled - u_crash).abs() <= 1e-12 * u_crash.abs(),
            "{interface}: u_settled {u_settled} N, the crash's {u_crash} N"
        );
        // Every state, state derivative and output; the crash CSV writes der(q) as d_q and
        // der(d_q) as dd_q.
        let nq = info.nq();
        let mut worst = (0.0, String::new());
        for variable in layout.variables().filter(|v| {
            matches!(
                v,
                Variable::State(_) | Variable::Derivative(_) | Variable::Output(_)
            )
        }) {
            let name = layout.name(variable);
            let crash_name = match variable {
                Variable::Derivative(i) => {
                    let prefix = if i < nq { "d_" } else { "dd_" };
                    format!("{prefix}{}", info.coordinates[i % nq].name)
                }
                _ => name.clone(),
            };
            let value = got["variables"][&name].as_f64().unwrap();
            let expected = row(&crash_name);
            let difference = (value - expected).abs() / expected.abs().max(1.0);
            if difference >= worst.0 {
                worst = (difference, name);
            }
        }
        println!(
            "settled start ({interface}): u_settled {u_settled:.6} N; largest difference from the \
             crash's first row {:.1e} ({})",
            worst.0, worst.1
        );
        assert!(
            worst.0 < 1e-9,
            "{interface}: {} differs by {:.2e}",
            worst.1,
            worst.0
        );
    }
    let rest = report["at_rest"]["max_speed"].as_f64().unwrap();
    println!("held at u_settled with w = 0 for 50 ms: largest speed {rest:.1e}");
    assert!(rest < 1e-6, "the settled start moves at {rest}");

    // The pulse, held over each step, against the project's run: the chest's forward
    // acceleration (RMS and largest difference over the step ends, relative to its peak) and
    // its position in the vehicle (largest difference, m).
    let chest = &info.outputs[info.roles.chest_acceleration.unwrap()].name;
    let position = &info.outputs[info.roles.chest_position.unwrap()].name;
    for (name, _) in &pulses {
        let mut chest_position = Vec::new();
        for h in ["0.001", "0.0001"] {
            let measure = |hold: &str| {
                let variables = &report["pulses"][name][h][hold]["variables"];
                let number = |name: &str, key| variables[name][key].as_f64().unwrap();
                let peak = number(chest, "max_abs_value");
                [
                    number(chest, "rms_error") / peak,
                    number(chest, "max_abs_error") / peak,
                    number(position, "max_abs_error"),
                ]
            };
            let [start, midpoint, mean] = ["start", "midpoint", "mean"].map(measure);
            println!(
                "{name}, {h} s steps, w held at the step's start / midpoint / mean: {chest} \
                 differs from the project's run by {:.2e} / {:.2e} / {:.2e} RMS and {:.2e} / \
                 {:.2e} / {:.2e} at most (of its peak), {position} by {:.1e} / {:.1e} / {:.1e} m",
                start[0],
                midpoint[0],
                mean[0],
                start[1],
                midpoint[1],
                mean[1],
                start[2],
                midpoint[2],
                mean[2]
            );
            // The midpoint: the chest acceleration within 0.5 % RMS of its peak at 1 ms steps
            // and 0.03 % at 0.1 ms (measured 0.30 % and 0.013 % at most); holding the start
            // lags the pulse by half a step, which moves the chest 10 times as far.
            let bound = if h == "0.001" { 5e-3 } else { 3e-4 };
            assert!(
                midpoint[0] < bound,
                "{name}, {h} s steps: the midpoint hold differs by {:.2e} RMS",
                midpoint[0]
            );
            assert!(
                start[2] > 10.0 * midpoint[2],
                "{name}, {h} s steps: the start hold moves the chest {:.1e} m, the midpoint \
                 {:.1e} m",
                start[2],
                midpoint[2]
            );
            chest_position.push(midpoint[2]);
        }
        // Second order in the step: a tenth of the step, a hundredth of the difference
        // (measured 0.010 and 0.027); the start hold's is first order.
        assert!(
            chest_position[1] < 0.05 * chest_position[0],
            "{name}: the midpoint hold's chest position difference {chest_position:?} m at 1 \
             and 0.1 ms steps"
        );
    }
}

#[test]
fn every_model_gives_an_fmu_that_fmpy_validates_and_evaluates_as_the_runtime_does() {
    let dir = scratch("fmu_every_model");
    let fmus: Vec<PathBuf> = occupant_generated::MODELS
        .iter()
        .map(|model| {
            let name = model.info().name;
            let fmu = dir.join(format!("{name}.fmu"));
            let made = occupant(&["fmu", "--model", name, "--out", path(&fmu)]);
            assert!(
                made.status.success(),
                "{}",
                String::from_utf8_lossy(&made.stderr)
            );
            fmu
        })
        .collect();
    let paths: Vec<&Path> = fmus.iter().map(PathBuf::as_path).collect();
    let report = run_in_fmpy("validate_fmus.py", &paths);
    for (model, fmu) in occupant_generated::MODELS.iter().zip(&fmus) {
        let info = model.info();
        let entry = &report[path(fmu)];
        assert_eq!(entry["problems"], json!([]), "{}", info.name);
        // The derivatives at the spec's initial state: [qd0; qdd0] from the forward dynamics.
        let system = System::new(*model);
        let (q0, qd0) = system.initial_state();
        let mut qdd = vec![0.0; info.nq()];
        let mut ws = Workspace::new(info);
        let u = vec![0.0; info.nu()];
        occupant_runtime::forward_dynamics(&system, &mut ws, 0.0, &q0, &qd0, &u, &mut qdd).unwrap();
        let layout = Layout::new(info);
        for (i, expected) in qd0.iter().chain(&qdd).enumerate() {
            let name = layout.name(Variable::Derivative(i));
            let got = entry["derivatives"][&name].as_f64().unwrap();
            // The same computation; serde_json's parsing of the printed number may be one
            // unit in the last place off.
            assert!(
                (got - expected).abs() <= 2.0 * f64::EPSILON * expected.abs(),
                "{}: {name} = {got}, the runtime's {expected}",
                info.name
            );
        }
    }
}

#[test]
fn bad_input_is_refused_and_leaves_the_output_alone() {
    let dir = scratch("fmu_bad_input");
    let existing = dir.join("kept.fmu");
    std::fs::write(&existing, "an earlier file").unwrap();

    let unknown = occupant(&["fmu", "--model", "no_such_model", "--out", path(&existing)]);
    let stderr = String::from_utf8_lossy(&unknown.stderr);
    assert!(!unknown.status.success());
    assert!(
        stderr.contains("--model") && stderr.contains("design"),
        "{stderr}"
    );

    let missing = dir.join("missing.so");
    let no_library = occupant(&[
        "fmu",
        "--model",
        "design",
        "--library",
        path(&missing),
        "--out",
        path(&existing),
    ]);
    let stderr = String::from_utf8_lossy(&no_library.stderr);
    assert!(!no_library.status.success());
    assert!(
        stderr.contains("--library") && stderr.contains("missing.so"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(&existing).unwrap(),
        "an earlier file"
    );

    let folder = dir.join("a_folder.fmu");
    std::fs::create_dir(&folder).unwrap();
    let not_a_file = occupant(&["fmu", "--model", "design", "--out", path(&folder)]);
    let stderr = String::from_utf8_lossy(&not_a_file.stderr);
    assert!(!not_a_file.status.success());
    assert!(
        stderr.contains("--out") && stderr.contains("not a regular file"),
        "{stderr}"
    );
    assert!(folder.is_dir());
    for output in [&unknown, &no_library, &not_a_file] {
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(left.len(), 2, "no temporary files left behind: {left:?}");
}
