//! The description of every input and output that the spec does not describe itself: what it
//! measures and its sign convention, derived from its definition (kind, point, component,
//! frame; the load or field an input drives; the element a force belongs to) and from the role
//! the spec gives it. Written into the generated metadata (`Input::description`,
//! `Output::description`), the report and the FMU's modelDescription.xml.

use super::expr::Expr;
use super::model::*;

/// Fills in the description of every input and output whose spec gives none.
pub fn describe(spec: &mut Spec) {
    let inputs: Vec<String> = (0..spec.inputs.len()).map(|i| input(spec, i)).collect();
    let outputs: Vec<String> = (0..spec.outputs.len()).map(|i| output(spec, i)).collect();
    for (input, derived) in spec.inputs.iter_mut().zip(inputs) {
        if input.description.is_empty() {
            input.description = derived;
        }
    }
    for (output, derived) in spec.outputs.iter_mut().zip(outputs) {
        if output.description.is_empty() {
            output.description = derived;
        }
    }
}

/// How the model's axes read: the ground frame, which a crash model (one with a crash pulse)
/// calls the vehicle, "forward" along the field's direction (where the bodies are thrown when
/// the vehicle decelerates) and "up" against gravity.
struct Axes {
    /// `ground axes` or `vehicle axes (ground; x forward, z up)`.
    name: String,
    /// The field's direction d, if there is a field.
    field: Option<Vec<f64>>,
    /// The ground frame is a vehicle (the spec declares a crash pulse).
    vehicle: bool,
    /// Gravity points along -z.
    up: bool,
}

impl Axes {
    fn new(spec: &Spec) -> Axes {
        let gravity = values(spec, &spec.gravity);
        let field = spec.field.as_ref().map(|f| values(spec, &f.direction));
        let vehicle = spec.roles.crash_pulse.is_some();
        let mut words = Vec::new();
        match field.as_deref() {
            Some([x, rest @ ..]) if vehicle && rest.iter().all(|c| *c == 0.0) => {
                words.push(if *x > 0.0 { "x forward" } else { "x rearward" })
            }
            _ => {}
        }
        let up = match gravity.as_slice() {
            [rest @ .., z] => rest.iter().all(|c| *c == 0.0) && *z < 0.0,
            [] => false,
        };
        if up {
            words.push("z up");
        }
        let frame = if vehicle {
            "vehicle axes (ground"
        } else {
            "ground axes ("
        };
        let name = match (vehicle, words.is_empty()) {
            (false, true) => "ground axes".to_owned(),
            (true, _) => format!("{frame}; {})", words.join(", ")),
            (false, false) => format!("{frame}{})", words.join(", ")),
        };
        Axes {
            name,
            field,
            vehicle,
            up,
        }
    }
}

/// An input: the force of the loads it drives, or the magnitude of the acceleration field.
fn input(spec: &Spec, i: usize) -> String {
    let axes = Axes::new(spec);
    let mut parts = Vec::new();
    match spec.inputs[i].kind {
        InputKind::Force => {
            if spec.roles.belt_force == Some(i) {
                parts.push("the belt force the controller sets (roles.belt_force)".to_owned());
            }
            let loads: Vec<&Load> = spec.loads.iter().filter(|l| l.input == i).collect();
            if loads.is_empty() {
                parts.push("a force input that drives no load".to_owned());
            }
            for load in loads {
                let d = values(spec, &load.direction);
                let mut text = format!(
                    "force of load {}, applied at {} along {} in {}, positive along that direction",
                    load.name,
                    load.point.label,
                    vector(&d),
                    axes.name
                );
                if let Some(payout) = payout_sign(spec, &load.point, &d) {
                    text.push_str(payout);
                }
                parts.push(text);
            }
        }
        InputKind::Field => {
            if spec.roles.crash_pulse == Some(i) {
                parts.push("the crash pulse (roles.crash_pulse)".to_owned());
            }
            let d = axes.field.as_deref().map_or("d".to_owned(), vector);
            let frame = if axes.vehicle {
                "the ground frame (the vehicle)"
            } else {
                "the ground frame"
            };
            parts.push(format!(
                "the magnitude w of the acceleration field: {frame} accelerates by -w {d} relative to \
                 inertial space, so every body feels the force m w {d} at its centre of mass"
            ));
            parts.push(if axes.vehicle {
                format!(
                    "positive while the vehicle decelerates moving along {d} (forward), as in a \
                     frontal crash"
                )
            } else {
                format!("positive while the ground frame decelerates moving along {d}")
            });
        }
    }
    sentence(parts)
}

