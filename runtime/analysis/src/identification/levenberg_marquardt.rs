//! Levenberg-Marquardt least squares with box bounds, for fitting a design model's uncertain
//! parameters: Moré's scaled method (MINPACK's diagonal scaling, damped steps by QR) with
//! Nielsen's damping update, and the bounds by an active set and projection onto the box.
//!
//! The cost is `F(p) = 0.5 |r(p)|^2`. Each iteration holds fixed the parameters at a bound whose
//! gradient component points out of the box, solves the damped Gauss-Newton system
//! `(J_F^T J_F + mu D_F^2) h = -J_F^T r` for the others (as the least-squares problem
//! `[J_F; sqrt(mu) D_F] h = [-r; 0]`, so the condition number is not squared), projects `p + h`
//! onto the box and judges the projected step by the ratio of actual to predicted reduction.
//! Rejected steps keep the Jacobian and its QR factorization; only the residuals are evaluated
//! again. All buffers are allocated before the first iteration.

use std::fmt;

use nalgebra::{DMatrix, DVector};

/// A least-squares problem: residuals `r(p)` (length [`residual_count`](Self::residual_count))
/// of parameters `p`, fitted by minimizing `0.5 |r|^2`.
pub trait Residuals {
    /// What a failed evaluation reports (passed on as [`LmError::Evaluation`]).
    type Error;

    /// The number of residuals, the same for every `p`.
    fn residual_count(&self) -> usize;

    /// Writes the residuals at `p` into `r` (length [`residual_count`](Self::residual_count)).
    fn residuals(&mut self, p: &[f64], r: &mut [f64]) -> Result<(), Self::Error>;

    /// The typical magnitude of parameter `_index` (finite, positive; default 1): the scale of
    /// the finite-difference step where the parameter itself is near zero.
    fn typical_magnitude(&self, _index: usize) -> f64 {
        1.0
    }

    /// Writes the residuals at each of `points` into the matching entry of `out` (each of
    /// length [`residual_count`](Self::residual_count)). The default evaluates them one after
    /// another; a problem whose evaluations are independent may run them in parallel.
    fn residuals_at(
        &mut self,
        points: &[Vec<f64>],
        out: &mut [Vec<f64>],
    ) -> Result<(), Self::Error> {
        for (p, r) in points.iter().zip(out) {
            self.residuals(p, r)?;
        }
        Ok(())
    }

    /// Writes `dr/dp` (`r.len() x p.len()`, resized if it has another shape) at `p` into `j`,
    /// where `r` are the residuals at `p`.
    ///
    /// The default takes forward differences, one residual evaluation per parameter (all
    /// through one [`residuals_at`](Self::residuals_at)), with the step
    /// `h_i = fd_step * max(|p_i|, typical_magnitude(i))` taken backwards when `p_i + h_i`
    /// would leave the bounds (towards the farther bound when the box is narrower than the
    /// step), so it never evaluates outside the box; a parameter with equal bounds gets a zero
    /// column.
    fn jacobian(
        &mut self,
        p: &[f64],
        r: &[f64],
        bounds: &Bounds,
        fd_step: f64,
        j: &mut DMatrix<f64>,
    ) -> Result<(), Self::Error> {
        let m = r.len();
        if j.shape() != (m, p.len()) {
            *j = DMatrix::zeros(m, p.len());
        }
        // (parameter, step actually taken, exact in floating point) of each non-zero column.
        let mut steps = Vec::new();
        let mut points = Vec::new();
        for (i, &pi) in p.iter().enumerate() {
            let lower = bounds.lower.get(i).copied().unwrap_or(f64::NEG_INFINITY);
            let upper = bounds.upper.get(i).copied().unwrap_or(f64::INFINITY);
            let h = fd_step * pi.abs().max(self.typical_magnitude(i));
            let xi = difference_point(pi, h, lower, upper);
            j.column_mut(i).fill(0.0);
            if xi != pi {
                let mut x = p.to_vec();
                x[i] = xi;
                points.push(x);
                steps.push((i, xi - pi));
            }
        }
        let mut values = vec![vec![0.0; m]; points.len()];
        self.residuals_at(&points, &mut values)?;
        for ((i, step), value) in steps.into_iter().zip(values) {
            for ((c, v), &ri) in j.column_mut(i).iter_mut().zip(value).zip(r) {
                *c = (v - ri) / step;
            }
        }
        Ok(())
    }
}

