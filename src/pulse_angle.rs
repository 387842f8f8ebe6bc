//! `--pulse-angle DEG`: the direction of the crash pulse for a model whose field's direction is
//! written in a parameter (role `pulse_angle`, rad), as degrees from x (forward) towards y
//! (left): 0 is frontal, positive throws the occupant to the left.

use occupant_analysis::roles::{self, Role};
use occupant_runtime::System;

use crate::parameter_file::Assignment;

/// The generated model `model` with the parameter file `file` (if any) and then the pulse angle
/// (if any) applied, as [`apply`] checks it.
pub fn system(
    model: &str,
    file: Option<&std::path::Path>,
    degrees: Option<f64>,
) -> Result<System<'static>, String> {
    let assignments = crate::parameter_file::assignments(file, &[])?;
    apply(
        crate::parameter_file::system_with(model, &assignments)?,
        degrees,
        &assignments,
    )
}

/// `system` with its pulse-angle parameter set to `degrees` (given by `--pulse-angle`), after
/// checking that the model declares the role and that none of the `assignments` (the
/// parameter file's and the `--param` overrides, already applied) sets the same parameter.
pub fn apply(
    system: System<'static>,
    degrees: Option<f64>,
    assignments: &[Assignment],
) -> Result<System<'static>, String> {
    apply_from(system, degrees, "--pulse-angle", assignments)
}

/// [`apply`] with the angle's `source` named in the messages (an option, or what the angle was
/// derived from).
pub fn apply_from(
    system: System<'static>,
    degrees: Option<f64>,
    source: &str,
    assignments: &[Assignment],
) -> Result<System<'static>, String> {
    let Some(degrees) = degrees else {
        return Ok(system);
    };
    let info = system.info();
    if !degrees.is_finite() {
        return Err(format!(
            "{source} {degrees}: the angle must be a finite number of degrees"
        ));
    }
    let index = roles::index(info, Role::PulseAngle, "--pulse-angle")
        .map_err(|e| format!("{source}: {e}"))?;
    let name = info.parameters[index].name;
    if let Some((set, _, _)) = assignments.iter().find(|(_, n, _)| n == name) {
        return Err(format!(
            "{source} {degrees} and {set} both set parameter {name} (the pulse angle): give one"
        ));
    }
    let radians = degrees.to_radians();
    crate::parameter_file::physically_valid(info, name, radians)
        .map_err(|e| format!("{source} {degrees} (parameter {name} = {radians} rad): {e}"))?;
    system
        .with_param(name, radians)
        .map_err(|e| format!("{source} {degrees}: {e}"))
}
