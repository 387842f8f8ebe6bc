//! Oracle: the downstream crate and the FMU's library are users of the generated equations
//! only, and so is the CLI without its `regenerate` feature (the README's first command), so
//! their normal and build dependency trees (as `cargo tree` resolves them from the lock file)
//! must contain the generated models and the runtime (and, for the downstream crate and the
//! CLI, the analyses), and nothing from Symbolica.

use std::process::Command;

/// The packages `cargo tree -p package -e normal,build` lists, one per line.
fn tree(package: &str) -> String {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    // --offline --frozen: resolve from Cargo.lock only, with no network and no lock-file
    // update, so that this works inside `cargo test` and in sandboxes.
    let out = Command::new(&cargo)
        .args([
            "tree",
            "-p",
            package,
            "-e",
            "normal,build",
            "--prefix",
            "none",
            "--offline",
            "--frozen",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap_or_else(|e| panic!("could not run {cargo} tree: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "{cargo} tree -p {package} failed ({}):\nstdout:\n{stdout}\nstderr:\n{stderr}",
        out.status
    );
    stdout
}

#[test]
fn dependency_trees_have_no_symbolica() {
    // The downstream crate also runs the analyses (the pipeline through the library).
    let analyses: &[&str] = &["occupant-analysis", "occupant-realtime"];
    for (package, also) in [
        ("occupant-downstream", analyses),
        ("occupant-fmu", &[]),
        ("occupant", &["occupant-analysis", "occupant-fmu"]),
    ] {
        let listed = tree(package);
        let names: Vec<&str> = listed
            .lines()
            .filter_map(|l| l.split_whitespace().next())
            .collect();
        println!("cargo tree -p {package} lists {} lines", names.len());
        let required = [package, "occupant-generated", "occupant-runtime"];
        for &required in required.iter().chain(also) {
            assert!(
                names.contains(&required),
                "cargo tree -p {package} does not list {required}:\n{listed}"
            );
        }
        let offending: Vec<&str> = listed
            .lines()
            .filter(|l| l.to_ascii_lowercase().contains("symbolica"))
            .collect();
        assert!(
            offending.is_empty(),
            "the tree of {package} reaches Symbolica: {offending:?}"
        );
    }
}
