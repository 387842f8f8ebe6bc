//! From the spec as written ([`raw`]) to the resolved [`Spec`]: every name looked up, every
//! number checked, the joint tree ordered; each failure names the file, line:column and field.
//! One module per section, resolved in the order of the file, each looking up what the earlier
//! ones resolved.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use serde_saphyr::{Location as Loc, Spanned};

use super::error::SpecError;
use super::expr::Expr;
use super::model::*;
use super::raw::{self, Scalar};

mod belts;
mod bodies;
mod contacts;
mod inputs;
mod joints;
mod loads;
mod outputs;
mod parameters;
mod roles;
mod spatial;
mod springs;

pub(super) type Result<T> = std::result::Result<T, SpecError>;

/// Resolves and checks a parsed spec.
pub fn validate(file: &Path, hash: String, raw: raw::RawSpec) -> Result<Spec> {
    let space = match raw.space.as_ref().map(|s| s.value) {
        None | Some(raw::SpaceRaw::Planar) => Space::Planar,
        Some(raw::SpaceRaw::Spatial) => Space::Spatial,
    };
    let mut v = Validator::new(file, space);
    v.check_identifier(&raw.name, "name")?;
    v.parameters(&raw.parameters)?;
    let gravity = match &raw.gravity {
        Some(g) => v.vector(g, "gravity")?,
        None => v.zero_with_last(-9.81),
    };
    let mut s = Resolved::new(v, &raw, hash, gravity);
    inputs::inputs(&mut s, &raw.inputs)?;
    inputs::field(&mut s, &raw.field, &raw.inputs)?;
    bodies::ground(&mut s, &raw.ground)?;
    bodies::bodies(&mut s, &raw.bodies)?;
    joints::joints(&mut s, &raw.joints, &raw.bodies)?;
    joints::work_budget(&s, &raw.joints, &raw.formulation)?;
    springs::springs(&mut s, &raw.springs)?;
    contacts::contacts(&mut s, &raw.contacts)?;
    loads::loads(&mut s, &raw.loads)?;
    belts::belts(&mut s, &raw.belts)?;
    outputs::outputs(&mut s, &raw.outputs)?;
    if let Some(r) = &raw.roles {
        s.spec.roles = s.roles(r)?;
    }
    super::describe::describe(&mut s.spec);
    Ok(s.spec)
}

/// The spec resolved so far, which each section extends and the later ones look names up in
/// (the lookups are next to the section that resolves what they find).
struct Resolved<'a> {
    v: Validator<'a>,
    names: Names,
    /// The named points of ground, which the resolved spec keeps only where they are referenced.
    ground: Vec<(String, Vector)>,
    spec: Spec,
}

impl<'a> Resolved<'a> {
    /// The spec with its name, parameters and gravity, before the first section.
    fn new(v: Validator<'a>, raw: &raw::RawSpec, hash: String, gravity: Vector) -> Self {
        // Parameter names (duplicates among them were reported by `parameters`) share one
        // namespace with every other name in the spec.
        let names = Names {
            seen: raw
                .parameters
                .iter()
                .map(|rp| rp.value.name.value.clone())
                .collect(),
        };
        let spec = Spec {
            name: raw.name.value.clone(),
            description: raw.description.clone(),
            space: v.space,
            formulation: match raw.formulation.as_ref().map(|f| f.value) {
                None | Some(raw::FormulationRaw::Expanded) => Formulation::Expanded,
                Some(raw::FormulationRaw::Recursive) => Formulation::Recursive,
            },
            hash,
            gravity,
            parameters: v.parameters.clone(),
            inputs: Vec::new(),
            field: None,
            bodies: Vec::new(),
            joints: Vec::new(),
            coordinates: Vec::new(),
            springs: Vec::new(),
            contacts: Vec::new(),
            loads: Vec::new(),
            belts: Vec::new(),
            outputs: Vec::new(),
            roles: Roles::default(),
        };
        Resolved {
            v,
            names,
            ground: Vec::new(),
            spec,
        }
    }

    /// Checks the name of the element at `field` and claims it.
    fn declare(&mut self, name: &raw::Name, field: &str) -> Result<()> {
        let field = format!("{field}.name");
        self.v.check_identifier(name, &field)?;
        self.names
            .claim(&self.v, &name.value, name.referenced, &field)
    }

