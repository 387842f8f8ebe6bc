//! Crash records as labs deliver them, through the crash: padding with zeros before and after
//! changes no criterion (the integrator's step is bounded by the pulse's rows), the usual faults
//! of a record (a wrong sign, a zero offset, noise, milliseconds, a rebound after the crash)
//! have their documented outcome, the crash window is where the vehicle decelerates, the
//! controller stops pulling after it, and implausible results are flagged.
//!
//! Run with `cargo test -p occupant-analysis --release --test records -- --nocapture` to see
//! the figures each test prints.

use std::path::Path;

use occupant_analysis::crash::{
    along_delta_v, check_validity, condition, run_crash, to_g, CrashError, CrashResult,
    CrashSettings, OffsetRemoval, Pulse, PulseFilter, PulseSign, RecordOptions, Restraint,
    ValidityLimits, STANDARD_GRAVITY, TURN_LIMIT,
};
use occupant_generated::design::Design;
use occupant_runtime::System;

/// The criteria of a run: CFC 180 chest peak and a3ms (g), chest excursion (m), CFC 60 belt
/// peak (N).
#[derive(Debug, Clone, Copy)]
struct Criteria {
    peak: f64,
    a3ms: f64,
    excursion: f64,
    belt: f64,
}

fn criteria(run: &CrashResult) -> Criteria {
    Criteria {
        peak: to_g(run.chest_peak().unwrap()),
        a3ms: to_g(run.chest_a3ms_cumulative().unwrap()),
        excursion: run.chest_excursion().unwrap(),
        belt: run
            .belt_force_cfc60()
            .unwrap()
            .into_iter()
            .fold(0.0, f64::max),
    }
}

/// Asserts two runs' criteria agree within `g` (g), `m` (m) and `n` (N).
fn assert_close(label: &str, a: Criteria, b: Criteria, g: f64, m: f64, n: f64) {
    println!("{label}: {a:?} against {b:?}");
    assert!((a.peak - b.peak).abs() <= g, "{label}: peak {a:?} {b:?}");
    assert!((a.a3ms - b.a3ms).abs() <= g, "{label}: a3ms {a:?} {b:?}");
    assert!(
        (a.excursion - b.excursion).abs() <= m,
        "{label}: excursion {a:?} {b:?}"
    );
    assert!((a.belt - b.belt).abs() <= n, "{label}: belt {a:?} {b:?}");
}

fn bundled() -> Pulse {
    Pulse::bundled_default().unwrap()
}

/// The bundled pulse's rows resampled every `dt` (s) from `start` to `end` (s), zero outside
/// its support: a record of the same crash with other padding.
fn resampled(dt: f64, start: f64, end: f64) -> (Vec<f64>, Vec<f64>) {
    let pulse = bundled();
    let n = ((end - start) / dt).round() as usize;
    let times: Vec<f64> = (0..=n).map(|k| start + k as f64 * dt).collect();
    let values = times.iter().map(|&t| pulse.w(t)).collect();
    (times, values)
}

/// The crash of the design model under `pulse`, run to 300 ms (a pulse that ends earlier with
/// the rest as the settings' margin: the criteria then cover the same time, the excursion's
/// largest value after the pulse's end among them).
fn crash(pulse: &Pulse, restraint: Restraint) -> CrashResult {
    run_crash(
        &System::new(&Design),
        pulse,
        &restraint,
        &CrashSettings {
            margin: (RUN_END - pulse.end()).max(0.0),
            ..CrashSettings::default()
        },
    )
    .unwrap_or_else(|e| panic!("{restraint:?}: {e}"))
}

/// The end of every run here (s).
const RUN_END: f64 = 0.3;

fn conditioned(times: Vec<f64>, values: Vec<f64>, options: &RecordOptions) -> Pulse {
    condition(&Pulse::from_table(times, values).unwrap(), options)
        .unwrap()
        .0
}

