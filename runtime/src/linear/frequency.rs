//! Frequency responses G(j 2 pi f) = C (j 2 pi f I - A)^-1 B + D of LTI state-space models, and
//! their Bode form. Frequencies in Hz, magnitudes in dB, phases in degrees.
//!
//! The fast path reduces A once to upper Hessenberg form and then costs O(n^2) per frequency
//! (Laub 1981); the dense path factors j omega I - A per frequency and serves as its reference.

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix, DMatrixView};

use super::error::{ensure_finite, ensure_shape, LinearError, LinearResult};

/// What [`LinearError::Singular`] names when a frequency hits an eigenvalue of A.
const SHIFTED_MATRIX: &str = "j 2 pi f I - A at a requested frequency";

/// Frequency response G(j 2 pi f) = C (j 2 pi f I - A)^-1 B + D at each frequency (Hz):
/// [`at(k)`](Self::at) is the p x m matrix at `frequencies[k]`.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyResponse {
    /// The frequencies (Hz), as requested.
    pub frequencies: Vec<f64>,
    /// p and m.
    shape: (usize, usize),
    /// G at each frequency, column-major p x m blocks one after another (one allocation).
    values: Vec<Complex<f64>>,
}

impl FrequencyResponse {
    /// G at `frequencies[k]`, outputs x inputs. Panics if `k` is out of range.
    pub fn at(&self, k: usize) -> DMatrixView<'_, Complex<f64>> {
        let (p, m) = self.shape;
        DMatrixView::from_slice(&self.values[k * p * m..(k + 1) * p * m], p, m)
    }

    /// The SISO channel from `input` to `output` along the frequencies, e.g. for [`bode`].
    /// Panics if either index is out of range.
    pub fn channel(&self, output: usize, input: usize) -> Vec<Complex<f64>> {
        (0..self.frequencies.len())
            .map(|k| self.at(k)[(output, input)])
            .collect()
    }
}

/// Frequency response by one orthogonal Hessenberg reduction A = Q H Q^T, then per frequency an
/// O(n^2) LU factorization P L U = j omega I - H by Gaussian elimination with adjacent-row
/// pivoting, and G = D + (C Q U^-1) (L^-1 P^T Q^T B). Allocates nothing inside the frequency
/// loop. Fails on bad shapes, non-finite data, or a frequency at an eigenvalue of A
/// ([`LinearError::Singular`]).
pub fn frequency_response(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    frequencies_hz: &[f64],
) -> LinearResult<FrequencyResponse> {
    validate(a, b, c, d, frequencies_hz)?;
    let (q, h) = hessenberg(a);
    let form = HessenbergForm {
        neg_h: (-h).transpose().as_slice().to_vec(),
        qtb: q.transpose() * b,
        cq: (c * &q).transpose(),
        a_norm: a.norm(),
    };
    let mut scratch = Scratch::new(a.nrows(), b.ncols(), c.nrows());
    let mut values = Vec::with_capacity(frequencies_hz.len() * d.len());
    for &f in frequencies_hz {
        factor_shifted(&form, TAU * f, &mut scratch)?;
        solve_left(&form, &mut scratch);
        push_output(&scratch, d, &mut values);
    }
    Ok(FrequencyResponse {
        frequencies: frequencies_hz.to_vec(),
        shape: d.shape(),
        values,
    })
}

/// Reference frequency response: a dense complex LU factorization (partial pivoting) of
/// j omega I - A per frequency on the original A, independent of the Hessenberg path. O(n^3)
/// per frequency; same errors as [`frequency_response`].
pub fn frequency_response_dense(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    frequencies_hz: &[f64],
) -> LinearResult<FrequencyResponse> {
    validate(a, b, c, d, frequencies_hz)?;
    let (b, c, d) = (complexify(b), complexify(c), complexify(d));
    let a_norm = a.norm();
    let mut values = Vec::with_capacity(frequencies_hz.len() * d.len());
    for &f in frequencies_hz {
        let omega = TAU * f;
        let shifted = DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| {
            Complex::new(-a[(i, j)], if i == j { omega } else { 0.0 })
        });
        let x = solve_dense(shifted, &b, a_norm, omega)?;
        values.extend_from_slice(output_map(&c, &x, &d).as_slice());
    }
    Ok(FrequencyResponse {
        frequencies: frequencies_hz.to_vec(),
        shape: d.shape(),
        values,
    })
}

