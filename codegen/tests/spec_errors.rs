//! Malformed specs: each is the valid `BASE` spec with one targeted edit. The error must name the
//! file, the line and column of the offending text (computed from the edited text, not written
//! down), the field path, and say what is wrong.

use std::path::Path;

use occupant_codegen::spec::{self, SpecError};

/// Small but complete: every section, all three joint types, a contact and a belt.
const BASE: &str = "\
name: base
description: A small valid spec that every malformed variant starts from.
parameters:
  - {name: m1, value: 1.0, unit: kg, min: 0.5, max: 2.0}
  - {name: l1, value: 0.5, unit: m}
inputs:
  - {name: push, kind: force}
ground:
  points:
    - {name: anchor, at: [0.0, 1.0]}
    - {name: pulley, at: [0.5, 1.0]}
    - {name: floor_a, at: [-1.0, 0.0]}
    - {name: floor_b, at: [1.0, 0.0]}
bodies:
  - name: cart
    mass: m1
    inertia: 0.05
    points:
      - {name: eye, at: [0.0, 0.1]}
  - name: pole
    mass: 0.5
    inertia: m1 * l1^2 / 12
    com: [0, l1/2]
    points:
      - {name: tip, at: [0, l1]}
  - name: block
    mass: 1.0
    inertia: 0.01
joints:
  - name: x_cart
    type: prismatic
    parent: ground
    child: cart
    axis: [1, 0]
  - name: phi
    type: revolute
    parent: cart
    child: pole
    parent_point: eye
    initial_position: 0.3
  - name: free
    type: planar
    parent: ground
    child: block
    initial_position: [0.0, 0.5, 0.0]
springs:
  - {name: tie, from: ground.anchor, to: pole.tip, stiffness: 100.0}
contacts:
  - name: foot
    body: block
    center: [0, 0]
    radius: 0.05
    surface: [ground.floor_a, ground.floor_b]
    stiffness: 1.0e4
    damping: 10.0
loads:
  - {name: push_force, input: push, point: cart.origin, direction: [1, 0]}
belts:
  - name: belt
    path:
      - {point: cart.eye}
      - {point: ground.pulley, friction: 0.2}
      - {point: block.origin}
    stiffness: 1.0e4
outputs:
  - {name: cart_x, kind: coordinate, coordinate: x_cart}
  - {name: tip_z, kind: position, point: pole.tip, component: z}
";

/// The block's planar joint, removed or rewritten by several cases.
const FREE_JOINT: &str = "  - name: free
    type: planar
    parent: ground
    child: block
    initial_position: [0.0, 0.5, 0.0]
";

/// A small valid spatial spec: a tensor inertia, a spherical joint, a revolute about a tilted
/// axis, a spring.
const SPATIAL: &str = "\
name: spatial_base
space: spatial
gravity: [0, 0, -9.81]
ground:
  points:
    - {name: anchor, at: [0.2, 0.1, 0.0]}
bodies:
  - name: arm
    mass: 1.0
    inertia: {xx: 0.02, yy: 0.03, zz: 0.04, xy: 0.001}
    com: [0, 0, -0.2]
    points:
      - {name: end, at: [0, 0, -0.4]}
  - name: hand
    mass: 0.5
    inertia: {xx: 0.01, yy: 0.01, zz: 0.01}
joints:
  - name: shoulder
    type: spherical
    sequence: zyx
    parent: ground
    child: arm
  - name: wrist
    type: revolute
    axis: [1, 1, 0]
    parent: arm
    child: hand
    parent_point: end
springs:
  - {name: tie, from: ground.anchor, to: hand.origin, stiffness: 10.0}
outputs:
  - {name: hand_y, kind: position, point: hand.origin, component: y}
";

/// `BASE` with each `(find, replace)` applied in turn; each `find` must occur exactly once.
fn variant(edits: &[(&str, &str)]) -> String {
    edit(BASE, edits)
}

/// `SPATIAL` with each `(find, replace)` applied in turn.
fn spatial(edits: &[(&str, &str)]) -> String {
    edit(SPATIAL, edits)
}

fn edit(base: &str, edits: &[(&str, &str)]) -> String {
    let mut text = base.to_string();
    for (find, replace) in edits {
        assert_eq!(
            text.matches(find).count(),
            1,
            "{find:?} must occur exactly once in the spec being edited"
        );
        text = text.replacen(find, replace, 1);
    }
    text
}

/// 1-based (line, column) of the first `target` inside `context`, which must occur exactly once
/// in `text`.
fn at(text: &str, context: &str, target: &str) -> (u64, u64) {
    assert_eq!(
        text.matches(context).count(),
        1,
        "{context:?} must occur exactly once in the variant"
    );
    let offset = text.find(context).unwrap()
        + context
            .find(target)
            .unwrap_or_else(|| panic!("{target:?} is not in {context:?}"));
    let before = &text[..offset];
    let line = before.matches('\n').count() as u64 + 1;
    let column = before[before.rfind('\n').map_or(0, |n| n + 1)..]
        .chars()
        .count() as u64
        + 1;
    (line, column)
}

fn parse(text: &str) -> Result<spec::Spec, SpecError> {
    spec::parse(Path::new("bad.yaml"), text)
}

/// The spec is rejected at `location` in `field`, with a message containing every `words`.
fn rejects(text: &str, location: (u64, u64), field: &str, words: &[&str]) -> SpecError {
    let e = match parse(text) {
        Ok(_) => panic!("accepted a malformed spec (expected an error in {field}):\n{text}"),
        Err(e) => e,
    };
    assert_eq!(
        (e.line, e.column, e.field.as_str()),
        (location.0, location.1, field),
        "wrong place for: {e}"
    );
    for w in words {
        assert!(e.message.contains(w), "message lacks {w:?}: {e}");
    }
    assert_eq!(e.file, Path::new("bad.yaml"));
    assert_eq!(
        e.to_string(),
        format!("bad.yaml:{}:{}: {field}: {}", e.line, e.column, e.message)
    );
    e
}

#[test]
fn base_spec_is_valid() {
    let s = parse(BASE).expect("the base spec is valid");
    assert_eq!(
        (s.bodies.len(), s.joints.len(), s.coordinates.len()),
        (3, 3, 5)
    );
    // Rest lengths not given are measured in the initial state and become parameters.
    let generated: Vec<&str> = s.parameters[2..].iter().map(|p| p.name.as_str()).collect();
    assert_eq!(generated, ["tie_rest_length", "belt_rest_length"]);
    assert_eq!(s.formulation, spec::Formulation::Expanded);
    let recursive = variant(&[("name: base\n", "name: base\nformulation: recursive\n")]);
    let s = parse(&recursive).expect("the recursive formulation is valid");
    assert_eq!(s.formulation, spec::Formulation::Recursive);
}

#[test]
fn every_spec_in_model_spec_parses() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).expect("model-spec/ is readable") {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "yaml") {
            if let Err(e) = spec::load(&path) {
                panic!("{e}");
            }
            count += 1;
        }
    }
    assert!(count >= 7, "found only {count} specs in {}", dir.display());
}

// --- Names and references -------------------------------------------------------------------

#[test]
fn unknown_body_as_joint_parent() {
    let t = variant(&[("    parent: cart\n", "    parent: carts\n")]);
    let loc = at(&t, "parent: carts", "carts");
    rejects(&t, loc, "joints[1].parent", &["unknown body 'carts'"]);
}

#[test]
fn unknown_point_as_spring_end() {
    let t = variant(&[("to: pole.tip,", "to: pole.tipx,")]);
    let loc = at(&t, "to: pole.tipx", "pole.tipx");
    rejects(
        &t,
        loc,
        "springs[0].to",
        &["unknown point 'tipx' of 'pole'"],
    );
}

#[test]
fn belt_through_unknown_point() {
    let t = variant(&[("{point: ground.pulley,", "{point: ground.pully,")]);
    let loc = at(&t, "{point: ground.pully,", "ground.pully");
    rejects(
        &t,
        loc,
        "belts[0].path[1].point",
        &["unknown point 'pully' of 'ground'"],
    );
}

