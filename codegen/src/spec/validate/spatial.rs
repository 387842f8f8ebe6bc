//! What a spatial model (`space: spatial`) checks beyond a planar one: the bodies' inertia
//! tensors and the rotation sequences of spherical and free joints.

use serde_saphyr::Location as Loc;
use serde_saphyr::Spanned;

use super::super::expr::Expr;
use super::super::raw;
use super::{Result, Validator};

/// A body's inertia tensor about its centre of mass in body axes, `[xx, yy, zz, xy, xz, yz]`
/// (kg m^2, the matrix's entries), checked at the default parameters: positive definite and
/// its principal moments satisfying the triangle inequalities (each at most the sum of the
/// other two), which every rigid body's do.
pub(super) fn inertia_tensor(
    v: &Validator,
    t: &raw::RawTensor,
    at: Loc,
    field: &str,
) -> Result<Vec<Expr>> {
    let zero = |x: &Option<raw::Value>| {
        x.clone().unwrap_or(Spanned {
            value: raw::Scalar::Number(0.0),
            referenced: at,
            defined: at,
        })
    };
    let entries = [
        ("xx", t.xx.clone()),
        ("yy", t.yy.clone()),
        ("zz", t.zz.clone()),
        ("xy", zero(&t.xy)),
        ("xz", zero(&t.xz)),
        ("yz", zero(&t.yz)),
    ];
    let exprs = entries
        .iter()
        .map(|(name, value)| v.expr_at(value, at, &format!("{field}.{name}")))
        .collect::<Result<Vec<Expr>>>()?;
    let p = v.defaults();
    let [xx, yy, zz, xy, xz, yz] = [0, 1, 2, 3, 4, 5].map(|k| exprs[k].eval(&p));
    let moments = principal_moments([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]);
    let shown = format!("[{}, {}, {}]", moments[0], moments[1], moments[2]);
    if moments[0] <= 0.0 {
        return Err(v.err(
            at,
            field,
            format!("the inertia tensor must be positive definite, but its principal moments at the default parameters are {shown} kg m^2"),
        ));
    }
    // The largest moment against the sum of the other two, to rounding (a thin rod or a flat
    // plate meets it with equality).
    let slack = 1e-12 * (moments[0] + moments[1] + moments[2]);
    if moments[2] > moments[0] + moments[1] + slack {
        return Err(v.err(
            at,
            field,
            format!(
                "the inertia tensor's principal moments {shown} kg m^2 violate the triangle inequality: {} is more than the sum of the other two, {}, which no rigid body's is",
                moments[2],
                moments[0] + moments[1]
            ),
        ));
    }
    Ok(exprs)
}

/// The eigenvalues of a symmetric 3 x 3 matrix, ascending (the trigonometric closed form).
fn principal_moments(a: [[f64; 3]; 3]) -> [f64; 3] {
    let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
    let mut e = if off == 0.0 {
        [a[0][0], a[1][1], a[2][2]]
    } else {
        let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
        let p =
            (((a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * off)
                / 6.0)
                .sqrt();
        let b = |i: usize, j: usize| (a[i][j] - if i == j { q } else { 0.0 }) / p;
        let det = b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
            - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
            + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0));
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let largest = q + 2.0 * p * phi.cos();
        let smallest = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
        [smallest, 3.0 * q - largest - smallest, largest]
    };
    e.sort_by(f64::total_cmp);
    e
}

/// A spherical or free joint's rotation sequence: three axis letters (`x`, `y`, `z`), no two
/// successive ones equal (`zyx`, `zxz`), as axis indices.
pub(super) fn sequence(
    v: &Validator,
    given: &Option<Spanned<String>>,
    at: Loc,
    field: &str,
) -> Result<[usize; 3]> {
    let field = format!("{field}.sequence");
    let Some(text) = given else {
        return Err(v.err(
            at,
            field,
            "a spherical or free joint needs its rotation sequence, e.g. `sequence: zyx` (three successive rotations about the axes of the turning frame)",
        ));
    };
    let axes: Vec<Option<usize>> = text.value.chars().map(|c| "xyz".find(c)).collect();
    let bad = || {
        v.err(
            text.referenced,
            &field,
            format!(
                "'{}' is not a rotation sequence: three of the letters x, y, z, no two successive ones equal (zyx, xyz, zxz, ...)",
                text.value
            ),
        )
    };
    let [Some(a), Some(b), Some(c)] = axes.as_slice() else {
        return Err(bad());
    };
    if a == b || b == c {
        return Err(bad());
    }
    Ok([*a, *b, *c])
}
