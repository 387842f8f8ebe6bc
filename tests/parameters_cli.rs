//! Run-time parameters from the command line, parameter files and `eval` states: checked
//! against the spec's bounds and, for force laws, against negative values, with the source of
//! the value (the option, or the file and line) in the error, a non-zero exit and no output
//! written. No Symbolica here.

use std::path::Path;
use std::process::Output;

mod common;
use common::{occupant, scratch};

/// Fails with every one of `words` in its message, and `out` was not created.
fn refused(run: &Output, words: &[&str], out: &Path) {
    common::refused(run, words);
    assert!(!out.exists(), "{} was written", out.display());
}

#[test]
fn a_value_outside_the_spec_bounds_is_refused_with_its_option() {
    let dir = scratch("param_bounds");
    let out = dir.join("out");
    let run = occupant(&[
        "crash",
        "--case",
        "uncontrolled",
        "--param",
        "k_seat=-5",
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(
        &run,
        &["--param k_seat=-5", "outside the bounds", "design.yaml"],
        &out,
    );
}

#[test]
fn a_parameter_file_is_read_after_a_byte_order_mark_and_its_errors_name_the_line() {
    let dir = scratch("param_file");
    let (file, out) = (dir.join("fitted.txt"), dir.join("out"));
    std::fs::write(
        &file,
        "\u{feff}k_seat = 1e5\n# a comment\nk_bolster = 1e9\n",
    )
    .unwrap();
    let run = occupant(&[
        "crash",
        "--case",
        "uncontrolled",
        "--params-file",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(
        &run,
        &["fitted.txt:3", "k_bolster", "outside the bounds"],
        &out,
    );
    std::fs::write(&file, "\u{feff}k_seat = 1e5\nnope = 1\n").unwrap();
    let run = occupant(&[
        "crash",
        "--params-file",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    refused(&run, &["fitted.txt:2", "nope"], &out);
}

#[test]
fn eval_refuses_a_negative_force_law_parameter_with_its_field() {
    let dir = scratch("param_eval");
    let state = dir.join("state.json");
    std::fs::write(&state, r#"{"parameters": {"k_floor": -1.0}}"#).unwrap();
    let run = occupant(&[
        "eval",
        "model-spec/contact_block.yaml",
        "--state",
        state.to_str().unwrap(),
    ]);
    refused(
        &run,
        &["state.json", "k_floor", "must not be negative"],
        &dir.join("none"),
    );
}