#[test]
fn output_naming_unknown_coordinate() {
    let t = variant(&[("coordinate: x_cart}", "coordinate: x_kart}")]);
    let loc = at(&t, "coordinate: x_kart", "x_kart");
    rejects(
        &t,
        loc,
        "outputs[0].coordinate",
        &["unknown coordinate 'x_kart'"],
    );
}

#[test]
fn duplicate_body_names() {
    let t = variant(&[("  - name: block\n", "  - name: cart\n")]);
    let loc = at(&t, "  - name: cart\n    mass: 1.0", "cart");
    rejects(&t, loc, "bodies[2].name", &["duplicate name 'cart'"]);
}

#[test]
fn body_named_like_a_parameter() {
    let t = variant(&[("  - name: block\n", "  - name: l1\n")]);
    let loc = at(&t, "  - name: l1\n", "l1");
    rejects(&t, loc, "bodies[2].name", &["duplicate name 'l1'"]);
}

#[test]
fn output_named_like_a_joint() {
    let t = variant(&[("{name: cart_x,", "{name: phi,")]);
    let loc = at(&t, "{name: phi,", "phi");
    rejects(&t, loc, "outputs[0].name", &["duplicate name 'phi'"]);
}

/// Names become identifiers of the generated code (the model's module and struct, the fields
/// of `Parameters` and `Coordinates`, the intermediates): a Rust keyword is refused wherever it
/// would go, the model's name among them (`mod` would also overwrite `models/mod.rs`).
#[test]
fn rust_keywords_are_not_names() {
    for keyword in ["fn", "crate", "mod", "type", "async", "self", "yield"] {
        let t = variant(&[("name: base\n", &format!("name: {keyword}\n"))]);
        let loc = at(&t, &format!("name: {keyword}\n"), keyword);
        rejects(&t, loc, "name", &["Rust keyword"]);
        let t = variant(&[("{name: l1,", &format!("{{name: {keyword},"))]);
        let loc = at(&t, &format!("{{name: {keyword},"), keyword);
        rejects(&t, loc, "parameters[1].name", &["Rust keyword", keyword]);
    }
}

/// Two belt path points at the same place give a segment without a direction (its force would
/// be 0/0 at the initial state): refused for a lumped belt as for elastic spans.
#[test]
fn coincident_belt_points_are_refused() {
    let t = variant(&[(
        "      - {point: block.origin}\n",
        "      - {point: ground.pulley}\n      - {point: block.origin}\n",
    )]);
    let loc = at(&t, "      - {point: ground.pulley}\n", "{");
    rejects(&t, loc, "belts[0].path[2]", &["coincide", "zero length"]);
}

// --- The joint tree -------------------------------------------------------------------------

#[test]
fn cycle_in_joints() {
    // cart hangs from pole and pole from cart.
    let t = variant(&[(
        "    parent: ground\n    child: cart\n",
        "    parent: pole\n    child: cart\n",
    )]);
    let loc = at(&t, "    parent: pole\n", "pole");
    rejects(
        &t,
        loc,
        "joints[0].parent",
        &["'x_cart' is part of a cycle"],
    );
}

#[test]
fn cycle_is_reported_on_the_cycle_not_below_it() {
    // A joint hanging below the cart-pole cycle comes first: the error names a joint of the cycle.
    let t = variant(&[
        (
            "joints:\n",
            "joints:\n  - {name: hang, type: revolute, parent: pole, child: block}\n",
        ),
        (FREE_JOINT, ""),
        (
            "    parent: ground\n    child: cart\n",
            "    parent: pole\n    child: cart\n",
        ),
    ]);
    let loc = at(&t, "    parent: pole\n    child: cart", "pole");
    rejects(
        &t,
        loc,
        "joints[1].parent",
        &["'x_cart' is part of a cycle"],
    );
}

#[test]
fn second_root() {
    let t = variant(&[(FREE_JOINT, "")]);
    let loc = at(&t, "  - name: block\n", "block");
    rejects(
        &t,
        loc,
        "bodies[2]",
        &["body 'block' has no parent joint", "second root"],
    );
}

#[test]
fn body_with_two_parent_joints() {
    let t = variant(&[(
        "springs:\n",
        "  - {name: again, type: revolute, parent: ground, child: cart}\nsprings:\n",
    )]);
    let loc = at(&t, "parent: ground, child: cart}", "cart");
    rejects(
        &t,
        loc,
        "joints[3].child",
        &["body 'cart' already has a parent joint ('x_cart')"],
    );
}

#[test]
fn planar_joint_not_on_ground() {
    let t = variant(&[(
        "    parent: ground\n    child: block\n",
        "    parent: cart\n    child: block\n",
    )]);
    let loc = at(&t, "    parent: cart\n    child: block", "cart");
    rejects(
        &t,
        loc,
        "joints[2].parent",
        &["planar", "must hang from ground"],
    );
}

#[test]
fn zero_prismatic_axis() {
    let t = variant(&[("axis: [1, 0]", "axis: [0, 0]")]);
    let loc = at(&t, "axis: [0, 0]", "[");
    rejects(&t, loc, "joints[0].axis", &["direction must not be zero"]);
}

#[test]
fn empty_bodies() {
    let start = BASE.find("bodies:\n").unwrap();
    let end = BASE.find("joints:\n").unwrap();
    let t = variant(&[(&BASE[start..end], "bodies: []\n")]);
    let loc = at(&t, "bodies: []", "bodies");
    rejects(&t, loc, "bodies", &["at least one body"]);
}

// --- Values ---------------------------------------------------------------------------------

#[test]
fn zero_mass() {
    let t = variant(&[("    mass: m1\n", "    mass: 0\n")]);
    let loc = at(&t, "    mass: 0\n", "0");
    rejects(&t, loc, "bodies[0].mass", &["mass must be positive, got 0"]);
}

#[test]
fn zero_mass_from_an_expression() {
    let t = variant(&[("    mass: m1\n", "    mass: m1 - 1\n")]);
    let loc = at(&t, "    mass: m1 - 1\n", "m1");
    rejects(&t, loc, "bodies[0].mass", &["mass must be positive, got 0"]);
}

#[test]
fn negative_inertia() {
    let t = variant(&[("    inertia: 0.05\n", "    inertia: -0.05\n")]);
    let loc = at(&t, "    inertia: -0.05\n", "-");
    rejects(
        &t,
        loc,
        "bodies[0].inertia",
        &["inertia must be positive, got -0.05"],
    );
}

#[test]
fn non_positive_contact_radius() {
    let t = variant(&[("    radius: 0.05\n", "    radius: 0\n")]);
    let loc = at(&t, "    radius: 0\n", "0");
    rejects(&t, loc, "contacts[0].radius", &["radius must be positive"]);
    let t = variant(&[("    radius: 0.05\n", "    radius: -0.05\n")]);
    let loc = at(&t, "    radius: -0.05\n", "-");
    rejects(
        &t,
        loc,
        "contacts[0].radius",
        &["radius must be positive, got -0.05"],
    );
}

#[test]
fn parameter_value_outside_its_bounds() {
    let t = variant(&[("value: 1.0, unit: kg", "value: 3.0, unit: kg")]);
    let loc = at(&t, "value: 3.0", "3.0");
    rejects(
        &t,
        loc,
        "parameters[0].value",
        &["value 3 lies outside [0.5, 2]"],
    );
}

#[test]
fn friction_on_a_belt_end() {
    let t = variant(&[(
        "{point: block.origin}",
        "{point: block.origin, friction: 0.1}",
    )]);
    let loc = at(&t, "friction: 0.1", "0.1");
    rejects(
        &t,
        loc,
        "belts[0].path[2].friction",
        &["the ends of a belt are not pulleys"],
    );
    let t = variant(&[("{point: cart.eye}", "{point: cart.eye, friction: 0.1}")]);
    let loc = at(&t, "friction: 0.1", "0.1");
    rejects(
        &t,
        loc,
        "belts[0].path[0].friction",
        &["the ends of a belt are not pulleys"],
    );
}

