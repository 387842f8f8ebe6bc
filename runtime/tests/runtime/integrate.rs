//! The integrators: convergence order, accuracy against closed forms, conservation, exact output
//! times and error values.

use occupant_runtime::{
    integrate, simulate, AbsoluteTolerance, ConstantInputs, DormandPrince, Error, Method,
    MultibodyOde, OdeSystem, Result, Rk4, Rosenbrock, SimulationSettings, StepControl, Structure,
    System,
};

use crate::models::double_pendulum::DoublePendulum;
use crate::models::nan_force::NanForce;
use crate::models::oscillator::{self, step_response, Oscillator};
use crate::models::vanishing_mass::VanishingMass;

/// F = 3 N on the default oscillator (m = 1.5 kg, c = 0.8 N s/m, k = 40 N/m).
const FORCE: f64 = 3.0;

fn exact(t: f64) -> (f64, f64) {
    let (q0, qd0) = System::new(&Oscillator).initial_state();
    step_response(1.5, 0.8, 40.0, FORCE, q0[0], qd0[0], t)
}

fn tight() -> DormandPrince {
    DormandPrince {
        rtol: 1e-10,
        atol: AbsoluteTolerance::Uniform(1e-12),
        ..DormandPrince::default()
    }
}

/// The oscillator's state at `t_end` integrated with `method`.
fn oscillator_state(method: &Method, t_end: f64) -> [f64; 2] {
    let system = System::new(&Oscillator);
    let inputs = ConstantInputs::new(&oscillator::INFO, vec![FORCE]).unwrap();
    let mut ode = MultibodyOde::new(&system, &inputs);
    let (q0, qd0) = system.initial_state();
    let mut x = [q0[0], qd0[0]];
    integrate(&mut ode, method, &[0.0, t_end], &mut x, |_, _| Ok(())).unwrap();
    x
}

#[test]
fn rk4_global_error_falls_sixteenfold_when_the_step_halves() {
    let t_end = 2.0;
    let (x, v) = exact(t_end);
    let errors: Vec<f64> = [0.01, 0.005, 0.0025]
        .iter()
        .map(|&step| {
            let state = oscillator_state(&Method::Rk4(Rk4 { step }), t_end);
            (state[0] - x).abs().max((state[1] - v).abs())
        })
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (15.0..17.0).contains(&ratio),
            "errors {errors:?}, ratio {ratio}"
        );
    }
}

#[test]
fn rk4_splits_each_output_interval_into_equal_steps() {
    let system = System::new(&Oscillator);
    let inputs = ConstantInputs::new(&oscillator::INFO, vec![FORCE]).unwrap();
    let settings = SimulationSettings {
        duration: 1.0,
        output_interval: 0.1,
        method: Method::Rk4(Rk4 { step: 0.03 }),
    };
    let (q0, qd0) = system.initial_state();
    let trajectory = simulate(&system, &inputs, &q0, &qd0, &settings).unwrap();
    // 0.1 s in steps of at most 0.03 s: four of 0.025 s.
    assert_eq!(trajectory.stats().accepted_steps, 40);
    assert_eq!(trajectory.stats().rhs_evaluations, 160);
}

#[test]
fn dormand_prince_at_rtol_1e_10_matches_the_closed_form_to_1e_8() {
    let system = System::new(&Oscillator);
    let inputs = ConstantInputs::new(&oscillator::INFO, vec![FORCE]).unwrap();
    let settings = SimulationSettings {
        duration: 5.0,
        output_interval: 0.05,
        method: Method::DormandPrince(tight()),
    };
    let (q0, qd0) = system.initial_state();
    let trajectory = simulate(&system, &inputs, &q0, &qd0, &settings).unwrap();
    assert_eq!(trajectory.len(), 101);
    let mut worst: f64 = 0.0;
    for (k, &t) in trajectory.times().iter().enumerate() {
        let (x, v) = exact(t);
        worst = worst
            .max((trajectory.q(k)[0] - x).abs())
            .max((trajectory.qd(k)[0] - v).abs());
    }
    assert!(worst <= 1e-8, "worst error {worst}");
}

#[test]
fn dormand_prince_with_per_component_tolerances_converges() {
    let method = Method::DormandPrince(DormandPrince {
        rtol: 1e-10,
        atol: AbsoluteTolerance::PerComponent(vec![1e-12, 1e-11]),
        ..DormandPrince::default()
    });
    let state = oscillator_state(&method, 3.0);
    let (x, v) = exact(3.0);
    assert!(
        (state[0] - x).abs() <= 1e-8 && (state[1] - v).abs() <= 1e-8,
        "{state:?}"
    );
}