/// Where a forward difference of step `h` from `p` evaluates inside `[lower, upper]`: `p + h`,
/// else `p - h`, else the farther bound.
fn difference_point(p: f64, h: f64, lower: f64, upper: f64) -> f64 {
    let forward = p + h;
    if forward <= upper {
        return forward;
    }
    let backward = p - h;
    if backward >= lower {
        return backward;
    }
    if upper - p >= p - lower {
        upper
    } else {
        lower
    }
}

/// Box bounds `lower <= p <= upper`, one pair per parameter; either side may be infinite.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

impl Bounds {
    /// No bounds on `n` parameters.
    pub fn unbounded(n: usize) -> Self {
        Self {
            lower: vec![f64::NEG_INFINITY; n],
            upper: vec![f64::INFINITY; n],
        }
    }
}

/// The diagonal scaling D of the damped step `(J^T J + mu D^T D) s = -J^T r`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scaling {
    /// Moré's: the Jacobian's column norms, never decreasing. Invariant under rescaling the
    /// parameters, but weakly determined parameters take long steps.
    Jacobian,
    /// Levenberg's: the identity, for parameters already scaled to order 1, which then all
    /// take steps of about the same size.
    Unit,
}

/// When to stop and how to start. Tolerances are finite and nonnegative (zero disables a test).
#[derive(Debug, Clone, PartialEq)]
pub struct LmSettings {
    /// The most accepted steps.
    pub max_iterations: usize,
    /// Stop when every free component of the gradient `J^T r` is at most this times the norms of
    /// its Jacobian column and of `r` (the cosine of their angle, as MINPACK's `gtol`). It bounds
    /// the parameter error by about `gradient_tolerance |r| / sigma_min(J)`, hence the small
    /// default; forward-difference gradients rarely get below `sqrt(fd_step)`-ish cosines, and
    /// then the step and cost tests stop the fit.
    pub gradient_tolerance: f64,
    /// Stop when a step's scaled norm `|D s|` is at most this times `|D p| + step_tolerance`.
    pub step_tolerance: f64,
    /// Stop when an accepted step reduces the cost by at most this fraction of it. Before that
    /// step the parameters were within about `sqrt(2 cost_tolerance cost) / sigma_min(J)` of a
    /// minimum with nonzero residuals, hence a default near rounding.
    pub cost_tolerance: f64,
    /// The first damping `mu`, relative to `D^2`, which starts as the diagonal of `J^T J`
    /// (Marquardt's `tau`: 1e-3 when the start is believed good, up to 1 when it is poor).
    pub initial_damping: f64,
    /// The diagonal scaling D of the damping and of the step test.
    pub scaling: Scaling,
    /// The relative forward-difference step of the default Jacobian: `sqrt(machine epsilon)`
    /// balances truncation against rounding for residuals accurate to machine precision; take
    /// the square root of the residuals' relative accuracy when they are noisier (simulations
    /// with adaptive steps).
    pub fd_step: f64,
}

impl Default for LmSettings {
    /// At most 200 accepted steps; gradient tolerance 1e-12, step tolerance 1e-10, cost
    /// tolerance 1e-14 (dimensionless); initial damping 1e-3 (a start believed good); Moré's
    /// Jacobian scaling ([`Scaling::Jacobian`]); forward-difference step sqrt(machine
    /// epsilon), about 1.5e-8 relative.
    fn default() -> Self {
        Self {
            max_iterations: 200,
            gradient_tolerance: 1e-12,
            step_tolerance: 1e-10,
            cost_tolerance: 1e-14,
            initial_damping: 1e-3,
            scaling: Scaling::Jacobian,
            fd_step: f64::EPSILON.sqrt(),
        }
    }
}

/// The state after an accepted step, for progress reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Iteration<'a> {
    /// Accepted steps so far, counted from 1.
    pub iteration: usize,
    /// `0.5 |r|^2` at `p`.
    pub cost: f64,
    /// The damping for the next step, relative to `D^2`.
    pub damping: f64,
    /// The parameters.
    pub p: &'a [f64],
    /// Residual evaluations by the solver so far (see [`LmSolution::evaluations`]).
    pub evaluations: usize,
}

