//! Frequency responses and loop margins against closed forms and against each other: the
//! mass-spring-damper, the Hessenberg path against the dense LU path on random stiff systems and
//! on the linearized design model, Bode magnitude and phase unwrapping, singular frequencies and
//! input validation, and the margins of loops with closed-form crossovers.

use std::f64::consts::{PI, TAU};

use nalgebra::{Complex, DMatrix};
use occupant_runtime::linear::{
    bode, frequency_response, frequency_response_dense, log_frequencies, loop_margins,
    FrequencyResponse, LinearError,
};
use occupant_runtime::{state_jacobian, System, Workspace};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// s = j 2 pi f.
fn s_at(f: f64) -> Complex<f64> {
    Complex::new(0.0, TAU * f)
}

/// Fails unless |actual - expected| <= tolerance |expected|, naming `what`.
fn assert_relative(what: &str, actual: Complex<f64>, expected: Complex<f64>, tolerance: f64) {
    let error = (actual - expected).norm();
    assert!(
        error <= tolerance * expected.norm(),
        "{what}: {actual} vs {expected}, relative error {:e}",
        error / expected.norm()
    );
}

/// Fails unless the two responses agree at every frequency to `tolerance` relative to the
/// Frobenius norm of the reference.
fn assert_responses_agree(fast: &FrequencyResponse, reference: &FrequencyResponse, tolerance: f64) {
    assert_eq!(fast.frequencies, reference.frequencies);
    let mut worst: f64 = 0.0;
    for (k, f) in fast.frequencies.iter().enumerate() {
        let (g, g_ref) = (fast.at(k), reference.at(k));
        assert_eq!(g.shape(), g_ref.shape());
        let error = (g - g_ref).norm() / g_ref.norm();
        assert!(
            error <= tolerance,
            "at {f} Hz: relative difference {error:e}"
        );
        worst = worst.max(error);
    }
    println!("worst relative difference {worst:e}");
}

/// Mass-spring-damper x'' = (F - c x' - k x)/m with state [x, x'] and input F.
struct MassSpringDamper {
    m: f64,
    c: f64,
    k: f64,
}

impl MassSpringDamper {
    const TEST: Self = Self {
        m: 2.0,
        c: 3.0,
        k: 50.0,
    };

    fn a(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -self.k / self.m, -self.c / self.m])
    }

    fn b(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / self.m])
    }

    /// 1 / (m s^2 + c s + k).
    fn displacement(&self, s: Complex<f64>) -> Complex<f64> {
        (s * s * self.m + s * self.c + self.k).inv()
    }
}

/// A tiny linear congruential generator (Knuth's MMIX constants) for reproducible test data.
struct Lcg(u64);

impl Lcg {
    /// Uniform in [-1, 1).
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * 0.5 * (self.next() + 1.0)
    }

    fn matrix(&mut self, rows: usize, cols: usize) -> DMatrix<f64> {
        DMatrix::from_fn(rows, cols, |_, _| self.next())
    }
}

/// A random stable n-state system (n even) A = T J T^-1, J block diagonal with 2 x 2 blocks
/// [[-zeta w, w_d], [-w_d, -zeta w]] of natural frequencies w log-uniform in 1e-1..1e5 rad/s and
/// damping ratios zeta in 0.05..0.7, T = I + a random perturbation; B, C, D random.
fn random_stiff_system(
    rng: &mut Lcg,
    n: usize,
    m: usize,
    p: usize,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let mut j = DMatrix::zeros(n, n);
    for block in 0..n / 2 {
        let w = 10f64.powf(rng.uniform(-1.0, 5.0));
        let zeta = rng.uniform(0.05, 0.7);
        let (sigma, w_d) = (-zeta * w, w * (1.0 - zeta * zeta).sqrt());
        let i = 2 * block;
        j[(i, i)] = sigma;
        j[(i, i + 1)] = w_d;
        j[(i + 1, i)] = -w_d;
        j[(i + 1, i + 1)] = sigma;
    }
    let t = DMatrix::identity(n, n) + rng.matrix(n, n) * 0.3;
    let t_inv = t.clone().try_inverse().expect("T is invertible");
    (
        &t * j * t_inv,
        rng.matrix(n, m),
        rng.matrix(p, n),
        rng.matrix(p, m),
    )
}