/// Solves `shifted` X = `b` (shifted = j omega I - A) by LU with partial pivoting. An empty
/// system has the empty solution, which nalgebra's LU solve does not handle.
fn solve_dense(
    shifted: DMatrix<Complex<f64>>,
    b: &DMatrix<Complex<f64>>,
    a_norm: f64,
    omega: f64,
) -> LinearResult<DMatrix<Complex<f64>>> {
    if shifted.is_empty() {
        return Ok(b.clone());
    }
    let lu = shifted.lu();
    let u = lu.u();
    for &pivot in u.diagonal().iter() {
        ensure_pivot(pivot, a_norm, omega)?;
    }
    lu.solve(b).ok_or(LinearError::Singular {
        what: SHIFTED_MATRIX,
    })
}

/// `n` frequencies (Hz) spaced evenly in log f from `f_min` to `f_max`, both included exactly.
/// Needs 0 < `f_min` and 0 < `f_max` (panics otherwise); `n` = 1 gives `[f_min]`.
pub fn log_frequencies(f_min: f64, f_max: f64, n: usize) -> Vec<f64> {
    assert!(
        f_min > 0.0 && f_max > 0.0,
        "log_frequencies needs positive bounds, got {f_min} and {f_max} Hz"
    );
    let ratio = f_max / f_min;
    let last = n.saturating_sub(1);
    (0..n)
        .map(|k| match k {
            0 => f_min,
            k if k == last => f_max,
            k => f_min * ratio.powf(k as f64 / last as f64),
        })
        .collect()
}

/// Magnitude (dB, 20 log10 |G|) and phase (degrees) of a sampled SISO response. The first phase
/// lies in (-180, 180]; each next one is shifted by a multiple of 360 to lie within 180 of its
/// predecessor, so the phase is continuous along a grid fine enough to resolve it.
pub fn bode(values: &[Complex<f64>]) -> (Vec<f64>, Vec<f64>) {
    let magnitude_db = values.iter().map(|v| 20.0 * v.norm().log10()).collect();
    let mut phase_deg: Vec<f64> = Vec::with_capacity(values.len());
    for v in values {
        let wrapped = v.arg().to_degrees();
        let unwrapped = match phase_deg.last() {
            Some(&previous) => wrapped + 360.0 * ((previous - wrapped) / 360.0).round(),
            None => wrapped,
        };
        phase_deg.push(unwrapped);
    }
    (magnitude_db, phase_deg)
}

/// Checks that A is n x n, B n x m, C p x n, D p x m, all finite, and the frequencies finite.
fn validate(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    frequencies_hz: &[f64],
) -> LinearResult<()> {
    let (n, m, p) = (a.nrows(), b.ncols(), c.nrows());
    ensure_shape("A", a, n, n)?;
    ensure_shape("B", b, n, m)?;
    ensure_shape("C", c, p, n)?;
    ensure_shape("D", d, p, m)?;
    for (what, matrix) in [("A", a), ("B", b), ("C", c), ("D", d)] {
        ensure_finite(what, matrix)?;
    }
    if frequencies_hz.iter().all(|f| f.is_finite()) {
        Ok(())
    } else {
        Err(LinearError::NonFinite {
            what: "frequencies",
        })
    }
}

/// Q and H of A = Q H Q^T with H upper Hessenberg; an empty A (no states) is its own form,
/// which nalgebra's decomposition does not accept.
fn hessenberg(a: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    if a.is_empty() {
        (a.clone(), a.clone())
    } else {
        a.clone().hessenberg().unpack()
    }
}

/// A real matrix as a complex one.
fn complexify(m: &DMatrix<f64>) -> DMatrix<Complex<f64>> {
    m.map(|v| Complex::new(v, 0.0))
}

/// D + C X, the output equation at one frequency (allocates only the result).
fn output_map(
    c: &DMatrix<Complex<f64>>,
    x: &DMatrix<Complex<f64>>,
    d: &DMatrix<Complex<f64>>,
) -> DMatrix<Complex<f64>> {
    let one = Complex::new(1.0, 0.0);
    let mut g = d.clone();
    g.gemm(one, c, x, one);
    g
}

