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
use occupant_runtime::linear::{linearize, LinearChannels, LinearModel};
use occupant_runtime::{Result, System, Workspace};

/// `system` with the coefficient of every contact friction (the parameters of the
/// [`ElementKind::ContactFriction`] elements) set to zero, except a parameter that another
/// force law shares: that one, and with it that contact's friction, stays.
pub fn without_contact_friction<'a>(system: &System<'a>) -> System<'a> {
    let info = system.info();
    let mut params = system.params().to_vec();
    let friction = |kind| kind == ElementKind::ContactFriction;
    for e in info.elements.iter().filter(|e| friction(e.kind)) {
        for &p in e.parameters {
            let shared = info
                .elements
                .iter()
                .any(|other| !friction(other.kind) && other.parameters.contains(&p));
            if !shared {
                params[p] = 0.0;
            }
        }
    }
    system
        .clone()
        .with_params(&params)
        .expect("the system's own parameters, some set to zero, have its length and are finite")
}

/// The paper's LTI model (3) about x* = [q; 0] with w* = u* = 0 at time `t` (s), of `system`
/// without its contacts' friction ([`without_contact_friction`]).
pub fn linearize_at_rest(
    system: &System,
    ws: &mut Workspace,
    channels: &LinearChannels,
    t: f64,
    q: &[f64],
) -> Result<LinearModel> {
    let info = system.info();
    let (qd, inputs) = (vec![0.0; info.nq()], vec![0.0; info.nu()]);
    linearize(
        &without_contact_friction(system),
        ws,
        channels,
        t,
        q,
        &qd,
        &inputs,
    )
}