// ---------------------------------------------------------------------------------------------
// Mass-spring-damper in closed form
// ---------------------------------------------------------------------------------------------

#[test]
fn mass_spring_damper_displacement_matches_closed_form() {
    let msd = MassSpringDamper::TEST;
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let d = DMatrix::zeros(1, 1);
    let frequencies = log_frequencies(1e-2, 1e4, 300);
    for response in [
        frequency_response(&msd.a(), &msd.b(), &c, &d, &frequencies).unwrap(),
        frequency_response_dense(&msd.a(), &msd.b(), &c, &d, &frequencies).unwrap(),
    ] {
        for (&f, g) in frequencies.iter().zip(response.channel(0, 0)) {
            assert_relative(&format!("{f} Hz"), g, msd.displacement(s_at(f)), 1e-12);
        }
    }
}

#[test]
fn mass_spring_damper_acceleration_is_flat_at_high_frequency() {
    let msd = MassSpringDamper::TEST;
    let c = DMatrix::from_row_slice(1, 2, &[-msd.k / msd.m, -msd.c / msd.m]);
    let d = DMatrix::from_element(1, 1, 1.0 / msd.m);
    let frequencies = log_frequencies(1e-1, 1e5, 200);
    for response in [
        frequency_response(&msd.a(), &msd.b(), &c, &d, &frequencies).unwrap(),
        frequency_response_dense(&msd.a(), &msd.b(), &c, &d, &frequencies).unwrap(),
    ] {
        let channel = response.channel(0, 0);
        for (&f, &g) in frequencies.iter().zip(&channel) {
            let s = s_at(f);
            assert_relative(&format!("{f} Hz"), g, s * s * msd.displacement(s), 1e-9);
        }
        let (magnitude_db, phase_deg) = bode(&channel);
        let slope = |i: usize, j: usize| {
            (magnitude_db[j] - magnitude_db[i]) / (frequencies[j] / frequencies[i]).log10()
        };
        assert!(
            slope(197, 199).abs() < 1e-4,
            "high slope {} dB/decade",
            slope(197, 199)
        );
        assert!((magnitude_db[199] - 20.0 * (1.0 / msd.m).log10()).abs() < 1e-6);
        assert!(phase_deg[199].abs() < 1e-3, "phase {} deg", phase_deg[199]);
        // Well below the resonance, s^2 / k: +40 dB/decade.
        assert!(
            (slope(0, 2) - 40.0).abs() < 1.0,
            "low slope {} dB/decade",
            slope(0, 2)
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Hessenberg path against the dense LU path
// ---------------------------------------------------------------------------------------------

#[test]
fn methods_agree_on_random_stiff_mimo_systems() {
    let mut rng = Lcg(20_070_711);
    let frequencies = log_frequencies(1e-1, 1e4, 500);
    for _ in 0..5 {
        let (a, b, c, d) = random_stiff_system(&mut rng, 22, 3, 2);
        let fast = frequency_response(&a, &b, &c, &d, &frequencies).unwrap();
        let reference = frequency_response_dense(&a, &b, &c, &d, &frequencies).unwrap();
        assert_eq!(fast.at(0).shape(), (2, 3));
        assert_responses_agree(&fast, &reference, 1e-9);
    }
}

#[test]
fn methods_agree_on_the_design_model_belt_payout() {
    let model = occupant_generated::model("design").expect("the design model is generated");
    let system = System::new(model);
    let info = system.info();
    let (q0, _) = system.initial_state();
    let (qd0, u) = (vec![0.0; info.nq()], vec![0.0; info.nu()]);
    let jacobian = state_jacobian(&system, &mut Workspace::new(info), 0.0, &q0, &qd0, &u).unwrap();
    let payout = info
        .coordinates
        .iter()
        .position(|c| c.name == "belt_payout")
        .expect("the design model has a belt_payout coordinate");
    let n = 2 * info.nq();
    assert_eq!(n, 22);
    let c = DMatrix::from_fn(1, n, |_, j| if j == payout { 1.0 } else { 0.0 });
    let d = DMatrix::zeros(1, info.nu());
    let frequencies = log_frequencies(1e-1, 1e4, 1000);
    let fast = frequency_response(&jacobian.a, &jacobian.b, &c, &d, &frequencies).unwrap();
    let reference =
        frequency_response_dense(&jacobian.a, &jacobian.b, &c, &d, &frequencies).unwrap();
    assert_responses_agree(&fast, &reference, 1e-9);
}

#[test]
fn a_zero_leading_pivot_is_pivoted_away() {
    // A = [[0, 1], [1, 0]]: at 0 Hz, j omega I - A has a zero (0, 0) entry; G = 1 / (s^2 - 1).
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
    let c = DMatrix::from_row_slice(1, 2, &[0.0, 1.0]);
    let d = DMatrix::zeros(1, 1);
    let frequencies = [0.0, 1e-3, 0.5, 10.0];
    for response in [
        frequency_response(&a, &b, &c, &d, &frequencies).unwrap(),
        frequency_response_dense(&a, &b, &c, &d, &frequencies).unwrap(),
    ] {
        for (&f, g) in frequencies.iter().zip(response.channel(0, 0)) {
            let s = s_at(f);
            assert_relative(&format!("{f} Hz"), g, (s * s - 1.0).inv(), 1e-14);
        }
    }
}

#[test]
fn a_system_without_states_is_its_feedthrough() {
    let empty = DMatrix::zeros(0, 0);
    let (b, c) = (DMatrix::zeros(0, 2), DMatrix::zeros(3, 0));
    let d = DMatrix::from_fn(3, 2, |i, j| (i + 10 * j) as f64);
    for response in [
        frequency_response(&empty, &b, &c, &d, &[0.0, 1.0]).unwrap(),
        frequency_response_dense(&empty, &b, &c, &d, &[0.0, 1.0]).unwrap(),
    ] {
        for g in (0..2).map(|k| response.at(k)) {
            assert_eq!(g.map(|v| v.re), d);
            assert!(g.iter().all(|v| v.im == 0.0));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

#[test]
fn a_frequency_at_an_eigenvalue_is_singular() {
    let singular = |result: Result<FrequencyResponse, LinearError>| {
        matches!(result, Err(LinearError::Singular { .. }))
    };
    // An integrator at 0 Hz: an exact zero pivot.
    let (one, zero) = (DMatrix::from_element(1, 1, 1.0), DMatrix::zeros(1, 1));
    assert!(singular(frequency_response(
        &zero,
        &one,
        &one,
        &zero,
        &[1.0, 0.0]
    )));
    assert!(singular(frequency_response_dense(
        &zero,
        &one,
        &one,
        &zero,
        &[1.0, 0.0]
    )));
    // An undamped oscillator at its natural frequency 3 rad/s, hit to rounding.
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -9.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let f_n = [3.0 / TAU];
    assert!(singular(frequency_response(&a, &b, &c, &zero, &f_n)));
    assert!(singular(frequency_response_dense(&a, &b, &c, &zero, &f_n)));
    // Close to it, the (large) response is still computed.
    let near = [3.0 * (1.0 + 1e-9) / TAU];
    let g = frequency_response(&a, &b, &c, &zero, &near).unwrap().at(0)[(0, 0)];
    assert_relative(
        "near resonance",
        g,
        (s_at(near[0]).powi(2) + 9.0).inv(),
        1e-6,
    );
}

#[test]
fn shapes_and_finiteness_are_checked() {
    let msd = MassSpringDamper::TEST;
    let (a, b) = (msd.a(), msd.b());
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let d = DMatrix::zeros(1, 1);
    let dimension = |result: Result<FrequencyResponse, LinearError>| match result {
        Err(LinearError::Dimension { what, .. }) => what,
        other => panic!("expected a dimension error, got {other:?}"),
    };
    let non_square = DMatrix::zeros(2, 3);
    assert_eq!(
        dimension(frequency_response(&non_square, &b, &c, &d, &[1.0])),
        "A"
    );
    assert_eq!(
        dimension(frequency_response(
            &a,
            &DMatrix::zeros(3, 1),
            &c,
            &d,
            &[1.0]
        )),
        "B"
    );
    assert_eq!(
        dimension(frequency_response_dense(
            &a,
            &b,
            &DMatrix::zeros(1, 3),
            &d,
            &[1.0]
        )),
        "C"
    );
    assert_eq!(
        dimension(frequency_response(
            &a,
            &b,
            &c,
            &DMatrix::zeros(2, 1),
            &[1.0]
        )),
        "D"
    );
    let mut nan_a = a.clone();
    nan_a[(1, 0)] = f64::NAN;
    assert_eq!(
        frequency_response(&nan_a, &b, &c, &d, &[1.0]),
        Err(LinearError::NonFinite { what: "A" })
    );
    assert_eq!(
        frequency_response_dense(&a, &b, &c, &d, &[1.0, f64::INFINITY]),
        Err(LinearError::NonFinite {
            what: "frequencies"
        })
    );
}

// ---------------------------------------------------------------------------------------------
// Grids and Bode form
// ---------------------------------------------------------------------------------------------

#[test]
fn log_frequencies_include_both_ends_with_constant_ratio() {
    let f = log_frequencies(0.1, 1e4, 11);
    assert_eq!((f[0], f[10]), (0.1, 1e4));
    for (k, pair) in f.windows(2).enumerate() {
        assert!(
            (pair[1] / pair[0] - 10f64.powf(0.5)).abs() < 1e-12,
            "step {k}"
        );
    }
    assert_eq!(log_frequencies(2.0, 5.0, 1), vec![2.0]);
    assert!(log_frequencies(2.0, 5.0, 0).is_empty());
}

#[test]
fn bode_magnitude_is_exact_in_db() {
    let values = [10.0, 0.1, 1.0, 1e-3].map(|r| Complex::from_polar(r, 0.7));
    let (magnitude_db, _) = bode(&values);
    for (db, expected) in magnitude_db.iter().zip([20.0, -20.0, 0.0, -60.0]) {
        assert!((db - expected).abs() <= 1e-13, "{db} dB vs {expected} dB");
    }
}

#[test]
fn bode_phase_unwraps_three_poles_through_minus_180() {
    let frequencies = log_frequencies(1e-3, 1e2, 400);
    let three_poles = |f: f64| (s_at(f) + 1.0).powi(-3);
    let values: Vec<_> = frequencies.iter().map(|&f| three_poles(f)).collect();
    let (magnitude_db, phase_deg) = bode(&values);
    let (negated_db, negated_phase_deg) = bode(&values.iter().map(|v| -v).collect::<Vec<_>>());
    for (k, &f) in frequencies.iter().enumerate() {
        let omega = TAU * f;
        let expected_phase = -3.0 * omega.atan().to_degrees();
        assert!(
            (phase_deg[k] - expected_phase).abs() < 1e-9,
            "{f} Hz: {} deg",
            phase_deg[k]
        );
        // Negated, it starts near +180 (the first phase is taken in (-180, 180]).
        let negated_phase = negated_phase_deg[k] - 180.0;
        assert!(
            (negated_phase - expected_phase).abs() < 1e-9,
            "{f} Hz: -G {negated_phase} deg"
        );
        let expected_db = -30.0 * (1.0 + omega * omega).log10();
        assert!(
            (magnitude_db[k] - expected_db).abs() < 1e-9,
            "{f} Hz: {} dB",
            magnitude_db[k]
        );
        assert_eq!(negated_db[k], magnitude_db[k]);
    }
    assert!(phase_deg[399] < -269.0);
}

// ---------------------------------------------------------------------------------------------
// Loop margins
// ---------------------------------------------------------------------------------------------

#[test]
fn margins_of_k_over_s_s_plus_1_s_plus_2() {
    let k = 2.0;
    let loop_fn = |f: f64| {
        let s = s_at(f);
        k / (s * (s + 1.0) * (s + 2.0))
    };
    let margins = loop_margins(loop_fn, &log_frequencies(1e-3, 1e2, 200));
    // Im L = 0 where omega^2 = 2; there L = -K/6.
    let phase_crossover = margins.phase_crossover_hz.unwrap();
    assert!((phase_crossover - 2f64.sqrt() / TAU).abs() <= 1e-8 * phase_crossover);
    let gain_margin = margins.gain_margin_db.unwrap();
    assert!((gain_margin - 20.0 * (6.0 / k).log10()).abs() <= 1e-8 * gain_margin);
    // At the gain crossover, |L| = 1 and the margin is 90 - atan(omega) - atan(omega / 2).
    let crossover = margins.crossover_hz.unwrap();
    assert!((loop_fn(crossover).norm() - 1.0).abs() < 1e-9);
    let omega = TAU * crossover;
    let phase_margin = 90.0 - (omega.atan() + (omega / 2.0).atan()).to_degrees();
    assert!((margins.phase_margin_deg.unwrap() - phase_margin).abs() < 1e-8);
    // An unstable gain (K > 6) has a negative gain margin.
    let unstable = loop_margins(|f| 5.0 * loop_fn(f), &log_frequencies(1e-3, 1e2, 200));
    assert!((unstable.gain_margin_db.unwrap() - 20.0 * (6.0 / (5.0 * k)).log10()).abs() < 1e-8);
    assert!(unstable.phase_margin_deg.unwrap() < 0.0);
}

#[test]
fn margins_of_one_over_s_s_plus_1_have_no_phase_crossover() {
    let loop_fn = |f: f64| {
        let s = s_at(f);
        1.0 / (s * (s + 1.0))
    };
    let margins = loop_margins(loop_fn, &log_frequencies(1e-3, 1e3, 100));
    // |L| = 1 at omega^2 = (sqrt 5 - 1) / 2; the phase is -90 - atan(omega) > -180.
    let omega_c = ((5f64.sqrt() - 1.0) / 2.0).sqrt();
    let crossover = margins.crossover_hz.unwrap();
    assert!((crossover - omega_c / TAU).abs() <= 1e-8 * crossover);
    let phase_margin = 90.0 - omega_c.atan().to_degrees();
    assert!((margins.phase_margin_deg.unwrap() - phase_margin).abs() < 1e-8);
    assert_eq!(margins.phase_crossover_hz, None);
    assert_eq!(margins.gain_margin_db, None);
}

#[test]
fn margins_with_several_crossovers_report_the_first_crossover_and_the_smallest_margins() {
    // |L| = 1 + sin(pi f) / 2 crosses 1 at f = 1, 2, 3 Hz; arg L = -90 - 40 f degrees, so the
    // phase margins there are 50, 10 and -30 degrees (10 is the smallest in magnitude), and
    // arg L = -180 at f = 2.25 Hz.
    let loop_fn =
        |f: f64| Complex::from_polar(1.0 + 0.5 * (PI * f).sin(), (-90.0 - 40.0 * f).to_radians());
    let margins = loop_margins(loop_fn, &log_frequencies(0.5, 3.5, 50));
    assert!((margins.crossover_hz.unwrap() - 1.0).abs() < 1e-9);
    assert!((margins.phase_margin_deg.unwrap() - 10.0).abs() < 1e-7);
    assert!((margins.phase_crossover_hz.unwrap() - 2.25).abs() < 1e-9);
    let gain_margin = -20.0 * (1.0 + 0.5 * (0.25 * PI).sin()).log10();
    assert!((margins.gain_margin_db.unwrap() - gain_margin).abs() < 1e-8);
}

#[test]
fn an_integrator_has_no_phase_crossover_and_crosses_at_its_gain() {
    // L(s) = w_c / s: |L| = 1 at w_c, phase -90 everywhere: 90 degrees of phase margin.
    let w_c = 5e5 / 1e3;
    let margins = loop_margins(|f| w_c / s_at(f), &log_frequencies(1e-1, 1e4, 300));
    assert!((margins.crossover_hz.unwrap() - w_c / TAU).abs() < 1e-9 * w_c);
    assert!((margins.phase_margin_deg.unwrap() - 90.0).abs() < 1e-9);
    assert_eq!(margins.phase_crossover_hz, None);
}

#[test]
fn the_gain_margin_of_smallest_magnitude_is_reported_with_its_sign() {
    // |L| = 2 / f, arg L = -90 - 90 f degrees: -180 at 1 Hz (|L| = 2, -6.02 dB of margin) and
    // -540 at 5 Hz (|L| = 0.4, +7.96 dB); the first is nearer to -1.
    let loop_fn = |f: f64| Complex::from_polar(2.0 / f, (-90.0 - 90.0 * f).to_radians());
    let margins = loop_margins(loop_fn, &log_frequencies(0.1, 10.0, 80));
    assert!((margins.phase_crossover_hz.unwrap() - 1.0).abs() < 1e-9);
    assert!((margins.gain_margin_db.unwrap() + 20.0 * 2f64.log10()).abs() < 1e-8);
    assert!((margins.crossover_hz.unwrap() - 2.0).abs() < 1e-9);
}