#[test]
fn padding_with_zeros_changes_no_criterion() {
    // The bundled crash at 10 kHz in its own 140 ms, and inside a 320 ms record from -20 ms
    // (pre-trigger zeros) to 300 ms (zeros after the crash): before the step bound the
    // integrator stepped from rest over the whole padded pulse (0.0 g).
    let options = RecordOptions {
        filter: PulseFilter::None,
        ..RecordOptions::default()
    };
    let (t, w) = resampled(1e-4, 0.0, 0.14);
    let own = conditioned(t, w, &options);
    let (t, w) = resampled(1e-4, -0.02, 0.30);
    let padded = conditioned(t, w, &options);
    let (t, w) = resampled(1e-4, 0.0, 0.30);
    let after = conditioned(t, w, &options);
    // The locked retractor: the same criteria to the integrator's accuracy (README,
    // "Accuracy": 2e-3 g). The controller: its window ends where the CFC 60 pulse returns to
    // zero, which the filter spreads from the last row (140.0 ms) to 141.4 ms when zeros
    // follow; a_ref's ride-down ends there too, so its plateau and the criteria move by up to
    // 0.3 g (the documented bound, README "Measured records").
    for (restraint, g, m, n) in [
        (Restraint::locked(), 5e-3, 1e-4, 5.0),
        (Restraint::paper_controller(), 0.3, 0.01, 250.0),
    ] {
        let reference = criteria(&crash(&own, restraint));
        assert!(reference.peak > 10.0, "{reference:?}");
        for (label, pulse) in [("padded both sides", &padded), ("padded after", &after)] {
            let run = crash(pulse, restraint);
            assert_close(
                &format!("{restraint:?}, {label}"),
                criteria(&run),
                reference,
                g,
                m,
                n,
            );
        }
    }
}

#[test]
fn a_half_sine_inside_a_long_record_is_the_half_sine() {
    // 15.6 m/s over 100 ms as a 10 kHz table in a 300 ms file, against the analytic shape.
    let shape = Pulse::half_sine_with_delta_v(15.6, 0.1).unwrap();
    let times: Vec<f64> = (0..=3000).map(|k| k as f64 * 1e-4).collect();
    let values = times.iter().map(|&t| shape.w(t)).collect();
    let record = Pulse::from_table(times, values).unwrap();
    let (a, b) = (
        criteria(&crash(&record, Restraint::locked())),
        criteria(&crash(&shape, Restraint::locked())),
    );
    assert!(a.peak > 20.0, "{a:?}");
    assert_close("half-sine in a 300 ms record", a, b, 0.02, 1e-3, 20.0);
}

#[test]
fn a_wrong_sign_is_refused_with_how_to_flip_it_and_the_flip_is_exact() {
    let pulse = bundled();
    let (times, values) = pulse.table().unwrap();
    let negated = Pulse::from_table(times.to_vec(), values.iter().map(|w| -w).collect()).unwrap();
    let error = condition(&negated, &RecordOptions::default()).unwrap_err();
    assert!(
        matches!(error, CrashError::VehicleSpeedsUp { delta_v, flipped: false, .. } if (delta_v + 15.0).abs() < 0.01),
        "{error:?}"
    );
    let message = error.to_string();
    assert!(message.contains("--pulse-sign flip"), "{message}");
    let flip = RecordOptions {
        sign: PulseSign::Flipped,
        ..RecordOptions::default()
    };
    let (flipped, report) = condition(&negated, &flip).unwrap();
    let (original, _) = condition(&pulse, &RecordOptions::default()).unwrap();
    assert_eq!(flipped.table(), original.table());
    assert!(report.unwrap().flipped);
    // Flipping a record that is right already is refused too, saying so.
    let error = condition(&pulse, &flip).unwrap_err().to_string();
    assert!(error.contains("negated"), "{error}");
}

#[test]
fn a_pre_trigger_offset_is_removed_and_reported() {
    // The bundled crash at 10 kHz from -20 ms with a 1 g offset on every row.
    let (times, clean) = resampled(1e-4, -0.02, 0.30);
    let offset: Vec<f64> = clean.iter().map(|w| w + STANDARD_GRAVITY).collect();
    let (pulse, report) = condition(
        &Pulse::from_table(times.clone(), offset.clone()).unwrap(),
        &RecordOptions::default(),
    )
    .unwrap();
    let report = report.unwrap();
    assert_eq!(report.pre_trigger_samples, 200);
    assert!((report.offset_removed - STANDARD_GRAVITY).abs() < 1e-9);
    // 1 g over 320 ms is 3.1 m/s of delta-v: gone.
    assert!((report.delta_v_as_read - 15.0 - 0.32 * STANDARD_GRAVITY).abs() < 0.01);
    assert!((pulse.delta_v() - 15.0).abs() < 0.01, "{report:?}");
    let clean = conditioned(times.clone(), clean, &RecordOptions::default());
    assert_close(
        "offset removed",
        criteria(&crash(&pulse, Restraint::locked())),
        criteria(&crash(&clean, Restraint::locked())),
        1e-3,
        1e-5,
        1.0,
    );
    // Kept, it is reported, the window never ends and the run is flagged.
    let keep = RecordOptions {
        offset: OffsetRemoval::Keep,
        ..RecordOptions::default()
    };
    let (kept, report) = condition(&Pulse::from_table(times, offset).unwrap(), &keep).unwrap();
    assert_eq!(report.unwrap().offset_removed, 0.0);
    let run = crash(&kept, Restraint::locked());
    assert!(!run.window().ended);
    let validity = check_validity(&run, &ValidityLimits::default());
    assert!(
        validity
            .flags
            .iter()
            .any(|f| f.quantity == "vehicle deceleration"),
        "{validity:?}"
    );
}

