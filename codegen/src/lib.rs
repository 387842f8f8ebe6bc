//! The model generator: a YAML spec of bodies, joints, contacts and belts, planar or spatial
//! (`space: spatial`: rigid bodies in 3D on revolute, prismatic, spherical and free joints), is
//! expanded into symbolic T and V, Lagrange's equations M(q) qdd = k(q, qd) + Q_nc(q, qd, u),
//! their Jacobians and outputs, and emitted as flat Rust and a Markdown equation report.
//!
//! Symbolica does the symbolic work on the calling thread; it runs under its own licence (see the
//! workspace README). Never call [`generate`] from two threads or processes at once.

mod emit;
mod output;
pub mod spec;
pub mod symbolic;
mod timing;

use std::fmt;
use std::path::PathBuf;

pub use output::{
    existing_models, generate, run, spec_files, write, Generated, GeneratedFile, WriteMode,
};

/// Name and version written into every generated file.
pub const GENERATOR: &str = concat!("occupant-codegen ", env!("CARGO_PKG_VERSION"));

/// What can go wrong while generating.
#[derive(Debug)]
pub enum Error {
    /// A spec file is malformed or inconsistent.
    Spec(spec::SpecError),
    /// Reading or writing a file failed.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The symbolic pipeline or the emitter failed (a generator bug or an unsupported spec).
    Symbolic(String),
    /// `--check`: these generated files differ from a fresh generation.
    Stale(Vec<PathBuf>),
    /// A spec listed twice, or two specs of one model: refused before any work.
    Duplicate { path: PathBuf, message: String },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Error::Spec(e) => write!(f, "{e}"),
            Error::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Symbolic(m) => write!(f, "code generation failed: {m}"),
            Error::Duplicate { path, message } => write!(f, "{}: {message}", path.display()),
            Error::Stale(paths) => {
                write!(f, "generated files are stale (regenerate: `cargo run --release --features regenerate`, and commit the result):")?;
                for p in paths {
                    write!(f, "\n  {}", p.display())?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for Error {}

impl From<spec::SpecError> for Error {
    fn from(e: spec::SpecError) -> Self {
        Error::Spec(e)
    }
}