#[test]
fn non_finite_numbers() {
    let t = variant(&[("    mass: 1.0\n", "    mass: .nan\n")]);
    let loc = at(&t, "    mass: .nan\n", ".nan");
    rejects(&t, loc, "bodies[2].mass", &["non-finite float `.nan`"]);
    let t = variant(&[("value: 0.5, unit: m", "value: .inf, unit: m")]);
    let loc = at(&t, "value: .inf", ".inf");
    rejects(&t, loc, "parameters[1].value", &["non-finite float `.inf`"]);
    // A bound is read as a plain f64, which the YAML reader passes through: the validator checks.
    let t = variant(&[("unit: m}", "unit: m, min: .nan}")]);
    let loc = at(&t, "min: .nan", ".nan");
    rejects(
        &t,
        loc,
        "parameters[1].min",
        &["bound must be a finite number"],
    );
    // An expression can overflow too.
    let t = variant(&[("    mass: 1.0\n", "    mass: \"1/0\"\n")]);
    let loc = at(&t, "    mass: \"1/0\"\n", "\"");
    rejects(&t, loc, "bodies[2].mass", &["\"1/0\" is not finite"]);
}

// --- Expressions ----------------------------------------------------------------------------

#[test]
fn unknown_parameter_in_expression() {
    let t = variant(&[("inertia: m1 * l1^2 / 12", "inertia: m1 * l2^2 / 12")]);
    let loc = at(&t, "inertia: m1 * l2^2 / 12", "m1");
    rejects(
        &t,
        loc,
        "bodies[1].inertia",
        &["unknown parameter 'l2'", "at character 6"],
    );
}

#[test]
fn expression_syntax_errors() {
    let t = variant(&[("inertia: m1 * l1^2 / 12", "inertia: m1 * (l1^2 / 12")]);
    let loc = at(&t, "inertia: m1 * (l1^2 / 12", "m1");
    rejects(
        &t,
        loc,
        "bodies[1].inertia",
        &["expected ')'", "at character 16"],
    );
    let t = variant(&[(
        "    stiffness: 1.0e4\noutputs",
        "    stiffness: 1.0e4\n    rest_length: l1 +* 2\noutputs",
    )]);
    let loc = at(&t, "rest_length: l1 +* 2", "l1");
    rejects(
        &t,
        loc,
        "belts[0].rest_length",
        &["unexpected '*'", "at character 5"],
    );
}

// --- The YAML schema and syntax -------------------------------------------------------------

#[test]
fn unknown_field() {
    let t = variant(&[("    mass: m1\n", "    masss: m1\n")]);
    let loc = at(&t, "masss", "masss");
    rejects(&t, loc, "bodies[0].masss", &["unknown field `masss`"]);
    let t = variant(&[("stiffness: 100.0}", "stiffness: 100.0, strength: 1}")]);
    let loc = at(&t, "strength", "strength");
    rejects(
        &t,
        loc,
        "springs[0].strength",
        &["unknown field `strength`"],
    );
    let t = variant(&[("name: base\n", "name: base\ngravty: [0, -9.81]\n")]);
    let loc = at(&t, "gravty", "gravty");
    rejects(&t, loc, "gravty", &["unknown field `gravty`"]);
}

#[test]
fn wrong_type() {
    let t = variant(&[("    inertia: 0.01\n", "    inertia: [1, 2]\n")]);
    let loc = at(&t, "    inertia: [1, 2]\n", "inertia");
    rejects(
        &t,
        loc,
        "bodies[2].inertia",
        &[
            "invalid type: sequence",
            "expected a number or an expression",
        ],
    );
    let t = variant(&[("name: base\n", "name: base\nformulation: nested\n")]);
    let loc = at(&t, "formulation: nested", "nested");
    rejects(
        &t,
        loc,
        "formulation",
        &["unknown variant `nested`", "expanded", "recursive"],
    );
    let t = variant(&[("    type: revolute\n", "    type: hinge\n")]);
    let loc = at(&t, "type: hinge", "hinge");
    rejects(&t, loc, "joints[1].type", &["unknown variant `hinge`"]);
    let t = variant(&[("    parent_point: eye\n", "    parent_point: 5\n")]);
    let loc = at(&t, "    parent_point: 5\n", "parent_point");
    rejects(
        &t,
        loc,
        "joints[1].parent_point",
        &["invalid type: integer `5`", "a point name or a pair"],
    );
}

#[test]
fn missing_field() {
    // Reported at the start of the mapping that lacks it.
    let t = variant(&[("    inertia: 0.01\n", "")]);
    let loc = at(&t, "  - name: block\n", "name");
    rejects(&t, loc, "bodies[2].inertia", &["missing field `inertia`"]);
    let t = variant(&[("{name: m1, value: 1.0, unit: kg,", "{name: m1, value: 1.0,")]);
    let loc = at(&t, "{name: m1,", "{");
    rejects(&t, loc, "parameters[0].unit", &["missing field `unit`"]);
}

#[test]
fn yaml_syntax_error_bad_indentation() {
    // `mass` indented less than `name`: the mapping would end after `name` and the typed reader
    // would stop at "missing field `mass`"; the real cause is the indentation.
    let t = variant(&[(
        "  - name: cart\n    mass: m1\n",
        "  - name: cart\n   mass: m1\n",
    )]);
    let loc = at(&t, "   mass: m1\n", "mass");
    rejects(&t, loc, "mass", &["did not find expected '-' indicator"]);
    // A sequence entry indented less than its siblings.
    let t = variant(&[(
        "  - {name: l1, value: 0.5, unit: m}\n",
        "  - {name: l1, value: 0.5, unit: m}\n - {name: l2, value: 1, unit: m}\n",
    )]);
    let loc = at(&t, " - {name: l2", "-");
    rejects(&t, loc, "(document)", &["did not find expected key"]);
}

// --- Tabulated contacts, elastic belt spans ---------------------------------------------------

#[test]
fn contact_takes_stiffness_or_characteristic() {
    let t = variant(&[(
        "    stiffness: 1.0e4\n    damping: 10.0\nloads",
        "    stiffness: 1.0e4\n    characteristic: [[0.01, 100.0]]\n    damping: 10.0\nloads",
    )]);
    let loc = at(&t, "  - name: foot", "name");
    rejects(
        &t,
        loc,
        "contacts[0]",
        &["either `stiffness`", "`characteristic`"],
    );
}

#[test]
fn characteristic_penetrations_increase() {
    let t = variant(&[(
        "    stiffness: 1.0e4\n    damping: 10.0\nloads",
        "    characteristic: [[0.02, 100.0], [0.01, 200.0]]\n    damping: 10.0\nloads",
    )]);
    let loc = at(&t, "[0.01, 200.0]", "[0.01");
    rejects(
        &t,
        loc,
        "contacts[0].characteristic[1][0]",
        &["strictly increasing", "0.01 m after 0.02 m"],
    );
}

#[test]
fn characteristic_forces_are_not_negative() {
    let t = variant(&[(
        "    stiffness: 1.0e4\n    damping: 10.0\nloads",
        "    characteristic: [[0.01, -5.0]]\n    damping: 10.0\nloads",
    )]);
    let loc = at(&t, "[0.01, -5.0]", "[0.01");
    rejects(
        &t,
        loc,
        "contacts[0].characteristic[0][1]",
        &["must not be negative", "-5"],
    );
}

#[test]
fn unloading_ratio_is_at_most_one() {
    let t = variant(&[(
        "    damping: 10.0\nloads",
        "    damping: 10.0\n    unloading: 1.5\nloads",
    )]);
    let loc = at(&t, "unloading: 1.5", "1.5");
    rejects(&t, loc, "contacts[0].unloading", &["at most 1"]);
    let t = variant(&[(
        "    damping: 10.0\nloads",
        "    damping: 10.0\n    unloading_velocity: 0.1\nloads",
    )]);
    let loc = at(&t, "unloading_velocity: 0.1", "0.1");
    rejects(
        &t,
        loc,
        "contacts[0].unloading_velocity",
        &["needs `unloading`"],
    );
}