#[test]
fn dormand_prince_lands_exactly_on_every_output_time() {
    let system = System::new(&Oscillator);
    let inputs = ConstantInputs::new(&oscillator::INFO, vec![FORCE]).unwrap();
    let mut ode = MultibodyOde::new(&system, &inputs);
    let times = [0.0, 0.001, 0.3, 0.30000001, 0.7, 2.5];
    let mut seen = Vec::new();
    let mut x = [0.0, 0.0];
    let method = Method::DormandPrince(DormandPrince::default());
    integrate(&mut ode, &method, &times, &mut x, |t, _| {
        seen.push(t);
        Ok(())
    })
    .unwrap();
    assert_eq!(seen, times);
}

#[test]
fn energy_of_the_undamped_double_pendulum_is_conserved() {
    let model = DoublePendulum;
    let system = System::new(&model).with_param("c", 0.0).unwrap();
    let settings = SimulationSettings {
        duration: 5.0,
        output_interval: 0.01,
        method: Method::DormandPrince(DormandPrince {
            rtol: 1e-12,
            atol: AbsoluteTolerance::Uniform(1e-12),
            ..DormandPrince::default()
        }),
    };
    let inputs = ConstantInputs::new(system.info(), vec![0.0]).unwrap();
    let (q0, qd0) = system.initial_state();
    let trajectory = simulate(&system, &inputs, &q0, &qd0, &settings).unwrap();
    let total: Vec<f64> = trajectory.energy().iter().map(|[t, v]| t + v).collect();
    let drift = total
        .iter()
        .map(|e| (e - total[0]).abs())
        .fold(0.0, f64::max);
    assert!(
        drift <= 1e-9 * total[0].abs(),
        "drift {drift} of {}",
        total[0]
    );
    // The motion is not trivial: energy moves between kinetic and potential.
    let kinetic = trajectory.energy().iter().map(|e| e[0]).fold(0.0, f64::max);
    assert!(kinetic > 1.0, "{kinetic}");
}

fn nan_force_error(method: Method) -> Error {
    let system = System::new(&NanForce);
    let settings = SimulationSettings {
        duration: 5.0,
        output_interval: 0.1,
        method,
    };
    let no_inputs = |_: f64, _: &[f64], _: &[f64], _: &mut [f64]| {};
    simulate(&system, &no_inputs, &[0.0], &[0.0], &settings).unwrap_err()
}

#[test]
fn a_nan_from_the_model_is_an_error_naming_time_and_state() {
    for method in [
        Method::Rk4(Rk4 { step: 0.01 }),
        Method::DormandPrince(DormandPrince::default()),
    ] {
        let error = nan_force_error(method);
        let Error::NonFiniteDerivative {
            t,
            state,
            derivative,
        } = &error
        else {
            panic!("unexpected {error:?}");
        };
        // x'' = sqrt(1 - x) from rest passes x = 1 m after 1 s and before 3 s.
        assert!(*t > 1.0 && *t < 3.0, "{error}");
        assert!(state.get("q0 (x)").unwrap() > 1.0, "{error}");
        assert!(
            derivative.get("d/dt qd0 (d_x)").unwrap().is_nan(),
            "{error}"
        );
        let message = error.to_string();
        assert!(
            message.starts_with(&format!(
                "non-finite derivative at t = {t} s: d/dt qd0 (d_x) = NaN; state: q0 (x) = "
            )),
            "{message}"
        );
    }
}

#[test]
fn a_non_finite_initial_state_is_an_error_at_the_start_time() {
    let system = System::new(&Oscillator);
    let inputs = ConstantInputs::new(&oscillator::INFO, vec![0.0]).unwrap();
    let settings = SimulationSettings {
        duration: 1.0,
        output_interval: 0.1,
        method: Method::Rk4(Rk4 { step: 0.01 }),
    };
    let error = simulate(&system, &inputs, &[f64::NAN], &[-0.2], &settings).unwrap_err();
    assert!(
        matches!(error, Error::NonFiniteState { t: 0.0, .. }),
        "{error:?}"
    );
    assert_eq!(
        error.to_string(),
        "non-finite state at t = 0 s: q0 (x) = NaN, qd0 (d_x) = -0.2"
    );
}