/// `; it pulls against the belt payout: ...` (or along it) when the load's point moves with the
/// belt payout (a translation whose child body carries the point, or one of its descendants):
/// the sign of the load's direction along the payout's axis in the initial state. A spatial
/// payout's axis is read in ground's axes (a slider on ground, or one whose axis is given in
/// ground's); one in a turned parent's axes is not signed here.
fn payout_sign(spec: &Spec, point: &PointRef, direction: &[f64]) -> Option<&'static str> {
    let payout = spec.roles.belt_payout?;
    let joint = spec.joints.iter().find(|j| j.coordinates == [payout])?;
    let JointKind::Prismatic { axis, frame } = &joint.kind else {
        return None;
    };
    let mut body = point.body?;
    while body != joint.child {
        body = spec.joints.iter().find(|j| j.child == body)?.parent?;
    }
    let mut a = values(spec, axis);
    if let (AxisFrame::Parent, Some(parent)) = (frame, joint.parent) {
        if spec.space == Space::Spatial {
            return None;
        }
        let (s, c) = angle(spec, parent).sin_cos();
        a = vec![c * a[0] - s * a[1], s * a[0] + c * a[1]];
    }
    let along: f64 = direction.iter().zip(&a).map(|(d, a)| d * a).sum();
    if along < 0.0 {
        Some("; it pulls against the belt payout: positive retracts webbing into the retractor")
    } else if along > 0.0 {
        Some("; it pulls along the belt payout: positive pays webbing out of the retractor")
    } else {
        None
    }
}

/// A body's absolute angle in the initial state (rad): the sum of its revolute and planar
/// joints' initial angles down from ground.
fn angle(spec: &Spec, body: usize) -> f64 {
    let mut theta = 0.0;
    let mut at = Some(body);
    while let Some(b) = at {
        let Some(joint) = spec.joints.iter().find(|j| j.child == b) else {
            break;
        };
        theta += match joint.kind {
            JointKind::Revolute { .. } => spec.coordinates[joint.coordinates[0]].initial_position,
            JointKind::Planar => spec.coordinates[joint.coordinates[2]].initial_position,
            JointKind::Prismatic { .. } => 0.0,
            JointKind::Spherical { .. } | JointKind::Free { .. } | JointKind::Universal { .. } => {
                unreachable!("a planar body's angle: spherical and free joints are spatial")
            }
        };
        at = joint.parent;
    }
    theta
}