/// The base belt made elastic in every span, slipping through the pulley along `x_cart`.
const ELASTIC_BELT: (&str, &str) = (
    "      - {point: ground.pulley, friction: 0.2}\n      - {point: block.origin}\n    stiffness: 1.0e4\n",
    "      - {point: ground.pulley, friction: 0.2, slip: x_cart}\n      - {point: block.origin}\n    strain_stiffness: 1.0e5\n",
);

#[test]
fn elastic_spans_get_a_rest_length_each_and_elements_their_parameters() {
    let s = parse(&variant(&[ELASTIC_BELT])).expect("an elastic belt with a slip coordinate");
    let generated: Vec<&str> = s.parameters[2..].iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        generated,
        [
            "tie_rest_length",
            "belt_span0_rest_length",
            "belt_span1_rest_length"
        ]
    );
    let elements: Vec<(String, &str)> =
        s.elements().into_iter().map(|e| (e.name, e.kind)).collect();
    assert_eq!(
        elements,
        [
            ("tie".to_owned(), "Spring"),
            ("foot".to_owned(), "Contact"),
            ("belt".to_owned(), "Belt"),
            ("belt.pulley".to_owned(), "Pulley"),
        ]
    );
}

#[test]
fn elastic_spans_need_a_slip_coordinate_at_every_pulley() {
    let t = variant(&[ELASTIC_BELT]).replace(", slip: x_cart}", "}");
    let loc = at(&t, "{point: ground.pulley, friction: 0.2}", "{point");
    rejects(
        &t,
        loc,
        "belts[0].path[1].slip",
        &["needs a `slip` coordinate"],
    );
}

#[test]
fn slip_belongs_to_elastic_spans_and_translations() {
    let t = variant(&[(
        "{point: ground.pulley, friction: 0.2}",
        "{point: ground.pulley, friction: 0.2, slip: x_cart}",
    )]);
    let loc = at(&t, "slip: x_cart", "x_cart");
    rejects(&t, loc, "belts[0].path[1].slip", &["`strain_stiffness`"]);
    let t = variant(&[ELASTIC_BELT]).replace("slip: x_cart", "slip: phi");
    let loc = at(&t, "slip: phi", "phi");
    rejects(&t, loc, "belts[0].path[1].slip", &["is a translation"]);
}

#[test]
fn elastic_spans_take_no_lumped_fields() {
    let t = variant(&[ELASTIC_BELT]).replace(
        "    strain_stiffness: 1.0e5\n",
        "    strain_stiffness: 1.0e5\n    rest_length: 2.0\n",
    );
    let loc = at(&t, "rest_length: 2.0", "2.0");
    rejects(&t, loc, "belts[0].rest_length", &["takes no `rest_length`"]);
    let t = variant(&[ELASTIC_BELT]).replace(
        "    strain_stiffness: 1.0e5\n",
        "    strain_stiffness: 1.0e5\n    stiffness: 1.0e4\n",
    );
    let loc = at(&t, "  - name: belt", "name");
    rejects(&t, loc, "belts[0]", &["either `stiffness`"]);
}

// --- Roles ------------------------------------------------------------------------------------

/// `BASE` with a `roles:` section.
fn with_roles(roles: &str) -> String {
    format!("{BASE}roles:\n{roles}")
}

#[test]
fn roles_resolve_to_indices() {
    let t = with_roles(
        "  belt_force: push\n  belt_payout: x_cart\n  belt_displacement: cart_x\n  chest_position: tip_z\n  occupant: [pole, block]\n",
    );
    let s = parse(&t).expect("valid roles");
    let r = &s.roles;
    assert_eq!(
        (
            r.belt_force,
            r.belt_payout,
            r.belt_displacement,
            r.chest_position
        ),
        (Some(0), Some(0), Some(0), Some(1))
    );
    assert_eq!(r.occupant, Some(vec![1, 2]));
    assert_eq!(
        (r.crash_pulse, r.chest_acceleration, &r.seat_forces),
        (None, None, &None)
    );
    // Without the section no role is declared.
    assert!(parse(BASE).unwrap().roles.belt_force.is_none());
}

#[test]
fn roles_name_existing_items_of_the_right_kind() {
    let t = with_roles("  belt_force: pull\n");
    rejects(
        &t,
        at(&t, "belt_force: pull", "pull"),
        "roles.belt_force",
        &["unknown input 'pull'"],
    );
    let t = with_roles("  crash_pulse: push\n");
    rejects(
        &t,
        at(&t, "crash_pulse: push", "push"),
        "roles.crash_pulse",
        &["not of kind field"],
    );
    let t = with_roles("  belt_payout: phi\n");
    rejects(
        &t,
        at(&t, "belt_payout: phi", "phi"),
        "roles.belt_payout",
        &["is a rotation"],
    );
    let t = with_roles("  shoulder_belt: phi\n");
    rejects(
        &t,
        at(&t, "shoulder_belt: phi", "phi"),
        "roles.shoulder_belt",
        &["coordinate 'phi' is a rotation"],
    );
    // The belt across the shoulder needs the shoulder's extent: its coordinate's range.
    let t = with_roles("  shoulder_belt: x_cart\n");
    rejects(
        &t,
        at(&t, "shoulder_belt: x_cart", "x_cart"),
        "roles.shoulder_belt",
        &["coordinate 'x_cart' declares no range"],
    );
    let t = with_roles("  belt_payout: x_carts\n");
    rejects(
        &t,
        at(&t, "belt_payout: x_carts", "x_carts"),
        "roles.belt_payout",
        &["unknown coordinate"],
    );
    let t = with_roles("  chest_acceleration: cart_x\n");
    rejects(
        &t,
        at(&t, "chest_acceleration: cart_x", "cart_x"),
        "roles.chest_acceleration",
        &["'cart_x' is in m", "chest acceleration is in m/s^2"],
    );
    let t = with_roles("  seat_forces: [tip_z]\n");
    rejects(
        &t,
        at(&t, "[tip_z]", "tip_z"),
        "roles.seat_forces[0]",
        &["is in m", "in N"],
    );
}

/// The pulse angle is a parameter in rad that the field's direction is written in; the chest's
/// lateral acceleration and the head's lateral position are outputs in m/s^2 and m.
#[test]
fn the_oblique_roles_are_checked() {
    let t = with_roles("  pulse_angle: l1\n");
    rejects(
        &t,
        at(&t, "pulse_angle: l1", "l1"),
        "roles.pulse_angle",
        &["'l1' is in m", "in rad"],
    );
    let t = with_roles("  pulse_angle: theta\n");
    rejects(
        &t,
        at(&t, "pulse_angle: theta", "theta"),
        "roles.pulse_angle",
        &["unknown parameter 'theta'"],
    );
    let with_angle = |direction: &str| {
        let t = spatial(&[(
            "ground:\n",
            "parameters:\n  - {name: heading, value: 0.0, unit: rad}\ninputs:\n  - {name: w, kind: field}\nground:\n",
        )]);
        format!("{t}field: {{input: w, direction: {direction}}}\nroles:\n  pulse_angle: heading\n")
    };
    parse(&with_angle("[cos(heading), sin(heading), 0]")).expect("a field turned by the angle");
    for wrong in ["[1.0, 0.0, 0.0]", "[cos(heading), -sin(heading), 0]"] {
        let t = with_angle(wrong);
        rejects(
            &t,
            at(&t, "pulse_angle: heading", "heading"),
            "roles.pulse_angle",
            &["must be [cos(heading), sin(heading), 0]", "at 0.3 rad"],
        );
    }
    // A planar model's pulse has no lateral direction.
    let t = with_roles("  pulse_angle: l1\n").replace("unit: m}", "unit: rad}");
    rejects(
        &t,
        at(&t, "pulse_angle: l1", "l1"),
        "roles.pulse_angle",
        &["only a spatial model with a field"],
    );
    let t = with_roles("  chest_lateral_acceleration: tip_z\n");
    rejects(
        &t,
        at(&t, "chest_lateral_acceleration: tip_z", "tip_z"),
        "roles.chest_lateral_acceleration",
        &["is in m", "in m/s^2"],
    );
    let t = with_roles("  head_lateral_position: push\n");
    rejects(
        &t,
        at(&t, "head_lateral_position: push", "push"),
        "roles.head_lateral_position",
        &["unknown output 'push'"],
    );
}