/// Whether an LU pivot of j omega I - A is zero to working precision: |pivot| <= eps
/// (||A||_F + |omega|). Since the multipliers are bounded, such a pivot means a condition number
/// of about 1/eps or more, i.e. omega at an eigenvalue of A.
fn is_negligible_pivot(pivot: Complex<f64>, a_norm: f64, omega: f64) -> bool {
    pivot.l1_norm() <= f64::EPSILON * (a_norm + omega.abs())
}

/// The frequency-independent part of the Hessenberg path: A = Q H Q^T.
struct HessenbergForm {
    /// -H, n x n, row-major.
    neg_h: Vec<f64>,
    /// Q^T B, n x m (column-major, as nalgebra stores it).
    qtb: DMatrix<f64>,
    /// (C Q)^T, n x p: its columns are the rows of C Q.
    cq: DMatrix<f64>,
    /// ||A||_F = ||H||_F, the scale of the singularity test.
    a_norm: f64,
}

/// Per-frequency buffers of the Hessenberg path, real and imaginary parts apart so that the
/// inner loops vectorize: the LU factors of j omega I - H (n x n, row-major, U on and above the
/// diagonal), the reciprocals 1 / U_ii (n), Z = L^-1 P^T Q^T B (n x m, column-major) and
/// Y = C Q U^-1 (p x n, row-major).
struct Scratch {
    n: usize,
    lu_re: Vec<f64>,
    lu_im: Vec<f64>,
    inverse_pivots: Vec<Complex<f64>>,
    z_re: Vec<f64>,
    z_im: Vec<f64>,
    y_re: Vec<f64>,
    y_im: Vec<f64>,
}

impl Scratch {
    /// Buffers for n states, m inputs and p outputs.
    fn new(n: usize, m: usize, p: usize) -> Self {
        Self {
            n,
            lu_re: vec![0.0; n * n],
            lu_im: vec![0.0; n * n],
            inverse_pivots: vec![Complex::new(0.0, 0.0); n],
            z_re: vec![0.0; n * m],
            z_im: vec![0.0; n * m],
            y_re: vec![0.0; p * n],
            y_im: vec![0.0; p * n],
        }
    }
}

/// Factors j omega I - H = P L U into `s` and applies L^-1 P^T to Q^T B on the way (giving Z).
/// Gaussian elimination on a Hessenberg matrix has one subdiagonal entry per column, so partial
/// pivoting compares two adjacent rows. O(n^2 + n m), no allocation.
fn factor_shifted(form: &HessenbergForm, omega: f64, s: &mut Scratch) -> LinearResult<()> {
    let n = s.n;
    s.lu_re.copy_from_slice(&form.neg_h);
    s.lu_im.fill(0.0);
    for i in 0..n {
        s.lu_im[i * n + i] = omega;
    }
    s.z_re.copy_from_slice(form.qtb.as_slice());
    s.z_im.fill(0.0);
    for k in 0..n.saturating_sub(1) {
        let (pivot_re, next_re) = adjacent_rows(&mut s.lu_re, n, k);
        let (pivot_im, next_im) = adjacent_rows(&mut s.lu_im, n, k);
        let next = Complex::new(next_re[0], next_im[0]);
        let swap = next.l1_norm() > Complex::new(pivot_re[0], pivot_im[0]).l1_norm();
        if swap {
            pivot_re.swap_with_slice(next_re);
            pivot_im.swap_with_slice(next_im);
        }
        let pivot = Complex::new(pivot_re[0], pivot_im[0]);
        s.inverse_pivots[k] = checked_inverse(pivot, form.a_norm, omega)?;
        let multiplier = Complex::new(next_re[0], next_im[0]) * s.inverse_pivots[k];
        subtract_scaled(
            multiplier,
            (&pivot_re[1..], &pivot_im[1..]),
            (&mut next_re[1..], &mut next_im[1..]),
        );
        eliminate_in_z(s, k, swap, multiplier);
    }
    if let Some(last) = n.checked_sub(1) {
        let pivot = Complex::new(s.lu_re[n * n - 1], s.lu_im[n * n - 1]);
        s.inverse_pivots[last] = checked_inverse(pivot, form.a_norm, omega)?;
    }
    Ok(())
}

