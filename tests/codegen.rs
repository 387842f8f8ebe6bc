//! Tests that run Symbolica (through the generator). Symbolica's restricted mode allows one
//! thread per user, so this target has `harness = false`: the tests run one after another on
//! the main thread, and no other test target may generate.

use std::path::{Path, PathBuf};
use std::process::Command;

use occupant_codegen::{generate, spec_files, write, Error, Generated, GeneratedFile, WriteMode};

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn all_specs() -> Vec<PathBuf> {
    spec_files(&workspace().join("model-spec")).expect("model-spec/ lists")
}

/// A scratch directory under target/, emptied first.
fn scratch(name: &str) -> PathBuf {
    let dir = workspace().join("target").join("test-scratch").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// Every file under `dir` with its bytes, sorted by path.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                out.push((
                    path.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&path).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

/// The committed generated/ equals a fresh generation byte for byte, and generating twice in
/// one process gives the same bytes.
fn regeneration_is_byte_identical() -> Result<(), String> {
    let specs = all_specs();
    let first = generate(&specs, &[]).map_err(|e| e.to_string())?;
    let second = generate(&specs, &[]).map_err(|e| e.to_string())?;
    for (a, b) in first.files.iter().zip(&second.files) {
        if a.contents != b.contents {
            return Err(format!(
                "{} differs between two generations",
                a.path.display()
            ));
        }
    }
    match write(&workspace().join("generated"), &first, WriteMode::Check) {
        Ok(_) => Ok(()),
        Err(e) => Err(e.to_string()),
    }
}

/// A model's file does not depend on which other specs were generated before it.
fn output_does_not_depend_on_other_specs() -> Result<(), String> {
    let spec = workspace().join("model-spec/belt_pulley.yaml");
    let alone = generate(std::slice::from_ref(&spec), &[]).map_err(|e| e.to_string())?;
    let committed =
        std::fs::read_to_string(workspace().join("generated/src/models/belt_pulley.rs"))
            .map_err(|e| e.to_string())?;
    let file = alone
        .files
        .iter()
        .find(|f| f.path.ends_with("belt_pulley.rs"))
        .ok_or("no belt_pulley.rs")?;
    if file.contents != committed {
        return Err("belt_pulley.rs generated alone differs from the committed one".into());
    }
    Ok(())
}

/// `--check` fails on a stale copy, naming the file, and writes nothing.
fn check_mode_reports_stale_files() -> Result<(), String> {
    let out = scratch("stale");
    copy_dir(&workspace().join("generated"), &out);
    let victim = out.join("src/models/double_pendulum.rs");
    let mut text = std::fs::read_to_string(&victim).unwrap();
    text.push_str("// edited by hand\n");
    std::fs::write(&victim, &text).unwrap();
    let generated = generate(&all_specs(), &[]).map_err(|e| e.to_string())?;
    match write(&out, &generated, WriteMode::Check) {
        Err(Error::Stale(paths)) if paths == vec![victim.clone()] => {}
        other => {
            return Err(format!(
                "expected exactly double_pendulum.rs stale, got {other:?}"
            ))
        }
    }
    if std::fs::read_to_string(&victim).unwrap() != text {
        return Err("check mode rewrote a file".into());
    }
    let changed = write(&out, &generated, WriteMode::Write).map_err(|e| e.to_string())?;
    if changed != vec![victim] {
        return Err(format!(
            "write mode should rewrite only the stale file, rewrote {changed:?}"
        ));
    }
    Ok(())
}

/// The generated files of a deleted spec are stale, and regenerating removes them (and nothing
/// that is not generated).
fn files_of_a_deleted_spec_are_removed() -> Result<(), String> {
    let out = scratch("deleted");
    copy_dir(&workspace().join("generated"), &out);
    // In path order, as the stale list gives them.
    let gone = [out.join("reports/gone.md"), out.join("src/models/gone.rs")];
    std::fs::write(&gone[0], "<!-- @generated by an earlier run -->\n").unwrap();
    std::fs::write(&gone[1], "// @generated by an earlier run\n").unwrap();
    let kept = out.join("src/models/notes.rs");
    std::fs::write(&kept, "// written by hand\n").unwrap();
    let generated = generate(&all_specs(), &[]).map_err(|e| e.to_string())?;
    match write(&out, &generated, WriteMode::Check) {
        Err(Error::Stale(paths)) if paths == gone.to_vec() => {}
        other => {
            return Err(format!(
                "expected the two files of `gone` stale, got {other:?}"
            ))
        }
    }
    let removed = write(&out, &generated, WriteMode::Write).map_err(|e| e.to_string())?;
    if removed != gone.to_vec() || gone.iter().any(|p| p.exists()) || !kept.exists() {
        return Err(format!("removed {removed:?}"));
    }
    Ok(())
}