/// Why the solver stopped (failures are [`LmError`]s; all but `MaxIterations` mean converged).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// The projected gradient met the gradient tolerance (or the residuals are zero).
    Gradient,
    /// The step met the step tolerance, or the damping grew without bound because no step
    /// reduced the cost.
    Step,
    /// An accepted step's relative cost reduction met the cost tolerance.
    Cost,
    /// The accepted steps reached `max_iterations`.
    MaxIterations,
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Gradient => "the projected gradient is within the gradient tolerance",
            Self::Step => "the step is within the step tolerance",
            Self::Cost => "the relative cost reduction is within the cost tolerance",
            Self::MaxIterations => "the iteration limit was reached",
        })
    }
}

/// The result of [`levenberg_marquardt`].
#[derive(Debug, Clone, PartialEq)]
pub struct LmSolution {
    /// The parameters, inside the bounds.
    pub p: Vec<f64>,
    /// `0.5 |r|^2` at `p`.
    pub cost: f64,
    /// `0.5 |r|^2` at the start.
    pub initial_cost: f64,
    /// The residuals at `p`.
    pub residuals: Vec<f64>,
    /// Accepted steps.
    pub iterations: usize,
    /// Residual evaluations by the solver (the start and trial points); those a
    /// [`Residuals::jacobian`] makes (one per parameter with the default) are not counted.
    pub evaluations: usize,
    /// Jacobian evaluations.
    pub jacobians: usize,
    pub termination: Termination,
    /// Which parameters end exactly at their lower bound.
    pub at_lower: Vec<bool>,
    /// Which parameters end exactly at their upper bound.
    pub at_upper: Vec<bool>,
}

/// Why [`levenberg_marquardt`] failed; `E` is the problem's own evaluation error.
#[derive(Debug, Clone, PartialEq)]
pub enum LmError<E> {
    /// A setting is out of range (NaN, negative, or zero where it must be positive).
    InvalidSettings { name: &'static str, value: f64 },
    /// A bound is NaN or `lower > upper`.
    InvalidBounds {
        index: usize,
        lower: f64,
        upper: f64,
    },
    /// A typical magnitude is not finite and positive.
    InvalidTypicalMagnitude { index: usize, value: f64 },
    /// A starting parameter is NaN or infinite.
    NonFiniteStart { index: usize },
    /// A starting parameter is outside its bounds.
    StartOutsideBounds {
        index: usize,
        value: f64,
        lower: f64,
        upper: f64,
    },
    /// Residual `index` is not finite at the start (trial points with non-finite residuals are
    /// rejected steps instead).
    NonFiniteResiduals { index: usize },
    /// Jacobian entry (`row`, `column`) is not finite after `iteration` accepted steps.
    NonFiniteJacobian {
        iteration: usize,
        row: usize,
        column: usize,
    },
    /// A length or a Jacobian dimension disagrees with the parameters or the residual count.
    DimensionMismatch {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    /// The problem's residual or Jacobian evaluation failed.
    Evaluation(E),
}

impl<E: fmt::Display> fmt::Display for LmError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidSettings { name, value } => {
                write!(
                    f,
                    "Levenberg-Marquardt setting {name} = {value} is out of range"
                )
            }
            Self::InvalidBounds {
                index,
                lower,
                upper,
            } => write!(f, "parameter {index}: invalid bounds [{lower}, {upper}]"),
            Self::InvalidTypicalMagnitude { index, value } => write!(
                f,
                "parameter {index}: typical magnitude {value} is not finite and positive"
            ),
            Self::NonFiniteStart { index } => {
                write!(f, "parameter {index}: the starting value is not finite")
            }
            Self::StartOutsideBounds {
                index,
                value,
                lower,
                upper,
            } => write!(
                f,
                "parameter {index}: the starting value {value} is outside [{lower}, {upper}]"
            ),
            Self::NonFiniteResiduals { index } => {
                write!(f, "residual {index} is not finite at the start")
            }
            Self::NonFiniteJacobian {
                iteration,
                row,
                column,
            } => write!(
                f,
                "Jacobian entry ({row}, {column}) is not finite after {iteration} \
                 Levenberg-Marquardt steps"
            ),
            Self::DimensionMismatch {
                what,
                expected,
                found,
            } => write!(f, "{what}: expected {expected}, found {found}"),
            Self::Evaluation(e) => write!(f, "residual evaluation failed: {e}"),
        }
    }
}

