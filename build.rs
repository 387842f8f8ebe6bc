//! The code-emitting build step, the build script of `occupant-generated`: with its `regenerate`
//! feature (which the `occupant` CLI turns on), a changed spec in model-spec/ regenerates the
//! crate's models and reports before they are compiled, so one `cargo build` (or `cargo run`)
//! compiles the new dynamics. Without the feature it does nothing: downstream crates that link
//! the committed generated code build without Symbolica.
//!
//! It writes into the source tree, not OUT_DIR, because the generated code is committed for
//! review and linked by crates that must not need Symbolica. Files are rewritten only when their
//! bytes change, so an unchanged spec leaves the crate's fingerprint alone.

fn main() {
    #[cfg(feature = "regenerate")]
    regenerate();
}

#[cfg(feature = "regenerate")]
fn regenerate() {
    use std::path::PathBuf;

    let crate_dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let specs = crate_dir.join("../model-spec");
    // Only the specs: watching the generated files too would rerun the step, and recompile
    // the crate, on the build after every regeneration. A hand edit of a generated file is
    // caught by `generate --check` (CI), not overwritten here.
    println!("cargo:rerun-if-changed={}", specs.display());
    let result = occupant_codegen::spec_files(&specs).and_then(|files| {
        let generated = occupant_codegen::generate(&files, &[])?;
        occupant_codegen::write(&crate_dir, &generated, occupant_codegen::WriteMode::Write)
    });
    match result {
        Ok(changed) => {
            for path in changed {
                println!("cargo:warning=regenerated {}", path.display());
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            println!("cargo:warning={e}");
            std::process::exit(1);
        }
    }
}
