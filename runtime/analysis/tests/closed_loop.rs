//! The closed loop of van der Laan et al. (ACC 2007, Fig. 3) on the design model: the reference
//! deceleration against a closed form and its constraints on the default pulse, the restraint
//! laws, the energy balance of whole crashes, non-negative belt and contact forces, the
//! plausibility of the default uncontrolled crash, the controller's tracking, the integrator
//! tolerance study, the settled initial state (from the spec's state and from another), errors as values, the CSV file, and the
//! allocation-free right-hand side.
//!
//! The two default crashes (locked retractor, paper controller) are run once and shared. Slow in
//! debug builds: run with `cargo test -p occupant-analysis --release --test closed_loop`, and add
//! `-- --nocapture` to see the numbers each test prints.

use std::alloc::{GlobalAlloc, Layout, System as SystemAllocator};
use std::cell::Cell;
use std::fs;
use std::path::PathBuf;
use std::sync::OnceLock;

use occupant_analysis::at_rest::without_contact_friction;
use occupant_analysis::crash::{
    run_crash, settle, settle_from, to_g, ActuatorLimits, ClosedLoop, ClosedLoopError, CrashResult,
    CrashSettings, Pulse, ReferenceDeceleration, ReferenceSettings, Restraint,
    DEFAULT_AVAILABLE_TRAVEL, LOCKED_STIFFNESS, STOP_DAMPING, STOP_STIFFNESS, TRACKING_START,
};
use occupant_generated::design::Design;
use occupant_runtime::{
    forward_dynamics, AbsoluteTolerance, DormandPrince, Method, OdeSystem, Rosenbrock, System,
    Workspace,
};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

fn default_pulse() -> Pulse {
    Pulse::read_csv(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/pulses/frontal_15ms.csv"),
    )
    .unwrap()
}

/// The default crashes, run once: the locked retractor and the paper's controller.
struct DefaultRuns {
    uncontrolled: CrashResult,
    controlled: CrashResult,
}

fn default_runs() -> &'static DefaultRuns {
    static RUNS: OnceLock<DefaultRuns> = OnceLock::new();
    RUNS.get_or_init(|| {
        let (system, pulse, settings) = (
            System::new(&Design),
            default_pulse(),
            CrashSettings::default(),
        );
        let crash = |restraint: Restraint| {
            run_crash(&system, &pulse, &restraint, &settings)
                .unwrap_or_else(|e| panic!("{restraint:?}: {e}"))
        };
        let (uncontrolled, controlled) = (
            crash(Restraint::locked()),
            crash(Restraint::paper_controller()),
        );
        DefaultRuns {
            uncontrolled,
            controlled,
        }
    })
}

/// The former default integrator, the reference of the accuracy tests: Dormand-Prince 5(4) at
/// rtol 1e-7, atol 1e-9 (step-halving study in the README: the chest resultant within 2e-4 g
/// of rtol 3.1e-9).
fn dormand_prince_reference() -> Method {
    Method::DormandPrince(DormandPrince {
        rtol: 1e-7,
        atol: AbsoluteTolerance::Uniform(1e-9),
        min_step: 1e-14,
        max_steps: 10_000_000,
        ..DormandPrince::default()
    })
}

/// The default crashes integrated with [`dormand_prince_reference`] (settling too), run once.
fn reference_runs() -> &'static [CrashResult; 2] {
    static RUNS: OnceLock<[CrashResult; 2]> = OnceLock::new();
    RUNS.get_or_init(|| {
        let (system, pulse) = (System::new(&Design), default_pulse());
        let settings = CrashSettings {
            integrator: dormand_prince_reference(),
            settle_integrator: dormand_prince_reference(),
            ..CrashSettings::default()
        };
        [Restraint::locked(), Restraint::paper_controller()]
            .map(|restraint| run_crash(&system, &pulse, &restraint, &settings).unwrap())
    })
}

fn rms_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let sum: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    (sum / a.len() as f64).sqrt()
}