#[test]
fn a_singular_mass_matrix_during_a_run_is_an_error_at_the_time_it_happens() {
    let system = System::new(&VanishingMass);
    let (q0, qd0) = system.initial_state();
    for method in [
        Method::Rk4(Rk4 { step: 0.01 }),
        Method::DormandPrince(DormandPrince {
            max_step: 0.01,
            ..DormandPrince::default()
        }),
    ] {
        let settings = SimulationSettings {
            duration: 2.0,
            output_interval: 0.1,
            method,
        };
        let error = simulate(
            &system,
            &|_: f64, _: &[f64], _: &[f64], _: &mut [f64]| {},
            &q0,
            &qd0,
            &settings,
        )
        .unwrap_err();
        // x = t, so M = 1 - x first fails at a stage time in [1, 1.01] s.
        let Error::SingularMassMatrix { t, .. } = error else {
            panic!("unexpected {error:?}");
        };
        assert!((1.0 - 1e-12..=1.01 + 1e-12).contains(&t), "{error}");
        assert!(
            error.to_string().starts_with(&format!(
                "mass matrix is not positive definite at t = {t} s, q = [q0 (x) = "
            )),
            "{error}"
        );
    }
}

/// x' = x^2 from x(0) = 1: x = 1 / (1 - t) blows up at t = 1 s.
struct Riccati;

impl OdeSystem for Riccati {
    fn dimension(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        dxdt[0] = x[0] * x[0];
        Ok(())
    }
}

fn riccati(settings: DormandPrince) -> Result<f64> {
    let mut x = [1.0];
    integrate(
        &mut Riccati,
        &Method::DormandPrince(settings),
        &[0.0, 2.0],
        &mut x,
        |_, _| Ok(()),
    )?;
    Ok(x[0])
}

#[test]
fn a_blow_up_is_a_step_size_underflow_error() {
    let error = riccati(DormandPrince {
        min_step: 1e-9,
        ..DormandPrince::default()
    })
    .unwrap_err();
    let Error::StepSizeUnderflow { t, step, state, .. } = &error else {
        panic!("unexpected {error:?}");
    };
    assert!(*t > 0.99 && *t < 1.001 && *step < 1e-9, "{error}");
    assert!(state.get("x0").unwrap() > 100.0, "{error}");
    assert!(
        error.to_string().contains(&format!("at t = {t} s: x0 = ")),
        "{error}"
    );
}

#[test]
fn running_out_of_steps_is_an_error() {
    let error = riccati(DormandPrince {
        max_steps: 20,
        ..DormandPrince::default()
    })
    .unwrap_err();
    assert!(
        matches!(error, Error::TooManySteps { max_steps: 20, .. }),
        "{error:?}"
    );
    assert!(
        error
            .to_string()
            .starts_with("gave up after the maximum of 20 steps at t = "),
        "{error}"
    );
}

#[test]
fn settings_out_of_range_are_errors() {
    let invalid = [
        DormandPrince {
            rtol: 0.0,
            ..DormandPrince::default()
        },
        DormandPrince {
            atol: AbsoluteTolerance::Uniform(-1.0),
            ..DormandPrince::default()
        },
        DormandPrince {
            safety: 1.5,
            ..DormandPrince::default()
        },
        DormandPrince {
            min_step: f64::NAN,
            ..DormandPrince::default()
        },
        DormandPrince {
            max_step: 1e-13,
            ..DormandPrince::default()
        },
        DormandPrince {
            initial_step: Some(0.0),
            ..DormandPrince::default()
        },
        DormandPrince {
            max_steps: 0,
            ..DormandPrince::default()
        },
    ];
    for settings in invalid {
        let error = riccati(settings.clone()).unwrap_err();
        assert!(
            matches!(error, Error::InvalidSetting { .. }),
            "{settings:?}: {error:?}"
        );
    }
    let error = riccati(DormandPrince {
        atol: AbsoluteTolerance::PerComponent(vec![1e-9, 1e-9]),
        ..DormandPrince::default()
    })
    .unwrap_err();
    assert!(
        matches!(error, Error::Dimension { what: "atol", .. }),
        "{error:?}"
    );

    let rk4 = Method::Rk4(Rk4 { step: -0.1 });
    let error = integrate(&mut Riccati, &rk4, &[0.0, 0.5], &mut [1.0], |_, _| Ok(())).unwrap_err();
    assert!(matches!(error, Error::InvalidSetting { .. }), "{error:?}");
    let rk4 = Method::Rk4(Rk4 { step: 0.1 });
    let error = integrate(&mut Riccati, &rk4, &[0.0, 0.5, 0.5], &mut [1.0], |_, _| {
        Ok(())
    })
    .unwrap_err();
    assert_eq!(
        error.to_string(),
        "invalid setting output time 2 = 0.5: output times must be finite and strictly increasing"
    );
    let error = integrate(&mut Riccati, &rk4, &[0.0, 0.5], &mut [1.0, 2.0], |_, _| {
        Ok(())
    })
    .unwrap_err();
    assert!(matches!(error, Error::Dimension { .. }), "{error:?}");
}

