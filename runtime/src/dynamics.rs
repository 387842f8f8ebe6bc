//! Forward dynamics qdd = M(q)^-1 (k + Q_nc) and its linearization about a state.

use nalgebra::DMatrix;
use occupant_generated::ModelInfo;

use crate::error::{ensure_len, Error, Result, SingularJoint};
use crate::naming::{coordinate_label, named_coordinates};
use crate::system::{System, Workspace};

/// The linearization x' ~ A x + B u of x' = [qd; qdd(q, qd, u)] about one point, x = [q; qd].
#[derive(Debug, Clone, PartialEq)]
pub struct StateJacobian {
    /// d[qd; qdd]/d[q; qd], 2nq x 2nq.
    pub a: DMatrix<f64>,
    /// d[qd; qdd]/du, 2nq x nu.
    pub b: DMatrix<f64>,
}

/// How close to its singular configuration a spherical or free joint may come: the |cos| or
/// |sin| of its middle angle ([`occupant_generated::Singularity::clearance`]). Within it (0.06
/// degrees) M's condition number has grown by about 1e6 and the accelerations have lost six
/// digits, so a motion there is refused rather than integrated.
pub const SINGULAR_CLEARANCE: f64 = 1e-3;

/// Writes the accelerations qdd (m/s^2 or rad/s^2) at positions `q`, velocities `qd` and inputs
/// `u`, solving M qdd = f by M's L^T D L factorization along the coordinates' tree
/// ([`Model::factor_mass`](occupant_generated::Model::factor_mass)). `t` (s) only labels errors. A spherical or
/// free joint within [`SINGULAR_CLEARANCE`] of its singular configuration is an error naming
/// the joint. Does not allocate unless it fails.
pub fn forward_dynamics(
    system: &System,
    ws: &mut Workspace,
    t: f64,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
    qdd: &mut [f64],
) -> Result<()> {
    let info = system.info();
    ensure_len("q", info.nq(), q.len())?;
    ensure_len("qd", info.nq(), qd.len())?;
    ensure_len("u", info.nu(), u.len())?;
    ensure_len("qdd", info.nq(), qdd.len())?;
    ensure_len("workspace coordinates", info.nq(), ws.nq)?;
    ensure_len("workspace inputs", info.nu(), ws.nu)?;
    // Planar models have no singular joints: the check then costs a comparison, not a call.
    if !info.singularities.is_empty() {
        singular_joint(info, t, q)?;
    }
    let model = system.model();
    model.dynamics(system.params(), q, qd, u, &mut ws.mass, &mut ws.force);
    model
        .factor_mass(&mut ws.mass)
        .map_err(|pivot| Error::SingularMassMatrix {
            t,
            q: named_coordinates(info, q),
            pivot,
            value: ws.mass[pivot * ws.nq + pivot],
        })?;
    qdd.copy_from_slice(&ws.force);
    model.solve_mass(&ws.mass, qdd);
    Ok(())
}

/// The first spherical or free joint within [`SINGULAR_CLEARANCE`] of its singular
/// configuration at `q`, as an error.
fn singular_joint(info: &ModelInfo, t: f64, q: &[f64]) -> Result<()> {
    for s in info.singularities {
        let clearance = s.clearance(q);
        if clearance < SINGULAR_CLEARANCE {
            return Err(Error::SingularJoint(Box::new(SingularJoint {
                t,
                singularity: *s,
                coordinate: coordinate_label(info, s.coordinate),
                angle: q[s.coordinate],
                clearance,
                q: named_coordinates(info, q),
                spec_file: info.spec_file,
            })));
        }
    }
    Ok(())
}

/// A and B of [`StateJacobian`] at (`q`, `qd`, `u`), from the model's force Jacobians and
/// mass-matrix derivative: dqdd/dq = M^-1 (df/dq - d(M a)/dq at a = qdd), dqdd/dqd = M^-1 df/dqd,
/// dqdd/du = M^-1 df/du. `t` (s) only labels errors.
pub fn state_jacobian(
    system: &System,
    ws: &mut Workspace,
    t: f64,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
) -> Result<StateJacobian> {
    let (nq, nu) = (ws.nq, ws.nu);
    let mut jacobian = StateJacobian {
        a: DMatrix::zeros(2 * nq, 2 * nq),
        b: DMatrix::zeros(2 * nq, nu),
    };
    state_jacobian_into(system, ws, t, q, qd, u, &mut jacobian)?;
    Ok(jacobian)
}

/// [`state_jacobian`] into a preallocated `out` (2nq x 2nq and 2nq x nu), without allocating.
pub fn state_jacobian_into(
    system: &System,
    ws: &mut Workspace,
    t: f64,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
    out: &mut StateJacobian,
) -> Result<()> {
    let mut qdd = std::mem::take(&mut ws.qdd);
    let solved = forward_dynamics(system, ws, t, q, qd, u, &mut qdd)
        .map(|()| state_jacobian_after_dynamics(system, ws, q, qd, u, &qdd, out));
    ws.qdd = qdd;
    solved
}

/// [`state_jacobian_into`] right after [`forward_dynamics`] at the same (`q`, `qd`, `u`) with
/// the same `ws`, which then holds the factor of M(q), and its result `qdd`: the
/// forward dynamics are not repeated. Does not allocate.
pub fn state_jacobian_after_dynamics(
    system: &System,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
    qdd: &[f64],
    out: &mut StateJacobian,
) {
    let (model, p) = (system.model(), system.params());
    let (nq, nu) = (ws.nq, ws.nu);
    model.force_jacobians(p, q, qd, u, &mut ws.df_dq, &mut ws.df_dqd, &mut ws.df_du);
    model.mass_matrix_derivative(p, q, qdd, &mut ws.dma_dq);
    // One solve M X = [df/dq - d(M qdd)/dq, df/dqd, df/du] over all 2 nq + nu columns.
    let width = 2 * nq + nu;
    for i in 0..nq {
        let row = &mut ws.rhs[i * width..(i + 1) * width];
        for j in 0..nq {
            row[j] = ws.df_dq[i * nq + j] - ws.dma_dq[i * nq + j];
            row[nq + j] = ws.df_dqd[i * nq + j];
        }
        row[2 * nq..].copy_from_slice(&ws.df_du[i * nu..(i + 1) * nu]);
    }
    model.solve_mass_state(&ws.mass, &mut ws.rhs);

    let (a, b) = (&mut out.a, &mut out.b);
    // Contiguous fills: nalgebra's generic `fill` walks strides element by element.
    a.as_mut_slice().fill(0.0);
    b.as_mut_slice().fill(0.0);
    for i in 0..nq {
        a[(i, nq + i)] = 1.0;
        let row = &ws.rhs[i * width..(i + 1) * width];
        for j in 0..2 * nq {
            a[(nq + i, j)] = row[j];
        }
        for j in 0..nu {
            b[(nq + i, j)] = row[2 * nq + j];
        }
    }
}