/// Without a `source()`: the problem's error `E` need only be displayable (a `String` will do),
/// and its message is part of this one's.
impl<E: fmt::Debug + fmt::Display> std::error::Error for LmError<E> {}

/// Minimizes `0.5 |r(p)|^2` over `bounds` from `p0`, calling `progress` after each accepted step.
///
/// Invalid settings, bounds or start, non-finite residuals at the start, non-finite Jacobians and
/// failed evaluations are errors; a trial point with non-finite residuals is a rejected step.
pub fn levenberg_marquardt<R: Residuals>(
    problem: &mut R,
    p0: &[f64],
    bounds: &Bounds,
    settings: &LmSettings,
    mut progress: impl FnMut(&Iteration<'_>),
) -> Result<LmSolution, LmError<R::Error>> {
    validate(problem, p0, bounds, settings)?;
    let (lower, upper) = (bounds.lower.as_slice(), bounds.upper.as_slice());
    let n = p0.len();
    let m = problem.residual_count();

    let mut p = p0.to_vec();
    let mut r = DVector::zeros(m);
    problem
        .residuals(&p, r.as_mut_slice())
        .map_err(LmError::Evaluation)?;
    let mut evaluations = 1;
    if let Some(index) = r.iter().position(|v| !v.is_finite()) {
        return Err(LmError::NonFiniteResiduals { index });
    }
    let mut cost = 0.5 * r.norm_squared();
    let initial_cost = cost;

    // Buffers: the Jacobian, its free columns (then their QR), the damped system.
    let mut j = DMatrix::zeros(m, n);
    let mut gradient = DVector::zeros(n);
    let mut column_norms = vec![0.0; n];
    let mut scale = vec![0.0; n];
    let mut free = Vec::with_capacity(n);
    let mut jf = vec![0.0; m * n];
    let mut qtr = vec![0.0; m];
    let mut damped = vec![0.0; (m.min(n) + n) * n];
    let mut rhs = vec![0.0; m.min(n) + n];
    let mut p_trial = p.clone();
    let mut step = DVector::zeros(n);
    let mut j_step = DVector::zeros(m);
    let mut r_trial = DVector::zeros(m);

    let mut mu = settings.initial_damping;
    let mut nu = 2.0;
    let mut iterations = 0;
    let mut jacobians = 0;
    let termination = 'outer: loop {
        problem
            .jacobian(&p, r.as_slice(), bounds, settings.fd_step, &mut j)
            .map_err(LmError::Evaluation)?;
        jacobians += 1;
        for (what, expected, found) in [
            ("Jacobian rows", m, j.nrows()),
            ("Jacobian columns", n, j.ncols()),
        ] {
            if found != expected {
                return Err(LmError::DimensionMismatch {
                    what,
                    expected,
                    found,
                });
            }
        }
        if let Some(k) = j.iter().position(|v| !v.is_finite()) {
            return Err(LmError::NonFiniteJacobian {
                iteration: iterations,
                row: k % m,
                column: k / m,
            });
        }

        // Moré's scaling: the column norms, never decreasing, 1 for a column that starts zero.
        for (i, column) in j.column_iter().enumerate() {
            column_norms[i] = column.norm();
            scale[i] = match settings.scaling {
                Scaling::Jacobian => f64::max(scale[i], column_norms[i]),
                Scaling::Unit => 1.0,
            };
            if scale[i] == 0.0 {
                scale[i] = 1.0;
            }
        }
        gradient.gemv_tr(1.0, &j, &r, 0.0);

        // The active set (held at a bound the gradient pushes out of) and the gradient test on
        // the free components, which make up the projected gradient.
        let r_norm = r.norm();
        if r_norm == 0.0 {
            break Termination::Gradient;
        }
        free.clear();
        let mut worst_cosine = 0.0_f64;
        for i in 0..n {
            let g = gradient[i];
            if (p[i] <= lower[i] && g > 0.0) || (p[i] >= upper[i] && g < 0.0) {
                continue;
            }
            free.push(i);
            if column_norms[i] > 0.0 {
                worst_cosine = worst_cosine.max(g.abs() / (column_norms[i] * r_norm));
            }
        }
        if worst_cosine <= settings.gradient_tolerance {
            break Termination::Gradient;
        }
        if iterations >= settings.max_iterations {
            break Termination::MaxIterations;
        }

        // QR of the free columns, once per Jacobian: J_F = Q R, qtr = -Q^T r.
        let nf = free.len();
        let k = m.min(nf);
        for (c, &i) in free.iter().enumerate() {
            jf[c * m..(c + 1) * m].copy_from_slice(&j.as_slice()[i * m..(i + 1) * m]);
        }
        for (q, &ri) in qtr.iter_mut().zip(r.iter()) {
            *q = -ri;
        }
        householder_qr(&mut jf[..m * nf], m, nf, &mut qtr);

        loop {
            // The damped step on the free set: least squares [R; sqrt(mu) D_F] h = [qtr; 0].
            let rows = k + nf;
            let system = &mut damped[..rows * nf];
            system.fill(0.0);
            for c in 0..nf {
                let column = &mut system[c * rows..(c + 1) * rows];
                let top = (c + 1).min(k);
                column[..top].copy_from_slice(&jf[c * m..c * m + top]);
                column[k + c] = mu.sqrt() * scale[free[c]];
            }
            let rhs = &mut rhs[..rows];
            rhs[..k].copy_from_slice(&qtr[..k]);
            rhs[k..].fill(0.0);
            householder_qr(system, rows, nf, rhs);
            let solved = back_substitute(system, rows, nf, rhs);

            // The trial point, projected onto the box, and the model's prediction for it.
            p_trial.copy_from_slice(&p);
            if solved {
                for (c, &i) in free.iter().enumerate() {
                    p_trial[i] = (p[i] + rhs[c]).max(lower[i]).min(upper[i]);
                }
            }
            for i in 0..n {
                step[i] = p_trial[i] - p[i];
            }
            j_step.gemv(1.0, &j, &step, 0.0);
            let predicted = -(gradient.dot(&step) + 0.5 * j_step.norm_squared());
            let step_norm = scaled_norm(&scale, step.as_slice());

            let evaluated = solved && step_norm > 0.0 && predicted > 0.0;
            let mut trial_cost = f64::NAN;
            if evaluated {
                problem
                    .residuals(&p_trial, r_trial.as_mut_slice())
                    .map_err(LmError::Evaluation)?;
                evaluations += 1;
                if r_trial.iter().all(|v| v.is_finite()) {
                    trial_cost = 0.5 * r_trial.norm_squared();
                }
            }

            if trial_cost < cost {
                let reduction = cost - trial_cost;
                let rho = reduction / predicted;
                mu *= f64::max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0).powi(3));
                nu = 2.0;
                std::mem::swap(&mut p, &mut p_trial);
                std::mem::swap(&mut r, &mut r_trial);
                let previous_cost = cost;
                cost = trial_cost;
                iterations += 1;
                progress(&Iteration {
                    iteration: iterations,
                    cost,
                    damping: mu,
                    p: &p,
                    evaluations,
                });
                if step_is_small(&scale, &p, step_norm, settings.step_tolerance) {
                    break 'outer Termination::Step;
                }
                if reduction <= settings.cost_tolerance * previous_cost {
                    break 'outer Termination::Cost;
                }
                continue 'outer;
            }

            // Rejected: a failed evaluated step this small cannot be improved on.
            if evaluated && step_is_small(&scale, &p, step_norm, settings.step_tolerance) {
                break 'outer Termination::Step;
            }
            mu *= nu;
            nu *= 2.0;
            if !mu.is_finite() {
                break 'outer Termination::Step;
            }
        }
    };

    let at_lower = p.iter().zip(lower).map(|(x, l)| x == l).collect();
    let at_upper = p.iter().zip(upper).map(|(x, u)| x == u).collect();
    Ok(LmSolution {
        p,
        cost,
        initial_cost,
        residuals: r.as_slice().to_vec(),
        iterations,
        evaluations,
        jacobians,
        termination,
        at_lower,
        at_upper,
    })
}