/// An output: its role, what it measures and its sign.
fn output(spec: &Spec, i: usize) -> String {
    let axes = Axes::new(spec);
    let mut parts: Vec<String> = output_roles(spec, i);
    match &spec.outputs[i].kind {
        OutputKind::Point {
            point,
            derivative,
            component,
            frame,
            inertial,
        } => {
            let what = match derivative {
                Derivative::Position => "position",
                Derivative::Velocity => "velocity",
                Derivative::Acceleration => "acceleration",
            };
            let relative = match (derivative, inertial, axes.field.as_deref()) {
                (Derivative::Acceleration, true, Some(d)) => format!(
                    " relative to inertial space (the ground frame's own acceleration -w {} \
                     included, gravity not: what an accelerometer reads)",
                    vector(d)
                ),
                (Derivative::Acceleration, true, None) => " (gravity not included)".to_owned(),
                _ => " relative to ground".to_owned(),
            };
            let axes_name = match (frame, point.body) {
                (Frame::Body, Some(b)) => format!("the axes of body {}", spec.bodies[b].name),
                _ => axes.name.clone(),
            };
            let of = format!("the {what} of {}{relative}", point.label);
            match component {
                Component::Resultant => parts.push(format!(
                    "the magnitude {} of {of}: never negative, and where it is zero its \
                     derivatives are the zero subgradient",
                    match spec.space {
                        Space::Planar => "sqrt(x^2 + z^2)",
                        Space::Spatial => "sqrt(x^2 + y^2 + z^2)",
                    }
                )),
                Component::X | Component::Y | Component::Z => {
                    let axis = match component {
                        Component::X => "x",
                        Component::Y => "y",
                        _ => "z",
                    };
                    parts.push(format!("the {axis} component, in {axes_name}, of {of}"));
                    parts.push(sign(*derivative, axis, &axes, frame, point));
                }
            }
        }
        OutputKind::Coordinate(c) => {
            parts.push(format!(
                "coordinate {}: {}",
                spec.coordinates[*c].name,
                coordinate(spec, *c)
            ));
            if spec.roles.belt_payout == Some(*c) {
                parts.push(
                    "the belt payout (roles.belt_payout): webbing paid out of the retractor, \
                     positive as the belt comes out"
                        .to_owned(),
                );
            }
            if spec.roles.shoulder_belt == Some(*c) {
                let [lo, hi] = spec.coordinates[*c].range;
                parts.push(format!(
                    "the belt across the shoulder (roles.shoulder_belt): on the shoulder from \
                     {lo} to {hi} m, off it beyond"
                ));
            }
        }
        OutputKind::Angle { body, angle } => {
            let name = &spec.bodies[*body].name;
            parts.push(match angle {
                BodyAngle::Planar => format!(
                    "the angle of body {name}: from the x axis of {} to the body's x axis, \
                     positive counterclockwise from x towards z",
                    axes.name
                ),
                BodyAngle::Single => format!(
                    "the angle of the single rotation that turns {} into the axes of body \
                     {name}, from 0 to pi: never negative, and where it is zero its derivatives \
                     are the zero subgradient",
                    axes.name
                ),
                BodyAngle::Successive { sequence, step } => {
                    let letter = |k: usize| ["x", "y", "z"][sequence[k]];
                    let axis = letter(*step);
                    let range = if *step == 1 {
                        "from -pi/2 to pi/2".to_owned()
                    } else {
                        format!(
                            "from -pi to pi, jumping by 2 pi there, and undefined where the {} \
                             angle is +-pi/2",
                            letter(1)
                        )
                    };
                    format!(
                        "the {} of the successive rotations about the body-fixed {}, {} and {} \
                         axes (R = R{}(a) R{}(b) R{}(c)) that turn {} into the axes of body {name}: \
                         the angle about {axis}, positive counterclockwise seen from the positive \
                         {axis} axis (right-handed), {range}",
                        ["first", "second", "third"][*step],
                        letter(0),
                        letter(1),
                        letter(2),
                        letter(0),
                        letter(1),
                        letter(2),
                        axes.name
                    )
                }
            });
        }
        OutputKind::AngularVelocity {
            body,
            component,
            frame,
        } => {
            let name = &spec.bodies[*body].name;
            parts.push(match component {
                None => format!(
                    "the angular velocity of body {name}: the rate of its angle, positive \
                     counterclockwise from x towards z"
                ),
                Some(Component::Resultant) => format!(
                    "the magnitude sqrt(x^2 + y^2 + z^2) of the angular velocity of body \
                     {name}: never negative, and where it is zero its derivatives are the zero \
                     subgradient"
                ),
                Some(c) => {
                    let axis = match c {
                        Component::X => "x",
                        Component::Y => "y",
                        _ => "z",
                    };
                    let axes_name = match frame {
                        Frame::Body => format!("the axes of body {name}"),
                        Frame::Ground => axes.name.clone(),
                    };
                    format!(
                        "the {axis} component, in {axes_name}, of the angular velocity of body \
                         {name}: positive turning counterclockwise seen from the positive {axis} \
                         axis (right-handed)"
                    )
                }
            });
        }
        OutputKind::Force { element, span } => parts.push(force(spec, *element, *span)),
        OutputKind::FrictionPower { element } => parts.push(match element {
            Element::Belt(b) => {
                let belt = &spec.belts[*b];
                let pulleys: Vec<&str> = belt
                    .pulleys()
                    .iter()
                    .map(|&j| belt.path[j].point.label.as_str())
                    .collect();
                format!(
                    "power dissipated by the capstan friction of belt {} at its pulleys {}: never \
                     negative",
                    belt.name,
                    pulleys.join(", ")
                )
            }
            Element::Contact(c) => format!(
                "power dissipated by the friction of contact {}: never negative",
                spec.contacts[*c].name
            ),
            Element::Spring(_) => {
                unreachable!("validated: friction power is a belt's or a contact's")
            }
        }),
    }
    sentence(parts)
}

