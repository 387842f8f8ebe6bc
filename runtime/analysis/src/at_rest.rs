//! The model as the analyses that work at rest see it: without the friction of its contacts.
//!
//! A contact's regularized Coulomb friction, -mu F_n v_t / sqrt(v_t^2 + eps^2), vanishes at
//! rest, so the static equilibrium does not depend on it. But it holds a dynamic settling short
//! of that equilibrium (anywhere inside the friction cone, creeping at about the regularizing
//! velocity eps), and a linearization at zero velocity sees its slope mu F_n / eps (3e4 N s/m
//! for 0.4 under the pelvis's 700 N at eps = 0.01 m/s): a damping of the regularization that
//! no sliding occupant has, which would make an LTI model glue the occupant to the seat. So the
//! settling and the linearizations about [q; 0] use the model without its contacts' friction
//! (the paper's design model has none); the crash, the EKF and the estimators' nonlinear output
//! equation use the whole model. The belt's pulley friction stays: it is the paper's, and its
//! slip law is part of the models the paper linearizes.

use occupant_generated::ElementKind;
use occupant_runtime::linear::{linearize, LeftOut, LinearChannels, LinearModel};
use occupant_runtime::{Result, System, Workspace};

/// Why the analyses at rest leave the contacts' friction out (the module's doc, in one line, as
/// the exported linear models state it).
const WHY: &str =
    "regularized Coulomb friction: zero force at rest, and its slope there, mu F_n / \
                   eps, is the regularization's damping, not a sliding occupant's";

/// The contact frictions of `system` that the analyses at rest leave out: every
/// [`ElementKind::ContactFriction`] element with the parameters of its own (a parameter that
/// another force law shares stays, and with it that contact's friction), with their values.
pub fn contact_friction(system: &System) -> Vec<LeftOut> {
    let info = system.info();
    let friction = |kind| kind == ElementKind::ContactFriction;
    info.elements
        .iter()
        .filter(|e| friction(e.kind))
        .filter_map(|e| {
            let parameters: Vec<usize> = e
                .parameters
                .iter()
                .copied()
                .filter(|p| {
                    !info
                        .elements
                        .iter()
                        .any(|other| !friction(other.kind) && other.parameters.contains(p))
                })
                .collect();
            (!parameters.is_empty()).then(|| LeftOut {
                element: e.name,
                values: parameters.iter().map(|&p| system.params()[p]).collect(),
                parameters,
                why: WHY,
            })
        })
        .collect()
}

/// `system` without the laws of [`contact_friction`]: their parameters set to zero.
pub fn without_contact_friction<'a>(system: &System<'a>) -> System<'a> {
    without(system, &contact_friction(system))
}

/// `system` with the parameters of the laws `left_out` set to zero.
fn without<'a>(system: &System<'a>, left_out: &[LeftOut]) -> System<'a> {
    let mut params = system.params().to_vec();
    for p in left_out.iter().flat_map(|l| &l.parameters) {
        params[*p] = 0.0;
    }
    system
        .clone()
        .with_params(&params)
        .expect("the system's own parameters, some set to zero, have its length and are finite")
}

/// The paper's LTI model (3) about the design point x* = [q; 0] with w* = u* = 0 at time `t`
/// (s): [`linearize`] of `system` without its contacts' friction
/// ([`without_contact_friction`]; the model's [`left_out`](LinearModel::left_out) names them,
/// and its [`params`](LinearModel::params) are the reduced ones). At zero velocity a contact's friction force and its
/// derivatives by the positions vanish, so this leaves out exactly its regularization slope
/// mu F_n / eps: the velocity columns of A (and of C1 and C2, through qdd) differ from
/// [`linearize`]'s at the same point, x*, the drift, B1, B2, the D matrices, z* and y* do not.
/// The pipeline, its scan of operating points ([`scan`](crate::scan)) and the estimator design
/// ([`paper_design`](crate::estimate_in_loop::paper_design)) use it; for an arbitrary state
/// (velocities and inputs of a crash, every element included) call [`linearize`].
///
/// On the design model's settled state (the pipeline's tau = 0 ms), the slope is what keeps
/// A's slowest mode near the imaginary axis:
///
/// ```
/// use occupant_analysis::at_rest::linearize_at_rest;
/// use occupant_analysis::crash::{settle, CrashSettings};
/// use occupant_analysis::roles::linear_channels;
/// use occupant_runtime::linear::{linearize, spectral_abscissa};
/// use occupant_runtime::{System, Workspace};
///
/// let system = System::new(&occupant_generated::design::Design);
/// let info = system.info();
/// let q = settle(&system, &CrashSettings::default())?.q;
/// let channels = linear_channels(info, "this example")?;
/// let mut ws = Workspace::new(info);
/// let at_rest = linearize_at_rest(&system, &mut ws, &channels, 0.0, &q)?;
/// let (qd, inputs) = (vec![0.0; info.nq()], vec![0.0; info.nu()]);
/// let full = linearize(&system, &mut ws, &channels, 0.0, &q, &qd, &inputs)?;
///
/// // Only the derivatives by the velocities differ (A's last nq columns).
/// let difference = &full.a - &at_rest.a;
/// assert_eq!(difference.columns(0, info.nq()).amax(), 0.0);
/// assert!(difference.amax() > 1e4);
/// let abscissa = |a| spectral_abscissa("A", a);
/// assert!((abscissa(&at_rest.a)? - -0.214).abs() < 2e-3);
/// assert!((abscissa(&full.a)? - -0.035).abs() < 2e-3);
/// # Ok::<(), occupant_analysis::AnalysisError>(())
/// ```
pub fn linearize_at_rest(
    system: &System,
    ws: &mut Workspace,
    channels: &LinearChannels,
    t: f64,
    q: &[f64],
) -> Result<LinearModel> {
    let info = system.info();
    let (qd, inputs) = (vec![0.0; info.nq()], vec![0.0; info.nu()]);
    let left_out = contact_friction(system);
    let mut model = linearize(
        &without(system, &left_out),
        ws,
        channels,
        t,
        q,
        &qd,
        &inputs,
    )?;
    model.left_out = left_out;
    Ok(model)
}