/// Checks the settings, the dimensions, the bounds, the typical magnitudes and the start.
fn validate<R: Residuals>(
    problem: &R,
    p0: &[f64],
    bounds: &Bounds,
    settings: &LmSettings,
) -> Result<(), LmError<R::Error>> {
    let checks = [
        (
            "gradient_tolerance",
            settings.gradient_tolerance,
            settings.gradient_tolerance >= 0.0,
        ),
        (
            "step_tolerance",
            settings.step_tolerance,
            settings.step_tolerance >= 0.0,
        ),
        (
            "cost_tolerance",
            settings.cost_tolerance,
            settings.cost_tolerance >= 0.0,
        ),
        (
            "initial_damping",
            settings.initial_damping,
            settings.initial_damping > 0.0,
        ),
        ("fd_step", settings.fd_step, settings.fd_step > 0.0),
    ];
    for (name, value, in_range) in checks {
        if !in_range || !value.is_finite() {
            return Err(LmError::InvalidSettings { name, value });
        }
    }
    for (what, found) in [
        ("lower bounds", bounds.lower.len()),
        ("upper bounds", bounds.upper.len()),
    ] {
        if found != p0.len() {
            return Err(LmError::DimensionMismatch {
                what,
                expected: p0.len(),
                found,
            });
        }
    }
    for (index, (&value, (&lower, &upper))) in p0
        .iter()
        .zip(bounds.lower.iter().zip(&bounds.upper))
        .enumerate()
    {
        if lower.is_nan() || upper.is_nan() || lower > upper {
            return Err(LmError::InvalidBounds {
                index,
                lower,
                upper,
            });
        }
        let typical = problem.typical_magnitude(index);
        let typical_valid = typical.is_finite() && typical > 0.0;
        if !typical_valid {
            return Err(LmError::InvalidTypicalMagnitude {
                index,
                value: typical,
            });
        }
        if !value.is_finite() {
            return Err(LmError::NonFiniteStart { index });
        }
        if value < lower || value > upper {
            return Err(LmError::StartOutsideBounds {
                index,
                value,
                lower,
                upper,
            });
        }
    }
    Ok(())
}

