//! `occupant crash`: the paper's frontal crash with the belt-force controller and with a locked
//! retractor, written as CSV, SVG figures like the paper's Figs. 2 and 4, and a summary.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::output_dir::Outputs;

use occupant_analysis::crash::{
    along_delta_v, condition, to_g, ActuatorLimits, CrashResult, CrashSettings, FilterConstant,
    OffsetRemoval, Pulse, PulseFilter, PulseShape, PulseSign, RecordOptions, RecordReport,
    ShoulderBelt, TwoAxisRecord, Validity, ValidityLimits, BUNDLED_DEFAULT_PATH,
};
use occupant_analysis::estimate_in_loop::{EstimatorOptions, LoopCase, Reading};
use occupant_analysis::pipeline::{run_named_crash, CrashRun};
use occupant_runtime::System;

use occupant_analysis::iso_mme::Test;

use crate::figures::{self, Curve, Panel, XScale};
use crate::report::{self, Report};

/// The bundled default pulse (relative to the workspace).
pub const DEFAULT_PULSE: &str = BUNDLED_DEFAULT_PATH;

/// Also flattened into `pipeline` and `linearize`, so it forms no argument group of its own.
#[derive(clap::Args, Clone)]
#[group(skip)]
pub struct Args {
    /// Crash pulse: a CSV file (`t [s],a [m/s^2]`, vehicle deceleration), or an analytic
    /// pulse `half-sine:DV:T`, `haversine:DV:T` or `trapezoid:DV:T:RISE:FALL` (delta-v in m/s,
    /// times in s).
    #[arg(long, default_value = DEFAULT_PULSE)]
    pub pulse: PathBuf,
    /// Output directory for CSV, SVG and the summary.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Generated model to crash.
    #[arg(long, default_value = "design")]
    pub model: String,
    /// Which cases to run.
    #[arg(long, value_enum, default_value_t = Case::Both)]
    pub case: Case,
    /// Chest travel available before the interior, m (sets the reference a_ref).
    #[arg(long, default_value_t = 0.30)]
    pub travel: f64,
    /// Load limiter of the locked retractor, N (default: none).
    #[arg(long)]
    pub load_limit: Option<f64>,
    /// What the controller reads: the true chest acceleration (`truth`: continuously, the
    /// paper's loop; `sampled-truth`: sampled as the estimate loops are), or the estimate of the
    /// paper's LTI estimator or of the EKF from the measured belt displacement (sampled at 10 kHz,
    /// the force held between samples).
    #[arg(long, value_enum, default_value_t = FeedbackArg::Truth)]
    pub feedback: FeedbackArg,
    /// The CFC filters' design constant: SAE J211's 2.0775 or ISO 6487's 25/12 (0.28 % apart).
    #[arg(long, value_enum, default_value_t = FilterArg::J211)]
    pub filter_constant: FilterArg,
    /// The belt actuator of the controller: `none` (the paper's: no limits) or `car` (6 kN,
    /// 1 kN/ms, 0.15 m of reel-in).
    #[arg(long, value_enum, default_value_t = ActuatorArg::None)]
    pub actuator: ActuatorArg,
    /// A parameter file (`NAME = VALUE` lines, e.g. what `fit` writes), applied before the
    /// `--param` overrides.
    #[arg(long)]
    pub params_file: Option<PathBuf>,
    /// A parameter override, NAME=VALUE (repeatable, once per parameter).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub params: Vec<String>,
    /// The crash pulse's direction, degrees from x (forward) towards y (left): 0 is frontal,
    /// positive throws the occupant to the left. For a model whose spec writes its field's
    /// direction in a parameter (role `pulse_angle`), which this sets.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub pulse_angle: Option<f64>,
    /// The vehicle's lateral acceleration (SAE J211's y, to the right, as recorded) beside
    /// `--pulse`'s forward one: a channel `TEST:CODE` of the ISO-MME test `--pulse` reads, or a
    /// pulse file at `--pulse`'s times. The record is then two-axis, and the pulse the record
    /// along the direction of its delta-v, which sets the model's roles.pulse_angle.
    #[arg(long, value_name = "TEST:CODE|FILE", conflicts_with = "pulse_angle")]
    pub pulse_lateral: Option<String>,
    /// The sign of a pulse file's values: `as-recorded` (a deceleration, positive while the
    /// vehicle slows down) or `flip` (the record is the vehicle's x acceleration, SAE J211
    /// sign: negative in a frontal crash).
    #[arg(long, value_enum, default_value_t = SignArg::AsRecorded)]
    pub pulse_sign: SignArg,
    /// A pulse file's zero offset: `remove` the mean of its pre-trigger rows (t < 0, at least
    /// 10; SAE J211 / ISO 6487 practice) or `keep` it (it is reported either way).
    #[arg(long, value_enum, default_value_t = OffsetArg::Remove)]
    pub pulse_offset: OffsetArg,
    /// What drives the occupant: a pulse file after `cfc60` (SAE J211's class for a collision
    /// simulation's input) or as recorded (`none`). The crash window and a_ref come from the
    /// CFC 60 pulse either way.
    #[arg(long, value_enum, default_value_t = PulseFilterArg::Cfc60)]
    pub pulse_filter: PulseFilterArg,
    /// Exit 0 even when a result is flagged as outside the model's range or implausible (the
    /// flags are still printed and reported); without it such a run exits with status 3
    /// after writing its files.
    #[arg(long)]
    pub allow_invalid: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum SignArg {
    AsRecorded,
    Flip,
}

/// The conditioning's sign for `--pulse-sign`.
pub fn pulse_sign(arg: SignArg) -> PulseSign {
    match arg {
        SignArg::AsRecorded => PulseSign::AsRecorded,
        SignArg::Flip => PulseSign::Flipped,
    }
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum OffsetArg {
    Remove,
    Keep,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PulseFilterArg {
    Cfc60,
    None,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FeedbackArg {
    Truth,
    SampledTruth,
    Lti,
    Ekf,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FilterArg {
    J211,
    Iso6487,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ActuatorArg {
    None,
    Car,
}

impl Args {
    /// The model with the parameter file, the `--param` overrides and the pulse angle applied:
    /// `--pulse-angle`'s, or the direction of the two-axis record `pulse` (from
    /// [`pulse`](Self::pulse)).
    pub fn system(&self, pulse: &LoadedPulse) -> Result<System<'static>, String> {
        let assignments =
            crate::parameter_file::assignments(self.params_file.as_deref(), &self.params)?;
        let system = crate::parameter_file::system_with(&self.model, &assignments)?;
        match (&pulse.two_axis, &self.pulse_lateral) {
            (Some(record), Some(lateral)) => crate::pulse_angle::apply_from(
                system,
                Some(record.angle.to_degrees()),
                &format!("--pulse-lateral {lateral} (the two-axis record's direction, deg)"),
                &assignments,
            ),
            _ => crate::pulse_angle::apply(system, self.pulse_angle, &assignments),
        }
    }

    /// How a pulse file is conditioned.
    pub fn record_options(&self) -> RecordOptions {
        RecordOptions {
            offset: match self.pulse_offset {
                OffsetArg::Remove => OffsetRemoval::PreTrigger,
                OffsetArg::Keep => OffsetRemoval::Keep,
            },
            sign: pulse_sign(self.pulse_sign),
            filter: match self.pulse_filter {
                PulseFilterArg::Cfc60 => PulseFilter::Cfc60,
                PulseFilterArg::None => PulseFilter::None,
            },
            constant: filter_constant(self.filter_constant),
        }
    }

    /// The pulse of `--pulse` (with `--pulse-lateral`, the two-axis record along its delta-v),
    /// conditioned as the options say.
    pub fn pulse(&self) -> Result<LoadedPulse, String> {
        match &self.pulse_lateral {
            Some(lateral) => load_two_axis(&self.pulse, lateral, &self.record_options()),
            None => load_pulse(&self.pulse, &self.record_options()),
        }
    }

    /// The uncontrolled case: the locked retractor, with the load limiter asked for.
    pub fn uncontrolled_case(&self) -> LoopCase {
        LoopCase::Locked {
            load_limit: self.load_limit,
        }
    }

    /// The controlled case: what the controller reads and its actuator.
    pub fn controlled_case(&self) -> LoopCase {
        LoopCase::Controlled {
            reading: match self.feedback {
                FeedbackArg::Truth => Reading::Truth,
                FeedbackArg::SampledTruth => Reading::SampledTruth,
                FeedbackArg::Lti => Reading::Lti,
                FeedbackArg::Ekf => Reading::Ekf,
            },
            limits: match self.actuator {
                ActuatorArg::None => ActuatorLimits::NONE,
                ActuatorArg::Car => ActuatorLimits::PRODUCTION,
            },
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Case {
    Controlled,
    Uncontrolled,
    Both,
}

/// The files [`execute`] writes for `case`: each case's CSV and the figures.
pub fn files(case: Case) -> Vec<&'static str> {
    let mut files = Vec::new();
    if case != Case::Controlled {
        files.extend(["uncontrolled.csv", "uncontrolled_iso.zip"]);
    }
    if case != Case::Uncontrolled {
        files.extend(["controlled.csv", "controlled_iso.zip"]);
    }
    files.extend(FIGURES);
    files
}

pub fn run(args: &Args) -> Result<Status, String> {
    let mut names = files(args.case);
    names.extend(["summary.md", report::FILE]);
    let out = Outputs::new("--out", &args.out, &names)?;
    let crash = execute(args, &EstimatorOptions::default(), &out)?;
    let cases = crash.cases();
    out.text("summary.md", &crash.summary)?;
    report::write(
        &out,
        report::FILE,
        &Report {
            title: format!(
                "{} of the {} model",
                title(crash.runs.first().and_then(|r| r.result.pulse_angle())),
                crash.system.info().name
            ),
            animations: report::crash_animations(&crash.system, &cases),
            plots: report::crash_plots(&cases)?,
            summary: &crash.summary,
            figures: &FIGURES,
        },
    )?;
    // Printed before the files are moved in: a failed print (a full device; a closed pipe is
    // not a failure) leaves the output directory as it was.
    crate::console::print(&crash.summary)?;
    out.commit()?;
    Ok(Status::of(crash.flagged(), args.allow_invalid))
}

/// The crash's figures, in the order of the report.
pub const FIGURES: [&str; 2] = ["fig2_pulse.svg", "fig4_crash.svg"];

/// What [`execute`] ran: the system, the runs and the summary's Markdown.
pub struct Crash {
    pub system: System<'static>,
    pub runs: Vec<CrashRun>,
    pub summary: String,
    /// The pulse record's own flags ([`LoadedPulse::validity`]).
    pub record: Validity,
}

impl Crash {
    /// The runs, as [`stage`] and the report take them.
    pub fn cases(&self) -> Vec<&CrashRun> {
        self.runs.iter().collect()
    }

    /// Whether the record or any case was flagged
    /// ([`Validity`](occupant_analysis::crash::Validity)).
    pub fn flagged(&self) -> bool {
        !self.record.is_valid() || flagged(&self.cases())
    }
}

/// Whether any of `runs` was flagged ([`Validity`](occupant_analysis::crash::Validity)).
fn flagged(runs: &[&CrashRun]) -> bool {
    runs.iter().any(|run| !run.validity.is_valid())
}

/// How a command that reports crash results ended: every result valid, or some flagged
/// (outside the model's range or implausible), which the CLI exits with status 3 for unless
/// `--allow-invalid` is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Valid,
    Flagged,
}

impl Status {
    /// [`Status::Flagged`] when `flagged` and the run does not allow invalid results
    /// (`--allow-invalid`).
    pub fn of(flagged: bool, allowed: bool) -> Self {
        if flagged && !allowed {
            Self::Flagged
        } else {
            Self::Valid
        }
    }
}

/// Runs the cases `args` asks for and stages their CSV and figures in `out`; an estimate in
/// the loop is designed and started as `estimate` says.
pub fn execute(args: &Args, estimate: &EstimatorOptions, out: &Outputs) -> Result<Crash, String> {
    let loaded = args.pulse()?;
    let system = args.system(&loaded)?;
    let settings = settings(args)?;
    let limits = ValidityLimits::default();
    let mut runs = Vec::new();
    for (name, case, wanted) in [
        ("uncontrolled", args.uncontrolled_case(), Case::Uncontrolled),
        ("controlled", args.controlled_case(), Case::Controlled),
    ] {
        if args.case == wanted || args.case == Case::Both {
            let run = run_named_crash(
                name,
                case,
                &system,
                &loaded.pulse,
                &settings,
                estimate,
                &limits,
            );
            runs.push(run.map_err(|e| e.to_string())?);
        }
    }
    let summary = stage(out, args, &loaded, &runs.iter().collect::<Vec<_>>())?;
    Ok(Crash {
        system,
        runs,
        summary,
        record: loaded.validity(),
    })
}

/// Notes how long each of `runs` took, stages its CSV and ISO-MME test and the figures in
/// `out`, and returns the summary's Markdown.
pub fn stage(
    out: &Outputs,
    args: &Args,
    loaded: &LoadedPulse,
    runs: &[&CrashRun],
) -> Result<String, String> {
    for run in runs {
        let name = run.name;
        crate::console::note(format_args!(
            "{name} crash simulated in {:.1} ms",
            run.elapsed.as_secs_f64() * 1e3
        ));
        let csv = out.path(&format!("{name}.csv"))?;
        run.result.write_csv(&csv).map_err(|e| e.to_string())?;
        let title = format!("{name} crash of the {} model", run.result.info().name);
        let test =
            occupant_analysis::iso_mme::crash_test(&run.result, &name.to_uppercase(), &title)
                .map_err(|e| format!("{name} crash as an ISO-MME test: {e}"))?;
        out.bytes(&format!("{name}_iso.zip"), &test)?;
    }
    write_figures(out, &loaded.pulse, runs)?;
    summary(args, loaded, runs)
}

/// The crash settings of `args`: the defaults with the chest travel asked for. Checks the
/// options' values first (`--travel`, `--load-limit`), naming the option.
pub fn settings(args: &Args) -> Result<CrashSettings, String> {
    // The chest's room before the interior: a car's is well under a metre.
    crate::option_check::positive("--travel", args.travel, 2.0, "m")?;
    if let Some(limit) = args.load_limit {
        crate::option_check::positive("--load-limit", limit, f64::MAX, "N")?;
    }
    let mut settings = CrashSettings {
        filter_constant: filter_constant(args.filter_constant),
        ..CrashSettings::default()
    };
    settings.reference.available_travel = args.travel;
    Ok(settings)
}

/// A pulse as the crash gets it, and what conditioning its record found and did.
#[derive(Clone)]
pub struct LoadedPulse {
    pub pulse: Pulse,
    pub record: Option<RecordReport>,
    /// A two-axis record's direction and delta-v (`--pulse-lateral`).
    pub two_axis: Option<TwoAxisRecord>,
}

impl LoadedPulse {
    /// The record's own flags (a two-axis record that turned), apart from any run's.
    pub fn validity(&self) -> Validity {
        self.two_axis
            .as_ref()
            .map(|two| two.validity.clone())
            .unwrap_or_default()
    }
}

/// `TEST:CODE` of an ISO-MME test (a folder, its `.mme` or a zip) and the 16-character channel
/// code (`?` a wildcard) of its vehicle's X acceleration, e.g.
/// `v10146:10VEHC0000CG00ACXP`; `None` for anything else.
fn iso_mme_selection(text: &str) -> Option<(&str, &str)> {
    let (test, code) = text.rsplit_once(':')?;
    let is_code = code.len() == 16 && code.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'?');
    (is_code && !test.is_empty()).then_some((test, code))
}

fn filter_constant(arg: FilterArg) -> FilterConstant {
    match arg {
        FilterArg::J211 => FilterConstant::SaeJ211,
        FilterArg::Iso6487 => FilterConstant::Iso6487,
    }
}

/// The pulse named on the command line: an analytic shape, or a CSV file conditioned as
/// `options` say (zero offset, sign, filter; `occupant_analysis::crash::condition`). The
/// bundled default pulse is built in, so `--pulse` may name it from any directory.
pub fn load_pulse(arg: &Path, options: &RecordOptions) -> Result<LoadedPulse, String> {
    let text = arg.to_string_lossy();
    if let Some((test, code)) = iso_mme_selection(&text) {
        let channel = Test::open(test)
            .and_then(|t| t.channel(code))
            .map_err(|e| format!("--pulse {text}: {e}"))?;
        let record = channel
            .forward_deceleration()
            .map_err(|e| e.to_string())
            .and_then(|w| Pulse::from_table(channel.times.clone(), w).map_err(|e| e.to_string()))
            .map_err(|e| format!("--pulse {text}: {e}"))?;
        let (pulse, record) =
            condition(&record, options).map_err(|e| format!("--pulse {text}: {e}"))?;
        return Ok(LoadedPulse {
            pulse,
            record,
            two_axis: None,
        });
    }
    let Some((shape, numbers)) = text
        .split_once(':')
        .filter(|(s, _)| ["half-sine", "haversine", "trapezoid"].contains(s))
    else {
        let record = read_pulse_file(arg)?;
        let (pulse, record) = condition(&record, options).map_err(|e| e.to_string())?;
        return Ok(LoadedPulse {
            pulse,
            record,
            two_axis: None,
        });
    };
    let values: Vec<f64> = numbers
        .split(':')
        .map(|x| {
            x.parse::<f64>()
                .map_err(|_| format!("--pulse {text}: '{x}' is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let shape = match (shape, values.as_slice()) {
        ("half-sine", &[delta_v, duration]) => PulseShape::HalfSine { delta_v, duration },
        ("haversine", &[delta_v, duration]) => PulseShape::Haversine { delta_v, duration },
        ("trapezoid", &[delta_v, duration, rise, fall]) => PulseShape::Trapezoid {
            delta_v,
            duration,
            rise,
            fall,
        },
        _ => {
            return Err(format!(
            "--pulse {text}: expected half-sine:DV:T, haversine:DV:T or trapezoid:DV:T:RISE:FALL"
        ))
        }
    };
    let pulse = shape.pulse().map_err(|e| format!("--pulse {text}: {e}"))?;
    Ok(LoadedPulse {
        pulse,
        record: None,
        two_axis: None,
    })
}

/// The two-axis record of `forward` (`--pulse`) and `lateral` (`--pulse-lateral`) along the
/// direction of its delta-v, conditioned as `options` say. Either two channels of one ISO-MME
/// test, `TEST:XCODE` and `TEST:YCODE` (the vehicle's X and Y accelerations, SAE J211's signs),
/// or two pulse files at the same times: the forward deceleration as any pulse file, and the
/// vehicle's acceleration to the right (SAE J211's y, as recorded). `--pulse-sign` must be as
/// recorded.
pub fn load_two_axis(
    forward: &Path,
    lateral: &str,
    options: &RecordOptions,
) -> Result<LoadedPulse, String> {
    let forward_text = forward.to_string_lossy();
    if options.sign != PulseSign::AsRecorded {
        return Err(format!(
            "--pulse-lateral {lateral}: a two-axis record's channels have their stated signs \
             (the forward deceleration, SAE J211's y acceleration); --pulse-sign flip does not apply"
        ));
    }
    let (times, w_x, w_y) = match (iso_mme_selection(&forward_text), iso_mme_selection(lateral)) {
        (Some((test_x, code_x)), Some((test_y, code_y))) => {
            if test_x != test_y {
                return Err(format!(
                    "--pulse-lateral {lateral}: test {test_y} is not --pulse's test {test_x}"
                ));
            }
            let test = Test::open(test_x).map_err(|e| format!("--pulse {forward_text}: {e}"))?;
            let x = test
                .channel(code_x)
                .map_err(|e| format!("--pulse {forward_text}: {e}"))?;
            let y = test
                .channel(code_y)
                .map_err(|e| format!("--pulse-lateral {lateral}: {e}"))?;
            let w_x = x
                .forward_deceleration()
                .map_err(|e| format!("--pulse {forward_text}: {e}"))?;
            let w_y = y
                .lateral_acceleration()
                .map_err(|e| format!("--pulse-lateral {lateral}: {e}"))?
                .to_vec();
            (same_times(lateral, x.times, &y.times)?, w_x, w_y)
        }
        (None, None) => {
            let read = |path: &Path| -> Result<(Vec<f64>, Vec<f64>), String> {
                let pulse = read_pulse_file(path)?;
                let (times, values) = pulse.table().expect("a pulse file is a table");
                Ok((times.to_vec(), values.to_vec()))
            };
            let (times, w_x) = read(forward)?;
            let (times_y, w_y) = read(Path::new(lateral))?;
            (same_times(lateral, times, &times_y)?, w_x, w_y)
        }
        _ => {
            return Err(format!(
                "--pulse-lateral {lateral}: a two-axis record is two channels of one ISO-MME \
                 test (--pulse TEST:XCODE --pulse-lateral TEST:YCODE) or two pulse files \
                 (--pulse FORWARD.csv --pulse-lateral LATERAL.csv)"
            ));
        }
    };
    let two_axis = along_delta_v(&times, &w_x, &w_y, options.offset)
        .map_err(|e| format!("--pulse {forward_text} with --pulse-lateral {lateral}: {e}"))?;
    let (pulse, record) = condition(&two_axis.record, options)
        .map_err(|e| format!("--pulse {forward_text} with --pulse-lateral {lateral}: {e}"))?;
    Ok(LoadedPulse {
        pulse,
        record,
        two_axis: Some(two_axis),
    })
}

/// The pulse file `path`, as read; the bundled default pulse is built in, so it may be named
/// from any directory.
fn read_pulse_file(path: &Path) -> Result<Pulse, String> {
    if path.to_string_lossy() == DEFAULT_PULSE && !path.exists() {
        Pulse::bundled_default()
    } else {
        Pulse::read_csv(path)
    }
    .map_err(|e| e.to_string())
}

/// `forward`'s times, if `lateral`'s are the same.
fn same_times(lateral: &str, forward: Vec<f64>, times: &[f64]) -> Result<Vec<f64>, String> {
    if forward != times {
        return Err(format!(
            "--pulse-lateral {lateral}: its samples are not at --pulse's times ({} and {} rows)",
            times.len(),
            forward.len()
        ));
    }
    Ok(forward)
}

fn ms(t: &[f64]) -> Vec<f64> {
    t.iter().map(|t| t * 1e3).collect()
}

/// The recorded signals of one case, in plot units (ms, N, g, mm): Fig. 4's and the report's.
pub struct Series {
    pub name: String,
    pub t: Vec<f64>,
    /// The belt force u at the retractor, N.
    pub belt: Vec<f64>,
    /// The chest's resultant acceleration after CFC 180, g.
    pub chest: Vec<f64>,
    /// The belt displacement (role `belt_displacement`), mm.
    pub x_belt: Vec<f64>,
    /// The reference deceleration a_ref, g.
    pub a_ref: Vec<f64>,
}

/// The signals of every case, in plot units.
pub fn series(cases: &[&CrashRun]) -> Result<Vec<Series>, String> {
    let Some(first) = cases.first() else {
        return Ok(Vec::new());
    };
    let belt = occupant_analysis::roles::index(
        first.result.info(),
        occupant_analysis::roles::Role::BeltDisplacement,
        "the crash's Fig. 4",
    )
    .map_err(|e| e.to_string())?;
    cases
        .iter()
        .map(|case| {
            let r = &case.result;
            let chest = r.chest_resultant_cfc180().map_err(|e| e.to_string())?;
            Ok(Series {
                name: case.name.to_string(),
                t: ms(r.times()),
                belt: r.belt_force(),
                chest: chest.iter().map(|a| to_g(*a)).collect(),
                x_belt: r.output(belt).iter().map(|x| x * 1e3).collect(),
                a_ref: r.reference_values().iter().map(|a| to_g(*a)).collect(),
            })
        })
        .collect()
}

fn write_figures(out: &Outputs, pulse: &Pulse, cases: &[&CrashRun]) -> Result<(), String> {
    // From the record's start (its pre-trigger part) to its end.
    let start = pulse.start().min(0.0);
    let t: Vec<f64> = (0..=2000)
        .map(|k| start + k as f64 * (pulse.end() - start) / 2000.0)
        .collect();
    let w: Vec<f64> = t.iter().map(|&t| pulse.w(t)).collect();
    figures::write(
        out,
        "fig2_pulse.svg",
        "Vehicle deceleration (Fig. 2)",
        "t [ms]",
        XScale::Linear,
        &[Panel {
            y_label: "a_veh [m/s^2]",
            curves: vec![Curve {
                label: "crash pulse w",
                x: &ms(&t),
                y: &w,
                dashed: false,
            }],
        }],
    )?;
    if cases.is_empty() {
        return Ok(());
    }
    let series = series(cases)?;
    let curves = |pick: fn(&Series) -> &Vec<f64>| -> Vec<Curve> {
        series
            .iter()
            .map(|s| Curve {
                label: &s.name,
                x: &s.t,
                y: pick(s),
                dashed: s.name == "uncontrolled",
            })
            .collect()
    };
    let mut chest = curves(|s| &s.chest);
    if let Some(s) = series.iter().find(|s| s.name == "controlled") {
        chest.push(Curve {
            label: "a_ref (deceleration)",
            x: &s.t,
            y: &s.a_ref,
            dashed: false,
        });
    }
    let panels = [
        Panel {
            y_label: "F_belt [N]",
            curves: curves(|s| &s.belt),
        },
        Panel {
            y_label: "a_chest, CFC 180 [g]",
            curves: chest,
        },
        Panel {
            y_label: "x_belt [mm]",
            curves: curves(|s| &s.x_belt),
        },
    ];
    figures::write(
        out,
        "fig4_crash.svg",
        "Belt force, chest acceleration and belt displacement (Fig. 4)",
        "t [ms]",
        XScale::Linear,
        &panels,
    )
}

/// The summary's title: frontal, or oblique at the pulse's angle (rad, shown in degrees).
pub fn title(angle: Option<f64>) -> String {
    match angle.map(f64::to_degrees) {
        Some(a) if a != 0.0 => format!("Oblique crash ({a:+.1} deg)"),
        _ => "Frontal crash".to_owned(),
    }
}

fn summary(args: &Args, loaded: &LoadedPulse, cases: &[&CrashRun]) -> Result<String, String> {
    let angle = cases.first().and_then(|c| c.result.pulse_angle());
    let path = &args.pulse;
    let pulse = &loaded.pulse;
    let mut s = String::new();
    let e = |e: std::fmt::Error| e.to_string();
    writeln!(s, "# {}\n", title(angle)).map_err(e)?;
    if let Some(a) = angle.map(f64::to_degrees) {
        writeln!(s, "Pulse direction: {a:.1} deg from x (forward) towards y (left), the model's roles.pulse_angle: the occupant is thrown along (cos, sin, 0) of it.\n").map_err(e)?;
    }
    writeln!(
        s,
        "Pulse `{}` (as it drives the occupant): delta-v {:.2} m/s, peak {:.0} m/s^2, {:.0} ms (from {:.1} to {:.1} ms).\n",
        path.display(),
        pulse.delta_v(),
        pulse.peak(),
        pulse.duration() * 1e3,
        pulse.start() * 1e3,
        pulse.end() * 1e3,
    )
    .map_err(e)?;
    if let Some(record) = &loaded.record {
        s += &record_line(record);
    }
    if let Some(two) = &loaded.two_axis {
        writeln!(
            s,
            "Two-axis record: delta-v {:.2} m/s forward and {:+.2} m/s lateral (towards the \
             left), so the direction {:+.1} deg from x towards y; the pulse is the record along \
             it, the direction held fixed: the velocity change across it reaches {:.2} m/s \
             during the record, which the model does not see.\n",
            two.delta_v_forward,
            two.delta_v_lateral,
            two.angle.to_degrees(),
            two.delta_v_across,
        )
        .map_err(e)?;
    }
    if let Some(first) = cases.first() {
        s += &window_line(&first.result);
    }
    if let Some(first) = cases.first() {
        let reference = first.result.reference();
        writeln!(s, "Reference a_ref: plateau {:.1} m/s^2 ({:.1} g), chest travel {:.3} m of {:.3} m available.\n", reference.plateau(), to_g(reference.plateau()), reference.max_excursion(), reference.available_travel()).map_err(e)?;
    }
    let lateral = cases
        .first()
        .is_some_and(|c| c.result.chest_axes().lateral.is_some());
    let axes = if lateral {
        "forward, lateral and vertical"
    } else {
        "forward and vertical"
    };
    writeln!(s, "Chest: the resultant of the {axes} accelerations, each filtered at CFC 180 (SAE J211); peak belt force: the actuator's input u at the retractor (not a span's tension) after CFC 60; filter constant {}. Pelvis on seat: the seat cushion (the outputs of role seat_forces together) carries a positive force at every sample; below the table, the smallest sum and when, and from when each contact carries nothing.\n", cases.first().map_or(FilterConstant::SaeJ211, |c| c.result.filter_constant()).label()).map_err(e)?;
    writeln!(s, "| case | peak a_chest [g] | a3ms cumulative [g] | a3ms single window [g] | chest excursion [m] | peak belt force [N] | pelvis on seat | tracking RMS after 20 ms [% of plateau] |").map_err(e)?;
    writeln!(s, "|---|---|---|---|---|---|---|---|").map_err(e)?;
    for case in cases {
        let (name, r) = (case.name, &case.result);
        let belt_peak = r
            .belt_force_cfc60()
            .map_err(|e| e.to_string())?
            .iter()
            .copied()
            .fold(0.0, f64::max);
        writeln!(
            s,
            "| {name} | {:.1} | {:.1} | {:.1} | {:.3} | {:.0} | {} | {} |",
            to_g(r.chest_peak().map_err(|e| e.to_string())?),
            to_g(r.chest_a3ms_cumulative().map_err(|e| e.to_string())?),
            to_g(r.chest_a3ms_single_window().map_err(|e| e.to_string())?),
            r.chest_excursion().map_err(|e| e.to_string())?,
            belt_peak,
            if r.seat_check().on_seat { "yes" } else { "no" },
            percent_of_plateau(r.tracking_error(0.020)),
        )
        .map_err(e)?;
    }
    for case in cases {
        let (name, r) = (case.name, &case.result);
        let seat = r.seat_check();
        write!(
            s,
            "\n{name}: smallest seat force {:.0} N at {:.1} ms",
            seat.min_seat_force,
            1e3 * seat.time_of_min
        )
        .map_err(e)?;
        let info = r.info();
        let forces = occupant_analysis::roles::seat_forces(info, "the crash summary")
            .map_err(|e| e.to_string())?;
        for &i in forces {
            let values = r.output(i);
            if let Some(k) = values.iter().position(|&f| f <= 0.0) {
                write!(
                    s,
                    "; {} is zero from {:.1} ms",
                    info.outputs[i].name,
                    1e3 * r.times()[k]
                )
                .map_err(e)?;
            }
        }
        s += ".\n";
    }
    for case in cases {
        if let Some((y, t)) = case.result.head_lateral_excursion() {
            writeln!(s, "\n{}: head lateral excursion {y:+.3} m at {:.1} ms (the largest sideways move of roles.head_lateral_position from its start, to the left positive).", case.name, 1e3 * t).map_err(e)?;
        }
        if let Some(belt) = case.result.shoulder_belt() {
            writeln!(s, "\n{}: {}", case.name, shoulder_belt_line(&belt)).map_err(e)?;
        }
    }
    if cases.iter().any(|case| case.name == "controlled") {
        writeln!(s, "\nControlled: {}.", args.controlled_case().label()).map_err(e)?;
    }
    for case in cases {
        s += &actuator_line(case.name, &case.result);
    }
    let record = loaded.validity();
    let validities: Vec<(&str, &Validity)> = std::iter::once(("record", &record))
        .chain(cases.iter().map(|c| (c.name, &c.validity)))
        .collect();
    s += &validity_section(&validities, args.allow_invalid);
    Ok(s)
}

/// What conditioning a record found and did, as a paragraph.
pub fn record_line(record: &RecordReport) -> String {
    let offset = match record.pre_trigger_mean {
        Some(mean) if record.removed => format!(
            "zero offset {:.3} g (the mean of its {} pre-trigger rows) removed",
            to_g(mean),
            record.pre_trigger_samples
        ),
        Some(mean) => format!(
            "zero offset {:.3} g (the mean of its {} pre-trigger rows) kept (--pulse-offset keep)",
            to_g(mean),
            record.pre_trigger_samples
        ),
        None => format!(
            "no zero offset removed ({} pre-trigger rows, fewer than {})",
            record.pre_trigger_samples,
            occupant_analysis::crash::MIN_PRE_TRIGGER_SAMPLES
        ),
    };
    format!(
        "Record: {offset}; {}; delta-v {:.2} m/s as read, {:.2} m/s as driven; the occupant \
         is driven by the record after the filter {}.\n\n",
        if record.flipped {
            "negated (--pulse-sign flip)"
        } else {
            "sign as recorded"
        },
        record.delta_v_as_read,
        record.delta_v,
        record.filter.label(),
    )
}

/// The crash window of a run and what the controller does in it, as a paragraph.
pub fn window_line(run: &CrashResult) -> String {
    let w = run.window();
    let ended = if w.ended {
        String::new()
    } else {
        " (the deceleration does not return to zero within the record: the window ends with \
         it)"
        .to_owned()
    };
    format!(
        "Crash window (from the CFC 60 pulse): trigger at {:.1} ms (5 % of its peak {:.1} g), \
         end of the vehicle's deceleration (its return to zero) at {:.1} ms{ended}, with {:.2} of the record's {:.2} \
         m/s of delta-v. The controller holds the settled belt force before the trigger, \
         tracks a_ref inside the window and stops pulling at its end (the retractor locks where \
         the webbing is); the criteria are taken over the whole run, {:.1} to {:.1} ms, the \
         tracking error over the window from 20 ms after the trigger.\n\n",
        1e3 * w.trigger,
        to_g(w.peak),
        1e3 * w.end,
        w.delta_v_at_end - w.delta_v_at_trigger,
        w.delta_v_total,
        1e3 * run.times().first().copied().unwrap_or(0.0),
        1e3 * run.times().last().copied().unwrap_or(0.0),
    )
}

/// The validity flags of every named run, as a Markdown section.
pub fn validity_section(runs: &[(&str, &Validity)], allowed: bool) -> String {
    let mut s = String::from("\n## Validity\n\n");
    if runs.iter().all(|(_, v)| v.is_valid()) {
        s += "Every result is within the model's range (declared joint ranges, the available \
              travel) and physically plausible (chest, belt force, payout rate, energy \
              balance).\n";
        return s;
    }
    s += "**Flagged: these results are outside the range the model is meant for, or \
          implausible; do not act on their figures.**\n\n";
    for (name, validity) in runs {
        for flag in &validity.flags {
            s += &format!("- {name}: {flag}\n");
        }
    }
    s += if allowed {
        "\nThe run exits 0 (--allow-invalid).\n"
    } else {
        "\nThe run exits with status 3 (--allow-invalid exits 0).\n"
    };
    s
}

/// How close the run came to its actuator's limits (the command u_c of a controller, the belt
/// force of a locked retractor), as a sentence.
/// A tracking error relative to the plateau, in %: `-` for a pulse without one (no crash, no
/// reference to track).
pub fn percent_of_plateau(relative: f64) -> String {
    if relative.is_finite() {
        format!("{:.1}", 100.0 * relative)
    } else {
        "- (no plateau)".to_owned()
    }
}

pub fn actuator_line(name: &str, run: &CrashResult) -> String {
    let usage = run.actuator_usage();
    let [force, rate, stroke] = usage.fractions();
    let of = |fraction: f64| {
        if fraction > 0.0 {
            format!(" ({:.0} % of the limit)", 100.0 * fraction)
        } else {
            String::new()
        }
    };
    format!(
        "{name}: peak force {:.0} N{}, peak force rate {:.2} kN/ms{}, largest reel-in {:.3} m{}.\n",
        usage.peak_force,
        of(force),
        usage.peak_force_rate / 1e6,
        of(rate),
        usage.peak_stroke,
        of(stroke),
    )
}

/// Where the belt lay across the shoulder (role `shoulder_belt`), and whether it stayed on it.
pub fn shoulder_belt_line(belt: &ShoulderBelt) -> String {
    let [lo, hi] = belt.shoulder;
    let verdict = match belt.off {
        None => "stays on the shoulder".to_owned(),
        Some(t) => format!(
            "slips off the shoulder at {:.1} ms (past {:+.3} m; from there the model, whose belt still crosses the shoulder, does not follow the occupant)",
            1e3 * t,
            if belt.most > hi { hi } else { lo }
        ),
    };
    format!(
        "belt across the shoulder (roles.shoulder_belt) from {:+.3} to {:+.3} m, the shoulder from {lo:+.3} to {hi:+.3} m: {verdict}.",
        belt.least, belt.most
    )
}