#[test]
fn role_lists_are_not_empty_and_name_each_item_once() {
    let t = with_roles("  occupant: [pole, cart, pole]\n");
    rejects(
        &t,
        at(&t, "cart, pole]", "pole"),
        "roles.occupant[2]",
        &["listed twice"],
    );
    let t = with_roles("  occupant: [pole, wheel]\n");
    rejects(
        &t,
        at(&t, "wheel", "wheel"),
        "roles.occupant[1]",
        &["unknown body 'wheel'"],
    );
    let t = with_roles("  occupant: []\n");
    rejects(
        &t,
        at(&t, "occupant: []", "[]"),
        "roles.occupant",
        &["empty"],
    );
}

#[test]
fn unknown_role_is_an_error() {
    let t = with_roles("  belt_forse: push\n");
    rejects(
        &t,
        at(&t, "belt_forse", "belt_forse"),
        "roles.belt_forse",
        &["unknown field"],
    );
}

/// Limits before any symbolic work: nesting, length, the work bound of the expansion, and names.
#[test]
fn expressions_beyond_the_limits_are_refused_at_their_place() {
    // 10,000 signs deep (the stack overflow of the issue) and 100,000 parentheses: the length.
    let deep = format!("inertia: {}0.05{}", "-(".repeat(10_000), ")".repeat(10_000));
    let text = variant(&[("inertia: 0.05", &deep)]);
    let place = at(&text, &deep, "-(");
    rejects(
        &text,
        place,
        "bodies[0].inertia",
        &["30004 characters", "4096"],
    );
    let parentheses = format!("inertia: {}0.05{}", "(".repeat(50_000), ")".repeat(50_000));
    let text = variant(&[("inertia: 0.05", &parentheses)]);
    let place = at(&text, &parentheses, "(");
    rejects(
        &text,
        place,
        "bodies[0].inertia",
        &["characters long", "4096"],
    );
    // Within the length, too deep: refused before the parser recurses past the limit.
    let nested = format!("inertia: {}0.05{}", "-(".repeat(300), ")".repeat(300));
    let text = variant(&[("inertia: 0.05", &nested)]);
    let place = at(&text, &nested, "-(");
    rejects(
        &text,
        place,
        "bodies[0].inertia",
        &["nested more than 200 levels"],
    );
    // A valid expression whose expansion would keep the symbolic phase busy for minutes.
    let text = variant(&[("mass: 0.5", "mass: (m1*2)^1000000*0.05")]);
    let place = at(&text, "mass: (m1*2)^1000000*0.05", "(m1");
    rejects(
        &text,
        place,
        "bodies[1].mass",
        &["degree 1e6", "limit of 64"],
    );
    // Just inside the bound is accepted.
    assert!(parse(&variant(&[("mass: 0.5", "mass: (m1*0.5)^64*0.5")])).is_ok());
}

#[test]
fn names_beyond_the_length_limit_and_invalid_utf8_are_refused_at_their_place() {
    let long = "m".repeat(10_000);
    let text = variant(&[("name: base", &format!("name: {long}"))]);
    let place = at(&text, &format!("name: {long}"), &long);
    rejects(&text, place, "name", &["10000 characters", "limit of 64"]);

    let text = variant(&[("radius: 0.05", "radius: 0.0\u{fffd}5")]);
    let mut bytes = text.into_bytes();
    let k = bytes
        .windows(3)
        .position(|w| w == "\u{fffd}".as_bytes())
        .unwrap();
    bytes.splice(k..k + 3, [0xff]);
    let line = bytes[..k].iter().filter(|&&b| b == b'\n').count() as u64 + 1;
    let column = (k - bytes[..k].iter().rposition(|&b| b == b'\n').unwrap()) as u64;
    let e = spec::parse_bytes(Path::new("bad.yaml"), &bytes).unwrap_err();
    assert_eq!((e.line, e.column), (line, column), "{e}");
    assert!(e.message.contains("not UTF-8") && e.message.contains(&format!("byte offset {k}")));
}

/// The YAML library's wording is rephrased in the spec's terms where it would not be clear.
#[test]
fn yaml_errors_are_worded_for_the_spec() {
    for (text, words) in [
        ("name: base\nname: again\n", "duplicate key `name`"),
        ("name: base\nbodies: 3\n", "expected a list"),
        ("- a\n- b\n", "expected a mapping"),
        ("name: a\n  b: c\n", "check the indentation"),
        ("", "the file is empty"),
        ("name: &a x\nb: *c\n", "anchor"),
    ] {
        let e = parse(text).unwrap_err();
        assert!(e.message.contains(words), "{text:?}: {e}");
        for leak in [
            "DuplicateKeyPolicy",
            "Options",
            "sequence start",
            "mapping start",
            "in this context",
            "at line",
        ] {
            assert!(!e.message.contains(leak), "{text:?}: {e}");
        }
        assert!(e.line >= 1 && e.column >= 1, "{e}");
    }
}

// --- The generator's limits ------------------------------------------------------------------

/// `n` links in a chain (`chain`) or each hanging from ground, with `formulation` written when
/// given.
fn links(n: usize, chain: bool, formulation: Option<&str>) -> String {
    let mut text = String::from("name: links\n");
    if let Some(f) = formulation {
        text.push_str(&format!("formulation: {f}\n"));
    }
    text.push_str("bodies:\n");
    for i in 0..n {
        text.push_str(&format!(
            "  - {{name: b{i}, mass: 1.0, inertia: 0.1, points: [{{name: tip, at: [1, 0]}}]}}\n"
        ));
    }
    text.push_str("joints:\n");
    for i in 0..n {
        let parent = if chain && i > 0 {
            format!("b{}, parent_point: tip", i - 1)
        } else {
            "ground".to_owned()
        };
        text.push_str(&format!(
            "  - {{name: j{i}, type: revolute, parent: {parent}, child: b{i}}}\n"
        ));
    }
    text
}

/// The symbol tables hold 64 coordinates, 512 run-time parameters and 16 inputs: one more is
/// refused where it is declared, with the limit (it panicked in the symbolic phase).
#[test]
fn the_generator_s_tables_bound_coordinates_parameters_and_inputs() {
    assert_eq!(
        parse(&links(64, false, None)).unwrap().coordinates.len(),
        64
    );
    let text = links(65, false, None);
    let place = at(&text, "{name: j64,", "j64");
    rejects(
        &text,
        place,
        "joints[64].coordinates[0]",
        &["coordinate 65", "limit of 64"],
    );

    // BASE lists 2 parameters and generates 2 rest lengths (the spring's, then the belt's).
    let with_parameters = |n: usize| {
        let extra: String = (0..n)
            .map(|i| format!("  - {{name: extra{i}, value: 1.0, unit: \"1\"}}\n"))
            .collect();
        variant(&[("inputs:\n", &format!("{extra}inputs:\n"))])
    };
    assert_eq!(parse(&with_parameters(508)).unwrap().parameters.len(), 512);
    let text = with_parameters(509);
    let place = at(&text, "  - name: belt\n", "belt");
    rejects(
        &text,
        place,
        "belts[0].name",
        &["run-time parameter 513", "limit of 512", "rest lengths"],
    );
    let text = with_parameters(510);
    let place = at(&text, "{name: tie,", "tie");
    rejects(&text, place, "springs[0].name", &["parameter 513"]);
    let text = with_parameters(600);
    let place = at(&text, "{name: extra510,", "extra510");
    rejects(
        &text,
        place,
        "parameters[512].name",
        &["run-time parameter 513", "limit of 512"],
    );

    // BASE has one input.
    let with_inputs = |n: usize| {
        let extra: String = (0..n)
            .map(|i| format!("  - {{name: force{i}, kind: force}}\n"))
            .collect();
        variant(&[("ground:\n", &format!("{extra}ground:\n"))])
    };
    assert_eq!(parse(&with_inputs(15)).unwrap().inputs.len(), 16);
    let text = with_inputs(17);
    let place = at(&text, "{name: force15,", "force15");
    rejects(
        &text,
        place,
        "inputs[16].name",
        &["input 17", "limit of 16"],
    );
}

