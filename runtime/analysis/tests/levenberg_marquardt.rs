//! The bounded Levenberg-Marquardt solver against closed forms: the minima of Rosenbrock's and
//! Powell's singular functions, exact exponential-decay data, the normal-equation solution of a
//! seeded linear least-squares problem, bound-constrained minima with their KKT conditions, and
//! the error cases.

use nalgebra::{DMatrix, DVector};
use occupant_analysis::identification::{
    levenberg_marquardt, Bounds, Iteration, LmError, LmSettings, LmSolution, Residuals, Termination,
};

// ---------------------------------------------------------------------------------------------
// Problems and helpers
// ---------------------------------------------------------------------------------------------

/// Residuals from a closure, with the default finite-difference Jacobian; counts evaluations.
struct Closure<F> {
    count: usize,
    f: F,
    calls: usize,
}

impl<F: FnMut(&[f64], &mut [f64]) -> Result<(), String>> Closure<F> {
    fn new(count: usize, f: F) -> Self {
        Self { count, f, calls: 0 }
    }
}

impl<F: FnMut(&[f64], &mut [f64]) -> Result<(), String>> Residuals for Closure<F> {
    type Error = String;

    fn residual_count(&self) -> usize {
        self.count
    }

    fn residuals(&mut self, p: &[f64], r: &mut [f64]) -> Result<(), String> {
        self.calls += 1;
        (self.f)(p, r)
    }
}

/// Rosenbrock's function as least squares: r = [10 (p1 - p0^2), 1 - p0], minimum 0 at (1, 1).
fn rosenbrock(p: &[f64], r: &mut [f64]) -> Result<(), String> {
    r[0] = 10.0 * (p[1] - p[0] * p[0]);
    r[1] = 1.0 - p[0];
    Ok(())
}

/// Samples of y = a exp(-b t) + c, fitted for (a, b, c); `analytic` overrides the Jacobian.
struct Decay {
    t: Vec<f64>,
    y: Vec<f64>,
    analytic: bool,
    calls: usize,
}

const DECAY_TRUE: [f64; 3] = [3.0, 0.7, 0.5];

impl Decay {
    /// Exact data from `DECAY_TRUE` at t = 0, 0.25, ..., 6.
    fn new(analytic: bool) -> Self {
        let t: Vec<f64> = (0..=24).map(|k| 0.25 * k as f64).collect();
        let [a, b, c] = DECAY_TRUE;
        let y = t.iter().map(|&t| a * (-b * t).exp() + c).collect();
        Self {
            t,
            y,
            analytic,
            calls: 0,
        }
    }
}

/// The analytic Jacobian or, when `analytic` is false, the trait's default; a wrapper type
/// because a trait's default cannot be called from its override.
struct DecayProblem(Decay);

impl Residuals for Decay {
    type Error = String;

    fn residual_count(&self) -> usize {
        self.t.len()
    }

    fn residuals(&mut self, p: &[f64], r: &mut [f64]) -> Result<(), String> {
        self.calls += 1;
        for ((r, &t), &y) in r.iter_mut().zip(&self.t).zip(&self.y) {
            *r = p[0] * (-p[1] * t).exp() + p[2] - y;
        }
        Ok(())
    }
}

impl Residuals for DecayProblem {
    type Error = String;

    fn residual_count(&self) -> usize {
        self.0.residual_count()
    }

    fn residuals(&mut self, p: &[f64], r: &mut [f64]) -> Result<(), String> {
        self.0.residuals(p, r)
    }

    fn jacobian(
        &mut self,
        p: &[f64],
        r: &[f64],
        bounds: &Bounds,
        fd_step: f64,
        j: &mut DMatrix<f64>,
    ) -> Result<(), String> {
        if !self.0.analytic {
            return self.0.jacobian(p, r, bounds, fd_step, j);
        }
        for (k, &t) in self.0.t.iter().enumerate() {
            let e = (-p[1] * t).exp();
            j[(k, 0)] = e;
            j[(k, 1)] = -p[0] * t * e;
            j[(k, 2)] = 1.0;
        }
        Ok(())
    }
}

/// r = A p - b with the analytic Jacobian A.
struct Linear {
    a: DMatrix<f64>,
    b: DVector<f64>,
}

impl Residuals for Linear {
    type Error = String;

    fn residual_count(&self) -> usize {
        self.b.len()
    }

