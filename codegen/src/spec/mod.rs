//! The model spec: YAML on disk -> validated [`Spec`]. No symbolic work happens here.

mod describe;
pub mod drawing;
pub mod error;
pub mod expr;
pub mod model;
mod posture;
pub mod raw;
mod validate;

use std::path::Path;

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use serde_saphyr::Spanned;
use sha2::{Digest, Sha256};

pub use error::SpecError;
pub use model::*;
pub use posture::position;

/// The largest spec file, in bytes (the bundled ones are under 20 kB).
pub const MAX_SPEC_BYTES: u64 = 1 << 20;

/// The most coordinates a model may have: the generator's symbol table creates q, q̇ and q̈
/// symbols for this many up front (`symbolic/symbols.rs`; the bundled models have at most 18).
pub const MAX_COORDINATES: usize = 64;
/// The most run-time parameters, the generated rest lengths included (the symbol table's p).
pub const MAX_PARAMETERS: usize = 512;
/// The most inputs (the symbol table's u).
pub const MAX_INPUTS: usize = 16;
/// The largest work estimate of the `expanded` formulation: Σ d³ over the bodies, d the number
/// of coordinates between ground and the body (its own included). T and M hold a term per pair
/// of coordinates above each body, each a sum over them, so the work grows as Σ d³ (n⁴/4 for a
/// chain of n bodies). This is a chain of 12 bodies: a chain of 10 generates in 7.5 s, one of
/// 16 in 41 s and 650 MB.
pub const MAX_EXPANDED_WORK: usize = 6084;
/// The largest work estimate of the `recursive` formulation: Σ d² over the bodies (each
/// body's position and velocity are chain-ruled through the d coordinates above it). This is a
/// chain of 40 bodies (a chain of 30 generates in 17 s).
pub const MAX_RECURSIVE_WORK: usize = 22140;

/// Reads, parses and validates one spec file.
pub fn load(path: &Path) -> Result<Spec, SpecError> {
    let unreadable =
        |message: String| SpecError::new(path, serde_saphyr::Location::UNKNOWN, "(file)", message);
    check_file_name(path).map_err(unreadable)?;
    let size = std::fs::metadata(path)
        .map_err(|e| unreadable(format!("cannot read: {e}")))?
        .len();
    if size > MAX_SPEC_BYTES {
        return Err(unreadable(format!(
            "the file is {size} bytes, more than the limit of {MAX_SPEC_BYTES} for a spec"
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| unreadable(format!("cannot read: {e}")))?;
    parse_bytes(path, &bytes)
}

/// The characters a spec's file name may have besides letters and digits: the name is written
/// into the header comments of the generated module (`// @generated ... from NAME`) and report
/// (`<!-- ... from NAME -->`), which a line break or `-->` would end.
const FILE_NAME_PUNCTUATION: &str = " _-.+,()";

/// Refuses a file name that cannot appear in a generated header: not UTF-8, or with a
/// character other than letters, digits and [`FILE_NAME_PUNCTUATION`].
fn check_file_name(path: &Path) -> Result<(), String> {
    let Some(name) = path.file_name() else {
        return Ok(());
    };
    let Some(text) = name.to_str() else {
        return Err(format!(
            "the file name {name:?} is not UTF-8, and it is written into the generated files' headers"
        ));
    };
    match text
        .chars()
        .find(|&c| !c.is_alphanumeric() && !FILE_NAME_PUNCTUATION.contains(c))
    {
        Some(c) => Err(format!(
            "the file name {text:?} has the character {c:?} (U+{:04X}): a spec's file name is written into the generated files' headers, so it may have letters, digits and \"{FILE_NAME_PUNCTUATION}\" only; rename the file",
            c as u32
        )),
        None => Ok(()),
    }
}

/// Parses and validates spec bytes, which must be UTF-8 (an error names the line and column of
/// the first invalid byte); `path` names the file in messages.
pub fn parse_bytes(path: &Path, bytes: &[u8]) -> Result<Spec, SpecError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let valid = &bytes[..e.valid_up_to()];
        let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = valid.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        // The column counts characters, as the YAML parser's do.
        let column = String::from_utf8_lossy(&valid[line_start..])
            .chars()
            .count()
            + 1;
        SpecError {
            file: path.to_path_buf(),
            line: line as u64,
            column: column as u64,
            field: "(file)".to_owned(),
            message: format!(
                "not UTF-8: invalid byte 0x{:02x} at byte offset {}",
                bytes[e.valid_up_to()],
                e.valid_up_to()
            ),
        }
    })?;
    parse(path, text)
}