/// A write that fails part way (the reports' folder is a regular file, met after the model's
/// stale module was written) leaves every file under the output as it was: the stale module
/// not replaced, no orphan removed, no temporaries.
fn a_failed_write_leaves_the_output_as_it_was() -> Result<(), String> {
    let out = scratch("failed_write");
    copy_dir(&workspace().join("generated"), &out);
    let module = out.join("src/models/belt_pulley.rs");
    std::fs::write(&module, "// @generated by an earlier run\n").unwrap();
    std::fs::remove_dir_all(out.join("reports")).unwrap();
    std::fs::write(out.join("reports"), "not a folder\n").unwrap();
    let before = snapshot(&out);
    let spec = workspace().join("model-spec/belt_pulley.yaml");
    let generated = generate(&[spec], &[]).map_err(|e| e.to_string())?;
    match write(&out, &generated, WriteMode::Write) {
        Err(Error::Io { path, .. }) if path == out.join("reports/belt_pulley.md") => {}
        other => {
            return Err(format!(
                "expected the report's write to fail, got {other:?}"
            ))
        }
    }
    if snapshot(&out) != before {
        return Err("the output directory changed".into());
    }
    Ok(())
}

/// `generate` with one spec twice (by two paths) or two specs of one model is refused before
/// any work, naming the spec, and writes nothing (it staged the same file twice and failed
/// half-way, leaving temporaries).
fn a_spec_listed_twice_is_refused_before_any_write() -> Result<(), String> {
    let out = scratch("twice");
    copy_dir(&workspace().join("generated"), &out);
    std::fs::write(
        out.join("src/models/belt_pulley.rs"),
        "// @generated by an earlier run\n",
    )
    .unwrap();
    let before = snapshot(&out);
    let spec = workspace().join("model-spec/belt_pulley.yaml");
    let again = workspace().join("model-spec/../model-spec/belt_pulley.yaml");
    let copy = out.join("belt_pulley_copy.yaml");
    std::fs::copy(&spec, &copy).unwrap();
    for (specs, named, words) in [
        (vec![spec.clone(), spec.clone()], &spec, "listed twice"),
        (vec![spec.clone(), again.clone()], &again, "listed twice"),
        (
            vec![spec.clone(), copy.clone()],
            &copy,
            "model 'belt_pulley' is also the model of",
        ),
    ] {
        match occupant_codegen::run(&specs, &out, false) {
            Err(e @ Error::Duplicate { .. })
                if e.to_string().starts_with(&format!("{}: ", named.display()))
                    && e.to_string().contains(words) => {}
            other => return Err(format!("{specs:?}: expected a refusal, got {other:?}")),
        }
    }
    std::fs::remove_file(&copy).unwrap();
    if snapshot(&out) != before {
        return Err("the output directory changed".into());
    }
    Ok(())
}

/// A full disk while the files are written (here the process's file-size limit, which fails a
/// write the same way): the partly written temporary, the complete one before it and the
/// folder made for them are all removed, and the output is as it was. (A `.tmp-generate` file
/// was left behind.)
fn a_full_disk_leaves_nothing_behind() -> Result<(), String> {
    let out = scratch("full_disk");
    std::fs::create_dir_all(out.join("src/models")).unwrap();
    std::fs::write(out.join("src/models/small.rs"), "// @generated before\n").unwrap();
    let before = snapshot(&out);
    let file = |path: &str, bytes: usize| GeneratedFile {
        path: PathBuf::from(path),
        contents: "x".repeat(bytes),
    };
    let generated = Generated {
        // The first fits under the limit, the second does not; the report's folder is new.
        files: vec![
            file("src/models/small.rs", 100),
            file("reports/large.md", 100_000),
        ],
        complete: false,
        stats: Vec::new(),
    };
    let limit = 4096;
    let result = with_file_size_limit(limit, || write(&out, &generated, WriteMode::Write));
    match result {
        Err(Error::Io { path, .. }) if path == out.join("reports/large.md") => {}
        other => {
            return Err(format!(
                "expected the large file's write to fail, got {other:?}"
            ))
        }
    }
    if snapshot(&out) != before || out.join("reports").exists() {
        return Err(format!("the output changed: {:?}", snapshot(&out)));
    }
    // The same write within the limit goes through, so the limit is what failed it.
    let small = Generated {
        files: vec![
            file("src/models/small.rs", 100),
            file("reports/large.md", 1000),
        ],
        complete: false,
        stats: Vec::new(),
    };
    with_file_size_limit(limit, || write(&out, &small, WriteMode::Write))
        .map_err(|e| e.to_string())?;
    let names: Vec<PathBuf> = snapshot(&out).into_iter().map(|(p, _)| p).collect();
    if names
        != [
            PathBuf::from("reports/large.md"),
            PathBuf::from("src/models/small.rs"),
        ]
    {
        return Err(format!("expected exactly the two files, got {names:?}"));
    }
    Ok(())
}