/// `|D s| <= tolerance * (|D p| + tolerance)`, MINPACK's relative step test with a floor.
fn step_is_small(scale: &[f64], p: &[f64], step_norm: f64, tolerance: f64) -> bool {
    step_norm <= tolerance * (scaled_norm(scale, p) + tolerance)
}

/// `|D x|` for the diagonal scaling `D`.
fn scaled_norm(scale: &[f64], x: &[f64]) -> f64 {
    scale
        .iter()
        .zip(x)
        .map(|(d, x)| (d * x).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Householder QR in place: the column-major `rows x cols` matrix `a` becomes R in its upper
/// triangle (the strict lower triangle is left as scratch) and `b` (length `rows`) becomes
/// `Q^T b`.
fn householder_qr(a: &mut [f64], rows: usize, cols: usize, b: &mut [f64]) {
    for k in 0..cols.min(rows) {
        let (done, rest) = a.split_at_mut((k + 1) * rows);
        let v = &mut done[k * rows + k..];
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        // H = I - tau v v^T maps the column onto alpha e_1; alpha's sign avoids cancellation.
        let alpha = if v[0] > 0.0 { -norm } else { norm };
        v[0] -= alpha;
        let tau = 1.0 / (-alpha * v[0]);
        for column in rest.chunks_exact_mut(rows) {
            reflect(v, &mut column[k..], tau);
        }
        reflect(v, &mut b[k..], tau);
        v[0] = alpha;
    }
}

/// `x <- (I - tau v v^T) x`.
fn reflect(v: &[f64], x: &mut [f64], tau: f64) {
    let s = tau * v.iter().zip(x.iter()).map(|(v, x)| v * x).sum::<f64>();
    for (x, v) in x.iter_mut().zip(v) {
        *x -= s * v;
    }
}

/// Solves `R x = b[..n]` in place for the upper triangle of the column-major `rows x n` matrix
/// `r`; false when a pivot is zero or the solution is not finite.
fn back_substitute(r: &[f64], rows: usize, n: usize, b: &mut [f64]) -> bool {
    for i in (0..n).rev() {
        let mut s = b[i];
        for c in i + 1..n {
            s -= r[c * rows + i] * b[c];
        }
        b[i] = s / r[i * rows + i];
        if !b[i].is_finite() {
            return false;
        }
    }
    true
}
