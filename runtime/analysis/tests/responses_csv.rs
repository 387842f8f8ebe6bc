//! The reference-responses CSV loader and writer: unit conversion to SI, column order and
//! ignored columns, a bit-exact round trip, every rejection with its line and problem, the
//! in-memory check, and a writer that leaves nothing behind when it fails.

use std::fs;
use std::path::{Path, PathBuf};

use occupant_analysis::crash::STANDARD_GRAVITY;
use occupant_analysis::identification::{
    IdentificationError, Responses, ResponsesFileProblem, ResponsesProblem,
};

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// A fresh directory under the system's temporary directory, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "occupant-responses-csv-{}-{test}",
            std::process::id()
        ));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// The names of the directory's entries, sorted.
    fn entries(&self) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(&self.0)
            .unwrap()
            .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// The path named in the parse errors of these tests.
fn sled_path() -> PathBuf {
    Path::new("sled").join("test_17.csv")
}

const HEADER: &str = "t [ms],a_chest [g],x_belt [mm],F_belt [kN],a_vehicle [g]";

/// `HEADER` and five good rows, 4.5 ms apart.
fn good_rows() -> String {
    format!(
        "{HEADER}\n\
         0,0,0,0.05,0\n\
         4.5,1.25,4.5,0.5,3\n\
         9,10.5,9,2.25,12.5\n\
         13.5,30,13,4,25\n\
         18,42.75,20.5,5.5,31\n"
    )
}

/// The line and problem of a rejected file, checking that the message names the file and line.
fn rejection(text: &str) -> (usize, ResponsesFileProblem) {
    let error = Responses::parse_csv(text, &sled_path()).expect_err("the file should be rejected");
    let message = error.to_string();
    match error {
        IdentificationError::ResponsesFile {
            path,
            line,
            problem,
        } => {
            assert_eq!(path, sled_path());
            let location = format!("{}:{line}: ", sled_path().display());
            assert!(
                message.starts_with(&location) && message.contains("test_17.csv"),
                "message `{message}` should start with `{location}`"
            );
            assert!(
                message.len() > location.len() + 10,
                "message `{message}` should say what is wrong"
            );
            (line, problem)
        }
        other => panic!("expected a ResponsesFile error, got {other:?}"),
    }
}