    fn residuals(&mut self, p: &[f64], r: &mut [f64]) -> Result<(), String> {
        let ap = &self.a * DVector::from_column_slice(p);
        for ((r, ap), b) in r.iter_mut().zip(ap.iter()).zip(self.b.iter()) {
            *r = ap - b;
        }
        Ok(())
    }

    fn jacobian(
        &mut self,
        _p: &[f64],
        _r: &[f64],
        _bounds: &Bounds,
        _fd_step: f64,
        j: &mut DMatrix<f64>,
    ) -> Result<(), String> {
        j.copy_from(&self.a);
        Ok(())
    }
}

/// Powell's singular function: r = [p0 + 10 p1, sqrt5 (p2 - p3), (p1 - 2 p2)^2,
/// sqrt10 (p0 - p3)^2], minimum 0 at the origin where the Jacobian has rank 2.
struct Powell;

impl Residuals for Powell {
    type Error = String;

    fn residual_count(&self) -> usize {
        4
    }

    fn residuals(&mut self, p: &[f64], r: &mut [f64]) -> Result<(), String> {
        r[0] = p[0] + 10.0 * p[1];
        r[1] = 5f64.sqrt() * (p[2] - p[3]);
        r[2] = (p[1] - 2.0 * p[2]).powi(2);
        r[3] = 10f64.sqrt() * (p[0] - p[3]).powi(2);
        Ok(())
    }

    fn jacobian(
        &mut self,
        p: &[f64],
        _r: &[f64],
        _bounds: &Bounds,
        _fd_step: f64,
        j: &mut DMatrix<f64>,
    ) -> Result<(), String> {
        let (s5, s10) = (5f64.sqrt(), 10f64.sqrt());
        let (u, v) = (p[1] - 2.0 * p[2], p[0] - p[3]);
        j.copy_from(&DMatrix::from_row_slice(
            4,
            4,
            &[
                1.0,
                10.0,
                0.0,
                0.0,
                0.0,
                0.0,
                s5,
                -s5,
                0.0,
                2.0 * u,
                -4.0 * u,
                0.0,
                2.0 * s10 * v,
                0.0,
                0.0,
                -2.0 * s10 * v,
            ],
        ));
        Ok(())
    }
}

/// A 64-bit linear congruential generator (Knuth's MMIX constants) for seeded test data.
struct Lcg(u64);