/// The symbolic work is estimated from the tree before any of it: a chain of 13 bodies in the
/// expanded formulation (Σ d³ = 8281) is refused with a pointer to the recursive one; that of
/// a chain of 41 in the recursive formulation (Σ d² = 23821) too. The 40-body expanded chain of
/// the issue ran past 60 s.
#[test]
fn symbolic_work_is_bounded_before_it_starts() {
    assert!(parse(&links(12, true, None)).is_ok());
    let text = links(13, true, None);
    let place = at(&text, "child: b12}", "b12");
    rejects(
        &text,
        place,
        "joints[12].child",
        &[
            "expanded formulation",
            "Σ d³ = 8281",
            "13 for the deepest, 'b12'",
            "limit of 6084 (a chain of 12 bodies)",
            "formulation: recursive",
        ],
    );
    let text = links(40, true, Some("expanded"));
    let place = at(&text, "formulation: expanded", "expanded");
    rejects(
        &text,
        place,
        "formulation",
        &["Σ d³ = 672400", "formulation: recursive"],
    );
    // The same bodies side by side are cheap: depth, not size, costs.
    assert!(parse(&links(40, false, None)).is_ok());
    assert!(parse(&links(40, true, Some("recursive"))).is_ok());
    let text = links(41, true, Some("recursive"));
    let place = at(&text, "formulation: recursive", "recursive");
    rejects(
        &text,
        place,
        "formulation",
        &[
            "recursive formulation",
            "Σ d² = 23821",
            "limit of 22140 (a chain of 40 bodies)",
        ],
    );
}

/// A spec's file name is written into the generated headers: a line break (which broke the
/// module) or `-->` (which ends the report's comment) is refused before the file is read.
#[test]
fn file_names_that_cannot_appear_in_a_header_are_refused() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("spec_file_names");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (name, character) in [
        ("two\nlines.yaml", "'\\n'"),
        ("a-->b.yaml", "'>'"),
        ("tab\t.yaml", "'\\t'"),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, BASE).unwrap();
        let e = spec::load(&path).unwrap_err();
        assert_eq!(e.field, "(file)", "{e}");
        assert!(
            e.message.contains("file name")
                && e.message.contains(character)
                && e.message.contains("rename"),
            "{e}"
        );
    }
    let path = dir.join("Base model (v2), ontwerp-1.yaml");
    std::fs::write(&path, BASE).unwrap();
    assert!(spec::load(&path).is_ok());
}

// --- Declared ranges -------------------------------------------------------------------------

/// `range` on a one-coordinate joint and `ranges` by name on a planar joint become the
/// coordinates' `range`; a coordinate without one is unbounded.
#[test]
fn declared_ranges_reach_the_coordinates() {
    let text = variant(&[
        ("    initial_position: 0.3\n", "    initial_position: 0.3\n    range: [-pi/2, 1.2]\n"),
        (
            "    initial_position: [0.0, 0.5, 0.0]\n",
            "    initial_position: [0.0, 0.5, 0.0]\n    ranges: {free_pitch: [-1, 1], free_x: [-0.5, 0.5]}\n",
        ),
    ]);
    let s = parse(&text).unwrap();
    let range = |name: &str| s.coordinates.iter().find(|c| c.name == name).unwrap().range;
    assert_eq!(range("phi"), [-std::f64::consts::FRAC_PI_2, 1.2]);
    assert_eq!(range("free_x"), [-0.5, 0.5]);
    assert_eq!(range("free_pitch"), [-1.0, 1.0]);
    for unbounded in ["free_z", "x_cart"] {
        assert_eq!(range(unbounded), [f64::NEG_INFINITY, f64::INFINITY]);
    }
}

#[test]
fn declared_ranges_are_ordered_finite_and_hold_the_initial_position() {
    let phi = |range: &str| {
        variant(&[(
            "    initial_position: 0.3\n",
            &format!("    initial_position: 0.3\n    range: {range}\n"),
        )])
    };
    let text = phi("[1.0, -1.0]");
    let place = at(&text, "range: [1.0", "[1.0");
    rejects(
        &text,
        place,
        "joints[1].range",
        &["min < max", "[1, -1] rad"],
    );
    let text = phi("[0.5, 0.5]");
    let place = at(&text, "range: [0.5", "[0.5");
    rejects(&text, place, "joints[1].range", &["min < max"]);
    let text = phi("[0.5, 1.0]");
    let place = at(&text, "range: [0.5", "[0.5");
    rejects(
        &text,
        place,
        "joints[1].range",
        &[
            "initial position of 'phi', 0.3 rad",
            "outside the declared range [0.5, 1]",
        ],
    );
    let text = phi("[-1.0, .inf]");
    let place = at(&text, "range: [-1.0, .inf]", ".inf");
    rejects(&text, place, "joints[1].range[1]", &["non-finite"]);
    let text = phi("[-1.0, 1/0]");
    let place = at(&text, "range: [-1.0, 1/0]", "1/0");
    rejects(&text, place, "joints[1].range[1]", &["not finite"]);
    let text = phi("[-1.0]");
    let place = at(&text, "range: [-1.0", "[-1.0");
    rejects(&text, place, "joints[1].range", &["expected a pair"]);
}

#[test]
fn range_and_ranges_fit_the_joint() {
    let planar = |field: &str| {
        variant(&[(
            "    initial_position: [0.0, 0.5, 0.0]\n",
            &format!("    initial_position: [0.0, 0.5, 0.0]\n    {field}\n"),
        )])
    };
    let text = planar("range: [-1, 1]");
    let place = at(&text, "range: [-1, 1]", "[-1");
    rejects(
        &text,
        place,
        "joints[2].range",
        &["3 coordinates", "ranges: {free_x: [min, max]"],
    );
    let text = planar("ranges: {free_y: [-1, 1]}");
    let place = at(&text, "free_y", "free_y");
    rejects(
        &text,
        place,
        "joints[2].ranges.free_y",
        &[
            "'free_y' is not a coordinate of this joint",
            "free_x, free_z, free_pitch",
        ],
    );
    let text = planar("ranges: {free_z: [0.0, 0.4]}");
    let place = at(&text, "[0.0, 0.4]", "[0.0");
    rejects(
        &text,
        place,
        "joints[2].ranges.free_z",
        &["initial position of 'free_z', 0.5 m", "[0, 0.4]"],
    );
    let text = variant(&[(
        "    initial_position: 0.3\n",
        "    initial_position: 0.3\n    ranges: {phi: [-1, 1]}\n",
    )]);
    let place = at(&text, "ranges: {phi", "{phi");
    rejects(&text, place, "joints[1].ranges", &["`range: [min, max]`"]);
}

/// A `description` replaces the derived one, and must be one line, not blank and not too long;
/// each fault is reported at the description.
#[test]
fn descriptions_are_one_line_of_text() {
    let given = "{name: push, kind: force, description: \"the cart's push\"}";
    let text = variant(&[("{name: push, kind: force}", given)]);
    assert_eq!(
        parse(&text).unwrap().inputs[0].description,
        "the cart's push"
    );
    for (description, words) in [
        ("\"  \"", &["must not be blank"][..]),
        ("\"two\\nlines\"", &["one line of text"]),
        (
            &format!("\"{}\"", "x".repeat(501)),
            &["501 characters", "limit of 500"],
        ),
    ] {
        let edited = format!("component: z, description: {description}}}");
        let t = variant(&[("component: z}", &edited)]);
        let loc = at(&t, &edited, description);
        rejects(&t, loc, "outputs[1].description", words);
    }
}

