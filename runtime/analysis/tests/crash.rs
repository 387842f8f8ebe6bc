//! The crash module against closed forms: CFC filter gains inside the SAE J211 corridor and
//! equal to the bilinear Butterworth response, zero phase; a3ms of signals with known answers;
//! analytic pulse integrals; the default pulse file's numbers; the pulse loader's rejections.

use std::f64::consts::PI;
use std::fs;
use std::path::PathBuf;

use occupant_analysis::crash::{
    a3ms_cumulative, a3ms_single_window, cfc_filter, cumulative_level, forward_excursion, from_g,
    peak, single_window_level, to_g, CfcFilter, ChannelFrequencyClass, CrashError, Pulse,
    PulseFileProblem, SeriesProblem, A3MS_WINDOW, MAX_PULSE_DURATION, MAX_PULSE_SAMPLES,
    MIN_PULSE_DURATION, STANDARD_GRAVITY,
};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// Writes `text` to `name` in a fresh directory for `test` and returns the file's path.
fn scratch_file(test: &str, name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("crash-tests")
        .join(test);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    path
}

fn default_pulse_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../model-spec/pulses/frontal_15ms.csv")
}

/// Times `t0 + k dt` for k in 0..n.
fn grid(t0: f64, dt: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| t0 + k as f64 * dt).collect()
}

/// Composite Simpson integral of `f` over [a, b] with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n)
        .map(|k| f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(a) + f(b) + inner) * h / 3.0
}

fn assert_close(actual: f64, expected: f64, tolerance: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: got {actual}, expected {expected} within {tolerance}"
    );
}

// ---------------------------------------------------------------------------------------------
// CFC filter
// ---------------------------------------------------------------------------------------------

const FS: f64 = 10_000.0;
const DT: f64 = 1.0 / FS;

