//! The Lyapunov, CARE and Kalman filter solvers of `linear` against independent oracles: closed
//! forms (double integrator, scalar CARE), the Kronecker-product Lyapunov solution, residuals and
//! closed-loop spectra recomputed here for seeded random systems, and golden values from SciPy
//! for the 22-state design model (`tests/data/riccati/`, see its README).
//!
//! Regenerate the design problem with
//! `cargo test -p occupant-analysis --release --test riccati_problem -- --ignored
//! dump_design_problem` (it runs a crash), then its golden P with
//! `python3 tests/data/riccati/care_golden.py`.

use std::path::PathBuf;

use nalgebra::DMatrix;
use occupant_runtime::linear::{
    kalman_gain, solve_care, solve_lyapunov, KalmanFilterDesign, LinearError,
};

// ---------------------------------------------------------------------------------------------
// Oracles and helpers
// ---------------------------------------------------------------------------------------------

/// A 64-bit linear congruential generator (Knuth's MMIX constants) for seeded test matrices.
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

    /// An r x c matrix of uniform entries in [-1, 1).
    fn matrix(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        DMatrix::from_fn(r, c, |_, _| self.next())
    }

    /// A symmetric positive semidefinite n x n matrix F F^T of rank `rank`.
    fn gram(&mut self, n: usize, rank: usize) -> DMatrix<f64> {
        let f = self.matrix(n, rank);
        &f * f.transpose()
    }
}

/// ||X - Y||_F / ||Y||_F.
fn relative_error(x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
    (x - y).norm() / y.norm()
}

/// The largest real part of the eigenvalues of `m` (nalgebra's eigenvalues, not the solver's).
fn max_real_part(m: &DMatrix<f64>) -> f64 {
    m.complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// ||A P + P A^T - P C^T V^-1 C P + W||_F over the sum of the four terms' norms, recomputed.
fn kalman_residual(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    w: &DMatrix<f64>,
    v: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let ap = a * p;
    let pa = p * a.transpose();
    let pgp = p * c.transpose() * v.clone().try_inverse().unwrap() * c * p;
    (&ap + &pa - &pgp + w).norm() / (ap.norm() + pa.norm() + pgp.norm() + w.norm())
}

/// Checks a Kalman design against the Riccati residual, symmetry and semidefiniteness of P, the
/// gain K = P C^T V^-1 and the spectrum of A - K C, all recomputed here.
fn check_kalman(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    w: &DMatrix<f64>,
    v: &DMatrix<f64>,
    design: &KalmanFilterDesign,
) {
    let p = &design.p;
    let residual = kalman_residual(a, c, w, v, p);
    assert!(residual <= 1e-9, "residual {residual:e}");
    assert!(
        design.residual <= 1e-9,
        "reported residual {:e}",
        design.residual
    );
    assert!(
        (p - p.transpose()).norm() <= 1e-14 * p.norm(),
        "P not symmetric"
    );
    let min_eigenvalue = p.clone().symmetric_eigenvalues().min();
    assert!(
        min_eigenvalue >= -1e-10 * p.norm(),
        "P has eigenvalue {min_eigenvalue:e}"
    );
    let gain = p * c.transpose() * v.clone().try_inverse().unwrap();
    assert!(relative_error(&design.gain, &gain) <= 1e-12);
    let abscissa = max_real_part(&(a - &gain * c));
    assert!(
        abscissa < 0.0,
        "A - K C has an eigenvalue with real part {abscissa:e}"
    );
    // Loose: in the random problems the closed-loop eigenvalues have condition numbers up to
    // about 1e5 (numpy), and the solver computes them in balanced coordinates.
    assert!(
        (design.max_real_part - abscissa).abs() <= 1e-5 * abscissa.abs().max(1.0),
        "reported max real part {:e}, recomputed {abscissa:e}",
        design.max_real_part
    );
}

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data/riccati")
}

/// The matrix of a JSON array of rows.
fn from_json(value: &serde_json::Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(value.clone()).unwrap();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

fn read_json(name: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(data_dir().join(name)).unwrap();
    serde_json::from_str(&text).unwrap()
}

// ---------------------------------------------------------------------------------------------
// Closed forms
// ---------------------------------------------------------------------------------------------

/// The double integrator with Q = I, R = 1: X = [[√3, 1], [1, √3]].
#[test]
fn double_integrator_care() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let solution = solve_care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
    let s3 = 3f64.sqrt();
    let exact = DMatrix::from_row_slice(2, 2, &[s3, 1.0, 1.0, s3]);
    assert!(
        relative_error(&solution.x, &exact) <= 1e-13,
        "{}",
        solution.x
    );
    assert!(solution.residual <= 1e-14);
}