/// Applies elimination step k to every column of Z in `s`: swaps rows k and k + 1 if `swap`,
/// then subtracts `multiplier` times row k from row k + 1.
fn eliminate_in_z(s: &mut Scratch, k: usize, swap: bool, multiplier: Complex<f64>) {
    for column in (0..s.z_re.len()).step_by(s.n) {
        let (upper, lower) = (column + k, column + k + 1);
        if swap {
            s.z_re.swap(upper, lower);
            s.z_im.swap(upper, lower);
        }
        let above = Complex::new(s.z_re[upper], s.z_im[upper]);
        let below = Complex::new(s.z_re[lower], s.z_im[lower]) - multiplier * above;
        s.z_re[lower] = below.re;
        s.z_im[lower] = below.im;
    }
}

/// Rows k (from column k) and k + 1 (from column k) of the row-major n x n `m`, both mutable.
fn adjacent_rows(m: &mut [f64], n: usize, k: usize) -> (&mut [f64], &mut [f64]) {
    let (upper, lower) = m.split_at_mut((k + 1) * n);
    (&mut upper[k * n + k..], &mut lower[k..n])
}

/// 1 / `pivot`, or [`LinearError::Singular`] if the pivot is negligible (see
/// [`is_negligible_pivot`]).
fn checked_inverse(pivot: Complex<f64>, a_norm: f64, omega: f64) -> LinearResult<Complex<f64>> {
    ensure_pivot(pivot, a_norm, omega)?;
    Ok(pivot.inv())
}

/// dst -= factor src for split complex slices of equal length: the axpy of the hot loops.
fn subtract_scaled(factor: Complex<f64>, src: (&[f64], &[f64]), dst: (&mut [f64], &mut [f64])) {
    let (src_re, src_im, dst_re, dst_im) = (src.0, src.1, dst.0, dst.1);
    let pairs = dst_re.iter_mut().zip(dst_im).zip(src_re.iter().zip(src_im));
    for ((re, im), (&s_re, &s_im)) in pairs {
        *re -= factor.re * s_re - factor.im * s_im;
        *im -= factor.re * s_im + factor.im * s_re;
    }
}

/// Solves Y U = C Q for Y row by row, going forward along the rows of U so that each step is a
/// contiguous [`subtract_scaled`] (no accumulator chain). O(p n^2), no allocation.
fn solve_left(form: &HessenbergForm, s: &mut Scratch) {
    let n = s.n;
    s.y_re.copy_from_slice(form.cq.as_slice());
    s.y_im.fill(0.0);
    if n == 0 {
        return; // chunks of length 0 do not exist; Y is empty.
    }
    for (y_re, y_im) in s.y_re.chunks_exact_mut(n).zip(s.y_im.chunks_exact_mut(n)) {
        for i in 0..n {
            let yi = Complex::new(y_re[i], y_im[i]) * s.inverse_pivots[i];
            y_re[i] = yi.re;
            y_im[i] = yi.im;
            let row = i * n + i + 1..(i + 1) * n;
            subtract_scaled(
                yi,
                (&s.lu_re[row.clone()], &s.lu_im[row]),
                (&mut y_re[i + 1..], &mut y_im[i + 1..]),
            );
        }
    }
}

/// Appends G = D + Y Z (p x m, column-major) from the solved `s` to `values`.
fn push_output(s: &Scratch, d: &DMatrix<f64>, values: &mut Vec<Complex<f64>>) {
    let n = s.n;
    for c in 0..d.ncols() {
        let (z_re, z_im) = (&s.z_re[c * n..(c + 1) * n], &s.z_im[c * n..(c + 1) * n]);
        for r in 0..d.nrows() {
            let (y_re, y_im) = (&s.y_re[r * n..(r + 1) * n], &s.y_im[r * n..(r + 1) * n]);
            let mut g = Complex::new(d[(r, c)], 0.0);
            for i in 0..n {
                g += Complex::new(y_re[i], y_im[i]) * Complex::new(z_re[i], z_im[i]);
            }
            values.push(g);
        }
    }
}

/// [`LinearError::Singular`] if `pivot` is negligible (see [`is_negligible_pivot`]).
fn ensure_pivot(pivot: Complex<f64>, a_norm: f64, omega: f64) -> LinearResult<()> {
    if is_negligible_pivot(pivot, a_norm, omega) {
        Err(LinearError::Singular {
            what: SHIFTED_MATRIX,
        })
    } else {
        Ok(())
    }
}