/// Parses and validates spec text; `path` names the file in messages.
pub fn parse(path: &Path, text: &str) -> Result<Spec, SpecError> {
    let raw: raw::RawSpec = serde_saphyr::from_str(text).map_err(|e| yaml_error(path, text, &e))?;
    validate::validate(path, hash(text), raw).map_err(|e| locate_section(e, text))
}

/// A validation error without a location (e.g. an empty `bodies:` list) points at the
/// top-level key of its section.
fn locate_section(mut e: SpecError, text: &str) -> SpecError {
    if e.line == 0 {
        let section = e.field.split(['.', '[']).next().unwrap_or("");
        let key = format!("{section}:");
        if let Some(n) = text.lines().position(|l| l.starts_with(&key)) {
            e.line = n as u64 + 1;
            e.column = 1;
        }
    }
    e
}

/// SHA-256 of the spec text, hex: the generated header's fingerprint.
pub fn hash(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// A YAML or schema error (unknown field, wrong type, missing field) with its location.
///
/// The typed parse streams: a schema error (a mapping that ends without a required field) can be
/// raised before the parser reaches a syntax error further on that is its real cause (a
/// mis-indented key). So the text is first read as an untyped tree: a syntax error is reported
/// as such, and a schema error gets the path of the node it points at (`bodies[2].inertia`).
fn yaml_error(path: &Path, text: &str, e: &serde_saphyr::Error) -> SpecError {
    let options = serde_saphyr::options! {
        duplicate_keys: serde_saphyr::DuplicateKeyPolicy::PassThrough,
        non_finite_float_policy: serde_saphyr::NonFiniteFloatPolicy::PassThrough,
    };
    let tree = match serde_saphyr::from_str_with_options::<Spanned<Node>>(text, options) {
        Ok(tree) => tree,
        Err(syntax) => return located_error(path, text, &syntax, None),
    };
    located_error(path, text, e, Some(&tree))
}

fn located_error(
    path: &Path,
    text: &str,
    e: &serde_saphyr::Error,
    tree: Option<&Spanned<Node>>,
) -> SpecError {
    let mut location = e.location().unwrap_or(serde_saphyr::Location::UNKNOWN);
    let full = e.to_string();
    let first = full.lines().next().unwrap_or("").trim();
    // serde-saphyr prefixes "error: line L column C: "; the location is reported separately.
    let message = match first
        .strip_prefix("error: line")
        .and_then(|rest| rest.split_once(": "))
    {
        Some((_, message)) => message.to_string(),
        None => first.to_string(),
    };
    let message = in_spec_terms(&message, text);
    let named = named_field(&message);
    let at = (location.line(), location.column());
    let found = tree.and_then(|t| find(t, "", at));
    let field = match (found, named) {
        // "unknown field `x`" points at `x`, "missing field `x`" at the last key of the mapping
        // that lacks `x`: either way `x` belongs to the mapping holding that key, and a missing
        // field is better reported at the start of that mapping.
        (Some(Found::Key { parent, map_at, .. }), Some(name)) => {
            if message.starts_with("missing field") {
                location = map_at;
            }
            join(&parent, &name)
        }
        (Some(Found::Value { path, map: true }), Some(name)) => join(&path, &name),
        (Some(Found::Key { path, .. } | Found::Value { path, .. }), _) => path,
        (None, Some(name)) => name,
        (None, None) => key_before(text, location),
    };
    SpecError::new(path, location, field, message)
}

/// The YAML library's message in the spec's terms, where its wording names the library's
/// internals (options, parser events) rather than what is wrong in the file.
fn in_spec_terms(message: &str, text: &str) -> String {
    if let Some(key) = message.strip_prefix("duplicate mapping key: ") {
        let key = key.split(',').next().unwrap_or(key).trim();
        return format!("duplicate key `{key}`: each key may appear once in a mapping");
    }
    if message.starts_with("unexpected end of input") {
        return if text.trim().is_empty() {
            "the file is empty: a spec is a mapping with at least `name` and `bodies`".to_owned()
        } else {
            "unexpected end of the file".to_owned()
        };
    }
    let rephrased = match message {
        "expected sequence start" => "expected a list (`- item` lines or `[a, b]`)",
        "expected mapping start" => "expected a mapping of `key: value` entries",
        "mapping values are not allowed in this context" => {
            "a `key: value` where none can start: check the indentation of this line and of the one before"
        }
        "alias references unknown anchor" => {
            "an alias `*name` of an anchor `&name` that is not defined before it"
        }
        _ => return message.to_owned(),
    };
    rephrased.to_owned()
}

/// The untyped shape of a YAML document, with the location of every key and value.
enum Node {
    Map(Vec<(Spanned<Key>, Spanned<Node>)>),
    Seq(Vec<Spanned<Node>>),
    Leaf,
}

/// A mapping key, as text.
struct Key(String);

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct NodeVisitor;
        impl<'de> Visitor<'de> for NodeVisitor {
            type Value = Node;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("any YAML node")
            }
            fn visit_bool<E: de::Error>(self, _: bool) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_i64<E: de::Error>(self, _: i64) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_i128<E: de::Error>(self, _: i128) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_u64<E: de::Error>(self, _: u64) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_u128<E: de::Error>(self, _: u128) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_f64<E: de::Error>(self, _: f64) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_str<E: de::Error>(self, _: &str) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_bytes<E: de::Error>(self, _: &[u8]) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_unit<E: de::Error>(self) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_none<E: de::Error>(self) -> Result<Node, E> {
                Ok(Node::Leaf)
            }
            fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Node, D::Error> {
                Node::deserialize(d)
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element()? {
                    items.push(item);
                }
                Ok(Node::Seq(items))
            }
            fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = map.next_entry()? {
                    entries.push(entry);
                }
                Ok(Node::Map(entries))
            }
        }
        deserializer.deserialize_any(NodeVisitor)
    }
}