/// The sign of a point output's component.
fn sign(
    derivative: Derivative,
    axis: &str,
    axes: &Axes,
    frame: &Frame,
    point: &PointRef,
) -> String {
    let ground = *frame == Frame::Ground || point.body.is_none();
    let direction = match (ground, axis) {
        (true, "x") if axes.vehicle => " (forward)",
        (true, "z") if axes.up => " (up)",
        _ => "",
    };
    let positive = format!("positive along +{axis}{direction}");
    match (derivative, axis) {
        (Derivative::Acceleration, "x") => {
            format!("{positive}, so negative while the point slows down moving along +x")
        }
        _ => positive,
    }
}

/// What a coordinate measures: the joint that defines it.
fn coordinate(spec: &Spec, c: usize) -> String {
    let Some(joint) = spec.joints.iter().find(|j| j.coordinates.contains(&c)) else {
        return String::new();
    };
    let parent = joint
        .parent
        .map_or("ground", |b| spec.bodies[b].name.as_str());
    let child = &spec.bodies[joint.child].name;
    match &joint.kind {
        JointKind::Revolute { axis: None } => format!(
            "the angle (rad) of {child} relative to {parent} at joint {}, positive turning +x \
             toward +z (counterclockwise)",
            joint.name
        ),
        JointKind::Revolute { axis: Some(axis) } => format!(
            "the angle (rad) of {child} relative to {parent} at joint {} about the axis {} in \
             {parent}'s axes, positive turning right-handed about it",
            joint.name,
            vector(&values(spec, axis))
        ),
        JointKind::Universal { axes } => {
            let which = joint.coordinates.iter().position(|&k| k == c).unwrap_or(0);
            let whose = if which == 0 {
                format!("{parent}'s axes")
            } else {
                "the axes the first rotation turned".to_owned()
            };
            format!(
                "rotation {} of {child} relative to {parent} at the universal joint {} (rad):                  about the axis {} in {whose}, positive right-handed",
                which + 1,
                joint.name,
                vector(&values(spec, &axes[which]))
            )
        }
        JointKind::Spherical { sequence } | JointKind::Free { sequence } => {
            let which = joint.coordinates.iter().position(|&k| k == c).unwrap_or(0);
            let letters: String = sequence.iter().map(|&a| ['x', 'y', 'z'][a]).collect();
            let translations = joint.coordinates.len() - 3;
            if which < translations {
                format!(
                    "the {} translation (m) of {child}'s joint point from its point on {parent}, \
                     in {parent}'s axes",
                    ["x", "y", "z"][which]
                )
            } else {
                let k = which - translations;
                format!(
                    "rotation {} of the sequence {letters} of {child} relative to {parent} at \
                     joint {} (rad): about the {} axis of the frame turned by the rotations \
                     before it, positive right-handed",
                    k + 1,
                    joint.name,
                    letters.chars().nth(k).unwrap_or('?')
                )
            }
        }
        JointKind::Prismatic { axis, frame } => {
            let axes = match (frame, joint.parent) {
                (AxisFrame::Parent, Some(_)) => format!("{parent}'s"),
                _ => "ground".to_owned(),
            };
            format!(
                "the translation (m) of {child} along {} in {axes} axes at joint {}, positive \
                 along that direction",
                vector(&values(spec, axis)),
                joint.name
            )
        }
        JointKind::Planar => {
            let which = joint.coordinates.iter().position(|&k| k == c).unwrap_or(0);
            match which {
                0 => format!(
                    "the x displacement (m) of {child}'s joint point from its point on ground"
                ),
                1 => format!(
                    "the z displacement (m) of {child}'s joint point from its point on ground"
                ),
                _ => format!(
                    "the absolute angle (rad) of {child}, positive turning +x toward +z \
                     (counterclockwise)"
                ),
            }
        }
    }
}