#[test]
fn noise_and_a_rebound_leave_the_crash_as_it_was() {
    // The bundled crash from -20 to 300 ms at 10 kHz with the lab's noise (white, 1 g RMS,
    // seeded) and a rebound ringing after it: CFC 60 takes the noise out of the occupant's
    // input, the window ends with the crash, and the controller is released there.
    let (times, clean) = resampled(1e-4, -0.02, 0.30);
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let noisy: Vec<f64> = times
        .iter()
        .zip(&clean)
        .map(|(&t, w)| {
            let rebound = if t > 0.14 {
                -30.0 * (150.0 * (t - 0.14)).sin() * (-(t - 0.14) / 0.03).exp()
            } else {
                0.0
            };
            w + rebound + STANDARD_GRAVITY * 12f64.sqrt() * uniform()
        })
        .collect();
    let options = RecordOptions::default();
    let noisy = conditioned(times.clone(), noisy, &options);
    let clean = conditioned(times, clean, &options);
    let window = crash(&clean, Restraint::locked()).window();
    assert!((window.end - 0.14).abs() < 2e-3, "{window:?}");
    for restraint in [Restraint::locked(), Restraint::paper_controller()] {
        let (a, b) = (crash(&noisy, restraint), crash(&clean, restraint));
        assert!((a.window().end - 0.14).abs() < 3e-3, "{:?}", a.window());
        if restraint.is_controlled() {
            let release = a.release().expect("released after the crash");
            assert!(release >= a.window().end && release < a.window().end + 2e-4);
            // After the release the command is zero.
            let k = a.times().iter().position(|&t| t > release).unwrap();
            assert!(a.command()[k..].iter().all(|&c| c == 0.0));
        }
        // The rebound lobe pushes the occupant back: the excursion is the one criterion it
        // moves by more than the noise does.
        assert_close(
            &format!("{restraint:?}, noise and rebound"),
            criteria(&a),
            criteria(&b),
            1.5,
            0.02,
            300.0,
        );
        // Nothing is flagged inside the crash window; run on to 300 ms, the rebound folds the
        // occupant beyond its declared ranges (flagged after the window, as on the measured
        // record).
        let flags = check_validity(&a, &ValidityLimits::default()).flags;
        assert!(flags.iter().all(|f| f.after_window), "{flags:?}");
    }
}

#[test]
fn milliseconds_and_g_in_the_header_are_converted() {
    let seconds = Pulse::parse_csv(
        "t [s],a [m/s^2]\n0,0\n0.01,98.0665\n0.02,0\n",
        Path::new("s"),
    )
    .unwrap();
    let millis =
        Pulse::parse_csv("time [ms],decel [g]\n0,0\n10,10\n20,0\n", Path::new("ms")).unwrap();
    let (ts, ws) = seconds.table().unwrap();
    let (tm, wm) = millis.table().unwrap();
    for (a, b) in ts.iter().zip(tm).chain(ws.iter().zip(wm)) {
        assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{a} {b}");
    }
    let error = Pulse::parse_csv("t_s,accel_mps2\n0,0\n", Path::new("lab.csv"))
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("lab.csv, line 1") && error.contains("t [s],a [m/s^2]"),
        "{error}"
    );
}