/// Runs `f` with this process's file-size limit (RLIMIT_FSIZE) at `bytes` and SIGXFSZ ignored,
/// so that a write beyond it fails (EFBIG) as one on a full disk does (ENOSPC); then restores
/// both. The tests of this target run one at a time on one thread.
fn with_file_size_limit<T>(bytes: u64, f: impl FnOnce() -> T) -> T {
    // SAFETY: plain libc calls on valid pointers; nothing else runs in this process meanwhile.
    unsafe {
        let mut saved = libc::rlimit {
            rlim_cur: 0,
            rlim_max: 0,
        };
        assert_eq!(libc::getrlimit(libc::RLIMIT_FSIZE, &mut saved), 0);
        let handler = libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
        let limited = libc::rlimit {
            rlim_cur: bytes as libc::rlim_t,
            rlim_max: saved.rlim_max,
        };
        assert_eq!(libc::setrlimit(libc::RLIMIT_FSIZE, &limited), 0);
        let result = f();
        assert_eq!(libc::setrlimit(libc::RLIMIT_FSIZE, &saved), 0);
        libc::signal(libc::SIGXFSZ, handler);
        result
    }
}

/// An output folder that is a symbolic link (the output directory itself, or a folder in it)
/// is refused before anything is written, and nothing is written where it points.
fn symbolic_links_in_the_output_are_refused() -> Result<(), String> {
    let root = scratch("links");
    let real = root.join("real");
    std::fs::create_dir_all(real.join("src/models")).unwrap();
    let generated = Generated {
        files: vec![GeneratedFile {
            path: PathBuf::from("src/models/a.rs"),
            contents: "// @generated\n".to_owned(),
        }],
        complete: false,
        stats: Vec::new(),
    };
    let linked_out = root.join("out");
    std::os::unix::fs::symlink(&real, &linked_out).unwrap();
    let inner = root.join("inner");
    std::fs::create_dir_all(inner.join("src")).unwrap();
    std::os::unix::fs::symlink(real.join("src/models"), inner.join("src/models")).unwrap();
    let with_slash = PathBuf::from(format!("{}/", linked_out.display()));
    for (out, link) in [
        (&linked_out, linked_out.clone()),
        (&with_slash, linked_out.clone()),
        (&inner, inner.join("src/models")),
    ] {
        match write(out, &generated, WriteMode::Write) {
            Err(Error::Io { path, source })
                if path == link && source.to_string().contains("symbolic link") => {}
            other => {
                return Err(format!(
                    "{}: expected a refusal, got {other:?}",
                    out.display()
                ))
            }
        }
    }
    if std::fs::read_dir(real.join("src/models")).unwrap().count() != 0 {
        return Err("a file was written through the link".into());
    }
    Ok(())
}

/// The CLI on malformed specs: non-zero exit, a file:line:column: field message, no panic, and
/// the output directory untouched. (Validation fails before any symbolic work.)
fn cli_rejects_malformed_specs_without_touching_output() -> Result<(), String> {
    let out = scratch("malformed");
    copy_dir(&workspace().join("generated"), &out);
    let before = snapshot(&out);
    let base =
        std::fs::read_to_string(workspace().join("model-spec/double_pendulum.yaml")).unwrap();
    let cases = [
        ("mass: m2", "mass: -1", "bodies[1].mass"),
        ("parent: rod1", "parent: rod7", "joints[1].parent"),
        ("    com: [l2/2, 0]", "    centre: [l2/2, 0]", "centre"),
        ("value: 0.8, unit: kg", "value: .inf, unit: kg", "value"),
    ];
    for (from, to, field) in cases {
        assert!(base.contains(from), "base spec has {from}");
        let spec = out.join("bad.yaml");
        std::fs::write(&spec, base.replacen(from, to, 1)).unwrap();
        let run = Command::new(env!("CARGO_BIN_EXE_occupant"))
            .arg("generate")
            .arg(&spec)
            .arg("--out")
            .arg(&out)
            .output()
            .map_err(|e| e.to_string())?;
        let stderr = String::from_utf8_lossy(&run.stderr);
        let line = base.lines().position(|l| l.contains(from.trim())).unwrap() + 1;
        let expected = format!("bad.yaml:{line}:");
        if run.status.success()
            || !stderr.contains(&expected)
            || !stderr.contains(field)
            || stderr.contains("panicked")
        {
            return Err(format!(
                "case {to:?}: status {:?}, stderr {stderr}",
                run.status
            ));
        }
        std::fs::remove_file(&spec).unwrap();
    }
    if snapshot(&out) != before {
        return Err("the output directory changed".into());
    }
    Ok(())
}