impl Lcg {
    /// The next value, uniform in [-1, 1).
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn solve<R: Residuals>(
    problem: &mut R,
    p0: &[f64],
    bounds: &Bounds,
) -> Result<LmSolution, LmError<R::Error>> {
    levenberg_marquardt(problem, p0, bounds, &LmSettings::default(), |_| {})
}

fn bounds(lower: &[f64], upper: &[f64]) -> Bounds {
    Bounds {
        lower: lower.to_vec(),
        upper: upper.to_vec(),
    }
}

/// Asserts |x_i - y_i| <= tolerance * max(|y_i|, 1) for every component.
fn assert_close(x: &[f64], y: &[f64], tolerance: f64, what: &str) {
    assert_eq!(x.len(), y.len(), "{what}: lengths");
    for (i, (x, y)) in x.iter().zip(y).enumerate() {
        assert!(
            (x - y).abs() <= tolerance * y.abs().max(1.0),
            "{what}: component {i} is {x:e}, expected {y:e} (tolerance {tolerance:e})"
        );
    }
}

/// Asserts that the solver converged rather than running out of iterations.
fn assert_converged(solution: &LmSolution, what: &str) {
    assert_ne!(
        solution.termination,
        Termination::MaxIterations,
        "{what}: {solution:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Unconstrained problems with closed-form minima
// ---------------------------------------------------------------------------------------------

#[test]
fn rosenbrock_converges_to_one_one() {
    let mut problem = Closure::new(2, rosenbrock);
    let solution = solve(&mut problem, &[-1.2, 1.0], &Bounds::unbounded(2)).unwrap();
    assert_converged(&solution, "Rosenbrock");
    assert_close(&solution.p, &[1.0, 1.0], 1e-8, "Rosenbrock minimum");
    assert!(solution.cost < 1e-20, "cost {:e}", solution.cost);
    let initial_cost = 0.5 * (4.4f64.powi(2) + 2.2f64.powi(2));
    assert!((solution.initial_cost - initial_cost).abs() <= 1e-14 * initial_cost);
    // Every residual evaluation is the solver's own or one finite difference per parameter.
    assert_eq!(
        problem.calls,
        solution.evaluations + 2 * solution.jacobians,
        "{solution:?}"
    );
}

#[test]
fn exponential_decay_is_recovered_with_both_jacobians() {
    let start = [1.0, 3.0, -1.0];
    let mut fits = Vec::new();
    for analytic in [false, true] {
        let mut problem = DecayProblem(Decay::new(analytic));
        let solution = solve(&mut problem, &start, &Bounds::unbounded(3)).unwrap();
        assert_converged(&solution, "decay");
        assert_close(&solution.p, &DECAY_TRUE, 1e-9, "decay parameters");
        let per_jacobian = if analytic { 0 } else { 3 };
        assert_eq!(
            problem.0.calls,
            solution.evaluations + per_jacobian * solution.jacobians
        );
        fits.push((solution, problem.0.calls));
    }
    let (fd, analytic) = (&fits[0], &fits[1]);
    assert_close(&analytic.0.p, &fd.0.p, 1e-9, "analytic against FD");
    assert!(
        analytic.1 < fd.1,
        "analytic Jacobian: {} residual evaluations, FD: {}",
        analytic.1,
        fd.1
    );
}

/// The analytic Jacobian: forward differences of `A p - b` carry rounding errors of
/// `sqrt(eps) |r|`, which move the minimum of a problem with nonzero residuals by about as much.
#[test]
fn linear_least_squares_matches_the_normal_equations() {
    let mut rng = Lcg(20070711);
    let (m, n) = (30, 6);
    let a = DMatrix::from_fn(m, n, |_, _| rng.next());
    let b = DVector::from_fn(m, |_, _| 3.0 * rng.next());
    let oracle = (a.transpose() * &a)
        .cholesky()
        .unwrap()
        .solve(&(a.transpose() * &b));
    let mut problem = Linear { a, b };
    let solution = solve(&mut problem, &[0.0; 6], &Bounds::unbounded(n)).unwrap();
    assert_converged(&solution, "linear");
    assert_close(
        &solution.p,
        oracle.as_slice(),
        1e-10,
        "least-squares solution",
    );
    let optimal_cost = 0.5 * (&problem.a * &oracle - &problem.b).norm_squared();
    assert!(optimal_cost > 1.0, "the residuals are not zero");
    assert!((solution.cost - optimal_cost).abs() <= 1e-12 * optimal_cost);
}

#[test]
fn powell_singular_function_reaches_zero() {
    let solution = solve(&mut Powell, &[3.0, -1.0, 0.0, 1.0], &Bounds::unbounded(4)).unwrap();
    assert_converged(&solution, "Powell");
    assert!(
        solution.cost < 1e-30,
        "cost {:e}: {solution:?}",
        solution.cost
    );
    assert_close(&solution.p, &[0.0; 4], 1e-9, "Powell minimum");
}

/// A trial point with non-finite residuals (log of a negative number) is a rejected step.
#[test]
fn non_finite_trial_residuals_are_rejected_steps() {
    let mut problem = Closure::new(1, |p: &[f64], r: &mut [f64]| {
        r[0] = p[0].ln();
        Ok(())
    });
    let solution = solve(&mut problem, &[10.0], &Bounds::unbounded(1)).unwrap();
    assert_converged(&solution, "log");
    assert_close(&solution.p, &[1.0], 1e-10, "root of ln p");
    // The first Gauss-Newton step, 10 - 10 ln 10 < 0, was rejected.
    assert!(
        solution.evaluations > solution.iterations + 1,
        "{solution:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Bounds
// ---------------------------------------------------------------------------------------------

#[test]
fn target_outside_the_box_ends_on_the_bound() {
    let mut problem = Closure::new(1, |p: &[f64], r: &mut [f64]| {
        r[0] = p[0] - 3.0;
        Ok(())
    });
    let solution = solve(&mut problem, &[0.0], &bounds(&[-10.0], &[2.0])).unwrap();
    assert_eq!(solution.p, [2.0]);
    assert_eq!(solution.at_upper, [true]);
    assert_eq!(solution.at_lower, [false]);
    assert_eq!(solution.termination, Termination::Gradient);
    // KKT: the gradient r dr/dp = -1 pushes out of the box, so the projected gradient is zero.
    assert_eq!(solution.residuals, [-1.0]);
    assert_eq!(solution.cost, 0.5);
}

/// r = [p0 + 2 p1 - 4, p0 - 1], minimum (1, 1.5) without bounds; with p0 >= 2 the minimum is
/// p0 = 2, p1 = (4 - p0) / 2 = 1, where dF/dp0 = 1 > 0 (pushing out) and dF/dp1 = 0.
#[test]
fn one_active_bound_and_one_interior_coordinate() {
    let mut problem = Closure::new(2, |p: &[f64], r: &mut [f64]| {
        r[0] = p[0] + 2.0 * p[1] - 4.0;
        r[1] = p[0] - 1.0;
        Ok(())
    });
    let solution = solve(
        &mut problem,
        &[5.0, -3.0],
        &bounds(&[2.0, -10.0], &[10.0, 10.0]),
    )
    .unwrap();
    assert_converged(&solution, "2-D bound");
    assert_eq!(solution.p[0], 2.0);
    assert_close(&solution.p[1..], &[1.0], 1e-10, "interior coordinate");
    assert_eq!(solution.at_lower, [true, false]);
    assert_eq!(solution.at_upper, [false, false]);
    let r = &solution.residuals;
    let gradient = [r[0] + r[1], 2.0 * r[0]];
    assert!(
        (gradient[0] - 1.0).abs() < 1e-10,
        "multiplier {}",
        gradient[0]
    );
    assert!(
        gradient[1].abs() < 1e-10,
        "interior gradient {}",
        gradient[1]
    );
}

/// y = a exp(-b t) with a in [0, 2], b in [0.1, 3], started at both upper bounds: the residual
/// function fails outside the box, and the true (2, 0.5) lies on a's upper bound.
#[test]
fn finite_differences_stay_inside_the_box() {
    let (lower, upper) = ([0.0, 0.1], [2.0, 3.0]);
    let t: Vec<f64> = (0..20).map(|k| 0.3 * k as f64).collect();
    let y: Vec<f64> = t.iter().map(|&t| 2.0 * (-0.5 * t).exp()).collect();
    let mut problem = Closure::new(t.len(), |p: &[f64], r: &mut [f64]| {
        for i in 0..2 {
            if !(lower[i] <= p[i] && p[i] <= upper[i]) {
                return Err(format!("parameter {i} = {} outside the box", p[i]));
            }
        }
        for ((r, &t), &y) in r.iter_mut().zip(&t).zip(&y) {
            *r = p[0] * (-p[1] * t).exp() - y;
        }
        Ok(())
    });
    let solution = solve(&mut problem, &upper, &bounds(&lower, &upper)).unwrap();
    assert_converged(&solution, "boxed decay");
    assert_close(&solution.p, &[2.0, 0.5], 1e-8, "boxed decay parameters");
    assert!(solution.cost < 1e-20, "cost {:e}", solution.cost);
}

// ---------------------------------------------------------------------------------------------
// Progress reports
// ---------------------------------------------------------------------------------------------

/// An owned copy of an [`Iteration`].
struct Report {
    iteration: usize,
    cost: f64,
    damping: f64,
    p: Vec<f64>,
    evaluations: usize,
}

#[test]
fn progress_is_reported_once_per_accepted_step_with_decreasing_cost() {
    let mut problem = Closure::new(2, rosenbrock);
    let mut reports: Vec<Report> = Vec::new();
    let solution = levenberg_marquardt(
        &mut problem,
        &[-1.2, 1.0],
        &Bounds::unbounded(2),
        &LmSettings::default(),
        |it: &Iteration<'_>| {
            reports.push(Report {
                iteration: it.iteration,
                cost: it.cost,
                damping: it.damping,
                p: it.p.to_vec(),
                evaluations: it.evaluations,
            })
        },
    )
    .unwrap();
    assert!(solution.iterations > 5, "{solution:?}");
    assert_eq!(reports.len(), solution.iterations);
    let mut previous_cost = solution.initial_cost;
    let mut previous_evaluations = 1;
    for (k, report) in reports.iter().enumerate() {
        assert_eq!(report.iteration, k + 1);
        assert!(
            report.cost < previous_cost,
            "step {}: cost {} after {previous_cost}",
            report.iteration,
            report.cost
        );
        assert!(report.damping > 0.0);
        assert!(report.evaluations > previous_evaluations);
        previous_cost = report.cost;
        previous_evaluations = report.evaluations;
    }
    let last = reports.last().unwrap();
    assert_eq!(last.cost, solution.cost);
    assert_eq!(last.p, solution.p);
    assert!(last.evaluations <= solution.evaluations);
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/// r = p - (1, 2).
fn target(p: &[f64], r: &mut [f64]) -> Result<(), String> {
    r[0] = p[0] - 1.0;
    r[1] = p[1] - 2.0;
    Ok(())
}

#[test]
fn invalid_bounds_and_starts_are_errors() {
    let error = solve(
        &mut Closure::new(2, target),
        &[0.0, 0.0],
        &bounds(&[0.0, 1.0], &[1.0, 0.5]),
    );
    assert_eq!(
        error.unwrap_err(),
        LmError::InvalidBounds {
            index: 1,
            lower: 1.0,
            upper: 0.5
        }
    );
    let error = solve(
        &mut Closure::new(2, target),
        &[0.0, 0.0],
        &bounds(&[f64::NAN, 0.0], &[1.0, 1.0]),
    );
    assert!(matches!(
        error,
        Err(LmError::InvalidBounds { index: 0, .. })
    ));
    let error = solve(
        &mut Closure::new(2, target),
        &[0.0, f64::NAN],
        &Bounds::unbounded(2),
    );
    assert_eq!(error.unwrap_err(), LmError::NonFiniteStart { index: 1 });
    let error = solve(
        &mut Closure::new(2, target),
        &[0.0, 3.0],
        &bounds(&[0.0, 0.0], &[1.0, 2.0]),
    );
    let error = error.unwrap_err();
    assert_eq!(
        error,
        LmError::StartOutsideBounds {
            index: 1,
            value: 3.0,
            lower: 0.0,
            upper: 2.0
        }
    );
    assert_eq!(
        error.to_string(),
        "parameter 1: the starting value 3 is outside [0, 2]"
    );
    let error = solve(
        &mut Closure::new(2, target),
        &[0.0, 0.0],
        &Bounds::unbounded(3),
    );
    assert!(matches!(
        error,
        Err(LmError::DimensionMismatch {
            expected: 2,
            found: 3,
            ..
        })
    ));
    let settings = LmSettings {
        step_tolerance: -1.0,
        ..LmSettings::default()
    };
    let error = levenberg_marquardt(
        &mut Closure::new(2, target),
        &[0.0, 0.0],
        &Bounds::unbounded(2),
        &settings,
        |_| {},
    );
    assert!(matches!(
        error,
        Err(LmError::InvalidSettings {
            name: "step_tolerance",
            ..
        })
    ));
}

#[test]
fn non_finite_residuals_at_the_start_are_an_error() {
    let mut problem = Closure::new(3, |p: &[f64], r: &mut [f64]| {
        r[0] = p[0];
        r[1] = p[0].sqrt();
        r[2] = f64::NAN;
        Ok(())
    });
    let error = solve(&mut problem, &[-1.0], &Bounds::unbounded(1)).unwrap_err();
    assert_eq!(error, LmError::NonFiniteResiduals { index: 1 });
    assert_eq!(problem.calls, 1);
}

#[test]
fn evaluation_errors_are_propagated() {
    // At the start.
    let mut problem = Closure::new(1, |_: &[f64], _: &mut [f64]| Err("no model".to_string()));
    let error = solve(&mut problem, &[0.0], &Bounds::unbounded(1)).unwrap_err();
    assert_eq!(error, LmError::Evaluation("no model".to_string()));
    assert_eq!(error.to_string(), "residual evaluation failed: no model");
    let _: &dyn std::error::Error = &error;
    // Mid-run, from the third call (a finite difference of the first Jacobian).
    let mut calls = 0;
    let mut problem = Closure::new(2, |p: &[f64], r: &mut [f64]| {
        calls += 1;
        if calls == 3 {
            return Err(format!("call {calls}"));
        }
        rosenbrock(p, r)
    });
    let error = solve(&mut problem, &[-1.2, 1.0], &Bounds::unbounded(2)).unwrap_err();
    assert_eq!(error, LmError::Evaluation("call 3".to_string()));
}