// ---------------------------------------------------------------------------------------------
// Rosenbrock-W
// ---------------------------------------------------------------------------------------------

/// Stiff and non-autonomous with a closed form: x1' = -λ (x1 - cos t) - sin t, x2' = x1 - x2
/// from (1, 0), so x1 = cos t and x2 = (cos t + sin t - e^-t) / 2, with λ = 1e5 1/s. The
/// analytic Jacobian leaves out dF/dt, which a W-method does not need.
struct StiffLinear {
    analytic_jacobian: bool,
}

const LAMBDA: f64 = 1e5;

impl OdeSystem for StiffLinear {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
        dxdt[0] = -LAMBDA * (x[0] - t.cos()) - t.sin();
        dxdt[1] = x[0] - x[1];
        Ok(())
    }
    fn jacobian(&mut self, _t: f64, _x: &[f64], jacobian: &mut [f64]) -> Result<bool> {
        jacobian.copy_from_slice(&[-LAMBDA, 0.0, 1.0, -1.0]);
        Ok(self.analytic_jacobian)
    }
}

fn rosenbrock(rtol: f64, atol: f64) -> Method {
    Method::Rosenbrock(Rosenbrock {
        control: StepControl {
            rtol,
            atol: AbsoluteTolerance::Uniform(atol),
            ..StepControl::default()
        },
        jacobian_reuse: 1,
    })
}

/// The largest error against the closed form over 40 output times on [0, 4] s (interpolated
/// by the dense output), and the work done.
fn stiff_linear_error(method: &Method, analytic_jacobian: bool) -> (f64, occupant_runtime::Stats) {
    let mut ode = StiffLinear { analytic_jacobian };
    let times: Vec<f64> = (0..=40).map(|k| 0.1 * k as f64).collect();
    let mut x = [1.0, 0.0];
    let mut worst: f64 = 0.0;
    let stats = integrate(&mut ode, method, &times, &mut x, |t, x| {
        let exact = [t.cos(), 0.5 * (t.cos() + t.sin() - (-t).exp())];
        worst = worst
            .max((x[0] - exact[0]).abs())
            .max((x[1] - exact[1]).abs());
        Ok(())
    })
    .unwrap();
    (worst, stats)
}

/// With an error estimate of order 2 controlling a 3rd-order method, the global error scales
/// like the tolerance: dividing it by 8 divides the error by about 8, and the steps grow by
/// about 2, far below the λ h < 3.3 bound of an explicit method (about 120 000 steps). Finite
/// differences give the same result at n more right-hand sides per Jacobian.
#[test]
fn rosenbrock_error_is_proportional_to_the_tolerance_on_a_stiff_linear_system() {
    let levels: Vec<(f64, occupant_runtime::Stats)> = [1e-4, 1.25e-5, 1.5625e-6]
        .iter()
        .map(|&tol| stiff_linear_error(&rosenbrock(tol, tol), true))
        .collect();
    for (error, stats) in &levels {
        println!("error {error:.3e}, {stats:?}");
        assert!(stats.accepted_steps < 1000);
    }
    for pair in levels.windows(2) {
        let ratio = pair[0].0 / pair[1].0;
        assert!((4.0..16.0).contains(&ratio), "error ratio {ratio}");
    }
    let (fd_error, fd_stats) = stiff_linear_error(&rosenbrock(1.25e-5, 1.25e-5), false);
    println!("finite differences: error {fd_error:.3e}, {fd_stats:?}");
    assert!((fd_error / levels[1].0 - 1.0).abs() < 0.1);
    assert!(fd_stats.rhs_evaluations > levels[1].1.rhs_evaluations);
}