/// An element's force: a spring's tension, a contact's normal force, a belt span's tension.
fn force(spec: &Spec, element: Element, span: usize) -> String {
    match element {
        Element::Spring(s) => format!(
            "tension of spring {}: positive pulling its ends together, negative pushing them \
             apart",
            spec.springs[s].name
        ),
        Element::Contact(c) => {
            let contact = &spec.contacts[c];
            format!(
                "normal force of contact {} between body {} and the surface {}: never \
                 negative, zero unless it penetrates",
                contact.name,
                spec.bodies[contact.body].name,
                surface(&contact.surface)
            )
        }
        Element::Belt(b) => {
            let belt = &spec.belts[b];
            let mut bounds = vec![0];
            bounds.extend(belt.pulleys());
            bounds.push(belt.path.len() - 1);
            format!(
                "tension of span {span} of belt {}, from {} to {}: never negative, zero while \
                 slack",
                belt.name,
                belt.path[bounds[span]].point.label,
                belt.path[bounds[span + 1]].point.label
            )
        }
    }
}

/// What the roles say an output is (`the chest's forward acceleration
/// (roles.chest_acceleration)`), one entry per role it plays.
fn output_roles(spec: &Spec, i: usize) -> Vec<String> {
    let r = &spec.roles;
    let roles = [
        (
            r.belt_displacement,
            "belt_displacement",
            "the belt displacement the retractor's sensor measures",
        ),
        (
            r.chest_acceleration,
            "chest_acceleration",
            "the chest's forward acceleration",
        ),
        (
            r.chest_vertical_acceleration,
            "chest_vertical_acceleration",
            "the chest's vertical acceleration",
        ),
        (
            r.chest_lateral_acceleration,
            "chest_lateral_acceleration",
            "the chest's lateral acceleration",
        ),
        (
            r.chest_resultant,
            "chest_resultant",
            "the chest's resultant acceleration",
        ),
        (
            r.chest_position,
            "chest_position",
            "the chest's forward position in the vehicle",
        ),
        (
            r.pelvis_height,
            "pelvis_height",
            "the pelvis's height in the vehicle",
        ),
        (
            r.head_acceleration,
            "head_acceleration",
            "the head's forward acceleration",
        ),
        (
            r.head_vertical_acceleration,
            "head_vertical_acceleration",
            "the head's vertical acceleration",
        ),
        (
            r.pelvis_acceleration,
            "pelvis_acceleration",
            "the pelvis's forward acceleration",
        ),
        (
            r.pelvis_vertical_acceleration,
            "pelvis_vertical_acceleration",
            "the pelvis's vertical acceleration",
        ),
        (
            r.head_lateral_position,
            "head_lateral_position",
            "the head's lateral position in the vehicle",
        ),
    ];
    let mut out: Vec<String> = roles
        .iter()
        .filter(|(index, _, _)| *index == Some(i))
        .map(|(_, role, what)| format!("{what} (roles.{role})"))
        .collect();
    if r.seat_forces.as_ref().is_some_and(|s| s.contains(&i)) {
        out.push("a seat-cushion force (roles.seat_forces)".to_owned());
    }
    out
}

/// The parts joined into one sentence: the first capitalized, `; ` between them (a part that
/// starts with `;` already has it), a full stop at the end.
fn sentence(parts: Vec<String>) -> String {
    let mut text = String::new();
    for part in parts {
        if !text.is_empty() && !part.starts_with(';') {
            text.push_str("; ");
        }
        text.push_str(&part);
    }
    let mut chars = text.chars();
    let first = chars.next().map(|c| c.to_uppercase().collect::<String>());
    format!("{}{}.", first.unwrap_or_default(), chars.as_str())
}

/// A vector of expressions at the default parameters.
fn values(spec: &Spec, v: &[Expr]) -> Vec<f64> {
    let p: Vec<f64> = spec.parameters.iter().map(|p| p.default).collect();
    v.iter().map(|c| c.eval(&p)).collect()
}

/// `(0, -1)`, `(0, 0, 1)`.
fn vector(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| number(x)).collect();
    format!("({})", parts.join(", "))
}

/// At most three decimals, without trailing zeros: `0.689`, `-1`, `0`.
fn number(x: f64) -> String {
    let text = format!("{x:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" | "" => "0".to_owned(),
        t => t.to_owned(),
    }
}

/// A contact's surface as the report names it: `from -> to`, or the patch's three points.
fn surface(surface: &Surface) -> String {
    match surface {
        Surface::Segment([from, to]) => format!("{} -> {}", from.label, to.label),
        Surface::Patch([c0, c1, c2]) => format!(
            "patch with corner {} and edges to {} and {}",
            c0.label, c1.label, c2.label
        ),
    }
}