/// Without a `description` the generator derives one from the definition, with the sign.
#[test]
fn descriptions_are_derived_from_the_definitions() {
    let spec = parse(BASE).unwrap();
    let says = |text: &str, words: &[&str]| {
        for word in words {
            assert!(text.contains(word), "{word:?} not in {text:?}");
        }
    };
    let push = [
        "Force of load push_force",
        "cart.origin along (1, 0)",
        "positive along",
    ];
    says(&spec.inputs[0].description, &push);
    let tip_z = [
        "z component",
        "position of pole.tip",
        "positive along +z (up)",
    ];
    says(&spec.outputs[1].description, &tip_z);
    says(
        &spec.outputs[0].description,
        &["translation (m) of cart along (1, 0)"],
    );
}

#[test]
fn spatial_base_spec_is_valid() {
    let spec = parse(SPATIAL).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = spec.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        ["shoulder_rz", "shoulder_ry", "shoulder_rx", "wrist"]
    );
    // The spring's rest length is measured in 3D: |(0.2, 0.1, 0) - (0, 0, -0.4)|.
    let rest = spec
        .parameters
        .iter()
        .find(|p| p.name == "tie_rest_length")
        .unwrap();
    assert!(
        (rest.default - 0.21f64.sqrt()).abs() < 1e-12,
        "{}",
        rest.default
    );
}

#[test]
fn spatial_vectors_have_three_components() {
    let t = spatial(&[("com: [0, 0, -0.2]", "com: [0, -0.2]")]);
    let loc = at(&t, "com: [0, -0.2]", "[");
    rejects(
        &t,
        loc,
        "bodies[0].com",
        &["expected a vector [x, y, z]", "2 value(s)"],
    );
}

#[test]
fn spatial_inertia_must_be_positive_definite() {
    let t = spatial(&[(
        "{xx: 0.01, yy: 0.01, zz: 0.01}",
        "{xx: 0.01, yy: 0.01, zz: 0.01, xy: 0.02}",
    )]);
    let loc = at(&t, "{xx: 0.01, yy: 0.01, zz: 0.01, xy", "{");
    rejects(
        &t,
        loc,
        "bodies[1].inertia",
        &["positive definite", "principal moments"],
    );
}

#[test]
fn spatial_inertia_must_satisfy_the_triangle_inequality() {
    let t = spatial(&[(
        "{xx: 0.01, yy: 0.01, zz: 0.01}",
        "{xx: 0.01, yy: 0.01, zz: 0.03}",
    )]);
    let loc = at(&t, "{xx: 0.01, yy: 0.01, zz: 0.03}", "{");
    rejects(
        &t,
        loc,
        "bodies[1].inertia",
        &["triangle inequality", "0.03", "0.02"],
    );
}

#[test]
fn spatial_inertia_is_a_tensor_and_planar_one_a_moment() {
    let t = spatial(&[("{xx: 0.01, yy: 0.01, zz: 0.01}", "0.01")]);
    let loc = at(&t, "inertia: 0.01", "0");
    rejects(&t, loc, "bodies[1].inertia", &["tensor", "xx"]);
    let t = variant(&[("inertia: 0.05", "inertia: {xx: 0.05, yy: 0.05, zz: 0.05}")]);
    let loc = at(&t, "inertia: {xx: 0.05", "{");
    rejects(&t, loc, "bodies[0].inertia", &["space: spatial"]);
}

#[test]
fn spatial_revolute_needs_a_non_zero_axis() {
    let t = spatial(&[("axis: [1, 1, 0]", "axis: [0, 0, 0]")]);
    let loc = at(&t, "axis: [0, 0, 0]", "[");
    rejects(&t, loc, "joints[1].axis", &["direction must not be zero"]);
    let t = spatial(&[("    axis: [1, 1, 0]\n", "")]);
    let loc = at(&t, "- name: wrist", "name");
    rejects(&t, loc, "joints[1].axis", &["needs an axis"]);
}

#[test]
fn rotation_sequences_are_checked() {
    let t = spatial(&[("sequence: zyx", "sequence: zzx")]);
    let loc = at(&t, "sequence: zzx", "zzx");
    rejects(&t, loc, "joints[0].sequence", &["not a rotation sequence"]);
    let t = spatial(&[("    sequence: zyx\n", "")]);
    let loc = at(&t, "- name: shoulder", "name");
    rejects(&t, loc, "joints[0].sequence", &["sequence: zyx"]);
}

#[test]
fn spatial_joints_need_a_spatial_model() {
    let t = variant(&[(
        "    type: planar\n",
        "    type: spherical\n    sequence: zyx\n",
    )]);
    let loc = at(&t, "type: spherical", "spherical");
    rejects(&t, loc, "joints[2].type", &["space: spatial"]);
    let t = spatial(&[
        ("type: spherical", "type: planar"),
        ("    sequence: zyx\n", ""),
    ]);
    let loc = at(&t, "type: planar", "planar");
    rejects(&t, loc, "joints[0].type", &["free"]);
}

/// A universal joint: two perpendicular axes, its coordinates `{joint}_r1`, `{joint}_r2`;
/// refused with a missing, a single or an oblique axis, in a planar model, and `axes` on
/// another kind.
#[test]
fn universal_joints_are_checked() {
    let universal = "    type: universal\n    axes: [[1, 1, 0], [-1, 1, 1]]\n";
    let t = spatial(&[("    type: revolute\n    axis: [1, 1, 0]\n", universal)]);
    let s = parse(&t).expect("a universal joint with perpendicular axes is valid");
    let names: Vec<&str> = s.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(&names[3..], ["wrist_r1", "wrist_r2"]);

    let oblique = spatial(&[(
        "    type: revolute\n    axis: [1, 1, 0]\n",
        "    type: universal\n    axes: [[1, 1, 0], [0, 1, 1]]\n",
    )]);
    let loc = at(&oblique, "[[1, 1, 0], [0, 1, 1]]", "[0, 1, 1]");
    rejects(
        &oblique,
        loc,
        "joints[1].axes[1]",
        &["perpendicular", "cosine"],
    );
    let single = spatial(&[(
        "    type: revolute\n    axis: [1, 1, 0]\n",
        "    type: universal\n    axes: [[1, 1, 0]]\n",
    )]);
    let loc = at(&single, "axes: [[1, 1, 0]]", "[[");
    rejects(&single, loc, "joints[1].axes", &["two axes, got 1"]);
    let missing = spatial(&[
        ("    axis: [1, 1, 0]\n", ""),
        ("type: revolute", "type: universal"),
    ]);
    let loc = at(&missing, "- name: wrist", "name");
    rejects(
        &missing,
        loc,
        "joints[1].axes",
        &["axes: [[1, 0, 0], [0, 1, 0]]"],
    );
    let on_a_revolute = spatial(&[(
        "    axis: [1, 1, 0]\n",
        "    axis: [1, 1, 0]\n    axes: [[1, 0, 0], [0, 1, 0]]\n",
    )]);
    let loc = at(&on_a_revolute, "axes: [[1, 0, 0]", "[[");
    rejects(
        &on_a_revolute,
        loc,
        "joints[1].axes",
        &["only a universal joint"],
    );
    let planar = variant(&[(
        "    type: planar\n",
        "    type: universal\n    axes: [[1, 0, 0], [0, 1, 0]]\n",
    )]);
    let loc = at(&planar, "type: universal", "universal");
    rejects(&planar, loc, "joints[2].type", &["space: spatial"]);
}

#[test]
fn a_spatial_model_may_be_recursive() {
    let t = spatial(&[("outputs:", "formulation: recursive\noutputs:")]);
    let s = parse(&t).expect("a spatial model in the recursive formulation is valid");
    assert_eq!(s.formulation, spec::Formulation::Recursive);
}

#[test]
fn a_planar_model_has_no_y_component() {
    let t = variant(&[("component: z}", "component: y}")]);
    let loc = at(&t, "component: y}", "y");
    rejects(&t, loc, "outputs[1].component", &["no y component"]);
}

