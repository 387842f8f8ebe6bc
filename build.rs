//! The code-emitting build step, the build script of `occupant-generated`.
//!
//! - With its `regenerate` feature (the `occupant` CLI's feature of the same name), a changed
//!   spec in model-spec/ regenerates the crate's models and reports before they are compiled,
//!   so one `cargo build` (or `cargo run`) compiles the new dynamics. That runs Symbolica.
//! - Without it (the default, and every downstream crate), it only checks that each spec in
//!   model-spec/ is the one its committed module was generated from (the SHA-256 in the module's
//!   header), and fails the build naming the spec and the command that regenerates it when one
//!   is not: the committed code is compiled only for the spec it came from, and Symbolica is
//!   neither compiled nor run.
//!
//! It writes into the source tree, not OUT_DIR, because the generated code is committed for
//! review and linked by crates that must not need Symbolica. Files are rewritten only when their
//! bytes change, so an unchanged spec leaves the crate's fingerprint alone.

use std::path::{Path, PathBuf};

/// What the message of a stale spec tells its user to run.
#[cfg(not(feature = "regenerate"))]
const REGENERATE: &str = "regenerate with `cargo run --release --features regenerate` (the build \
     step; it compiles Symbolica the first time, about 10 minutes on 2 cores) or `cargo run \
     --release -p occupant-codegen --bin generate`, and commit generated/";

fn main() {
    let crate_dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let specs = crate_dir.join("../model-spec");
    // Only the specs: watching the generated files too would rerun the step, and recompile
    // the crate, on the build after every regeneration. A hand edit of a generated file is
    // caught by `generate --check` and the byte-for-byte test (tests/codegen.rs), not
    // overwritten here.
    println!("cargo:rerun-if-changed={}", specs.display());
    #[cfg(feature = "regenerate")]
    regenerate(&crate_dir, &specs);
    #[cfg(not(feature = "regenerate"))]
    {
        // The committed modules too: regenerating them (by the generator's own binary) must
        // clear a refusal.
        println!(
            "cargo:rerun-if-changed={}",
            crate_dir.join("src/models").display()
        );
        if let Err(stale) = check_specs(&crate_dir, &specs) {
            fail(&format!("{stale}: {REGENERATE}"));
        }
    }
}

/// Ends the build with `message` (on stderr and as a cargo warning, which cargo shows).
fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    println!("cargo:warning={message}");
    std::process::exit(1);
}

#[cfg(feature = "regenerate")]
fn regenerate(crate_dir: &Path, specs: &Path) {
    let result = occupant_codegen::spec_files(specs).and_then(|files| {
        let generated = occupant_codegen::generate(&files, &[])?;
        occupant_codegen::write(crate_dir, &generated, occupant_codegen::WriteMode::Write)
    });
    match result {
        Ok(changed) => {
            for path in changed {
                println!("cargo:warning=regenerated {}", path.display());
            }
        }
        Err(e) => fail(&e.to_string()),
    }
}

/// Without the generator: every `*.yaml` of `specs` has a committed module in `src/models`
/// whose header names it and carries its SHA-256 (the hash `occupant_codegen::spec::hash`
/// writes there), and every committed module's spec is still there. The first that is not, as
/// a message. No model-spec/ folder (a copy of the crate without the specs) is nothing to check.
#[cfg(not(feature = "regenerate"))]
fn check_specs(crate_dir: &Path, specs: &Path) -> Result<(), String> {
    use sha2::{Digest, Sha256};

    let Ok(entries) = std::fs::read_dir(specs) else {
        return Ok(());
    };
    let mut spec_files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    spec_files.sort();
    let modules = committed_modules(&crate_dir.join("src/models"));
    for path in &spec_files {
        let file = path.file_name().unwrap_or_default().to_string_lossy();
        let text = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let hash: String = Sha256::digest(&text)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        match modules.iter().find(|m| m.spec_file == file) {
            None => {
                return Err(format!(
                    "model-spec/{file} has no generated module in generated/src/models (a new spec)"
                ))
            }
            Some(m) if m.spec_hash != hash => {
                return Err(format!(
                    "model-spec/{file} changed since generated/src/models/{} was generated from \
                     it (SHA-256 {} there, {hash} now)",
                    m.module, m.spec_hash
                ))
            }
            Some(_) => {}
        }
    }
    for m in &modules {
        if !spec_files.iter().any(|p| {
            p.file_name()
                .is_some_and(|f| f.to_string_lossy() == m.spec_file)
        }) {
            return Err(format!(
                "generated/src/models/{} was generated from {}, which model-spec/ no longer has",
                m.module, m.spec_file
            ));
        }
    }
    Ok(())
}

/// A committed model module's header: which spec it was generated from, and that spec's hash.
#[cfg(not(feature = "regenerate"))]
struct CommittedModule {
    module: String,
    spec_file: String,
    spec_hash: String,
}

/// The modules of `models` with a generated header (`// @generated by ... from FILE: ...` and
/// `pub const SPEC_HASH: &str = "...";`, as `occupant_codegen` writes them).
#[cfg(not(feature = "regenerate"))]
fn committed_modules(models: &Path) -> Vec<CommittedModule> {
    let Ok(entries) = std::fs::read_dir(models) else {
        return Vec::new();
    };
    let mut modules: Vec<CommittedModule> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter_map(|e| {
            let text = std::fs::read_to_string(e.path()).ok()?;
            let header = text.lines().next()?.strip_prefix("// @generated by ")?;
            let spec_file = header.split_once(" from ")?.1.split_once(": ")?.0;
            let spec_hash = text
                .lines()
                .find_map(|l| l.strip_prefix("pub const SPEC_HASH: &str = \""))?
                .strip_suffix("\";")?;
            Some(CommittedModule {
                module: e.file_name().to_string_lossy().into_owned(),
                spec_file: spec_file.to_owned(),
                spec_hash: spec_hash.to_owned(),
            })
        })
        .collect();
    modules.sort_by(|a, b| a.module.cmp(&b.module));
    modules
}