/// Responses on a uniform grid with values that need all 17 significant digits, extremes and a
/// negative zero.
fn awkward_responses(source: &str) -> Responses {
    let n = 40;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 1e-4 + 1.0 / 3.0).collect();
    let wave = |k: usize, scale: f64| scale * ((k as f64) * 0.37).sin() + 0.1 + 0.2;
    let mut chest: Vec<f64> = (0..n).map(|k| wave(k, 123.456_789)).collect();
    chest[3] = -0.0;
    chest[4] = 5e-324;
    chest[5] = f64::MAX;
    chest[6] = -1.0e-300;
    let belt_displacement: Vec<f64> = (0..n).map(|k| wave(k, 0.123_456_789_012_345_6)).collect();
    let mut belt_force: Vec<f64> = (0..n).map(|k| wave(k, 9_876.543_21)).collect();
    belt_force[7] = 1.0e15;
    belt_force[8] = 9.999_999_999_999_999e14;
    belt_force[9] = 1.0e-4;
    belt_force[10] = 9.999_999_999_999_999e-5;
    let vehicle: Vec<f64> = (0..n)
        .map(|k| wave(k, std::f64::consts::PI * 100.0))
        .collect();
    Responses {
        source: source.to_owned(),
        time,
        chest,
        belt_displacement,
        belt_force,
        vehicle,
    }
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// The check's problem for `responses`, with the message naming the source.
fn check_problem(responses: &Responses) -> ResponsesProblem {
    let error = responses
        .check()
        .expect_err("the responses should be rejected");
    let message = error.to_string();
    match error {
        IdentificationError::Responses { what, problem } => {
            assert_eq!(what, responses.source);
            assert!(
                message.contains(&responses.source),
                "message `{message}` should name the source"
            );
            problem
        }
        other => panic!("expected a Responses error, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------------

#[test]
fn file_in_g_mm_kn_ms_converts_exactly_to_si() {
    let scratch = Scratch::new("convert");
    let path = scratch.path("sled.csv");
    fs::write(&path, good_rows()).unwrap();
    let responses = Responses::read_csv(&path).unwrap();

    assert_eq!(responses.source, path.display().to_string());
    let g = STANDARD_GRAVITY;
    assert_eq!(g, 9.80665);
    let ms = [0.0, 4.5, 9.0, 13.5, 18.0];
    let a_chest = [0.0, 1.25, 10.5, 30.0, 42.75];
    let mm = [0.0, 4.5, 9.0, 13.0, 20.5];
    let kn = [0.05, 0.5, 2.25, 4.0, 5.5];
    let a_vehicle = [0.0, 3.0, 12.5, 25.0, 31.0];
    let expect = |values: &[f64], convert: &dyn Fn(f64) -> f64| -> Vec<f64> {
        values.iter().map(|&v| convert(v)).collect()
    };
    assert_eq!(responses.time, expect(&ms, &|v| v / 1000.0));
    assert_eq!(responses.chest, expect(&a_chest, &|v| v * g));
    assert_eq!(responses.belt_displacement, expect(&mm, &|v| v / 1000.0));
    assert_eq!(responses.belt_force, expect(&kn, &|v| v * 1000.0));
    assert_eq!(responses.vehicle, expect(&a_vehicle, &|v| v * g));

    // Exactly the decimal values in SI (4.5e-3 and 9e-3 are where multiplying by 1e-3 would be
    // one ulp off).
    assert_eq!(responses.time, [0.0, 0.0045, 0.009, 0.0135, 0.018]);
    assert_eq!(
        responses.belt_displacement,
        [0.0, 0.0045, 0.009, 0.013, 0.0205]
    );
    assert_eq!(responses.belt_force, [50.0, 500.0, 2250.0, 4000.0, 5500.0]);
    // g = 9.80665 is not a binary fraction, so g values are the product with the f64 constant
    // (above), within an ulp of the decimal product.
    assert!((responses.chest[1] - 12.258_312_5).abs() < 2e-15);
    assert!((responses.vehicle[2] - 122.583_125).abs() < 2e-14);
    responses.check().unwrap();
}

#[test]
fn file_in_si_units_is_taken_as_is() {
    let text = "t [s],a_chest [m/s^2],x_belt [m],F_belt [N],a_vehicle [m/s^2]\n\
                0,0.1,0.2,0.3,0.4\n\
                0.001,1.1,1.2,1.3,1.4\n\
                0.002,2.1,2.2,2.3,2.4\n";
    let responses = Responses::parse_csv(text, &sled_path()).unwrap();
    assert_eq!(responses.source, sled_path().display().to_string());
    assert_eq!(responses.time, [0.0, 0.001, 0.002]);
    assert_eq!(responses.chest, [0.1, 1.1, 2.1]);
    assert_eq!(responses.belt_displacement, [0.2, 1.2, 2.2]);
    assert_eq!(responses.belt_force, [0.3, 1.3, 2.3]);
    assert_eq!(responses.vehicle, [0.4, 1.4, 2.4]);
}

#[test]
fn column_order_and_ignored_columns_do_not_matter() {
    let reference = Responses::parse_csv(&good_rows(), &sled_path()).unwrap();
    // Reordered, with channels the loader ignores (one of them not numeric, one a unit the
    // required columns do not accept, one a name that differs from a required one by case).
    let text = "\u{feff}  note [-] , F_belt [kN],a_head [g], x_belt [mm] ,t [ms],a_Chest [in],a_vehicle [g],a_chest [g]\r\n\
                start,0.05,0,0,0,x,0,0\r\n\
                \r\n\
                , 0.5 ,7,4.5,4.5,x,3,1.25\r\n\
                peak?,2.25,8,9,9,,12.5,10.5\r\n\
                -,4,9,13,13.5,x,25,30\r\n\
                end,5.5,nan,20.5,18,x,31,42.75\r\n";
    let reordered = Responses::parse_csv(text, &sled_path()).unwrap();
    assert_eq!(reordered, reference);
}

#[test]
fn unreadable_file_is_an_io_error() {
    let scratch = Scratch::new("unreadable");
    let path = scratch.path("missing.csv");
    match Responses::read_csv(&path) {
        Err(IdentificationError::Io {
            action,
            path: failed,
            ..
        }) => {
            assert_eq!(action, "read");
            assert_eq!(failed, path);
        }
        other => panic!("expected an Io error, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Rejections
// ---------------------------------------------------------------------------------------------

#[test]
fn empty_file_is_rejected_at_line_1() {
    assert_eq!(rejection(""), (1, ResponsesFileProblem::Empty));
    assert_eq!(rejection("\n  \r\n\t\n"), (1, ResponsesFileProblem::Empty));
    assert_eq!(rejection("\u{feff}"), (1, ResponsesFileProblem::Empty));
}

#[test]
fn missing_header_is_rejected() {
    let text = "0,0,0,0.05,0\n4.5,1,2,3,4\n";
    assert_eq!(
        rejection(text),
        (
            1,
            ResponsesFileProblem::MissingHeader {
                found: "0".to_owned()
            }
        )
    );
    assert_eq!(
        rejection("\n\n 1.5 ,0,0,0,0\n"),
        (
            3,
            ResponsesFileProblem::MissingHeader {
                found: "1.5".to_owned()
            }
        )
    );
}

#[test]
fn header_field_without_unit_is_rejected() {
    let text = "t [ms],a_chest,x_belt [mm],F_belt [kN],a_vehicle [g]\n0,0,0,0,0\n1,1,1,1,1\n";
    assert_eq!(
        rejection(text),
        (
            1,
            ResponsesFileProblem::BadColumnHeader {
                column: 2,
                text: "a_chest".to_owned()
            }
        )
    );
    // A trailing comma is an empty header field.
    let text = format!("{HEADER},\n0,0,0,0,0,\n");
    assert_eq!(
        rejection(&text),
        (
            1,
            ResponsesFileProblem::BadColumnHeader {
                column: 6,
                text: String::new()
            }
        )
    );
}

#[test]
fn missing_required_column_is_named_with_its_units() {
    let text = "\nt [ms],a_chest [g],x_belt [mm],a_vehicle [g],F [kN]\n0,0,0,0,0\n1,1,1,1,1\n";
    let (line, problem) = rejection(text);
    assert_eq!(line, 2);
    assert_eq!(
        problem,
        ResponsesFileProblem::MissingColumn {
            name: "F_belt",
            expected: &["N", "kN"]
        }
    );
    let message = problem.to_string();
    assert!(
        message.contains("`F_belt`") && message.contains("[N]") && message.contains("[kN]"),
        "{message}"
    );

    let (line, problem) = rejection("t [ms]\n0\n1\n");
    assert_eq!(line, 1);
    assert_eq!(
        problem,
        ResponsesFileProblem::MissingColumn {
            name: "a_chest",
            expected: &["m/s^2", "g"]
        }
    );
}

#[test]
fn duplicated_required_column_is_rejected() {
    let text = format!("{HEADER},a_chest [m/s^2]\n0,0,0,0,0,0\n1,1,1,1,1,1\n");
    assert_eq!(
        rejection(&text),
        (
            1,
            ResponsesFileProblem::DuplicateColumn {
                name: "a_chest",
                first: 2,
                second: 6
            }
        )
    );
    // Duplicated ignored columns are not the loader's business.
    let text: String = good_rows()
        .lines()
        .enumerate()
        .map(|(i, line)| {
            let extra = if i == 0 {
                ",extra [V],extra [V]"
            } else {
                ",1,2"
            };
            format!("{line}{extra}\n")
        })
        .collect();
    let expected = Responses::parse_csv(&good_rows(), &sled_path()).unwrap();
    assert_eq!(
        Responses::parse_csv(&text, &sled_path()).unwrap(),
        expected,
        "{text}"
    );
}

#[test]
fn bad_unit_is_rejected() {
    let text = "t [ms],a_chest [g],x_belt [in],F_belt [kN],a_vehicle [g]\n0,0,0,0,0\n1,1,1,1,1\n";
    let (line, problem) = rejection(text);
    assert_eq!(line, 1);
    assert_eq!(
        problem,
        ResponsesFileProblem::Unit {
            name: "x_belt",
            found: "in".to_owned(),
            expected: &["m", "mm"]
        }
    );
    let message = problem.to_string();
    assert!(
        message.contains("[in]") && message.contains("[m]") && message.contains("[mm]"),
        "{message}"
    );
    // A unit of another column is no better.
    let text = "t [mm],a_chest [g],x_belt [mm],F_belt [kN],a_vehicle [g]\n0,0,0,0,0\n1,1,1,1,1\n";
    assert_eq!(
        rejection(text),
        (
            1,
            ResponsesFileProblem::Unit {
                name: "t",
                found: "mm".to_owned(),
                expected: &["s", "ms"]
            }
        )
    );
}

#[test]
fn row_with_wrong_field_count_is_rejected() {
    let text = format!("{HEADER}\n0,0,0,0,0\n1,1,1,1\n2,2,2,2,2\n");
    assert_eq!(
        rejection(&text),
        (
            3,
            ResponsesFileProblem::FieldCount {
                expected: 5,
                found: 4
            }
        )
    );
    let text = format!("{HEADER}\n0,0,0,0,0\n1,1,1,1,1,1\n");
    assert_eq!(
        rejection(&text),
        (
            3,
            ResponsesFileProblem::FieldCount {
                expected: 5,
                found: 6
            }
        )
    );
    // Fields of ignored columns must be there too.
    let text = format!("{HEADER},a_head [g]\n0,0,0,0,0,0\n1,1,1,1,1\n");
    assert_eq!(
        rejection(&text),
        (
            3,
            ResponsesFileProblem::FieldCount {
                expected: 6,
                found: 5
            }
        )
    );
}

#[test]
fn non_number_is_rejected_with_its_column() {
    let text = format!("{HEADER}\n0,0,0,0,0\n1,1,1 mm,1,1\n");
    assert_eq!(
        rejection(&text),
        (
            3,
            ResponsesFileProblem::NotANumber {
                column: "x_belt",
                text: "1 mm".to_owned()
            }
        )
    );
    let text = format!("{HEADER}\n0,0,0,0,0\n1,1,1,,1\n");
    assert_eq!(
        rejection(&text),
        (
            3,
            ResponsesFileProblem::NotANumber {
                column: "F_belt",
                text: String::new()
            }
        )
    );
    let text = format!("{HEADER}\n0,0,0,0,0\n1,1,1,1,1\n2,2,2,2,2;3\n");
    assert_eq!(
        rejection(&text),
        (
            4,
            ResponsesFileProblem::NotANumber {
                column: "a_vehicle",
                text: "2;3".to_owned()
            }
        )
    );
}

#[test]
fn nan_and_infinity_are_rejected() {
    for (field, column, row) in [
        ("NaN", "a_chest", "1,NaN,1,1,1"),
        ("inf", "t", "inf,1,1,1,1"),
        ("-infinity", "a_vehicle", "1,1,1,1,-infinity"),
    ] {
        let text = format!("{HEADER}\n0,0,0,0,0\n\n{row}\n");
        assert_eq!(
            rejection(&text),
            (
                4,
                ResponsesFileProblem::NonFinite {
                    column,
                    text: field.to_owned()
                }
            ),
            "{row}"
        );
    }
    // Finite in g but not in m/s^2.
    let text = format!("{HEADER}\n0,0,0,0,0\n1,1e308,1,1,1\n");
    assert_eq!(
        rejection(&text),
        (
            3,
            ResponsesFileProblem::OutOfRange {
                column: "a_chest",
                text: "1e308".to_owned()
            }
        )
    );
}

#[test]
fn non_increasing_time_is_rejected() {
    let text = format!("{HEADER}\n0,0,0,0,0\n1,1,1,1,1\n1,2,2,2,2\n");
    assert_eq!(
        rejection(&text),
        (
            4,
            ResponsesFileProblem::NonIncreasingTime {
                previous: 0.001,
                time: 0.001
            }
        )
    );
    let text = format!("{HEADER}\n0,0,0,0,0\n1,1,1,1,1\n2,2,2,2,2\n1.5,3,3,3,3\n");
    assert_eq!(
        rejection(&text),
        (
            5,
            ResponsesFileProblem::NonIncreasingTime {
                previous: 0.002,
                time: 0.0015
            }
        )
    );
}

#[test]
fn gap_is_rejected_at_the_row_after_it() {
    // Steps of 1 ms, then 11 ms (> 10 median steps): rows are missing.
    let text =
        format!("{HEADER}\n0,0,0,0,0\n1,1,1,1,1\n2,2,2,2,2\n3,3,3,3,3\n14,4,4,4,4\n15,5,5,5,5\n");
    assert_eq!(
        rejection(&text),
        (
            6,
            ResponsesFileProblem::Gap {
                previous: 0.003,
                time: 0.014,
                median_step: 0.001
            }
        )
    );
    // 10 median steps exactly is still no gap.
    let text =
        format!("{HEADER}\n0,0,0,0,0\n1,1,1,1,1\n2,2,2,2,2\n3,3,3,3,3\n13,4,4,4,4\n14,5,5,5,5\n");
    Responses::parse_csv(&text, &sled_path()).unwrap();
}

#[test]
fn fewer_than_two_rows_are_rejected_after_the_last_line() {
    assert_eq!(
        rejection(&format!("{HEADER}\n0,0,0,0,0\n")),
        (3, ResponsesFileProblem::TooFewRows { found: 1 })
    );
    assert_eq!(
        rejection(&format!("{HEADER}\n")),
        (2, ResponsesFileProblem::TooFewRows { found: 0 })
    );
    assert_eq!(
        rejection(&format!("\n{HEADER}\n\n0,0,0,0,0\n\n\n")),
        (5, ResponsesFileProblem::TooFewRows { found: 1 })
    );
}

#[test]
fn blank_lines_count_in_line_numbers() {
    let text = format!("\n\r\n{HEADER}\r\n\r\n0,0,0,0,0\r\n   \r\n1,1,1,1,1\r\n\n2,x,2,2,2\r\n");
    assert_eq!(
        rejection(&text),
        (
            9,
            ResponsesFileProblem::NotANumber {
                column: "a_chest",
                text: "x".to_owned()
            }
        )
    );
    let text = format!("\u{feff}\n\n{HEADER}\n0,0,0,0,0\n\n\n\n\n1,1,1,1\n");
    assert_eq!(
        rejection(&text),
        (
            9,
            ResponsesFileProblem::FieldCount {
                expected: 5,
                found: 4
            }
        )
    );
}

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

#[test]
fn write_then_read_is_bit_identical() {
    let scratch = Scratch::new("round-trip");
    let path = scratch.path("responses.csv");
    let written = awkward_responses("model run");
    written.write_csv(&path).unwrap();
    let text = fs::read_to_string(&path).unwrap();
    assert_eq!(
        text.lines().next(),
        Some("t [s],a_chest [m/s^2],x_belt [m],F_belt [N],a_vehicle [m/s^2]")
    );
    assert_eq!(text.lines().count(), written.time.len() + 1);

    let read = Responses::read_csv(&path).unwrap();
    assert_eq!(read.source, path.display().to_string());
    assert_eq!(bits(&read.time), bits(&written.time));
    assert_eq!(bits(&read.chest), bits(&written.chest));
    assert_eq!(
        bits(&read.belt_displacement),
        bits(&written.belt_displacement)
    );
    assert_eq!(bits(&read.belt_force), bits(&written.belt_force));
    assert_eq!(bits(&read.vehicle), bits(&written.vehicle));
    assert_eq!(scratch.entries(), ["responses.csv"], "no temporary left");

    // Writing the loaded responses again gives the same file, over the old one.
    read.write_csv(&path).unwrap();
    assert_eq!(fs::read_to_string(&path).unwrap(), text);
    assert_eq!(scratch.entries(), ["responses.csv"]);
}

#[test]
fn write_into_a_missing_directory_fails_and_leaves_nothing() {
    let scratch = Scratch::new("missing-dir");
    let missing = scratch.path("not-there");
    let path = missing.join("responses.csv");
    match awkward_responses("run").write_csv(&path) {
        Err(IdentificationError::Io {
            action,
            path: failed,
            ..
        }) => {
            assert_eq!(action, "write");
            assert_eq!(failed, path);
        }
        other => panic!("expected an Io error, got {other:?}"),
    }
    assert!(!missing.exists());
    assert!(scratch.entries().is_empty(), "{:?}", scratch.entries());
}

#[test]
fn invalid_responses_are_not_written() {
    let scratch = Scratch::new("invalid");
    let path = scratch.path("responses.csv");
    let mut nan = awkward_responses("nan");
    nan.belt_force[12] = f64::NAN;
    let mut short = awkward_responses("short");
    short.vehicle.pop();
    let mut gap = awkward_responses("gap");
    for t in &mut gap.time[20..] {
        *t += 0.1;
    }
    for responses in [nan, short, gap] {
        match responses.write_csv(&path) {
            Err(IdentificationError::Responses { what, .. }) => {
                assert_eq!(what, responses.source);
            }
            other => panic!(
                "{}: expected a Responses error, got {other:?}",
                responses.source
            ),
        }
        assert!(scratch.entries().is_empty(), "{:?}", scratch.entries());
    }

    // Nor over an existing file.
    fs::write(&path, "old").unwrap();
    let mut backwards = awkward_responses("backwards");
    backwards.time.swap(1, 2);
    assert!(backwards.write_csv(&path).is_err());
    assert_eq!(fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(scratch.entries(), ["responses.csv"]);
}

// ---------------------------------------------------------------------------------------------
// The in-memory check
// ---------------------------------------------------------------------------------------------

#[test]
fn check_rejects_malformed_responses() {
    awkward_responses("good").check().unwrap();

    let mut r = awkward_responses("lengths");
    r.belt_displacement.push(0.0);
    assert_eq!(
        check_problem(&r),
        ResponsesProblem::LengthMismatch {
            signal: "belt_displacement",
            len: 41,
            time_len: 40
        }
    );

    let one = |source: &str| Responses {
        source: source.to_owned(),
        time: vec![0.0],
        chest: vec![0.0],
        belt_displacement: vec![0.0],
        belt_force: vec![0.0],
        vehicle: vec![0.0],
    };
    assert_eq!(
        check_problem(&one("one sample")),
        ResponsesProblem::TooFewSamples { found: 1 }
    );

    let mut r = awkward_responses("infinite");
    r.chest[7] = f64::NEG_INFINITY;
    assert_eq!(
        check_problem(&r),
        ResponsesProblem::NonFinite {
            signal: "chest",
            index: 7,
            value: f64::NEG_INFINITY
        }
    );
    let mut r = awkward_responses("nan time");
    r.time[0] = f64::NAN;
    assert!(matches!(
        check_problem(&r),
        ResponsesProblem::NonFinite {
            signal: "time",
            index: 0,
            value
        } if value.is_nan()
    ));

    let mut r = awkward_responses("backwards");
    r.time[5] = r.time[4];
    assert_eq!(
        check_problem(&r),
        ResponsesProblem::NonIncreasingTime {
            index: 5,
            previous: r.time[4],
            time: r.time[4]
        }
    );
}

#[test]
fn writer_names_the_gap_it_refuses() {
    let scratch = Scratch::new("gap");
    let mut r = awkward_responses("gap");
    for t in &mut r.time[20..] {
        *t += 0.1;
    }
    r.check().unwrap();
    let error = r.write_csv(scratch.path("gap.csv")).unwrap_err();
    match error {
        IdentificationError::Responses {
            problem:
                ResponsesProblem::Gap {
                    index,
                    previous,
                    time,
                    ..
                },
            ..
        } => {
            assert_eq!(index, 20);
            assert_eq!(previous, r.time[19]);
            assert_eq!(time, r.time[20]);
        }
        other => panic!("expected a gap, got {other:?}"),
    }
    assert!(scratch.entries().is_empty());
}