fn max(values: &[f64]) -> f64 {
    values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

fn max_abs_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// v(t) = ∫ (w - a_ref) and s(t) = ∫ v by the trapezoidal rule with step `dt` on [0, end],
/// independently of the reference's own propagation: (final v, min v, max s, max a_ref). The
/// rule smears the drop of a_ref at a plateau's end over one step, an error of up to A dt / 2
/// in v.
fn integrate_reference(
    pulse: &Pulse,
    reference: &ReferenceDeceleration,
    dt: f64,
) -> (f64, f64, f64, f64) {
    let n = (reference.end() / dt).ceil() as usize;
    let h = reference.end() / n as f64;
    let relative = |t: f64| pulse.w(t) - reference.value(t);
    let (mut v, mut s, mut v_min, mut s_max, mut a_max) = (0.0, 0.0, 0.0f64, 0.0f64, 0.0f64);
    let mut f0 = relative(0.0);
    for k in 1..=n {
        let t = k as f64 * h;
        let f1 = relative(t);
        let v_new = v + 0.5 * h * (f0 + f1);
        s += 0.5 * h * (v + v_new);
        v = v_new;
        f0 = f1;
        v_min = v_min.min(v);
        s_max = s_max.max(s);
        a_max = a_max.max(reference.value(t));
    }
    (v, v_min, s_max, a_max)
}

// ---------------------------------------------------------------------------------------------
// Reference deceleration
// ---------------------------------------------------------------------------------------------

/// A constant pulse W0 on [0, T] (Δv = W0 T) exceeds any plateau below W0 from the start, so
/// a_ref = A from t = 0 until the chest stops relative to the vehicle at Δv / A, after the
/// vehicle: the chest travels Δv^2 / (2 A), the vehicle Δv T / 2, and s_avail = their
/// difference gives A = Δv^2 / (2 s_avail + Δv T).
#[test]
fn reference_of_a_constant_pulse_has_the_closed_form() {
    let (w0, duration) = (200.0, 0.1);
    let pulse = Pulse::from_table(vec![0.0, duration], vec![w0, w0]).unwrap();
    let dv = w0 * duration;
    for travel in [0.1, 0.3, 0.6] {
        let settings = ReferenceSettings {
            available_travel: travel,
            stop_by_pulse_end: false,
            ..ReferenceSettings::default()
        };
        let reference = ReferenceDeceleration::optimal(&pulse, &settings).unwrap();
        let a = dv * dv / (2.0 * travel + dv * duration);
        println!(
            "s_avail {travel} m: A = {} m/s^2 (closed form {a}), plateau {:?}, excursion {} m",
            reference.plateau(),
            reference.plateau_intervals(),
            reference.max_excursion()
        );
        assert!((reference.plateau() - a).abs() <= 1e-9 * a);
        assert_eq!(reference.plateau_intervals().len(), 1);
        assert_eq!(reference.plateau_start(), Some(0.0));
        let end = reference.plateau_end().unwrap();
        assert!((end - dv / a).abs() <= 1e-9, "plateau end {end} s");
        assert!((reference.end() - dv / a).abs() <= 1e-9);
        assert!(reference.max_excursion() <= travel);
        assert!((reference.max_excursion() - travel).abs() <= 1e-9 * travel);
        assert_eq!(*reference.relative_velocity().last().unwrap(), 0.0);
        // a_ref is A throughout the plateau and zero after it.
        assert_eq!(reference.value(0.5 * end), reference.plateau());
        assert_eq!(reference.value(end + 1e-6), 0.0);
    }

    // If the chest must stop with the vehicle at T, the only way is to ride down: A = W0.
    let strict = ReferenceSettings {
        stop_by_pulse_end: true,
        ..ReferenceSettings::default()
    };
    let reference = ReferenceDeceleration::optimal(&pulse, &strict).unwrap();
    assert!((reference.plateau() - w0).abs() <= 1e-9 * w0);
    assert!(reference.max_excursion() <= 1e-9);
}

#[test]
fn reference_meets_its_constraints_on_the_default_pulse() {
    let pulse = default_pulse();
    // Travel-limited reading: the crash ends for the occupant when its chest has stopped.
    let travel_limited = ReferenceSettings {
        stop_by_pulse_end: false,
        ..ReferenceSettings::default()
    };
    let reference = ReferenceDeceleration::optimal(&pulse, &travel_limited).unwrap();
    let a = reference.plateau();
    let (start, end) = (
        reference.plateau_start().unwrap(),
        reference.plateau_end().unwrap(),
    );
    let (v_end, v_min, s_max, a_max) = integrate_reference(&pulse, &reference, 1e-6);
    println!(
        "default pulse, s_avail {DEFAULT_AVAILABLE_TRAVEL} m: A = {a:.4} m/s^2 ({:.3} g), \
         plateau {start:.5}-{end:.5} s (pulse ends {} s), max excursion {:.6} m; \
         independent quadrature: v(end) {v_end:.2e} m/s, min v {v_min:.2e} m/s, \
         max s {s_max:.6} m, max a_ref {a_max:.4} m/s^2",
        to_g(a),
        pulse.end(),
        reference.max_excursion()
    );
    assert_eq!(reference.plateau_intervals().len(), 1);
    // The three phases: riding down with the vehicle (a_ref = w < A), the plateau from where w
    // first reaches A, then the chest stops relative to the vehicle.
    assert!((pulse.w(start) - a).abs() <= 1e-9 * a);
    for k in 0..1000 {
        let t = start * k as f64 / 1000.0;
        assert_eq!(reference.value(t), pulse.w(t));
        assert!(pulse.w(t) <= a);
    }
    // Relative velocity 0 at the end (to the quadrature's A dt / 2), never rearward,
    // excursion = s_avail, a_ref <= A.
    assert!(v_end.abs() <= 0.5 * a * 1e-6 * 1.01, "v(end) = {v_end} m/s");
    assert!(v_min >= -1e-9, "the chest moved rearward: v = {v_min} m/s");
    assert!(
        (s_max - DEFAULT_AVAILABLE_TRAVEL).abs() <= 0.01 * DEFAULT_AVAILABLE_TRAVEL,
        "max excursion {s_max} m"
    );
    assert!(a_max <= a);
    assert!(reference.values().iter().all(|&v| v <= a));
    assert!((reference.max_excursion() - DEFAULT_AVAILABLE_TRAVEL).abs() <= 1e-9);
    assert_eq!(*reference.relative_velocity().last().unwrap(), 0.0);
    assert!(reference.excursion().windows(2).all(|s| s[1] >= s[0]));

    // The strict reading: the chest moves with the vehicle again by the end of the pulse.
    let strict = ReferenceDeceleration::optimal(
        &pulse,
        &ReferenceSettings {
            stop_by_pulse_end: true,
            ..ReferenceSettings::default()
        },
    )
    .unwrap();
    let (v_end, _, s_max, _) = integrate_reference(&pulse, &strict, 1e-6);
    println!(
        "stopping by the pulse end: A = {:.4} m/s^2 ({:.3} g), plateau {:?}, max excursion \
         {:.4} m",
        strict.plateau(),
        to_g(strict.plateau()),
        strict.plateau_intervals(),
        s_max
    );
    assert!(strict.plateau() > a);
    assert!(strict.plateau_end().unwrap() <= pulse.end() + 1e-12);
    assert!(v_end.abs() <= 0.5 * strict.plateau() * 1e-6 * 1.01);
    assert!(s_max <= DEFAULT_AVAILABLE_TRAVEL);
}

#[test]
fn reference_rejects_bad_settings() {
    let pulse = default_pulse();
    for (travel, step) in [
        (0.0, 1e-4),
        (f64::NAN, 1e-4),
        (0.3, 0.0),
        (0.3, f64::INFINITY),
    ] {
        let settings = ReferenceSettings {
            available_travel: travel,
            grid_step: step,
            stop_by_pulse_end: false,
        };
        assert!(ReferenceDeceleration::optimal(&pulse, &settings).is_err());
    }
}

// ---------------------------------------------------------------------------------------------
// Restraint laws
// ---------------------------------------------------------------------------------------------

#[test]
fn restraint_laws_clamp_and_stop_integrating_in_saturation() {
    let force_limited = |force| ActuatorLimits {
        force,
        ..ActuatorLimits::NONE
    };
    let controller = Restraint::Controlled {
        gain: 5e5,
        limits: force_limited(4000.0),
    };
    assert_eq!(controller.belt_force(0.002, 9.0, 9.0), 1000.0);
    assert_eq!(controller.belt_force(-0.002, 0.0, 0.0), 0.0);
    assert_eq!(controller.belt_force(0.02, 0.0, 0.0), 4000.0);
    // Conditional anti-windup: frozen only while saturated and pushed further.
    assert_eq!(controller.integrator_rate(0.002, 7.0, 0.0), 7.0);
    assert_eq!(controller.integrator_rate(0.02, 7.0, 0.0), 0.0);
    assert_eq!(controller.integrator_rate(0.02, -7.0, 0.0), -7.0);
    assert_eq!(controller.integrator_rate(-0.001, -7.0, 0.0), 0.0);
    assert_eq!(controller.integrator_rate(-0.001, 7.0, 0.0), 7.0);
    assert_eq!(controller.integrator_state_for(1000.0), 0.002);

    // The force-rate limit clamps xi' to rate / gain: here 1e6 N/s over 5e5 N s/m = 2 m/s^2.
    let rate_limited = Restraint::Controlled {
        gain: 5e5,
        limits: ActuatorLimits {
            force_rate: 1e6,
            ..ActuatorLimits::NONE
        },
    };
    assert_eq!(rate_limited.integrator_rate(0.002, 7.0, 0.0), 2.0);
    assert_eq!(rate_limited.integrator_rate(0.002, -7.0, 0.0), -2.0);
    assert_eq!(rate_limited.integrator_rate(0.002, 1.5, 0.0), 1.5);

    // The stroke's end stop: 0.1 m of reel-in, then a locked spool's reaction, and the
    // integrator frozen while the stop holds and the error asks for more force.
    let stroke_limited = Restraint::Controlled {
        gain: 5e5,
        limits: ActuatorLimits {
            stroke: 0.1,
            ..ActuatorLimits::NONE
        },
    };
    assert_eq!(stroke_limited.belt_force(0.004, -0.099, -1.0), 2000.0);
    let reaction = STOP_STIFFNESS * 0.001 + STOP_DAMPING * 1.0;
    let at_stop = stroke_limited.belt_force(0.004, -0.101, -1.0);
    assert!((at_stop - (2000.0 - reaction)).abs() < 1e-9, "{at_stop}");
    assert_eq!(stroke_limited.belt_force(0.004, -0.2, 0.0), 0.0);
    assert_eq!(stroke_limited.integrator_rate(0.004, 7.0, -0.101), 0.0);
    assert_eq!(stroke_limited.integrator_rate(0.004, -7.0, -0.101), -7.0);

    let locked = Restraint::locked();
    assert_eq!(locked.belt_force(5.0, 0.001, 0.0), 1000.0);
    assert_eq!(locked.belt_force(0.0, 0.001, 2.0), 2000.0);
    assert_eq!(locked.belt_force(0.0, -0.001, 0.0), 0.0);
    assert_eq!(locked.integrator_rate(0.0, 50.0, 0.0), 0.0);
    let limited = Restraint::load_limited(4000.0);
    assert_eq!(limited.belt_force(0.0, 0.01, 0.0), 4000.0);

    for bad in [
        Restraint::Controlled {
            gain: 0.0,
            limits: force_limited(1.0),
        },
        Restraint::Controlled {
            gain: 1.0,
            limits: force_limited(0.0),
        },
        Restraint::controller(ActuatorLimits {
            force_rate: -1.0,
            ..ActuatorLimits::NONE
        }),
        Restraint::controller(ActuatorLimits {
            stroke: f64::NAN,
            ..ActuatorLimits::NONE
        }),
        Restraint::Locked {
            stiffness: -1.0,
            damping: 0.0,
            load_limit: None,
        },
        Restraint::load_limited(0.0),
    ] {
        assert!(bad.validate().is_err(), "{bad:?}");
    }
}

#[test]
fn the_controller_needs_a_reference() {
    let system = System::new(&Design);
    let pulse = default_pulse();
    assert!(matches!(
        ClosedLoop::crash(&system, &pulse, Restraint::paper_controller(), None),
        Err(ClosedLoopError::MissingReference)
    ));
    assert!(ClosedLoop::settling(&system, Restraint::paper_controller()).is_err());
}

// ---------------------------------------------------------------------------------------------
// Whole crashes: energy, forces, plausibility, tracking
// ---------------------------------------------------------------------------------------------

/// With the Dormand-Prince reference (the default Rosenbrock-W integrator at rtol 1e-5, with the
/// accounts as quadratures by Simpson's rule on its steps, closes the balance only to about
/// 2e-6: the check is on the integrator's accuracy, and the energy accounts are about as
/// accurate as the motion).
#[test]
fn energy_balance_holds_over_whole_crashes() {
    let [uncontrolled, controlled] = reference_runs();
    let runs = default_runs();
    for (name, run, default) in [
        ("uncontrolled", uncontrolled, &runs.uncontrolled),
        ("controlled", controlled, &runs.controlled),
    ] {
        let k = run.len() - 1;
        let (t, v) = (run.kinetic_energy(), run.potential_energy());
        println!(
            "{name}: T+V change {:.3} J, W_u {:.3} J, W_w {:.3} J, D {:.3} J; largest residual \
             relative to the energy scale {:.2e} (default integrator {:.2e})",
            t[k] + v[k] - t[0] - v[0],
            run.work_belt()[k],
            run.work_pulse()[k],
            run.dissipated()[k],
            run.energy_balance_error(),
            default.energy_balance_error()
        );
        assert!(run.energy_balance_error() <= 1e-6);
        assert!(default.energy_balance_error() <= 1e-4);
        // The pulse does the work; the belt, contacts and dampers take it.
        assert!(run.work_pulse()[k] > 0.0 && run.dissipated()[k] > 0.0);
    }
}

#[test]
fn belt_and_contact_forces_are_never_negative() {
    let runs = default_runs();
    for run in [&runs.uncontrolled, &runs.controlled] {
        let info = run.info();
        for (i, output) in info.outputs.iter().enumerate() {
            if !output.name.starts_with("F_") {
                continue;
            }
            for k in 0..run.len() {
                let value = run.outputs(k)[i];
                assert!(
                    value >= 0.0,
                    "{} = {value} N at t = {} s ({:?})",
                    output.name,
                    run.times()[k],
                    run.restraint()
                );
            }
        }
        assert!(run.min_force().unwrap().value >= 0.0);
        assert!(run.belt_force().iter().all(|&u| u >= 0.0));
    }
}

#[test]
fn uncontrolled_chest_peak_and_excursion_are_plausible() {
    let run = &default_runs().uncontrolled;
    let peak = to_g(run.chest_peak().unwrap());
    let excursion = run.chest_excursion().unwrap();
    println!(
        "uncontrolled: chest peak {peak:.2} g, a3ms {:.2} g cumulative / {:.2} g single window, \
         forward excursion {excursion:.4} m, belt force peak {:.0} N (CFC 60 {:.0} N)",
        to_g(run.chest_a3ms_cumulative().unwrap()),
        to_g(run.chest_a3ms_single_window().unwrap()),
        max(&run.belt_force()),
        max(&run.belt_force_cfc60().unwrap())
    );
    assert!((25.0..=70.0).contains(&peak), "peak {peak} g");
    assert!((0.05..=0.5).contains(&excursion), "excursion {excursion} m");
}

/// Fails with the spec's defaults: the torso jackknifes over the lap belt (pelvis pitch about
/// -1.3 rad) and both seat contacts unload. c_hip = 50 N m s/rad (the spec's upper bound)
/// keeps the pelvis on the seat.
#[test]
fn uncontrolled_pelvis_stays_on_the_seat() {
    let run = &default_runs().uncontrolled;
    let check = run.seat_check();
    let pitch = (0..run.len()).map(|k| run.q(k)[2]).fold(0.0, f64::min);
    println!("uncontrolled seat check: {check:?}, lowest pelvis pitch {pitch:.3} rad");
    assert!(
        check.on_seat,
        "the seat force F_seat + F_seat_thighs falls to {} N at t = {} s (pelvis rises up to \
         {:.4} m, pelvis pitch down to {pitch:.3} rad)",
        check.min_seat_force, check.time_of_min, check.max_pelvis_rise
    );
}

/// Fails with the spec's defaults by a small margin (about 11 %): short bursts where the belt
/// reverses its slip at the D-ring (beta_dring = 0.2) and the capstan ratio flips.
#[test]
fn controlled_chest_tracks_the_reference() {
    let run = &default_runs().controlled;
    let error = run.tracking_error(TRACKING_START);
    println!(
        "controlled: RMS tracking error after {TRACKING_START} s = {:.2} % of the plateau {:.3} \
         m/s^2; belt force peak {:.0} N",
        100.0 * error,
        run.reference().plateau(),
        max(&run.belt_force())
    );
    assert!(
        error <= 0.10,
        "RMS tracking error {:.4} of the plateau",
        error
    );
}

#[test]
fn control_lowers_peak_and_a3ms_and_keeps_the_chest_off_the_interior() {
    let runs = default_runs();
    let (u, c) = (&runs.uncontrolled, &runs.controlled);
    let criteria = |run: &CrashResult| {
        [
            run.chest_peak().unwrap(),
            run.chest_a3ms_cumulative().unwrap(),
            run.chest_a3ms_single_window().unwrap(),
        ]
    };
    let (cu, cc) = (criteria(u), criteria(c));
    let excursion = c.chest_excursion().unwrap();
    println!(
        "peak {:.2} -> {:.2} g, a3ms cumulative {:.2} -> {:.2} g, single window {:.2} -> {:.2} g; \
         controlled excursion {excursion:.4} m (s_avail {} m)",
        to_g(cu[0]),
        to_g(cc[0]),
        to_g(cu[1]),
        to_g(cc[1]),
        to_g(cu[2]),
        to_g(cc[2]),
        c.reference().available_travel()
    );
    for (a, b) in cu.iter().zip(&cc) {
        assert!(b < a);
    }
    assert!(excursion < c.reference().available_travel());
}

#[test]
fn settling_ends_in_static_equilibrium_on_the_seat() {
    let run = &default_runs().uncontrolled;
    let settling = run.settling();
    let weight = 77.7 * 9.81;
    let y = run.outputs(0);
    let seat = ["F_seat", "F_seat_thighs"].map(|name| {
        y[run
            .info()
            .outputs
            .iter()
            .position(|o| o.name == name)
            .unwrap()]
    });
    println!(
        "settling: {} s dynamic ({:?}; max speed {:.3} at its end), Newton equilibrium {}, \
         residual acceleration {:.2e}, seat forces {seat:?} N (weight {weight:.0} N), belt force \
         {:.2} N",
        settling.duration,
        settling.stats,
        settling.dynamic_max_speed,
        settling.equilibrium,
        settling.residual_acceleration,
        settling.belt_force
    );
    assert!(settling.equilibrium);
    assert!(settling.residual_acceleration <= 1e-6);
    assert_eq!(settling.max_speed, 0.0);
    assert!(seat.iter().all(|&f| f > 0.0));
    assert!((0.8 * weight..=1.2 * weight).contains(&(seat[0] + seat[1])));
    // The crash starts at rest: no chest acceleration before the pulse acts.
    assert!(run.chest_deceleration()[0].abs() <= 1e-6);
    assert_eq!(run.times()[0], 0.0);
}

/// The settling from another start ([`settle_from`]) locks the retractor where that start's
/// webbing is: the settled payout is the start's plus the locked retractor's stretch u / k,
/// and the settled state is a static equilibrium by the model's own forward dynamics (without
/// the contacts' friction, which vanishes at rest). From the spec's state it is [`settle`]'s.
#[test]
fn settling_from_another_start_locks_the_retractor_there() {
    let system = System::new(&Design);
    let info = system.info();
    let settings = CrashSettings::default();
    let payout = info.roles.belt_payout.unwrap();
    let (q0, qd0) = system.initial_state();
    assert_eq!(
        settle_from(&system, &settings, &q0, &qd0).unwrap(),
        settle(&system, &settings).unwrap()
    );
    let mut shifted = q0.clone();
    shifted[payout] += 5e-3;
    for start in [&q0, &shifted] {
        let settled = settle_from(&system, &settings, start, &qd0).unwrap();
        let stretch = settled.belt_force / LOCKED_STIFFNESS;
        println!(
            "start payout {:.4} m: settled payout {:.6} m, belt force {:.3} N",
            start[payout], settled.q[payout], settled.belt_force
        );
        assert!((settled.q[payout] - (start[payout] + stretch)).abs() < 1e-12);
        let mut u = vec![0.0; info.nu()];
        u[info.roles.belt_force.unwrap()] = settled.belt_force;
        let mut qdd = vec![0.0; info.nq()];
        let mut ws = Workspace::new(info);
        let frictionless = without_contact_friction(&system);
        forward_dynamics(
            &frictionless,
            &mut ws,
            0.0,
            &settled.q,
            &settled.qd,
            &u,
            &mut qdd,
        )
        .unwrap();
        let residual = qdd.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
        assert!(residual < 1e-6, "largest acceleration {residual}");
    }
}

// ---------------------------------------------------------------------------------------------
// Integration accuracy and cost
// ---------------------------------------------------------------------------------------------

/// The step-halving study behind the default tolerances: dividing rtol and atol by 8 about
/// halves the steps of ROS34PW2 (error estimate O(h^3)). At each level the chest resultant
/// (every 0.1 ms, unfiltered and after CFC 180) against the Dormand-Prince reference, and its
/// CFC 180 peak and cumulative a3ms. The default must keep the injury criteria, peak and a3ms,
/// within 0.01 g of the reference, and the CFC 180 chest resultant within 0.2 g pointwise and
/// 0.02 g RMS; the finer level closer still. The unfiltered signal is only printed and required
/// to converge: its largest differences are single samples at the belt's slip reversals and the
/// contact switches, where a step boundary moves the kink by a fraction of a millisecond, and
/// they move with the last digit of the equations (0.38 g and 0.72 g for two evaluation orders
/// of the same equations).
#[test]
fn tolerance_study() {
    let (system, pulse) = (System::new(&Design), default_pulse());
    let default = CrashSettings::default();
    let Method::Rosenbrock(rosenbrock) = &default.integrator else {
        panic!("the default integrator is Rosenbrock-W");
    };
    let AbsoluteTolerance::Uniform(atol) = rosenbrock.control.atol else {
        panic!("the default absolute tolerance is uniform");
    };
    for (restraint, reference) in [Restraint::locked(), Restraint::paper_controller()]
        .into_iter()
        .zip(reference_runs())
    {
        let chest = system.info().roles.chest_resultant.unwrap();
        let a_reference = reference.output(chest);
        let filtered_reference = reference.chest_resultant_cfc180().unwrap();
        let criteria = |run: &CrashResult| {
            [
                run.chest_peak().unwrap(),
                run.chest_a3ms_cumulative().unwrap(),
            ]
            .map(to_g)
        };
        let expected = criteria(reference);
        println!(
            "{restraint:?}: Dormand-Prince rtol 1e-7: {} steps, peak {:.4} g, a3ms {:.4} g",
            reference.stats().accepted_steps,
            expected[0],
            expected[1]
        );
        let levels: Vec<[f64; 5]> = [8.0, 1.0, 1.0 / 8.0]
            .iter()
            .map(|&factor| {
                let mut control = rosenbrock.control.clone();
                control.rtol *= factor;
                control.atol = AbsoluteTolerance::Uniform(atol * factor);
                let settings = CrashSettings {
                    integrator: Method::Rosenbrock(Rosenbrock {
                        control,
                        ..rosenbrock.clone()
                    }),
                    ..default.clone()
                };
                let run = run_crash(&system, &pulse, &restraint, &settings).unwrap();
                let a = run.output(chest);
                let [peak, a3ms] = criteria(&run);
                let (largest, rms) = (
                    to_g(max_abs_difference(&a, &a_reference)),
                    to_g(rms_difference(&a, &a_reference)),
                );
                let filtered = run.chest_resultant_cfc180().unwrap();
                let (largest_filtered, rms_filtered) = (
                    to_g(max_abs_difference(&filtered, &filtered_reference)),
                    to_g(rms_difference(&filtered, &filtered_reference)),
                );
                println!(
                    "  Rosenbrock rtol {:.2e}: {} steps ({} rejected, {} Jacobians), peak {peak:.4} \
                     g, a3ms {a3ms:.4} g, a_chest vs reference: max {largest:.2e} g, RMS \
                     {rms:.2e} g, after CFC 180 max {largest_filtered:.2e} g, RMS \
                     {rms_filtered:.2e} g; energy error {:.1e}",
                    rosenbrock.control.rtol * factor,
                    run.stats().accepted_steps,
                    run.stats().rejected_steps,
                    run.stats().jacobian_evaluations,
                    run.energy_balance_error()
                );
                [
                    largest,
                    largest_filtered,
                    rms_filtered,
                    (peak - expected[0]).abs(),
                    (a3ms - expected[1]).abs(),
                ]
            })
            .collect();
        let (default_level, fine) = (levels[1], levels[2]);
        assert!(
            default_level[1] < 0.2 && default_level[2] < 0.02,
            "{default_level:?}"
        );
        assert!(
            default_level[3] < 0.01 && default_level[4] < 0.01,
            "{default_level:?}"
        );
        assert!(
            (0..3).all(|k| fine[k] < default_level[k]),
            "{fine:?} against {default_level:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Errors, files, allocation
// ---------------------------------------------------------------------------------------------

#[test]
fn a_diverging_run_is_an_error_with_time_and_state() {
    // A 100 g rearward pulse for 0.3 s throws the occupant through the seat back.
    let system = System::new(&Design);
    let pulse = Pulse::from_table(vec![0.0, 0.3], vec![-1000.0, -1000.0]).unwrap();
    let error = run_crash(
        &system,
        &pulse,
        &Restraint::locked(),
        &CrashSettings::default(),
    )
    .unwrap_err();
    println!("{error}");
    let ClosedLoopError::Diverged { t, reason, state } = &error else {
        panic!("expected a divergence, got {error}");
    };
    assert!(*t > 0.0 && *t <= 0.3);
    assert!(reason.contains("moved"));
    assert!(state.get("q9 (knee)").is_some() && state.get("xi").is_some());
    assert!(error.to_string().contains("t = "));
}

#[test]
fn crash_csv_has_units_and_is_written_whole() {
    let run = &default_runs().uncontrolled;
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("closed-loop-tests");
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    let path = dir.join("crash.csv");
    run.write_csv(&path).unwrap();
    let text = fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for column in [
        "t [s]",
        "x_pelvis [m]",
        "d_pitch_pelvis [rad/s]",
        "dd_belt_payout [m/s^2]",
        "a_chest [m/s^2]",
        "F_retractor [N]",
        "u [N]",
        "w [m/s^2]",
        "a_ref [m/s^2]",
        "xi [m/s]",
        "W_u [J]",
        "W_w [J]",
        "D [J]",
        "energy_residual [J]",
    ] {
        assert!(header.contains(&column), "no column {column}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), run.len());
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let t = header.iter().position(|&h| h == "t [s]").unwrap();
    let a = header.iter().position(|&h| h == "a_chest [m/s^2]").unwrap();
    assert_eq!(rows[100][t], run.times()[100]);
    assert_eq!(rows[700][a], run.outputs(700)[0]);
    let leftovers: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "crash.csv")
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    assert!(run.write_csv(dir.join("missing").join("x.csv")).is_err());
}

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Counts the allocations of the current thread, so that parallel tests do not disturb it.
struct Counting;

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { SystemAllocator.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { SystemAllocator.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { SystemAllocator.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

#[test]
fn the_right_hand_side_does_not_allocate() {
    let system = System::new(&Design);
    let pulse = default_pulse();
    let reference = ReferenceDeceleration::optimal(&pulse, &ReferenceSettings::default()).unwrap();
    for restraint in [Restraint::locked(), Restraint::paper_controller()] {
        let mut ode = ClosedLoop::crash(&system, &pulse, restraint, Some(&reference))
            .unwrap()
            .with_drag(1.0)
            .unwrap();
        let (q, qd) = system.initial_state();
        let x = ode.initial_state(&q, &qd, 0.001).unwrap();
        let mut dxdt = vec![0.0; ode.dimension()];
        let before = ALLOCATIONS.with(Cell::get);
        for k in 0..200 {
            ode.rhs(k as f64 * 1e-3, &x, &mut dxdt).unwrap();
        }
        assert_eq!(ALLOCATIONS.with(Cell::get) - before, 0, "{restraint:?}");
        assert!(dxdt.iter().all(|v| v.is_finite()));
    }
}