/// Van der Pol with μ = 1000 over 1 s (x1' = x2, x2' = μ (1 - x1^2) x2 - x1, from (2, 0)): its
/// slow branch is stiff (eigenvalue about -2 μ). Rosenbrock-W at rtol 1e-6 with its Jacobian against Dormand-Prince at
/// rtol 1e-12, at 100 output times.
#[test]
fn rosenbrock_matches_a_tight_dormand_prince_on_stiff_van_der_pol() {
    struct VanDerPol;
    const MU: f64 = 1000.0;
    impl OdeSystem for VanDerPol {
        fn dimension(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
            dxdt[0] = x[1];
            dxdt[1] = MU * (1.0 - x[0] * x[0]) * x[1] - x[0];
            Ok(())
        }
        fn jacobian(&mut self, _t: f64, x: &[f64], jacobian: &mut [f64]) -> Result<bool> {
            let row = [-2.0 * MU * x[0] * x[1] - 1.0, MU * (1.0 - x[0] * x[0])];
            jacobian.copy_from_slice(&[0.0, 1.0, row[0], row[1]]);
            Ok(true)
        }
    }
    let times: Vec<f64> = (0..=100).map(|k| 0.01 * k as f64).collect();
    let solve = |method: &Method| {
        let mut x = [2.0, 0.0];
        let mut samples = Vec::new();
        let stats = integrate(&mut VanDerPol, method, &times, &mut x, |_, x| {
            samples.push([x[0], x[1]]);
            Ok(())
        })
        .unwrap();
        (samples, stats)
    };
    let (reference, dp_stats) = solve(&Method::DormandPrince(DormandPrince {
        rtol: 1e-12,
        atol: AbsoluteTolerance::Uniform(1e-14),
        max_steps: 10_000_000,
        ..DormandPrince::default()
    }));
    let (samples, stats) = solve(&rosenbrock(1e-6, 1e-9));
    let worst = samples
        .iter()
        .zip(&reference)
        .map(|(a, b)| ((a[0] - b[0]).abs()).max((a[1] - b[1]).abs() / 100.0))
        .fold(0.0, f64::max);
    println!("Dormand-Prince {dp_stats:?}; Rosenbrock {stats:?}, worst difference {worst:.2e}");
    assert!(worst < 1e-4, "worst difference {worst}");
    assert!(stats.accepted_steps < dp_stats.accepted_steps);
}

/// A damped oscillator x'' = -x - 0.1 x' with the quadrature E' = x^2 (E = ∫ x^2), declared
/// as [`Structure`] or not. The eliminated positions change only round-off; Simpson's rule
/// for the quadrature leaves E about as accurate as x (against a tight Dormand-Prince), with
/// one evaluation of its rate alone per step and none in the stages.
#[test]
fn rosenbrock_with_structure_eliminates_positions_and_integrates_quadratures() {
    struct Damped {
        structured: bool,
    }
    impl OdeSystem for Damped {
        fn dimension(&self) -> usize {
            3
        }
        fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
            self.rhs_without_quadratures(t, x, dxdt)?;
            dxdt[2] = x[0] * x[0];
            Ok(())
        }
        fn rhs_without_quadratures(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<()> {
            dxdt[0] = x[1];
            dxdt[1] = -x[0] - 0.1 * x[1];
            Ok(())
        }
        fn quadrature_rates(&mut self, _t: f64, x: &[f64], rates: &mut [f64]) -> Result<()> {
            rates[0] = x[0] * x[0];
            Ok(())
        }
        fn jacobian(&mut self, _t: f64, x: &[f64], jacobian: &mut [f64]) -> Result<bool> {
            jacobian.copy_from_slice(&[0.0, 1.0, 0.0, -1.0, -0.1, 0.0, 2.0 * x[0], 0.0, 0.0]);
            Ok(true)
        }
        fn structure(&self) -> Structure {
            if self.structured {
                Structure {
                    second_order: 1,
                    quadratures: 1,
                }
            } else {
                Structure::default()
            }
        }
    }
    let times: Vec<f64> = (0..=50).map(|k| 0.2 * k as f64).collect();
    let solve = |method: &Method, structured: bool| {
        let mut x = [1.0, 0.0, 0.0];
        let stats = integrate(
            &mut Damped { structured },
            method,
            &times,
            &mut x,
            |_, _| Ok(()),
        )
        .unwrap();
        (x, stats)
    };
    let (reference, _) = solve(
        &Method::DormandPrince(DormandPrince {
            rtol: 1e-12,
            atol: AbsoluteTolerance::Uniform(1e-14),
            ..DormandPrince::default()
        }),
        false,
    );
    let method = rosenbrock(1e-6, 1e-9);
    let (plain, plain_stats) = solve(&method, false);
    let (structured, stats) = solve(&method, true);
    let error = |x: [f64; 3], i: usize| (x[i] - reference[i]).abs();
    println!(
        "plain {plain_stats:?}: errors {:.1e} {:.1e}; structured {stats:?}: errors {:.1e} {:.1e}",
        error(plain, 0),
        error(plain, 2),
        error(structured, 0),
        error(structured, 2)
    );
    assert!(error(plain, 0) < 1e-4 && error(structured, 0) < 1e-4);
    assert!(
        error(structured, 2) < 1e-4,
        "quadrature error {}",
        error(structured, 2)
    );
    assert_eq!(stats.quadrature_evaluations, stats.accepted_steps);
    assert_eq!(plain_stats.quadrature_evaluations, 0);
}
