//! The spec file as written: serde types that keep the line and column of every value.
//!
//! Field meanings, units and defaults are documented in model-spec/README.md; validation into
//! the resolved [`crate::spec::Spec`] happens in `validate.rs`.

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use serde_saphyr::Spanned;

/// A number, or an expression over parameters written as a string (`"m1 * l1^2 / 12"`).
#[derive(Debug, Clone, PartialEq)]
pub enum Scalar {
    Number(f64),
    Expression(String),
}

impl<'de> Deserialize<'de> for Scalar {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ScalarVisitor;
        impl Visitor<'_> for ScalarVisitor {
            type Value = Scalar;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or an expression string")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Scalar, E> {
                Ok(Scalar::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Scalar, E> {
                Ok(Scalar::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Scalar, E> {
                Ok(Scalar::Number(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Scalar, E> {
                Ok(Scalar::Expression(v.to_owned()))
            }
        }
        deserializer.deserialize_any(ScalarVisitor)
    }
}

/// A scalar with its location in the file.
pub type Value = Spanned<Scalar>;
/// A list of scalars: a pair `[x, z]` (or `[min, max]`), or a spatial model's `[x, y, z]`.
pub type Pair = Spanned<Vec<Value>>;
/// A name, or a `body.point` reference, with its location.
pub type Name = Spanned<String>;

/// A joint location: the name of a point of the body, or coordinates `[x, z]` in the body frame.
#[derive(Debug, Clone)]
pub enum Location {
    Point(String),
    Coordinates(Vec<Value>),
}

impl<'de> Deserialize<'de> for Location {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct LocationVisitor;
        impl<'de> Visitor<'de> for LocationVisitor {
            type Value = Location;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a point name or a pair [x, z]")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Location, E> {
                Ok(Location::Point(v.to_owned()))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Location, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element::<Value>()? {
                    items.push(item);
                }
                Ok(Location::Coordinates(items))
            }
        }
        deserializer.deserialize_any(LocationVisitor)
    }
}

/// One number or a list of numbers (initial coordinates of a joint with one or three).
#[derive(Debug, Clone)]
pub enum OneOrMany {
    One(Value),
    Many(Vec<Value>),
}

impl<'de> Deserialize<'de> for OneOrMany {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct OneOrManyVisitor;
        impl<'de> Visitor<'de> for OneOrManyVisitor {
            type Value = OneOrMany;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, an expression string or a list of them")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<OneOrMany, E> {
                Ok(OneOrMany::One(unspanned(Scalar::Number(v))))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<OneOrMany, E> {
                Ok(OneOrMany::One(unspanned(Scalar::Number(v as f64))))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<OneOrMany, E> {
                Ok(OneOrMany::One(unspanned(Scalar::Number(v as f64))))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<OneOrMany, E> {
                Ok(OneOrMany::One(unspanned(Scalar::Expression(v.to_owned()))))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<OneOrMany, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element::<Value>()? {
                    items.push(item);
                }
                Ok(OneOrMany::Many(items))
            }
        }
        deserializer.deserialize_any(OneOrManyVisitor)
    }
}

/// A single scalar seen through [`OneOrMany`]: its own location is that of the enclosing field.
fn unspanned(value: Scalar) -> Value {
    Spanned {
        value,
        referenced: serde_saphyr::Location::UNKNOWN,
        defined: serde_saphyr::Location::UNKNOWN,
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpec {
    pub name: Name,
    #[serde(default)]
    pub description: String,
    pub space: Option<Spanned<SpaceRaw>>,
    pub formulation: Option<Spanned<FormulationRaw>>,
    pub gravity: Option<Pair>,
    #[serde(default)]
    pub parameters: Vec<Spanned<RawParameter>>,
    #[serde(default)]
    pub inputs: Vec<Spanned<RawInput>>,
    pub field: Option<Spanned<RawField>>,
    pub ground: Option<Spanned<RawGround>>,
    pub bodies: Vec<Spanned<RawBody>>,
    pub joints: Vec<Spanned<RawJoint>>,
    #[serde(default)]
    pub springs: Vec<Spanned<RawSpring>>,
    #[serde(default)]
    pub contacts: Vec<Spanned<RawContact>>,
    #[serde(default)]
    pub loads: Vec<Spanned<RawLoad>>,
    #[serde(default)]
    pub belts: Vec<Spanned<RawBelt>>,
    #[serde(default)]
    pub outputs: Vec<Spanned<RawOutput>>,
    pub roles: Option<Spanned<RawRoles>>,
}

/// What the analyses read of the model, each role naming an input, coordinate, output or body.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRoles {
    pub belt_force: Option<Name>,
    pub crash_pulse: Option<Name>,
    pub belt_payout: Option<Name>,
    pub belt_displacement: Option<Name>,
    pub chest_acceleration: Option<Name>,
    pub chest_vertical_acceleration: Option<Name>,
    pub chest_lateral_acceleration: Option<Name>,
    pub chest_resultant: Option<Name>,
    pub chest_position: Option<Name>,
    pub pelvis_height: Option<Name>,
    pub head_acceleration: Option<Name>,
    pub head_vertical_acceleration: Option<Name>,
    pub pelvis_acceleration: Option<Name>,
    pub pelvis_vertical_acceleration: Option<Name>,
    pub head_lateral_position: Option<Name>,
    pub pulse_angle: Option<Name>,
    pub shoulder_belt: Option<Name>,
    pub seat_forces: Option<Spanned<Vec<Name>>>,
    pub occupant: Option<Spanned<Vec<Name>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawParameter {
    pub name: Name,
    pub value: Value,
    pub unit: Spanned<String>,
    pub min: Option<Spanned<f64>>,
    pub max: Option<Spanned<f64>>,
    #[serde(default)]
    pub uncertain: bool,
    #[serde(default)]
    pub description: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InputKindRaw {
    Force,
    Field,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInput {
    pub name: Name,
    pub kind: Spanned<InputKindRaw>,
    pub unit: Option<Spanned<String>>,
    pub description: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawField {
    pub input: Name,
    pub direction: Pair,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPoint {
    pub name: Name,
    pub at: Pair,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGround {
    #[serde(default)]
    pub points: Vec<Spanned<RawPoint>>,
}

/// A body's inertia about its centre of mass: a number or expression (planar: the moment about
/// the plane's normal), or a mapping of the tensor's entries in body axes (spatial).
#[derive(Debug)]
pub enum RawInertia {
    Moment(Scalar),
    Tensor(Box<RawTensor>),
}

impl<'de> Deserialize<'de> for RawInertia {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct InertiaVisitor;
        impl<'de> Visitor<'de> for InertiaVisitor {
            type Value = RawInertia;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or an expression string (spatial: a mapping {xx, yy, zz, xy, xz, yz})")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawInertia, E> {
                Ok(RawInertia::Moment(Scalar::Number(v)))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawInertia, E> {
                Ok(RawInertia::Moment(Scalar::Number(v as f64)))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawInertia, E> {
                Ok(RawInertia::Moment(Scalar::Number(v as f64)))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawInertia, E> {
                Ok(RawInertia::Moment(Scalar::Expression(v.to_owned())))
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<RawInertia, A::Error> {
                RawTensor::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(|t| RawInertia::Tensor(Box::new(t)))
            }
        }
        deserializer.deserialize_any(InertiaVisitor)
    }
}

/// The entries of an inertia tensor (kg m^2) in body axes, the matrix's own (`xy = -∫ x y dm`);
/// the products of inertia default to 0.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTensor {
    pub xx: Value,
    pub yy: Value,
    pub zz: Value,
    pub xy: Option<Value>,
    pub xz: Option<Value>,
    pub yz: Option<Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBody {
    pub name: Name,
    pub mass: Value,
    pub inertia: Spanned<RawInertia>,
    pub com: Option<Pair>,
    #[serde(default)]
    pub points: Vec<Spanned<RawPoint>>,
    #[serde(default)]
    pub description: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpaceRaw {
    Planar,
    Spatial,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FormulationRaw {
    #[default]
    Expanded,
    Recursive,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointTypeRaw {
    Revolute,
    Prismatic,
    Planar,
    Spherical,
    Free,
    Universal,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisFrameRaw {
    Parent,
    Ground,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpringLaw {
    pub stiffness: Spanned<OneOrMany>,
    pub rest: Option<Spanned<OneOrMany>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawJoint {
    pub name: Name,
    #[serde(rename = "type")]
    pub kind: Spanned<JointTypeRaw>,
    pub parent: Name,
    pub child: Name,
    pub parent_point: Option<Spanned<Location>>,
    pub child_point: Option<Spanned<Location>>,
    pub axis: Option<Pair>,
    pub axis_frame: Option<Spanned<AxisFrameRaw>>,
    /// The rotation sequence of a spherical or free joint (`zyx`).
    pub sequence: Option<Spanned<String>>,
    /// The two perpendicular axes of a universal joint, `[[x, y, z], [x, y, z]]`.
    pub axes: Option<Spanned<Vec<Pair>>>,
    pub coordinates: Option<Spanned<Vec<Name>>>,
    pub spring: Option<Spanned<RawSpringLaw>>,
    pub damping: Option<Spanned<OneOrMany>>,
    pub initial_position: Option<Spanned<OneOrMany>>,
    pub initial_velocity: Option<Spanned<OneOrMany>>,
    /// The declared range `[min, max]` of a one-coordinate joint.
    pub range: Option<Pair>,
    /// The declared ranges of a planar joint's coordinates, by name.
    pub ranges: Option<Spanned<Ranges>>,
}

/// `{coordinate: [min, max], ...}`: declared ranges by coordinate name, in the order written.
#[derive(Debug)]
pub struct Ranges(pub Vec<(Name, Pair)>);

impl<'de> Deserialize<'de> for Ranges {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct RangesVisitor;
        impl<'de> Visitor<'de> for RangesVisitor {
            type Value = Ranges;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a mapping of coordinate names to [min, max]")
            }
            fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<Ranges, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = map.next_entry()? {
                    entries.push(entry);
                }
                Ok(Ranges(entries))
            }
        }
        deserializer.deserialize_map(RangesVisitor)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpring {
    pub name: Name,
    pub from: Name,
    pub to: Name,
    #[serde(default)]
    pub stiffness: Option<Value>,
    pub rest_length: Option<Value>,
    pub damping: Option<Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawContact {
    pub name: Name,
    pub body: Name,
    pub center: Spanned<Location>,
    pub radius: Option<Value>,
    pub semi_axes: Option<Pair>,
    pub angle: Option<Value>,
    pub surface: Spanned<Vec<Name>>,
    pub stiffness: Option<Value>,
    pub characteristic: Option<Spanned<Vec<Pair>>>,
    pub damping: Value,
    pub unloading: Option<Value>,
    pub unloading_velocity: Option<Value>,
    pub friction: Option<Value>,
    pub friction_velocity: Option<Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLoad {
    pub name: Name,
    pub input: Name,
    pub point: Name,
    pub direction: Pair,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPathPoint {
    pub point: Name,
    pub friction: Option<Value>,
    pub slip: Option<Name>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBelt {
    pub name: Name,
    pub path: Spanned<Vec<Spanned<RawPathPoint>>>,
    pub stiffness: Option<Value>,
    pub damping: Option<Value>,
    pub strain_stiffness: Option<Value>,
    pub strain_damping: Option<Value>,
    pub rest_length: Option<Value>,
    pub slip_velocity: Option<Value>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputKindRaw {
    Acceleration,
    Velocity,
    Position,
    Coordinate,
    Angle,
    AngularVelocity,
    Force,
    FrictionPower,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ComponentRaw {
    X,
    Y,
    Z,
    Resultant,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameRaw {
    Ground,
    Body,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    pub name: Name,
    pub kind: Spanned<OutputKindRaw>,
    pub point: Option<Name>,
    pub body: Option<Name>,
    pub component: Option<Spanned<ComponentRaw>>,
    pub frame: Option<Spanned<FrameRaw>>,
    /// The rotation sequence of a spatial body's angle (`yxz`).
    pub sequence: Option<Spanned<String>>,
    #[serde(default)]
    pub inertial: Option<Spanned<bool>>,
    pub coordinate: Option<Name>,
    pub element: Option<Name>,
    pub span: Option<Spanned<usize>>,
    pub description: Option<Spanned<String>>,
}