impl<'de> Deserialize<'de> for Key {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct KeyVisitor;
        impl Visitor<'_> for KeyVisitor {
            type Value = Key;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a scalar key")
            }
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_unit<E: de::Error>(self) -> Result<Key, E> {
                Ok(Key("~".to_string()))
            }
        }
        deserializer.deserialize_any(KeyVisitor)
    }
}

/// What sits at a location: a mapping key (its entry's path, the mapping's path and location),
/// or a value.
enum Found {
    Key {
        path: String,
        parent: String,
        map_at: serde_saphyr::Location,
    },
    Value {
        path: String,
        map: bool,
    },
}

/// A node's child: its path, its key (in a mapping) and its value.
type Child<'a> = (String, Option<&'a Spanned<Key>>, &'a Spanned<Node>);

/// The key or value of `node` (at `path`) written at `at` (line, column), outermost first.
fn find(node: &Spanned<Node>, path: &str, at: (u64, u64)) -> Option<Found> {
    let here = |l: serde_saphyr::Location| (l.line(), l.column()) == at;
    let children: Vec<Child> = match &node.value {
        Node::Map(entries) => entries
            .iter()
            .map(|(k, v)| (join(path, &k.value.0), Some(k), v))
            .collect(),
        Node::Seq(items) => items
            .iter()
            .enumerate()
            .map(|(i, v)| (format!("{path}[{i}]"), None, v))
            .collect(),
        Node::Leaf => Vec::new(),
    };
    for (child, key, value) in children {
        // A block mapping starts at its first key: the mapping is the better match.
        if here(value.referenced) {
            let map = matches!(value.value, Node::Map(_));
            return Some(Found::Value { path: child, map });
        }
        if key.is_some_and(|k| here(k.referenced)) {
            return Some(Found::Key {
                path: child,
                parent: path.to_string(),
                map_at: node.referenced,
            });
        }
        if let Some(found) = find(value, &child, at) {
            return Some(found);
        }
    }
    None
}

/// `parent.child`, or `child` at the top level.
fn join(parent: &str, child: &str) -> String {
    if parent.is_empty() {
        child.to_string()
    } else {
        format!("{parent}.{child}")
    }
}

/// The field a serde message names in backquotes ("unknown field `masss`", "missing field `mass`").
fn named_field(message: &str) -> Option<String> {
    if !message.contains("field `") {
        return None;
    }
    message.split('`').nth(1).map(str::to_string)
}

/// The mapping key at `location` (when it points at a key) or written last before it on its
/// line (when it points at a value): the field a bad value belongs to.
fn key_before(text: &str, location: serde_saphyr::Location) -> String {
    let line = text
        .lines()
        .nth(location.line().saturating_sub(1) as usize)
        .unwrap_or("");
    let column = location.column().saturating_sub(1) as usize;
    let from: String = line.chars().skip(column).collect();
    let word: String = from
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    if !word.is_empty() && from[word.len()..].trim_start().starts_with(':') {
        return word;
    }
    let upto: String = line.chars().take(column).collect();
    let key = upto
        .rsplit([',', '{', '-'])
        .find_map(|part| part.split_once(':').map(|(k, _)| k.trim().to_string()))
        .filter(|k| !k.is_empty());
    key.unwrap_or_else(|| "(document)".to_string())
}
