//! Oracle: the SHA-256 of each spec file against the one in its committed module's header. The
//! generated crate's build step without the generator (what a downstream crate and the default
//! CLI build run) compiles the committed models only for the specs they were generated from: in
//! a scratch workspace of the generated crate and a copy of model-spec/, `cargo check` passes,
//! fails naming the spec and the command that regenerates it when a spec is edited, added or
//! deleted, and passes again when it is put back.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A workspace of the generated crate alone (its sources, the build step, the lock file and
/// the specs; the generator's manifest and sources, which cargo resolves but does not compile
/// without the feature), with the repository's `[workspace.package]`.
fn scratch_workspace() -> PathBuf {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("stale_spec");
    let _ = std::fs::remove_dir_all(root.join("model-spec"));
    let _ = std::fs::remove_dir_all(root.join("generated"));
    let _ = std::fs::remove_dir_all(root.join("codegen"));
    let repo = repository();
    let manifest = std::fs::read_to_string(repo.join("Cargo.toml")).unwrap();
    let start = manifest
        .find("[workspace.package]")
        .expect("a [workspace.package]");
    let package = manifest[start..].split("\n\n").next().unwrap();
    std::fs::create_dir_all(root.join("model-spec")).unwrap();
    copy_tree(&repo.join("codegen"), &root.join("codegen"));
    copy_tree(&repo.join("generated/src"), &root.join("generated/src"));
    std::fs::write(
        root.join("Cargo.toml"),
        format!("[workspace]\nmembers = [\"generated\"]\nresolver = \"2\"\n\n{package}\n"),
    )
    .unwrap();
    for file in ["Cargo.lock", "build.rs", "generated/Cargo.toml"] {
        std::fs::copy(repo.join(file), root.join(file)).unwrap();
    }
    for entry in std::fs::read_dir(repo.join("model-spec")).unwrap() {
        let path = entry.unwrap().path();
        if path.is_file() {
            let name = path.file_name().unwrap();
            std::fs::copy(&path, root.join("model-spec").join(name)).unwrap();
        }
    }
    root
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_tree(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

/// `cargo check` of the scratch workspace (which runs the build step), offline.
fn check(root: &Path) -> Output {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    Command::new(cargo)
        .args(["check", "--offline", "--quiet", "-p", "occupant-generated"])
        .env("CARGO_TARGET_DIR", root.join("target"))
        .current_dir(root)
        .output()
        .expect("cargo runs")
}

fn refused_with(run: &Output, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "the build passed: {stderr}");
    for w in words {
        assert!(stderr.contains(w), "the message lacks {w:?}:\n{stderr}");
    }
}

#[test]
fn the_build_step_refuses_a_spec_its_committed_module_was_not_generated_from() {
    let root = scratch_workspace();
    let passes = |why: &str| {
        let run = check(&root);
        assert!(
            run.status.success(),
            "{why}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
    };
    passes("the committed specs");
    let spec = root.join("model-spec/cart_pole.yaml");
    let text = std::fs::read_to_string(&spec).unwrap();
    std::fs::write(&spec, format!("{text}# an edit\n")).unwrap();
    refused_with(
        &check(&root),
        &[
            "model-spec/cart_pole.yaml changed since generated/src/models/cart_pole.rs was generated",
            "--features regenerate",
            "occupant-codegen --bin generate",
        ],
    );
    std::fs::write(&spec, &text).unwrap();
    let new = root.join("model-spec/new.yaml");
    std::fs::write(&new, "name: new\n").unwrap();
    refused_with(
        &check(&root),
        &["model-spec/new.yaml has no generated module"],
    );
    std::fs::remove_file(&new).unwrap();
    let chain = root.join("model-spec/chain3.yaml");
    let chain_text = std::fs::read(&chain).unwrap();
    std::fs::remove_file(&chain).unwrap();
    refused_with(
        &check(&root),
        &["generated/src/models/chain3.rs was generated from chain3.yaml, which model-spec/ no longer has"],
    );
    std::fs::write(&chain, chain_text).unwrap();
    passes("the specs put back");
}
