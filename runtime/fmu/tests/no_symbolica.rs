//! Oracle: the FMU's library links the generated equations and the runtime only, so its normal
//! and build dependency tree (as `cargo tree` resolves it from the lock file) holds them and
//! nothing from Symbolica.

use std::process::Command;

#[test]
fn dependency_tree_has_no_symbolica() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    // --offline --frozen: from Cargo.lock alone, so that this works inside `cargo test`.
    let out = Command::new(&cargo)
        .args([
            "tree",
            "-p",
            "occupant-fmu",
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
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{cargo} tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let names: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    for required in ["occupant-fmu", "occupant-generated", "occupant-runtime"] {
        assert!(names.contains(&required), "no {required} in:\n{stdout}");
    }
    let offending: Vec<&str> = stdout
        .lines()
        .filter(|l| l.to_ascii_lowercase().contains("symbolica"))
        .collect();
    assert!(
        offending.is_empty(),
        "the FMU's tree reaches Symbolica: {offending:?}"
    );
}