/// A spatial contact: a sphere or an ellipsoid of three semi-axes, no angle, against a patch of
/// three ground points that are not collinear.
#[test]
fn spatial_contacts_are_checked() {
    let contact = |shape: &str, surface: &str| {
        let text = format!(
            "contacts:\n  - {{name: c, body: arm, center: [0, 0, 0], {shape}, surface: [{surface}], stiffness: 1.0, damping: 1.0}}\noutputs:"
        );
        spatial(&[
            ("    - {name: anchor, at: [0.2, 0.1, 0.0]}", "    - {name: anchor, at: [0.2, 0.1, 0.0]}\n    - {name: far_x, at: [1.2, 0.1, 0.0]}\n    - {name: far_y, at: [0.2, 1.1, 0.0]}\n    - {name: beyond, at: [2.2, 0.1, 0.0]}"),
            ("outputs:", &text),
        ])
    };
    let patch = "ground.anchor, ground.far_x, ground.far_y";
    parse(&contact("radius: 0.1", patch)).expect("a sphere on a patch");
    parse(&contact("semi_axes: [0.1, 0.2, 0.3]", patch)).expect("an ellipsoid on a patch");
    let t = contact("radius: 0.1", "ground.anchor, ground.far_x");
    let loc = at(&t, "surface: [ground.anchor", "[");
    rejects(&t, loc, "contacts[0].surface", &["three ground points"]);
    let t = contact("radius: 0.1", "ground.anchor, ground.far_x, ground.beyond");
    let loc = at(&t, "surface: [ground.anchor", "[");
    rejects(&t, loc, "contacts[0].surface", &["zero area", "collinear"]);
    let t = contact("semi_axes: [0.1, 0.2]", patch);
    let loc = at(&t, "semi_axes: [0.1", "[");
    rejects(&t, loc, "contacts[0].semi_axes", &["[a, b, c]"]);
    let t = contact("semi_axes: [0.1, 0.2, 0.3], angle: 0.2", patch);
    let loc = at(&t, "angle: 0.2", "0.2");
    rejects(
        &t,
        loc,
        "contacts[0].angle",
        &["no angle", "body's x, y and z"],
    );
    let t = contact("semi_axes: [0.1, -0.25, 0.3]", patch);
    let loc = at(&t, "-0.25", "-0.25");
    rejects(&t, loc, "contacts[0].semi_axes[1]", &["semi-axis"]);
}

/// An angular velocity names a moving body; in the plane it is the angle's rate, with no
/// component; in space it needs one.
#[test]
fn angular_velocity_outputs_are_checked() {
    let output = "  - {name: spin, kind: angular_velocity, body: arm, component: z, frame: body}\n";
    let t = spatial(&[("outputs:\n", &format!("outputs:\n{output}"))]);
    parse(&t).expect("a spatial body's angular velocity");
    let t = spatial(&[(
        "outputs:\n",
        "outputs:\n  - {name: spin, kind: angular_velocity, body: arm}\n",
    )]);
    let loc = at(&t, "{name: spin", "{");
    rejects(&t, loc, "outputs[0].component", &["x, y, z or resultant"]);
    let t = spatial(&[(
        "outputs:\n",
        "outputs:\n  - {name: spin, kind: angular_velocity, body: ground, component: z}\n",
    )]);
    let loc = at(&t, "body: ground", "ground");
    rejects(&t, loc, "outputs[0].body", &["does not turn"]);
    let t = variant(&[(
        "outputs:\n",
        "outputs:\n  - {name: spin, kind: angular_velocity, body: pole, component: x}\n",
    )]);
    let loc = at(&t, "component: x}", "x");
    rejects(&t, loc, "outputs[0].component", &["rate of its angle"]);
}

/// A body's angle names a moving body and has no frame; in the plane it has no component, in
/// space it needs one.
#[test]
fn angle_outputs_are_checked() {
    let t = spatial(&[(
        "outputs:\n",
        "outputs:\n  - {name: tilt, kind: angle, body: arm, component: resultant}\n",
    )]);
    parse(&t).expect("a spatial body's angle");
    let t = spatial(&[(
        "outputs:\n",
        "outputs:\n  - {name: tilt, kind: angle, body: arm}\n",
    )]);
    let loc = at(&t, "{name: tilt", "{");
    rejects(
        &t,
        loc,
        "outputs[0].component",
        &["x, y, z or resultant", "angle"],
    );
    let with = |fields: &str| {
        spatial(&[(
            "outputs:\n",
            &format!("outputs:\n  - {{name: tilt, kind: angle, body: arm, {fields}}}\n"),
        )])
    };
    parse(&with("component: x, sequence: yxz")).expect("an angle of a sequence");
    let t = with("component: x");
    let loc = at(&t, "{name: tilt", "{");
    rejects(
        &t,
        loc,
        "outputs[0].sequence",
        &["missing field `sequence`"],
    );
    let t = with("component: x, sequence: xyx");
    let loc = at(&t, "xyx", "xyx");
    rejects(&t, loc, "outputs[0].sequence", &["repeats an axis"]);
    let t = with("component: x, sequence: xxz");
    let loc = at(&t, "xxz", "xxz");
    rejects(&t, loc, "outputs[0].sequence", &["repeats an axis"]);
    let t = with("component: x, sequence: xwz");
    let loc = at(&t, "xwz", "xwz");
    rejects(&t, loc, "outputs[0].sequence", &["not a rotation sequence"]);
    let t = with("component: resultant, sequence: xyz");
    let loc = at(&t, "xyz", "xyz");
    rejects(&t, loc, "outputs[0].sequence", &["single rotation"]);
    let t = spatial(&[(
        "outputs:\n",
        "outputs:\n  - {name: spin, kind: angular_velocity, body: arm, component: x, sequence: xyz}\n",
    )]);
    let loc = at(&t, "xyz", "xyz");
    rejects(&t, loc, "outputs[0].sequence", &["only a body's angle"]);
    let t = spatial(&[(
        "outputs:\n",
        "outputs:\n  - {name: tilt, kind: angle, body: arm, component: y, frame: body}\n",
    )]);
    let loc = at(&t, "frame: body", "body");
    rejects(&t, loc, "outputs[0].frame", &["relative to ground's axes"]);
    let t = variant(&[(
        "outputs:\n",
        "outputs:\n  - {name: tilt, kind: angle, body: pole, component: z}\n",
    )]);
    let loc = at(&t, "angle, body: pole, component: z}", "z}");
    rejects(&t, loc, "outputs[0].component", &["one angle"]);
    let t = variant(&[(
        "outputs:\n",
        "outputs:\n  - {name: tilt, kind: angle, body: ground}\n",
    )]);
    let loc = at(&t, "body: ground", "ground");
    rejects(&t, loc, "outputs[0].body", &["does not turn"]);
}

/// A multi-coordinate joint's spring and damper have one entry per coordinate.
#[test]
fn joint_springs_have_one_entry_per_coordinate() {
    let with = |law: &str| spatial(&[("    child: arm\n", &format!("    child: arm\n{law}"))]);
    parse(&with(
        "    spring: {stiffness: [1.0, 2.0, 0.0], rest: [0.1, 0, 0]}\n    damping: [0.1, 0.2, 0.3]\n",
    ))
    .expect("three springs and dampers");
    let t = with("    spring: {stiffness: [1.0, 2.0]}\n");
    let loc = at(&t, "[1.0, 2.0]", "[");
    rejects(
        &t,
        loc,
        "joints[0].spring.stiffness",
        &["expected 3 values", "one per coordinate"],
    );
    let t = with("    damping: 0.5\n");
    let loc = at(&t, "damping: 0.5", "0.5");
    rejects(&t, loc, "joints[0].damping", &["expected 3 values"]);
    let t = with("    spring: {stiffness: [1.0, -2.0, 0.0]}\n");
    let loc = at(&t, "-2.0", "-2.0");
    rejects(
        &t,
        loc,
        "joints[0].spring.stiffness[1]",
        &["must not be negative"],
    );
}