    /// The generated parameter `<element><part>_rest_length`, defaulting to the element's (or its
    /// part's) `length` (m) measured in the initial state, lengthened by
    /// [`SLACK_ULPS`] units in the last place: the generated code evaluates the length in
    /// another order and may find it an ulp or two longer, which would leave the initial state
    /// on the taut side of the element's law (a tension of 1e-11 N and the taut branch's
    /// Jacobians there). So the initial state is exactly slack.
    fn measured_length(
        &mut self,
        element: &raw::Name,
        part: &str,
        kind: &str,
        field: &str,
        length: f64,
    ) -> Result<Expr> {
        let name = format!("{}{part}_rest_length", element.value);
        self.v.room_for_parameter(
            self.spec.parameters.len(),
            element.referenced,
            &format!("{field}.name"),
        )?;
        self.names
            .claim(&self.v, &name, element.referenced, &format!("{field}.name"))?;
        self.spec.parameters.push(Parameter {
            name,
            unit: "m".to_string(),
            default: length * (1.0 + SLACK_ULPS * f64::EPSILON),
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            uncertain: false,
            description: format!("length of {kind} {} in the initial state", element.value),
        });
        Ok(Expr::Parameter(self.spec.parameters.len() - 1))
    }
}

/// The longest name (model, parameter, body, ...), in characters.
pub const MAX_NAME_LENGTH: usize = 64;

/// The longest `description` of an input or output, in characters: a sentence or two.
pub const MAX_DESCRIPTION_LENGTH: usize = 500;

/// Rust's keywords, strict and reserved (2021 edition and later): names become identifiers
/// of the generated code.
const RUST_KEYWORDS: [&str; 52] = [
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate",
    "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if", "impl",
    "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "self", "static", "struct", "super", "trait", "true", "try", "type", "typeof",
    "union", "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// How many units in the last place a measured rest length exceeds the measured length (see
/// [`Resolved::measured_length`]).
const SLACK_ULPS: f64 = 8.0;

/// Tracks names so that every body, joint, coordinate, parameter, input, element and output is unique.
struct Names {
    seen: HashSet<String>,
}

impl Names {
    fn claim(&mut self, v: &Validator, name: &str, at: Loc, field: &str) -> Result<()> {
        if !self.seen.insert(name.to_string()) {
            return Err(v.err(at, field, format!("duplicate name '{name}'")));
        }
        Ok(())
    }
}

pub(super) struct Validator<'a> {
    file: &'a Path,
    /// The plane or space: the number of components of points and vectors.
    space: Space,
    /// Independent parameters: run-time inputs.
    parameters: Vec<Parameter>,
    parameter_index: HashMap<String, usize>,
    /// Parameters given by expressions: substituted where used.
    derived: HashMap<String, Expr>,
}

impl<'a> Validator<'a> {
    fn new(file: &'a Path, space: Space) -> Self {
        Validator {
            file,
            space,
            parameters: Vec::new(),
            parameter_index: HashMap::new(),
            derived: HashMap::new(),
        }
    }
}