/// Gain (dB) and phase (rad) of the filtered steady sine sin(2 pi f t), by a least-squares fit
/// of a sin + b cos over the middle half of a 1 s record (start and end transients excluded).
fn sine_response(class: ChannelFrequencyClass, f: f64) -> (f64, f64) {
    let n = FS as usize;
    let t = grid(0.0, DT, n);
    let x: Vec<f64> = t.iter().map(|&t| (2.0 * PI * f * t).sin()).collect();
    let y = cfc_filter(class, &t, &x).unwrap();
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in n / 4..3 * n / 4 {
        let (s, c) = (2.0 * PI * f * t[k]).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += y[k] * s;
        yc += y[k] * c;
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    (20.0 * a.hypot(b).log10(), b.atan2(a))
}

/// The closed-form gain (dB) of the two passes: the bilinear transform of a 2-pole Butterworth
/// prewarped to 2.0775 CFC, squared: 1 / (1 + (tan(pi f T) / tan(pi 2.0775 CFC T))^4).
fn closed_form_gain_db(class: ChannelFrequencyClass, f: f64) -> f64 {
    let fd = 2.0775 * f64::from(class.number());
    let r = (PI * f * DT).tan() / (PI * fd * DT).tan();
    -20.0 * (1.0 + r.powi(4)).log10()
}

/// The SAE J211-1 magnitude corridor (lower, upper) in dB at `f` Hz.
///
/// Source: SAE J211-1 (MAR95 and later), Figure 1 and Table 1, "channel frequency class"
/// response corridors, reproduced in ISO 6487. The class table (F_H, F_N, N):
///   CFC 60: 60 Hz, 100 Hz, -30 dB;  CFC 180: 180 Hz, 300 Hz, -30 dB;
///   CFC 600: 600 Hz, 1000 Hz, -40 dB;  CFC 1000: 1000 Hz, 1650 Hz, -40 dB.
/// The -3 dB frequencies 100/300/1000/1650 Hz and the stop-band levels -30/-30/-40/-40 dB are
/// confirmed by a public vendor page (Weisang FlexPro, "CFC Filter Analysis Object"); the
/// corridor's break points and slopes below are from the standard's figure as we know it
/// (the standard's own text could not be retrieved here, so treat them as recalled):
///   - pass band, F_L = 0.1 Hz to F_H: +0.5 / -1 dB (the -1 dB is the figure's point at F_H;
///     the figure's band "a" is +-0.5 dB, which our filter also meets below F_H),
///   - from F_H to F_N: upper +0.5 dB, lower falling linearly in log f to -4 dB at F_N,
///   - above F_N: upper falling at -9 dB/octave down to the stop-band level N, lower falling at
///     -24 dB/octave (the figure ends the lower limit at some high frequency; the test
///     frequencies here stay at or below fs/5, where the line is still checked).
fn j211_corridor(class: ChannelFrequencyClass, f: f64) -> (f64, f64) {
    let (f_h, f_n, stop) = match class {
        ChannelFrequencyClass::Cfc60 => (60.0, 100.0, -30.0),
        ChannelFrequencyClass::Cfc180 => (180.0, 300.0, -30.0),
        ChannelFrequencyClass::Cfc600 => (600.0, 1000.0, -40.0),
        ChannelFrequencyClass::Cfc1000 => (1000.0, 1650.0, -40.0),
    };
    let octaves_above_n = (f / f_n).log2();
    let upper = if f <= f_n {
        0.5
    } else {
        (0.5 - 9.0 * octaves_above_n).max(stop)
    };
    let lower = if f <= f_h {
        -1.0
    } else if f <= f_n {
        -1.0 - 3.0 * (f / f_h).ln() / (f_n / f_h).ln()
    } else {
        -4.0 - 24.0 * octaves_above_n
    };
    (lower, upper)
}

#[test]
fn cfc60_and_cfc180_gains_lie_in_the_j211_corridor_and_match_the_closed_form() {
    let cases = [
        (
            ChannelFrequencyClass::Cfc60,
            &[10.0, 30.0, 50.0, 60.0, 80.0, 100.0, 200.0, 300.0, 1000.0][..],
        ),
        (
            ChannelFrequencyClass::Cfc180,
            &[
                10.0, 50.0, 100.0, 180.0, 250.0, 300.0, 600.0, 1000.0, 2000.0,
            ][..],
        ),
    ];
    for (class, frequencies) in cases {
        for &f in frequencies {
            let (gain, _) = sine_response(class, f);
            let (lower, upper) = j211_corridor(class, f);
            assert!(
                lower <= gain && gain <= upper,
                "CFC {} at {f} Hz: gain {gain:.3} dB outside the corridor [{lower:.2}, {upper:.2}] dB",
                class.number()
            );
            let expected = closed_form_gain_db(class, f);
            assert_close(
                gain,
                expected,
                0.01,
                &format!("CFC {} gain (dB) at {f} Hz", class.number()),
            );
        }
    }
}

#[test]
fn the_minus_3_db_point_is_near_five_thirds_of_the_class() {
    for (class, f_n) in [
        (ChannelFrequencyClass::Cfc60, 100.0),
        (ChannelFrequencyClass::Cfc180, 300.0),
    ] {
        assert!((f_n / f64::from(class.number()) - 5.0 / 3.0).abs() < 1e-12);
        let (gain, _) = sine_response(class, f_n);
        assert_close(
            gain,
            -3.0,
            0.1,
            &format!("CFC {} gain at {f_n} Hz", class.number()),
        );
    }
}

#[test]
fn the_filter_is_zero_phase() {
    for (class, f) in [
        (ChannelFrequencyClass::Cfc60, 20.0),
        (ChannelFrequencyClass::Cfc60, 80.0),
        (ChannelFrequencyClass::Cfc180, 250.0),
    ] {
        let (_, phase) = sine_response(class, f);
        assert!(
            phase.abs() < 1e-6,
            "CFC {} at {f} Hz: phase {phase} rad",
            class.number()
        );
    }
    // A symmetric bump keeps its peak sample and stays symmetric (a single causal pass would
    // delay it by about 2 ms = 20 samples).
    let t = grid(0.0, DT, 1001);
    let x: Vec<f64> = t
        .iter()
        .map(|&t| (-0.5 * ((t - 0.05) / 0.004_f64).powi(2)).exp())
        .collect();
    let y = cfc_filter(ChannelFrequencyClass::Cfc60, &t, &x).unwrap();
    let argmax = |v: &[f64]| (0..v.len()).max_by(|&i, &j| v[i].total_cmp(&v[j])).unwrap();
    assert_eq!(argmax(&x), 500);
    assert_eq!(argmax(&y), 500);
    assert!(y[500] < x[500], "the bump is attenuated a little");
    for k in 1..500 {
        assert_close(
            y[500 + k],
            y[500 - k],
            1e-9,
            "symmetry of the filtered bump",
        );
    }
}

#[test]
fn a_constant_passes_unchanged() {
    let filter = CfcFilter::new(ChannelFrequencyClass::Cfc180, DT).unwrap();
    for y in filter.apply(&[3.7; 50]).unwrap() {
        assert_close(y, 3.7, 1e-12, "filtered constant");
    }
}

#[test]
fn the_coefficients_follow_the_j211_formulas() {
    let dt = 1e-4;
    let filter = CfcFilter::new(ChannelFrequencyClass::Cfc60, dt).unwrap();
    let wd = 2.0 * PI * 60.0 * 2.0775;
    let wa = (wd * dt / 2.0).tan();
    let s2 = 2f64.sqrt();
    let den = 1.0 + s2 * wa + wa * wa;
    let c = filter.coefficients();
    assert_close(c.a0, wa * wa / den, 1e-15, "a0");
    assert_close(c.a1, 2.0 * c.a0, 1e-15, "a1");
    assert_close(c.a2, c.a0, 1e-15, "a2");
    assert_close(c.b1, -2.0 * (wa * wa - 1.0) / den, 1e-14, "b1");
    assert_close(c.b2, (-1.0 + s2 * wa - wa * wa) / den, 1e-14, "b2");
}

#[test]
fn bad_filter_inputs_are_errors() {
    let class = ChannelFrequencyClass::Cfc60;
    // Non-uniform sampling: the fourth step is 1.5 times the others.
    let mut t = grid(0.0, 1e-4, 10);
    for ti in &mut t[4..] {
        *ti += 0.5e-4;
    }
    let x = vec![0.0; 10];
    match cfc_filter(class, &t, &x) {
        Err(CrashError::Series {
            problem: SeriesProblem::NonUniformStep { index: 4, .. },
            ..
        }) => {}
        other => panic!("non-uniform sampling: {other:?}"),
    }
    // Too few samples.
    match cfc_filter(class, &[0.0, 1e-4], &[1.0, 2.0]) {
        Err(CrashError::Series {
            problem:
                SeriesProblem::TooFewSamples {
                    found: 2,
                    needed: 3,
                },
            ..
        }) => {}
        other => panic!("two samples: {other:?}"),
    }
    // Non-increasing times, mismatched lengths, NaN.
    assert!(matches!(
        cfc_filter(class, &[0.0, 1e-4, 1e-4], &[0.0; 3]),
        Err(CrashError::Series {
            problem: SeriesProblem::NonIncreasingTime { index: 2, .. },
            ..
        })
    ));
    assert!(matches!(
        cfc_filter(class, &[0.0, 1e-4, 2e-4], &[0.0; 4]),
        Err(CrashError::Series {
            problem: SeriesProblem::LengthMismatch { .. },
            ..
        })
    ));
    let error = CfcFilter::new(class, 1e-4)
        .unwrap()
        .apply(&[0.0, f64::NAN, 0.0])
        .unwrap_err();
    assert!(
        error.to_string().contains("value sample 1 is NaN"),
        "{error}"
    );
    // A sample rate at which tan(wd T / 2) is undefined: CFC 1000 at 1 kHz.
    let error = CfcFilter::new(ChannelFrequencyClass::Cfc1000, 1e-3).unwrap_err();
    assert!(
        matches!(error, CrashError::SampleRateTooLow { cfc: 1000, .. }),
        "{error:?}"
    );
    assert!(CfcFilter::new(class, 0.0).is_err());
    assert!(CfcFilter::new(class, f64::NAN).is_err());
    // Only the four classes exist.
    assert_eq!(
        ChannelFrequencyClass::from_number(180).unwrap(),
        ChannelFrequencyClass::Cfc180
    );
    assert!(ChannelFrequencyClass::from_number(100).is_err());
}

// ---------------------------------------------------------------------------------------------
// Injury criteria
// ---------------------------------------------------------------------------------------------

const STEP: f64 = 1e-4;

/// Samples `STEP` apart from -10 ms to 30 ms of `level(k)` for sample index k (k = 100 at t = 0).
fn sampled(level: impl Fn(usize) -> f64) -> (Vec<f64>, Vec<f64>) {
    let t = grid(-0.01, STEP, 401);
    let v = (0..t.len()).map(level).collect();
    (t, v)
}

/// Index of time `t_ms` (ms) on the grid of [`sampled`].
fn at_ms(t_ms: f64) -> usize {
    (100.0 + t_ms * 10.0).round() as usize
}

#[test]
fn a_50_g_rectangle_for_5_ms_gives_50_g_in_both_forms() {
    let (t, v) = sampled(|k| {
        if (at_ms(0.0)..=at_ms(5.0)).contains(&k) {
            from_g(50.0)
        } else {
            0.0
        }
    });
    assert_close(
        to_g(a3ms_cumulative(&t, &v).unwrap()),
        50.0,
        1e-9,
        "cumulative",
    );
    assert_close(
        to_g(a3ms_single_window(&t, &v).unwrap()),
        50.0,
        1e-9,
        "single window",
    );
}

#[test]
fn triangles_give_the_closed_form_in_both_forms() {
    // Apex P at 5 ms, rise r and fall f: the level held for 3 ms is P (1 - 3 ms / (r + f)),
    // the same contiguous or cumulative, as each level set of a triangle is one interval.
    let p = from_g(60.0);
    for (rise_ms, fall_ms) in [(10.0, 10.0), (4.0, 12.0)] {
        let apex = at_ms(5.0) as f64;
        let (t, v) = sampled(|k| {
            let k = k as f64;
            let u = if k <= apex {
                1.0 - (apex - k) / (rise_ms * 10.0)
            } else {
                1.0 - (k - apex) / (fall_ms * 10.0)
            };
            p * u.max(0.0)
        });
        let expected = p * (1.0 - 3.0 / (rise_ms + fall_ms));
        let what = format!("triangle {rise_ms}/{fall_ms} ms");
        assert_close(a3ms_cumulative(&t, &v).unwrap(), expected, 1e-9, &what);
        assert_close(a3ms_single_window(&t, &v).unwrap(), expected, 1e-9, &what);
    }
}

#[test]
fn two_separate_2_ms_blocks_count_together_only_cumulatively() {
    // 60 g over [0, 2] ms and 40 g over [12, 14] ms: above 40 g the signal spends 2 ms plus
    // parts of the ramps (< 3 ms); just below 40 g it spends more than 4 ms. So the cumulative
    // a3ms is 40 g, while every single 3 ms window reaches the zero between or around the
    // blocks, so the single-window a3ms is 0.
    let (t, v) = sampled(|k| {
        if (at_ms(0.0)..=at_ms(2.0)).contains(&k) {
            from_g(60.0)
        } else if (at_ms(12.0)..=at_ms(14.0)).contains(&k) {
            from_g(40.0)
        } else {
            0.0
        }
    });
    assert_close(
        to_g(a3ms_cumulative(&t, &v).unwrap()),
        40.0,
        1e-9,
        "cumulative",
    );
    assert_close(
        to_g(a3ms_single_window(&t, &v).unwrap()),
        0.0,
        1e-12,
        "single window",
    );
}

#[test]
fn a_short_dip_inside_every_window_lowers_only_the_single_window_form() {
    // 50 g over [0, 5] ms with a one-sample dip to 20 g at 2.5 ms: every 3 ms window on the
    // plateau contains the dip, so the single-window a3ms is 20 g; the time at or above any
    // level below 50 g is still more than 4.8 ms, so the cumulative a3ms is 50 g.
    let (t, v) = sampled(|k| {
        if k == at_ms(2.5) {
            from_g(20.0)
        } else if (at_ms(0.0)..=at_ms(5.0)).contains(&k) {
            from_g(50.0)
        } else {
            0.0
        }
    });
    assert_close(
        to_g(a3ms_cumulative(&t, &v).unwrap()),
        50.0,
        1e-9,
        "cumulative",
    );
    assert_close(
        to_g(a3ms_single_window(&t, &v).unwrap()),
        20.0,
        1e-9,
        "single window",
    );
}

#[test]
fn both_forms_match_a_brute_force_oracle_on_a_wavy_signal() {
    let wavy = |t: f64| {
        300.0
            + 200.0 * (2.0 * PI * 40.0 * t).sin()
            + 80.0 * (2.0 * PI * 170.0 * t + 1.0).sin()
            + 30.0 * (2.0 * PI * 410.0 * t).sin()
    };
    let t = grid(0.0, 1e-4, 501);
    let v: Vec<f64> = t.iter().map(|&t| wavy(t)).collect();
    // The piecewise-linear signal on a 2 us grid.
    let fine_dt = 2e-6;
    let fine: Vec<f64> = (0..=25_000)
        .map(|k| {
            let s = k as f64 * fine_dt;
            let i = ((s / 1e-4) as usize).min(499);
            let w = (s - t[i]) / 1e-4;
            v[i] + w * (v[i + 1] - v[i])
        })
        .collect();
    let per_window = (A3MS_WINDOW / fine_dt).round() as usize;
    let mut sorted = fine.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let cumulative_oracle = sorted[per_window - 1];
    let single_oracle = fine
        .windows(per_window + 1)
        .map(|w| w.iter().copied().fold(f64::INFINITY, f64::min))
        .fold(f64::NEG_INFINITY, f64::max);
    let cumulative = a3ms_cumulative(&t, &v).unwrap();
    let single = a3ms_single_window(&t, &v).unwrap();
    assert_close(cumulative, cumulative_oracle, 1.5, "cumulative vs oracle");
    assert_close(single, single_oracle, 1.5, "single window vs oracle");
    assert!(
        single <= cumulative,
        "single {single} > cumulative {cumulative}"
    );
    assert!(
        cumulative - single > 10.0,
        "the wavy signal separates the two forms"
    );
}

#[test]
fn peak_excursion_and_g_conversions() {
    assert_eq!(peak(&[1.0, 7.5, -9.0, 7.4]).unwrap(), 7.5);
    assert_close(
        forward_excursion(&[0.1, 0.15, 0.32, 0.28, 0.05]).unwrap(),
        0.22,
        1e-15,
        "excursion",
    );
    assert_eq!(forward_excursion(&[0.3, 0.2, 0.1]).unwrap(), 0.0);
    assert_eq!(STANDARD_GRAVITY, 9.80665);
    assert_eq!(to_g(9.80665), 1.0);
    assert_close(to_g(from_g(37.5)), 37.5, 1e-12, "round trip");
}

#[test]
fn bad_criterion_inputs_are_errors() {
    assert!(peak(&[]).is_err());
    assert!(peak(&[1.0, f64::INFINITY]).is_err());
    assert!(forward_excursion(&[]).is_err());
    let t = grid(0.0, 1e-4, 51);
    let v = vec![1.0; 51];
    // 5 ms of signal is enough; 2 ms is not.
    assert!(a3ms_cumulative(&t, &v).is_ok());
    match a3ms_single_window(&t[..21], &v[..21]) {
        Err(CrashError::Series {
            problem: SeriesProblem::TooShort { .. },
            ..
        }) => {}
        other => panic!("2 ms signal: {other:?}"),
    }
    assert!(a3ms_cumulative(&t[..21], &v[..21]).is_err());
    assert!(a3ms_cumulative(&t, &v[..50]).is_err());
    assert!(a3ms_cumulative(&[0.0, 0.004, 0.004], &[1.0; 3]).is_err());
    assert!(cumulative_level(&t, &v, 0.0).is_err());
    assert!(single_window_level(&t, &v, f64::NAN).is_err());
    let mut w = v.clone();
    w[3] = f64::NAN;
    assert!(a3ms_single_window(&t, &w).is_err());
}

// ---------------------------------------------------------------------------------------------
// Pulses
// ---------------------------------------------------------------------------------------------

/// Checks `delta_v_until` and `delta_v` against a numerical integral of `w`.
fn check_integrals(pulse: &Pulse, what: &str) {
    let (a, b) = (pulse.start(), pulse.end());
    for fraction in [0.13, 0.5, 0.77, 1.0] {
        let t = a + fraction * (b - a);
        let numeric = simpson(|s| pulse.w(s), a, t, 20_000);
        assert_close(
            pulse.delta_v_until(t),
            numeric,
            1e-6 * pulse.delta_v().max(1.0),
            &format!("{what}: delta-v until {t} s"),
        );
    }
    assert_close(pulse.delta_v(), pulse.delta_v_until(b), 1e-12, what);
    assert_eq!(pulse.delta_v_until(a - 1.0), 0.0);
    assert_eq!(pulse.delta_v_until(b + 1.0), pulse.delta_v());
    assert_eq!(pulse.w(a - 1e-3), 0.0);
    assert_eq!(pulse.w(b + 1e-3), 0.0);
    match (pulse.table(), pulse.delta_v_at_rows()) {
        (Some((times, _)), Some(rows)) => {
            assert_eq!(rows.len(), times.len(), "{what}");
            for (&t, v) in times.iter().zip(rows) {
                assert_close(
                    v,
                    pulse.delta_v_until(t),
                    1e-12,
                    &format!("{what}: row at {t} s"),
                );
            }
        }
        (None, None) => {}
        _ => panic!("{what}: rows' delta-v without a table, or a table without them"),
    }
}

#[test]
fn half_sine_and_haversine_have_their_closed_form_delta_v() {
    let (a, t) = (250.0, 0.12);
    let half = Pulse::half_sine(a, t).unwrap();
    assert_close(half.delta_v(), 2.0 * a * t / PI, 1e-12, "half-sine delta-v");
    assert_eq!(
        (half.peak(), half.peak_time(), half.duration()),
        (a, t / 2.0, t)
    );
    check_integrals(&half, "half-sine");
    let hav = Pulse::haversine(a, t).unwrap();
    assert_close(hav.delta_v(), a * t / 2.0, 1e-12, "haversine delta-v");
    assert_close(hav.w(t / 4.0), a / 2.0, 1e-12, "haversine at T/4");
    check_integrals(&hav, "haversine");

    // From a delta-v: 15 m/s in 140 ms needs 168 m/s^2 as a half-sine, 214 as a haversine.
    let half = Pulse::half_sine_with_delta_v(15.0, 0.14).unwrap();
    assert_close(half.peak(), PI * 15.0 / 0.28, 1e-12, "half-sine peak");
    assert_close(half.peak(), 168.3, 0.1, "half-sine peak");
    assert_close(half.delta_v(), 15.0, 1e-12, "half-sine delta-v");
    let hav = Pulse::haversine_with_delta_v(15.0, 0.14).unwrap();
    assert_close(hav.peak(), 214.3, 0.1, "haversine peak");
    assert_close(hav.delta_v(), 15.0, 1e-12, "haversine delta-v");
}

#[test]
fn trapezoids_have_their_closed_form_delta_v() {
    let pulse = Pulse::trapezoid(200.0, 0.02, 0.05, 0.04).unwrap();
    assert_close(
        pulse.delta_v(),
        200.0 * (0.01 + 0.05 + 0.02),
        1e-12,
        "delta-v",
    );
    assert_close(pulse.duration(), 0.11, 1e-15, "duration");
    assert_close(pulse.w(0.01), 100.0, 1e-9, "mid-rise");
    assert_close(pulse.w(0.09), 100.0, 1e-9, "mid-fall");
    assert_eq!((pulse.peak(), pulse.peak_time()), (200.0, 0.02));
    check_integrals(&pulse, "trapezoid");
    let pulse = Pulse::trapezoid_with_delta_v(15.0, 0.14, 0.02, 0.04).unwrap();
    assert_close(pulse.delta_v(), 15.0, 1e-12, "delta-v");
    assert_close(pulse.duration(), 0.14, 1e-15, "duration");
    assert_close(pulse.peak(), 15.0 / (0.14 - 0.03), 1e-9, "level");
    // A triangle (no plateau) and a rectangle (no ramps) are trapezoids too.
    let triangle = Pulse::trapezoid_with_delta_v(10.0, 0.1, 0.05, 0.05).unwrap();
    assert_close(triangle.peak(), 200.0, 1e-9, "triangle peak");
    let step = Pulse::trapezoid(100.0, 0.0, 0.1, 0.0).unwrap();
    assert_eq!(
        (step.w(0.0), step.w(0.1), step.delta_v()),
        (100.0, 100.0, 10.0)
    );
}

#[test]
fn bad_pulse_parameters_are_errors() {
    let named = |result: Result<Pulse, CrashError>, name: &str| match result {
        Err(CrashError::InvalidParameter { name: n, .. }) if n == name => {}
        other => panic!("expected a bad `{name}`, got {other:?}"),
    };
    named(Pulse::half_sine(100.0, -0.1), "duration");
    named(Pulse::half_sine(f64::NAN, 0.1), "peak");
    named(Pulse::haversine(-1.0, 0.1), "peak");
    named(Pulse::haversine_with_delta_v(15.0, 0.0), "duration");
    named(Pulse::half_sine_with_delta_v(f64::INFINITY, 0.1), "delta-v");
    named(Pulse::trapezoid(100.0, -0.01, 0.05, 0.01), "rise");
    named(
        Pulse::trapezoid(100.0, 0.0, 0.0, 0.0),
        "rise + plateau + fall",
    );
    named(
        Pulse::trapezoid_with_delta_v(15.0, 0.1, 0.06, 0.05),
        "rise + fall",
    );
    named(
        Pulse::trapezoid_with_delta_v(15.0, 0.1, 0.02, f64::NAN),
        "fall",
    );
    assert!(Pulse::from_table(vec![0.0], vec![1.0]).is_err());
    assert!(Pulse::from_table(vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
    assert!(Pulse::from_table(vec![0.0, 1.0], vec![1.0]).is_err());
    // Durations a crash can run: from MIN_PULSE_DURATION to MAX_PULSE_DURATION (a pulse of
    // 1e6 s would record 1e10 samples; one of 1e-300 s would never end its first step).
    named(Pulse::half_sine_with_delta_v(15.0, 1e6), "duration");
    named(Pulse::half_sine_with_delta_v(15.0, 1e-300), "duration");
    named(
        Pulse::haversine(100.0, MAX_PULSE_DURATION * 1.01),
        "duration",
    );
    assert!(Pulse::half_sine(100.0, MIN_PULSE_DURATION).is_ok());
    assert!(Pulse::half_sine(100.0, MAX_PULSE_DURATION).is_ok());
    named(
        Pulse::from_table(vec![0.0, 1e6], vec![100.0, 0.0]),
        "pulse table duration",
    );
    let too_many: Vec<f64> = (0..=MAX_PULSE_SAMPLES).map(|k| k as f64 * 1e-6).collect();
    named(
        Pulse::from_table(too_many.clone(), vec![0.0; too_many.len()]),
        "pulse table samples",
    );
}

#[test]
fn a_table_interpolates_linearly_and_is_zero_outside() {
    let pulse = Pulse::from_table(vec![0.01, 0.02, 0.04], vec![0.0, 100.0, 20.0]).unwrap();
    assert_eq!(pulse.w(0.005), 0.0);
    assert_close(pulse.w(0.015), 50.0, 1e-9, "w");
    assert_close(pulse.w(0.03), 60.0, 1e-9, "w");
    assert_eq!(pulse.w(0.041), 0.0);
    assert_close(pulse.delta_v(), 0.5 + 1.2, 1e-12, "trapezoidal delta-v");
    assert_eq!((pulse.peak(), pulse.peak_time()), (100.0, 0.02));
    assert_close(pulse.duration(), 0.03, 1e-15, "duration");
    check_integrals(&pulse, "table");
}

#[test]
fn the_default_frontal_pulse_meets_its_targets() {
    let pulse = Pulse::read_csv(default_pulse_path()).unwrap();
    let (t, w) = pulse.table().unwrap();
    assert_eq!(t.len(), 141);
    assert!(
        t.windows(2).all(|s| (s[1] - s[0] - 1e-3).abs() < 1e-12),
        "1 ms steps"
    );
    assert_eq!((w[0], w[140]), (0.0, 0.0), "starts and ends at 0");
    assert!(
        (pulse.delta_v() - 15.0).abs() <= 0.01 * 15.0,
        "delta-v {}",
        pulse.delta_v()
    );
    assert!(
        (pulse.peak() - 370.0).abs() <= 0.05 * 370.0,
        "peak {}",
        pulse.peak()
    );
    assert!(
        (pulse.duration() - 0.14).abs() <= 0.005,
        "duration {}",
        pulse.duration()
    );
    // Back-loaded: the peak in the second half, 75-95 ms, and less than half the delta-v by
    // mid-crash.
    let mid = pulse.start() + 0.5 * pulse.duration();
    assert!(pulse.peak_time() > mid && (0.075..=0.095).contains(&pulse.peak_time()));
    assert!(pulse.delta_v_until(mid) < 0.5 * pulse.delta_v());
    // Shape: an early peak in the first 25 ms above the dip that follows it.
    let early = w[..=25].iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let dip = w[25..=45].iter().copied().fold(f64::INFINITY, f64::min);
    assert!(early > dip + 20.0, "early peak {early}, dip {dip}");
    // CFC 60 (as for vehicle structure) keeps its delta-v and most of the peak.
    let filtered = cfc_filter(ChannelFrequencyClass::Cfc60, t, w).unwrap();
    let filtered = Pulse::from_table(t.to_vec(), filtered).unwrap();
    assert_close(
        filtered.delta_v(),
        pulse.delta_v(),
        0.005 * 15.0,
        "filtered delta-v",
    );
    assert!(
        filtered.peak() > 0.9 * pulse.peak(),
        "filtered peak {}",
        filtered.peak()
    );
    // An analytic pulse with the same delta-v and duration has a far lower peak.
    let half = Pulse::half_sine_with_delta_v(pulse.delta_v(), pulse.duration()).unwrap();
    assert!(half.peak() < 0.5 * pulse.peak());
}

// ---------------------------------------------------------------------------------------------
// Pulse files
// ---------------------------------------------------------------------------------------------

/// Loads `text` as a pulse file, expecting a rejection at `line` whose message names the file
/// and the line and contains `fragment`.
fn rejected(test: &str, text: &str, line: usize, fragment: &str) -> PulseFileProblem {
    let error = Pulse::read_csv(scratch_file(test, "pulse.csv", text)).unwrap_err();
    let message = error.to_string();
    let CrashError::PulseFile {
        path,
        line: at,
        problem,
    } = error
    else {
        panic!("{test}: unexpected {error:?}");
    };
    assert!(
        path.ends_with(format!("{test}/pulse.csv")),
        "{test}: {message}"
    );
    assert_eq!(at, line, "{test}: {message}");
    assert!(
        message.contains(&format!("pulse.csv, line {line}: ")),
        "{test}: {message}"
    );
    assert!(message.contains(fragment), "{test}: {message}");
    problem
}

const HEADER: &str = "t [s],a [m/s^2]\n";

#[test]
fn each_malformed_pulse_file_is_rejected_with_its_line() {
    use PulseFileProblem as P;
    // Beyond the pulse limits (found by the fuzz target): named at the table's last row.
    assert!(matches!(
        rejected(
            "too_long",
            "t [s],a [m/s^2]\n0.00,1.875\n0.138,1\n51.40,0\n\n",
            4,
            "from 3 ms to 2 s"
        ),
        P::OutsideLimits { .. }
    ));
    assert_eq!(rejected("empty", "", 1, "empty"), P::Empty);
    assert_eq!(rejected("blank", "\n  \n", 1, "empty"), P::Empty);
    assert!(matches!(
        rejected("no_header", "0,0\n0.001,1\n", 1, "no header line"),
        P::MissingHeader { .. }
    ));
    assert_eq!(
        rejected(
            "three_columns",
            "t [s],a [m/s^2],F [N]\n0,0,0\n",
            1,
            "3 columns"
        ),
        P::ColumnCount { found: 3 }
    );
    assert_eq!(
        rejected("one_column", "t [s]\n0\n0.001\n", 1, "1 columns"),
        P::ColumnCount { found: 1 }
    );
    assert!(matches!(
        rejected("bad_field", "t [s],a\n0,0\n", 1, "column 2 header `a`"),
        P::BadColumnHeader { column: 2, .. }
    ));
    assert!(matches!(
        rejected(
            "time_unit",
            "t [min],a [m/s^2]\n0,0\n1,1\n",
            1,
            "[s] or [ms], found [min]"
        ),
        P::TimeUnit { .. }
    ));
    assert!(matches!(
        rejected("accel_unit", "t [s],F [N]\n0,0\n0.001,1\n", 1, "found [N]"),
        P::AccelerationUnit { .. }
    ));
    let rows = |rows: &str| format!("{HEADER}{rows}");
    assert_eq!(
        rejected("fields", &rows("0,0\n0.001,1,2\n"), 3, "found 3"),
        P::FieldCount { found: 3 }
    );
    assert!(matches!(
        rejected(
            "not_a_number",
            &rows("0,0\n0.001,abc\n"),
            3,
            "`abc` is not a number"
        ),
        P::NotANumber {
            column: "deceleration",
            ..
        }
    ));
    assert!(matches!(
        rejected("nan", &rows("0,0\nNaN,1\n"), 3, "time: `NaN` is not finite"),
        P::NonFinite { column: "time", .. }
    ));
    assert!(matches!(
        rejected("inf", &rows("0,0\n0.001,inf\n"), 3, "not finite"),
        P::NonFinite { .. }
    ));
    assert!(matches!(
        rejected(
            "backwards",
            &rows("0,0\n0.002,1\n0.001,2\n"),
            4,
            "does not increase"
        ),
        P::NonIncreasingTime { .. }
    ));
    assert!(matches!(
        rejected(
            "repeated",
            &rows("0,0\n0.001,1\n0.001,2\n"),
            4,
            "does not increase"
        ),
        P::NonIncreasingTime { .. }
    ));
    // Steps of 1, 1, 48, 1 ms: the 48 ms step ends on line 5.
    assert!(matches!(
        rejected(
            "gap",
            &rows("0,0\n0.001,1\n0.002,2\n0.050,3\n0.051,4\n"),
            5,
            "gap"
        ),
        P::Gap { .. }
    ));
    assert_eq!(
        rejected("one_row", &rows("0,0\n"), 3, "1 data rows"),
        P::TooFewRows { found: 1 }
    );
    assert_eq!(
        rejected("no_rows", HEADER, 2, "0 data rows"),
        P::TooFewRows { found: 0 }
    );
    // Blank lines count: the bad row is on line 6.
    assert!(matches!(
        rejected("blank_lines", &rows("\n0,0\n\n0.001,1\nx,2\n"), 6, "`x`"),
        P::NotANumber { column: "time", .. }
    ));
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let path = scratch_file("missing", "other.csv", "").with_file_name("absent.csv");
    let error = Pulse::read_csv(&path).unwrap_err();
    assert!(matches!(error, CrashError::Io { .. }), "{error:?}");
    assert!(error.to_string().contains("absent.csv"), "{error}");
}

#[test]
fn g_units_bom_crlf_and_spaces_are_accepted() {
    let text = "\u{feff}time [s] , a [g]\r\n0.0, 0\r\n0.01 ,1\r\n\r\n0.02,0\r\n";
    let path = scratch_file("g_units", "pulse.csv", text);
    let pulse = Pulse::read_csv(&path).unwrap();
    assert_eq!(pulse.peak(), STANDARD_GRAVITY);
    assert_close(pulse.delta_v(), 0.01 * STANDARD_GRAVITY, 1e-12, "delta-v");
    assert_eq!(pulse.path(), Some(path.as_path()));
    // Uneven steps are fine as long as none is a gap.
    let text = format!("{HEADER}0,0\n0.001,1\n0.003,2\n0.004,1\n0.009,0\n");
    assert!(Pulse::read_csv(scratch_file("uneven", "pulse.csv", &text)).is_ok());
}
