//! What the CLI tests share: a scratch directory of their own under the target directory, the
//! `occupant` binary run from the project root (so that `model-spec/...` paths resolve), and the
//! columns of the CSV files `simulate` writes.
// Each test target uses the part it needs.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// `CARGO_TARGET_TMPDIR/name`, emptied and created.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The binary with `args`, run to its end.
pub fn occupant(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_occupant"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

/// The binary with `args` and `--out out`.
pub fn occupant_into(args: &[&str], out: &Path) -> Output {
    let mut all = args.to_vec();
    let out = out.to_str().expect("a UTF-8 path");
    all.extend(["--out", out]);
    occupant(&all)
}

/// Its standard error, as text.
pub fn stderr(run: &Output) -> String {
    String::from_utf8_lossy(&run.stderr).into_owned()
}

/// Asserts that `run` failed cleanly (a non-zero exit, no panic) with every one of `words` in
/// its message, and returns the message.
pub fn refused(run: &Output, words: &[&str]) -> String {
    let stderr = stderr(run);
    assert!(!run.status.success(), "accepted: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for w in words {
        assert!(stderr.contains(w), "message lacks {w:?}: {stderr}");
    }
    stderr
}

/// The columns of a CSV file by name, from its `name [unit]` header.
pub fn columns(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(|h| h.split(" [").next().unwrap_or(h).to_owned())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The trajectory that `simulate --model model` writes into the scratch directory `dir`: 1 s of
/// Dormand-Prince at rtol 1e-12 (and `extra` arguments), as [`columns`].
pub fn simulate_tight(dir: &str, model: &str, extra: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let out = scratch(dir).join("run.csv");
    let mut args = vec![
        "simulate",
        "--model",
        model,
        "--duration",
        "1",
        "--rtol",
        "1e-12",
        "--atol",
        "1e-12",
    ];
    args.extend_from_slice(extra);
    let run = occupant_into(&args, &out);
    assert!(run.status.success(), "{}", stderr(&run));
    columns(&std::fs::read_to_string(&out).unwrap())
}