impl Validator<'_> {
    pub(super) fn err(
        &self,
        at: Loc,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> SpecError {
        SpecError::new(self.file, at, field, message)
    }

    /// An input's or output's `description`, which replaces the derived one: one line of text
    /// (it is written into the generated metadata, the report's lists and the FMU's
    /// modelDescription.xml) of at most [`MAX_DESCRIPTION_LENGTH`] characters, not blank. `""`
    /// when there is none: the description is then derived ([`super::super::describe`]).
    fn description(&self, given: &Option<Spanned<String>>, field: &str) -> Result<String> {
        let Some(d) = given else {
            return Ok(String::new());
        };
        let text = &d.value;
        let problem = if text.trim().is_empty() {
            Some("a description must not be blank: leave it out to have one derived".to_owned())
        } else if text.chars().any(char::is_control) {
            Some("a description is one line of text, without line breaks or tabs".to_owned())
        } else if text.chars().count() > MAX_DESCRIPTION_LENGTH {
            Some(format!(
                "the description is {} characters long, more than the limit of {MAX_DESCRIPTION_LENGTH}",
                text.chars().count()
            ))
        } else {
            None
        };
        match problem {
            Some(message) => Err(self.err(d.referenced, field, message)),
            None => Ok(text.trim().to_owned()),
        }
    }

    fn check_identifier(&self, name: &raw::Name, field: &str) -> Result<()> {
        let s = &name.value;
        if s.chars().count() > MAX_NAME_LENGTH {
            return Err(self.err(
                name.referenced,
                field,
                format!(
                    "the name is {} characters long, more than the limit of {MAX_NAME_LENGTH} (names become identifiers and file names of the generated code)",
                    s.chars().count()
                ),
            ));
        }
        let ok = s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !s.ends_with('_');
        if !ok {
            return Err(self.err(name.referenced, field, format!("'{s}' is not a name: use letters, digits and inner underscores, starting with a letter")));
        }
        if s == "pi" {
            return Err(self.err(name.referenced, field, "'pi' is reserved"));
        }
        if RUST_KEYWORDS.contains(&s.as_str()) {
            return Err(self.err(
                name.referenced,
                field,
                format!(
                    "'{s}' is a Rust keyword, and names become identifiers of the generated code"
                ),
            ));
        }
        Ok(())
    }

    /// The default values of the run-time parameters, to evaluate expressions at.
    fn defaults(&self) -> Vec<f64> {
        self.parameters.iter().map(|p| p.default).collect()
    }

    /// An expression over earlier parameters (derived parameters substituted).
    fn expr(&self, value: &raw::Value, field: &str) -> Result<Expr> {
        self.expr_at(value, value.referenced, field)
    }

    fn expr_at(&self, value: &raw::Value, fallback: Loc, field: &str) -> Result<Expr> {
        let at = if value.referenced.line() == 0 {
            fallback
        } else {
            value.referenced
        };
        match &value.value {
            Scalar::Number(x) if x.is_finite() => Ok(Expr::Number(*x)),
            Scalar::Number(x) => Err(self.err(at, field, format!("{x} is not a finite number"))),
            Scalar::Expression(text) => {
                let lookup = |name: &str| match self.parameter_index.get(name) {
                    Some(&i) => Some(Expr::Parameter(i)),
                    None => self.derived.get(name).cloned(),
                };
                let expanded = Expr::parse(text, &lookup)
                    .map_err(|e| self.err(at, field, format!("in expression \"{text}\": {e}")))?;
                if !expanded.eval(&self.defaults()).is_finite() {
                    return Err(self.err(
                        at,
                        field,
                        format!("expression \"{text}\" is not finite at the default parameters"),
                    ));
                }
                Ok(expanded)
            }
        }
    }

    fn number(&self, value: &raw::Value, fallback: Loc, field: &str) -> Result<f64> {
        let e = self.expr_at(value, fallback, field)?;
        Ok(e.eval(&self.defaults()))
    }

    fn positive(&self, value: &raw::Value, field: &str, what: &str) -> Result<Expr> {
        let e = self.expr(value, field)?;
        let x = e.eval(&self.defaults());
        if x <= 0.0 {
            return Err(self.err(
                value.referenced,
                field,
                format!("{what} must be positive, got {x}"),
            ));
        }
        Ok(e)
    }

    fn non_negative(&self, value: &raw::Value, field: &str, what: &str) -> Result<Expr> {
        let e = self.expr(value, field)?;
        let x = e.eval(&self.defaults());
        if x < 0.0 {
            return Err(self.err(
                value.referenced,
                field,
                format!("{what} must not be negative, got {x}"),
            ));
        }
        Ok(e)
    }

    /// [`Self::non_negative`], zero when not given.
    fn non_negative_or_zero(
        &self,
        value: &Option<raw::Value>,
        field: &str,
        what: &str,
    ) -> Result<Expr> {
        value
            .as_ref()
            .map_or(Ok(Expr::Number(0.0)), |x| self.non_negative(x, field, what))
    }

    /// A force-penetration table: pairs `[d (m), F (N)]` with d > 0 strictly increasing and
    /// F >= 0 at the default parameters.
    fn characteristic(
        &self,
        table: &Spanned<Vec<raw::Pair>>,
        field: &str,
    ) -> Result<Vec<(Expr, Expr)>> {
        if table.value.is_empty() {
            return Err(self.err(
                table.referenced,
                field,
                "a characteristic needs at least one point [penetration, force]",
            ));
        }
        let p = self.defaults();
        let mut points = Vec::new();
        let mut previous = 0.0;
        for (k, pair) in table.value.iter().enumerate() {
            let f = format!("{field}[{k}]");
            let [d, force] = self.pair(pair, &f)?;
            let (dv, fv) = (d.eval(&p), force.eval(&p));
            if dv <= previous {
                return Err(self.err(
                    pair.referenced,
                    format!("{f}[0]"),
                    format!(
                        "penetrations must be positive and strictly increasing: {dv} m after {previous} m"
                    ),
                ));
            }
            if fv < 0.0 {
                return Err(self.err(
                    pair.referenced,
                    format!("{f}[1]"),
                    format!("a contact force must not be negative, got {fv} N"),
                ));
            }
            previous = dv;
            points.push((d, force));
        }
        Ok(points)
    }

    fn pair(&self, pair: &raw::Pair, field: &str) -> Result<[Expr; 2]> {
        self.pair_items(&pair.value, pair.referenced, field)
    }

    fn pair_items(&self, items: &[raw::Value], at: Loc, field: &str) -> Result<[Expr; 2]> {
        if items.len() != 2 {
            return Err(self.err(
                at,
                field,
                format!("expected a pair [x, z], got {} value(s)", items.len()),
            ));
        }
        Ok([
            self.expr_at(&items[0], at, &format!("{field}[0]"))?,
            self.expr_at(&items[1], at, &format!("{field}[1]"))?,
        ])
    }

    /// A point or vector of the model's space: a pair `[x, z]` in a planar model, `[x, y, z]`
    /// in a spatial one.
    fn vector(&self, v: &raw::Pair, field: &str) -> Result<Vector> {
        self.vector_items(&v.value, v.referenced, field)
    }

    fn vector_items(&self, items: &[raw::Value], at: Loc, field: &str) -> Result<Vector> {
        if self.space == Space::Planar {
            return Ok(self.pair_items(items, at, field)?.to_vec());
        }
        if items.len() != 3 {
            return Err(self.err(
                at,
                field,
                format!(
                    "expected a vector [x, y, z] (the model is spatial), got {} value(s)",
                    items.len()
                ),
            ));
        }
        (0..3)
            .map(|k| self.expr_at(&items[k], at, &format!("{field}[{k}]")))
            .collect()
    }

    /// The zero vector of the model's space.
    fn zero(&self) -> Vector {
        vec![Expr::Number(0.0); self.space.dimension()]
    }

    /// The vector of the model's space whose last component (z) is `z`, the others 0.
    fn zero_with_last(&self, z: f64) -> Vector {
        let mut v = self.zero();
        v[self.space.dimension() - 1] = Expr::Number(z);
        v
    }

    /// A direction, normalized to unit length (must not be zero).
    fn unit_direction(&self, pair: &raw::Pair, field: &str) -> Result<Vector> {
        let v = self.vector(pair, field)?;
        let p = self.defaults();
        let norm = match v.as_slice() {
            [x, z] => x.eval(&p).hypot(z.eval(&p)),
            _ => v.iter().map(|c| c.eval(&p).powi(2)).sum::<f64>().sqrt(),
        };
        if norm == 0.0 {
            return Err(self.err(pair.referenced, field, "direction must not be zero"));
        }
        if v.iter().all(|c| matches!(c, Expr::Number(_))) {
            return Ok(v.iter().map(|c| Expr::Number(c.eval(&p) / norm)).collect());
        }
        let squares = v
            .iter()
            .map(|c| Expr::Mul(Box::new(c.clone()), Box::new(c.clone())))
            .reduce(|a, b| Expr::Add(Box::new(a), Box::new(b)))
            .expect("a vector has components");
        let length = Expr::Call(super::expr::Function::Sqrt, Box::new(squares));
        Ok(v.into_iter()
            .map(|c| Expr::Div(Box::new(c), Box::new(length.clone())))
            .collect())
    }

    /// Named points of a body (or ground): each name unique and neither `origin` nor `com`.
    fn points(&self, raw: &[Spanned<raw::RawPoint>], field: &str) -> Result<Vec<(String, Vector)>> {
        let mut out: Vec<(String, Vector)> = Vec::new();
        for (k, rp) in raw.iter().enumerate() {
            let f = format!("{field}[{k}]");
            self.check_identifier(&rp.value.name, &format!("{f}.name"))?;
            let name = &rp.value.name.value;
            if out.iter().any(|(n, _)| n == name) || name == "origin" || name == "com" {
                return Err(self.err(
                    rp.value.name.referenced,
                    format!("{f}.name"),
                    format!("duplicate point name '{name}' (origin and com are implicit)"),
                ));
            }
            out.push((name.clone(), self.vector(&rp.value.at, &format!("{f}.at"))?));
        }
        Ok(out)
    }
}