/// Its Kalman dual, position measured: A P + P A^T - P C^T C P + I = 0 gives
/// P = [[√3, 1], [1, √3]], K = [√3; 1] and A - K C with s^2 + √3 s + 1 (real parts -√3/2).
#[test]
fn double_integrator_kalman() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    let (w, v) = (DMatrix::identity(2, 2), DMatrix::identity(1, 1));
    let design = kalman_gain(&a, &c, &w, &v).unwrap();
    let s3 = 3f64.sqrt();
    let p = DMatrix::from_row_slice(2, 2, &[s3, 1.0, 1.0, s3]);
    assert!(relative_error(&design.p, &p) <= 1e-13, "{}", design.p);
    let k = DMatrix::from_row_slice(2, 1, &[s3, 1.0]);
    assert!(relative_error(&design.gain, &k) <= 1e-13);
    assert!((design.max_real_part + s3 / 2.0).abs() <= 1e-13);
    check_kalman(&a, &c, &w, &v, &design);
}

/// 2 a x - x^2 b^2 / r + q = 0: x = r (a + sqrt(a^2 + b^2 q / r)) / b^2, for unstable and stable
/// a, and q = 0 with a < 0 (x = 0) and a > 0 (x = 2 a r / b^2).
#[test]
fn scalar_care() {
    for (a, b, q, r) in [
        (3.0f64, 2.0, 5.0, 0.5),
        (-2.0, 0.5, 1.0, 4.0),
        (-1.0, 1.0, 0.0, 1.0),
        (0.7, 1.5, 0.0, 2.0),
    ] {
        let exact = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
        let m = |v: f64| DMatrix::from_element(1, 1, v);
        let solution = solve_care(&m(a), &m(b), &m(q), &m(r)).unwrap();
        let x = solution.x[(0, 0)];
        assert!(
            (x - exact).abs() <= 1e-14 * exact.abs().max(1.0),
            "a = {a}: x = {x}, exact {exact}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Random systems
// ---------------------------------------------------------------------------------------------

/// Seeded random Kalman designs, stable (A shifted left) and unstable (shifted right), with a
/// full-rank and a rank-deficient W.
#[test]
fn random_kalman_designs() {
    let mut rng = Lcg(20070711);
    for (n, p, shift, rank) in [
        (4, 1, -2.0, 4),
        (6, 2, 1.5, 6),
        (8, 1, 0.5, 3),
        (10, 3, -0.5, 10),
        (12, 2, 2.0, 5),
    ] {
        for _ in 0..4 {
            let a = rng.matrix(n, n) * 2.0 + DMatrix::identity(n, n) * shift;
            let c = rng.matrix(p, n);
            let w = rng.gram(n, rank);
            let v = rng.gram(p, p) + DMatrix::identity(p, p) * 0.1;
            let design = kalman_gain(&a, &c, &w, &v).unwrap_or_else(|e| panic!("n = {n}: {e}"));
            check_kalman(&a, &c, &w, &v, &design);
        }
    }
}

/// Seeded random control-form CAREs, checked against their residual and closed loop.
#[test]
fn random_care() {
    let mut rng = Lcg(42);
    for (n, m) in [(3, 1), (5, 2), (9, 3)] {
        let a = rng.matrix(n, n) * 3.0;
        let b = rng.matrix(n, m);
        let q = rng.gram(n, n);
        let r = rng.gram(m, m) + DMatrix::identity(m, m);
        let solution = solve_care(&a, &b, &q, &r).unwrap();
        let x = &solution.x;
        let g = &b * r.clone().try_inverse().unwrap() * b.transpose();
        let xa = x * &a;
        let xgx = x * &g * x;
        let residual =
            (xa.transpose() + &xa - &xgx + &q).norm() / (2.0 * xa.norm() + xgx.norm() + q.norm());
        assert!(
            residual <= 1e-9 && solution.residual <= 1e-9,
            "{residual:e}"
        );
        assert!(max_real_part(&(&a - &g * x)) < 0.0);
    }
}

// ---------------------------------------------------------------------------------------------
// Lyapunov
// ---------------------------------------------------------------------------------------------

/// A X + X A^T + Q = 0 against vec(X) = -(I ⊗ A + A ⊗ I)^-1 vec(Q) for a random stable A.
#[test]
fn lyapunov_matches_kronecker_solution() {
    let mut rng = Lcg(7);
    let n = 6;
    let a = rng.matrix(n, n) - DMatrix::identity(n, n) * 3.0;
    assert!(max_real_part(&a) < 0.0);
    let q = rng.gram(n, n) - rng.gram(n, 2);
    let x = solve_lyapunov(&a, &q).unwrap();
    let identity = DMatrix::<f64>::identity(n, n);
    let operator = identity.kronecker(&a) + a.kronecker(&identity);
    let vec_q = DMatrix::from_column_slice(n * n, 1, q.as_slice());
    let vec_x = operator.lu().solve(&(-vec_q)).unwrap();
    let kronecker = DMatrix::from_column_slice(n, n, vec_x.as_slice());
    assert!(relative_error(&x, &kronecker) <= 1e-12);
    let residual = (&a * &x + &x * a.transpose() + &q).norm() / q.norm();
    assert!(residual <= 1e-13, "{residual:e}");
}

/// The Lyapunov solver refuses an unstable A and an asymmetric Q.
#[test]
fn lyapunov_rejects_bad_input() {
    let a = DMatrix::from_row_slice(2, 2, &[0.5, 1.0, 0.0, -1.0]);
    assert!(matches!(
        solve_lyapunov(&a, &DMatrix::identity(2, 2)),
        Err(LinearError::NotStabilizing { max_real_part, .. }) if max_real_part == 0.5
    ));
    let q = DMatrix::from_row_slice(2, 2, &[1.0, 0.5, 0.0, 1.0]);
    assert!(matches!(
        solve_lyapunov(&-a, &q),
        Err(LinearError::Unsolvable { what: "Q", .. })
    ));
}

/// Errors as values: an undamped oscillator with nothing measured (Hamiltonian eigenvalues
/// ±i), an indefinite V, an asymmetric W and a wrong shape.
#[test]
fn kalman_rejects_bad_problems() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    let c = DMatrix::zeros(1, 2);
    let (w, v) = (DMatrix::identity(2, 2), DMatrix::identity(1, 1));
    assert!(matches!(
        kalman_gain(&a, &c, &w, &v),
        Err(LinearError::Unsolvable { .. })
    ));
    let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
    assert!(matches!(
        kalman_gain(&a, &c, &w, &-&v),
        Err(LinearError::Singular { .. })
    ));
    let asymmetric = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
    assert!(matches!(
        kalman_gain(&a, &c, &asymmetric, &v),
        Err(LinearError::Unsolvable { .. })
    ));
    assert!(matches!(
        kalman_gain(&a, &c, &DMatrix::identity(3, 3), &v),
        Err(LinearError::Dimension { .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// The 22-state design model
// ---------------------------------------------------------------------------------------------

/// The Kalman filter of the design model at its settled operating point against SciPy
/// (tests/data/riccati/design_22_golden.json). The problem is moderately conditioned
/// (first-order condition number about 8e4, numpy), and SciPy's own P has a relative residual of
/// 2.7e-11, whose Newton correction moves it by 2.1e-11: hence 1e-9 against SciPy's P and 1e-12
/// against that P after one Newton step (residual 5e-15) by SciPy's Lyapunov solver.
#[test]
fn design_model_matches_scipy() {
    let problem = read_json("design_22.json");
    let [a, c, w, v] = ["a", "c", "w", "v"].map(|k| from_json(&problem[k]));
    let golden = read_json("design_22_golden.json");
    let design = kalman_gain(&a, &c, &w, &v).unwrap();
    check_kalman(&a, &c, &w, &v, &design);
    let error = relative_error(&design.p, &from_json(&golden["p"]));
    let refined_error = relative_error(&design.p, &from_json(&golden["p_refined"]));
    println!(
        "design model: residual {:e}, relative error to SciPy {error:e} (refined \
         {refined_error:e}), {} sign iterations, {} refinements, max real part {} 1/s",
        design.residual, design.iterations, design.refinements, design.max_real_part
    );
    assert!(error <= 1e-9, "relative error to SciPy {error:e}");
    assert!(
        refined_error <= 1e-12,
        "relative error to refined SciPy {refined_error:e}"
    );
    let scipy_abscissa = golden["max_real_part"].as_f64().unwrap();
    assert!((design.max_real_part - scipy_abscissa).abs() <= 1e-9 * scipy_abscissa.abs());
}
