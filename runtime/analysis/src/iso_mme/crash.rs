//! A crash's results as an ISO-MME test: the chest, belt and vehicle channels of
//! [`CRASH_CHANNELS`] in the SAE J211 signs (x forward, y right, z down), zipped, so that ISO-MME
//! viewers and pyisomme open what `crash` computed.

use super::{test_files, zip_test, ChannelCode, ChannelOut, IsoMmeError, CRASH_CHANNELS};
use crate::crash::CrashResult;
use crate::roles::{self, Role};

/// The zipped ISO-MME test `test` (letters, digits, `-`, `_`) titled `title` of `run`: the
/// chest's X and Z (and, for a spatial model that declares it, Y) accelerations raw and after
/// CFC 180 and their resultant, its forward
/// excursion, the belt force at the retractor raw and after CFC 60, the payout since the start,
/// the vehicle's X acceleration -w, and the head's and the pelvis's X and Z accelerations and
/// resultant (raw) where the model's roles name them. The model's z axis points up, ISO's down:
/// Z is negated. Fails on a run too short for the filters or an unwritable channel.
pub fn crash_test(run: &CrashResult, test: &str, title: &str) -> crate::Result<Vec<u8>> {
    let times = run.times();
    let (t0, dt) = match times {
        [t0, t1, ..] => (*t0, t1 - t0),
        _ => {
            return Err(IsoMmeError::Write {
                problem: "a crash run of fewer than two samples".to_owned(),
            }
            .into())
        }
    };
    let filtered = run.chest_axes_cfc180()?;
    let axes = run.chest_axes();
    let raw = [run.output(axes.forward), run.output(axes.vertical)];
    // SAE J211's y is to the right and z down; the models' y is to the left and z up.
    let down = |v: &[f64]| v.iter().map(|a| -a).collect::<Vec<f64>>();
    let chest = run.chest_positions();
    let excursion: Vec<f64> = chest.iter().map(|c| c - chest[0]).collect();
    // The vehicle accelerates by -w (cos a, sin a) in the model's axes: in SAE J211's (y to the
    // right), by -w cos a along X and +w sin a along Y.
    let angle = run.pulse_angle().unwrap_or(0.0);
    let (sin, cos) = angle.sin_cos();
    let vehicle: Vec<f64> = run.pulse().iter().map(|w| -w * cos).collect();
    let lateral: Vec<f64> = run.pulse().iter().map(|w| w * sin).collect();
    let mut signals: Vec<(&str, Vec<f64>)> = vec![
        ("11CHST000000ACX0", raw[0].clone()),
        ("11CHST000000ACZ0", down(&raw[1])),
        ("11CHST000000ACXC", filtered.forward.clone()),
        ("11CHST000000ACZC", down(&filtered.vertical)),
        ("11CHST000000ACRC", filtered.resultant()),
        ("11CHST000000DSX0", excursion),
        ("11SEBE0000B1FO00", run.belt_force()),
        ("11SEBE0000B1FO0D", run.belt_force_cfc60()?),
        ("11SEBE0000B1DS00", run.payout_since_start()),
        ("10VEHCCG0000ACX0", vehicle),
    ];
    if angle != 0.0 {
        signals.push(("10VEHCCG0000ACY0", lateral));
    }
    if let (Some(i), Some(y)) = (axes.lateral, &filtered.lateral) {
        signals.push(("11CHST000000ACY0", down(&run.output(i))));
        signals.push(("11CHST000000ACYC", down(y)));
    }
    // The head and the pelvis where the model's roles name their accelerations.
    let info = run.info();
    for (forward, vertical, codes) in [
        (
            Role::HeadAcceleration,
            Role::HeadVerticalAcceleration,
            ["11HEAD000000ACX0", "11HEAD000000ACZ0", "11HEAD000000ACR0"],
        ),
        (
            Role::PelvisAcceleration,
            Role::PelvisVerticalAcceleration,
            ["11PELV000000ACX0", "11PELV000000ACZ0", "11PELV000000ACR0"],
        ),
    ] {
        let (Ok(x), Ok(z)) = (
            roles::index(info, forward, "the ISO-MME test"),
            roles::index(info, vertical, "the ISO-MME test"),
        ) else {
            continue;
        };
        let (x, z) = (run.output(x), run.output(z));
        let resultant = x.iter().zip(&z).map(|(x, z)| x.hypot(*z)).collect();
        signals.push((codes[0], x));
        signals.push((codes[1], down(&z)));
        signals.push((codes[2], resultant));
    }
    let channels = signals
        .iter()
        .map(|(code, values)| {
            let name = CRASH_CHANNELS
                .iter()
                .find(|(c, ..)| c == code)
                .map_or(*code, |(_, name, _)| name);
            Ok(ChannelOut {
                code: ChannelCode::parse(code)?,
                name,
                t0,
                dt,
                values,
            })
        })
        .collect::<Result<Vec<_>, IsoMmeError>>()?;
    Ok(zip_test(&test_files(test, title, &channels)?)?)
}