/// Lines added plus lines removed between two texts (what `git diff --numstat` counts).
fn changed_lines(before: &str, after: &str) -> usize {
    similar::TextDiff::from_lines(before, after)
        .iter_all_changes()
        .filter(|c| c.tag() != similar::ChangeTag::Equal)
        .count()
}

/// The changed lines of `after` (added ones) with the item they fall in: the `pub fn` or
/// `pub static`/`pub const` that encloses them.
fn changed_items(before: &str, after: &str) -> Vec<String> {
    let mut item = String::from("(top)");
    let mut items = Vec::new();
    let diff = similar::TextDiff::from_lines(before, after);
    for change in diff.iter_all_changes() {
        if change.tag() == similar::ChangeTag::Delete {
            continue;
        }
        let line = change.value();
        for prefix in [
            "pub fn ",
            "pub static ",
            "pub const ",
            "pub struct ",
            "pub mod ",
            "impl ",
        ] {
            if let Some(rest) = line.strip_prefix(prefix) {
                item = rest
                    .split(|c: char| !c.is_alphanumeric() && c != '_')
                    .next()
                    .unwrap_or("")
                    .to_string();
            }
        }
        if change.tag() == similar::ChangeTag::Insert && !items.contains(&item) {
            items.push(item.clone());
        }
    }
    items
}