#[test]
fn the_default_crash_is_valid_and_tight_bounds_flag_it_at_the_first_sample_beyond() {
    // The crash as `crash` runs it: to the pulse's end.
    let run = run_crash(
        &System::new(&Design),
        &bundled(),
        &Restraint::paper_controller(),
        &CrashSettings::default(),
    )
    .unwrap();
    let validity = check_validity(&run, &ValidityLimits::default());
    assert!(validity.is_valid(), "{validity:?}");
    let bound = 10.0;
    let limits = ValidityLimits {
        chest_acceleration: bound * STANDARD_GRAVITY,
        ..ValidityLimits::default()
    };
    let flags = check_validity(&run, &limits).flags;
    let flag = flags
        .iter()
        .find(|f| f.quantity.starts_with("chest resultant"))
        .expect("flagged");
    // The first sample above 10 g, found here independently.
    let resultant = run.chest_resultant_cfc180().unwrap();
    let k = resultant
        .iter()
        .position(|a| to_g(*a) > bound)
        .expect("the crash passes 10 g");
    assert_eq!(flag.time, run.times()[k]);
    assert!(flag.value > bound && flag.to_string().contains("chest resultant"));
    // Its extreme is the run's peak.
    let peak = resultant.iter().copied().fold(0.0, f64::max);
    assert_eq!(flag.extreme, to_g(peak));
    assert!(!flag.after_window);
}

/// A two-axis record along its delta-v: two axes of one half-sine give its angle exactly, the
/// pulse along it is the half-sine's magnitude, and nothing is left across it; a lateral axis
/// that comes later turns the direction, which the velocity change across it shows (its
/// closed form: the lateral half-sine's delta-v reached while the forward one is done).
#[test]
fn a_two_axis_record_is_its_delta_v_direction() {
    let dt = 1e-4;
    let times: Vec<f64> = (0..=1500).map(|k| k as f64 * dt - 0.01).collect();
    let half_sine = |t: f64, start: f64, dv: f64, len: f64| {
        if t > start && t < start + len {
            dv * std::f64::consts::PI / (2.0 * len)
                * (std::f64::consts::PI * (t - start) / len).sin()
        } else {
            0.0
        }
    };
    let a = 20f64.to_radians();
    let forward: Vec<f64> = times
        .iter()
        .map(|&t| half_sine(t, 0.0, 15.0, 0.1) * a.cos())
        .collect();
    let lateral: Vec<f64> = times
        .iter()
        .map(|&t| half_sine(t, 0.0, 15.0, 0.1) * a.sin())
        .collect();
    let two = along_delta_v(&times, &forward, &lateral, OffsetRemoval::PreTrigger).unwrap();
    assert!((two.angle - a).abs() < 1e-12, "{}", two.angle);
    assert!(two.delta_v_across < 1e-12, "{}", two.delta_v_across);
    assert!(two.validity.is_valid(), "{:?}", two.validity);
    let (_, along) = two.record.table().unwrap();
    for (k, &t) in times.iter().enumerate() {
        assert!((along[k] - half_sine(t, 0.0, 15.0, 0.1)).abs() < 1e-9);
    }
    // Forward 10 m/s over 0-60 ms, lateral 5 m/s over 60-120 ms: the direction is atan2(5, 10);
    // across it, the forward delta-v alone at 60 ms: 10 sin(angle).
    let forward: Vec<f64> = times
        .iter()
        .map(|&t| half_sine(t, 0.0, 10.0, 0.06))
        .collect();
    let lateral: Vec<f64> = times
        .iter()
        .map(|&t| half_sine(t, 0.06, 5.0, 0.06))
        .collect();
    let two = along_delta_v(&times, &forward, &lateral, OffsetRemoval::PreTrigger).unwrap();
    let expected = 5f64.atan2(10.0);
    println!(
        "turning record: angle {:.3} deg, across {:.4} m/s",
        two.angle.to_degrees(),
        two.delta_v_across
    );
    assert!((two.angle - expected).abs() < 1e-6, "{}", two.angle);
    assert!(
        (two.delta_v_across - 10.0 * expected.sin()).abs() < 1e-3,
        "{}",
        two.delta_v_across
    );
    // 4.47 m/s across of 11.18 m/s is past TURN_LIMIT (a quarter): flagged from where the
    // across velocity change first passes 2.80 m/s, during the forward half-sine, to its
    // extreme at 60 ms.
    let flag = &two.validity.flags[..];
    assert_eq!(flag.len(), 1, "{flag:?}");
    let bound = TURN_LIMIT * 125f64.sqrt();
    assert!((flag[0].bound.abs() - bound).abs() < 1e-5, "{flag:?}");
    assert!(flag[0].time > 0.0 && flag[0].time < 0.06, "{flag:?}");
    assert!((flag[0].extreme_time - 0.06).abs() < 2e-4, "{flag:?}");
}