/// A spec edit changes the generated Rust about as much as it changes the report, and only in
/// the functions whose entries it changes. Each edit is applied to a copy of a bundled spec,
/// regenerated, and diffed against the unedited generation.
///
/// Bounds, from what the current generator gives (in the note of each case): the code repeats
/// an element's intermediates in every function that needs them (`nonconservative_forces`,
/// `dynamics`, `force_jacobians`, `outputs`, `output_jacobians`) where the report lists them
/// once, so a change to an element's geometry costs up to about five times the report's lines;
/// an added output appears in two functions (`outputs` and its Jacobians, with more entries
/// than the report prints) and adds its named row (`output::knee_x`): every entry is written at
/// named indices, so an output added first renumbers no later one.
fn spec_edits_give_diffs_of_their_own_size() -> Result<(), String> {
    let dir = scratch("edits");
    let base = std::fs::read_to_string(workspace().join("model-spec/design.yaml")).unwrap();
    let generate_text = |text: &str| -> Result<(String, String), String> {
        let spec = dir.join("design.yaml");
        std::fs::write(&spec, text).unwrap();
        let generated = generate(std::slice::from_ref(&spec), &[]).map_err(|e| e.to_string())?;
        let file = |suffix: &str| {
            generated
                .files
                .iter()
                .find(|f| f.path.to_string_lossy().ends_with(suffix))
                .map(|f| f.contents.clone())
                .ok_or(format!("no {suffix}"))
        };
        Ok((file("models/design.rs")?, file("reports/design.md")?))
    };
    let (rs0, md0) = generate_text(&base)?;
    let replace = |from: &str, to: &str| -> String {
        assert!(base.contains(from), "design.yaml has {from:?}");
        base.replacen(from, to, 1)
    };
    // (edit, edited spec, largest ratio of code to report lines, the only items that may change)
    let cases: Vec<(&str, String, f64, Option<&[&str]>)> = vec![
        (
            "add an output",
            replace(
                "  - {name: P_friction,",
                "  - {name: knee_x, kind: position, point: thighs.knee, component: x}\n  - {name: P_friction,",
            ),
            5.0,
            Some(&["SPEC_HASH", "NY", "output", "INFO", "outputs", "output_jacobians"]),
        ),
        (
            // Every later output keeps its named row: only the next one's definition changes.
            "add an output first",
            replace(
                "  - {name: a_chest, kind: acceleration",
                "  - {name: knee_x, kind: position, point: thighs.knee, component: x}\n  - {name: a_chest, kind: acceleration",
            ),
            5.0,
            Some(&["SPEC_HASH", "NY", "output", "INFO", "outputs", "output_jacobians"]),
        ),
        (
            "move a ground point",
            replace("{name: anchor, at: [-0.10, -0.10]}", "{name: anchor, at: [-0.11, -0.10]}"),
            5.0,
            None,
        ),
        (
            "change a contact radius",
            replace("center: back, radius: 0.10", "center: back, radius: 0.11"),
            5.0,
            None,
        ),
        (
            "add a body point nothing but the drawing uses",
            replace(
                "      - {name: kneecap, at: [0.46, 0.07]}",
                "      - {name: kneecap, at: [0.46, 0.07]}\n      - {name: spare, at: [0.3, 0.0]}",
            ),
            10.0,
            Some(&["SPEC_HASH", "NG", "INFO", "drawing"]),
        ),
        (
            "rename a parameter",
            base.replace("k_neck", "k_neck_base"),
            5.0,
            None,
        ),
        (
            "comment-only edit",
            replace("# D-ring, behind", "# the D-ring, behind"),
            1.0,
            Some(&["SPEC_HASH"]),
        ),
    ];
    let mut failures = Vec::new();
    for (edit, text, ratio, only) in cases {
        let (rs, md) = generate_text(&text)?;
        let (code, report) = (changed_lines(&rs0, &rs), changed_lines(&md0, &md));
        let items = changed_items(&rs0, &rs);
        eprintln!("  {edit}: {code} lines of Rust, {report} of the report, in {items:?}");
        if report == 0 || code as f64 > ratio * report as f64 {
            failures.push(format!(
                "{edit}: {code} changed lines of Rust against {report} of the report (at most {ratio}x)"
            ));
        }
        if let Some(only) = only {
            if let Some(extra) = items.iter().find(|i| !only.contains(&i.as_str())) {
                failures.push(format!("{edit}: changed {extra}, expected only {only:?}"));
            }
        }
    }
    // A comment changes one line of each: the hash.
    let (rs, md) = generate_text(&replace("# D-ring, behind", "# the D-ring, behind"))?;
    if changed_lines(&rs0, &rs) != 2 || changed_lines(&md0, &md) != 2 {
        failures.push("a comment-only edit changed more than the hash line".into());
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n  "))
    }
}

/// A test: Ok, or what went wrong.
type Test = fn() -> Result<(), String>;

fn main() {
    let tests: [(&str, Test); 10] = [
        (
            "regeneration_is_byte_identical",
            regeneration_is_byte_identical,
        ),
        (
            "output_does_not_depend_on_other_specs",
            output_does_not_depend_on_other_specs,
        ),
        (
            "check_mode_reports_stale_files",
            check_mode_reports_stale_files,
        ),
        (
            "files_of_a_deleted_spec_are_removed",
            files_of_a_deleted_spec_are_removed,
        ),
        (
            "a_failed_write_leaves_the_output_as_it_was",
            a_failed_write_leaves_the_output_as_it_was,
        ),
        (
            "a_spec_listed_twice_is_refused_before_any_write",
            a_spec_listed_twice_is_refused_before_any_write,
        ),
        (
            "a_full_disk_leaves_nothing_behind",
            a_full_disk_leaves_nothing_behind,
        ),
        (
            "symbolic_links_in_the_output_are_refused",
            symbolic_links_in_the_output_are_refused,
        ),
        (
            "cli_rejects_malformed_specs_without_touching_output",
            cli_rejects_malformed_specs_without_touching_output,
        ),
        (
            "spec_edits_give_diffs_of_their_own_size",
            spec_edits_give_diffs_of_their_own_size,
        ),
    ];
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let (mut passed, mut failed) = (0, 0);
    for (name, test) in tests {
        if !filter.is_empty() && !filter.iter().any(|f| name.contains(f.as_str())) {
            continue;
        }
        match test() {
            Ok(()) => {
                passed += 1;
                eprintln!("test {name} ... ok");
            }
            Err(message) => {
                failed += 1;
                eprintln!("test {name} ... FAILED\n  {message}");
            }
        }
    }
    println!(
        "test result: {}. {passed} passed; {failed} failed",
        if failed == 0 { "ok" } else { "FAILED" }
    );
    if failed > 0 {
        std::process::exit(1);
    }
}
