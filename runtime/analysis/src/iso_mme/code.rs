//! The 16-character ISO-MME channel code, its parts, its physical dimension's units and the
//! codes of the crash results.

use std::fmt;

use super::IsoMmeError;
use crate::crash::STANDARD_GRAVITY;

/// A 16-character channel code of ISO/TS 13499 (letters and digits, upper case), e.g.
/// `10VEHCCG0000ACXP`: test object `1`, position `0`, main location `VEHC`, fine locations
/// `CG`, `00`, `00`, physical dimension `AC`, direction `X`, filter class `P`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ChannelCode(String);

impl ChannelCode {
    /// Parses `code`: 16 ASCII letters or digits, case-insensitive (kept in upper case).
    pub fn parse(code: &str) -> Result<Self, IsoMmeError> {
        let code = code.trim();
        if code.len() != 16 || !code.bytes().all(|b| b.is_ascii_alphanumeric()) {
            return Err(IsoMmeError::Code {
                code: code.to_string(),
            });
        }
        Ok(Self(code.to_ascii_uppercase()))
    }

    /// The code's 16 characters.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// Character 1, the test object: `1`..`9` vehicle 1..9, `0` other, `S` sled, `D` dummy...
    pub fn test_object(&self) -> char {
        self.0.as_bytes()[0] as char
    }

    /// Character 2, the position: `0` the vehicle itself, `1` front left (the driver in a
    /// left-hand-drive car), `3` front right...
    pub fn position(&self) -> char {
        self.0.as_bytes()[1] as char
    }

    /// Characters 3-6, the main location: `VEHC` vehicle, `HEAD`, `CHST` chest, `PELV`
    /// pelvis, `SEBE` seat belt...
    pub fn main_location(&self) -> &str {
        &self.0[2..6]
    }

    /// Characters 7-12, fine locations 1, 2 and 3 (e.g. `CG` centre of gravity, `B3` upper
    /// diagonal belt, a dummy type such as `H3`; `00` not defined).
    pub fn fine_locations(&self) -> [&str; 3] {
        [&self.0[6..8], &self.0[8..10], &self.0[10..12]]
    }

    /// Characters 13-14, the physical dimension: `AC` acceleration, `DS` displacement, `FO`
    /// force, `VE` velocity...
    pub fn physical_dimension(&self) -> &str {
        &self.0[12..14]
    }

    /// Character 15, the direction.
    pub fn direction(&self) -> Direction {
        Direction::from_code(self.0.as_bytes()[14] as char)
    }

    /// Character 16, the filter class: `0` unfiltered, `A` CFC 1000, `B` CFC 600, `C` CFC
    /// 180, `D` CFC 60, `P` prefiltered above CFC 1000...
    pub fn filter_class(&self) -> char {
        self.0.as_bytes()[15] as char
    }

    /// Whether the code matches `pattern` (as [`ChannelCode::parse`] but with `?` for any one
    /// character), case-insensitively.
    pub fn matches(&self, pattern: &CodePattern) -> bool {
        self.0
            .bytes()
            .zip(pattern.0.bytes())
            .all(|(c, p)| p == b'?' || c == p)
    }
}

impl fmt::Display for ChannelCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// A channel code with `?` standing for any one character, e.g. `10VEHC????????ACX?`
/// (written in full, 16 characters).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodePattern(String);

impl CodePattern {
    /// Parses `pattern`: 16 ASCII letters, digits or `?`, case-insensitive.
    pub fn parse(pattern: &str) -> Result<Self, IsoMmeError> {
        let pattern = pattern.trim();
        if pattern.len() != 16
            || !pattern
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'?')
        {
            return Err(IsoMmeError::Code {
                code: pattern.to_string(),
            });
        }
        Ok(Self(pattern.to_ascii_uppercase()))
    }
}

impl fmt::Display for CodePattern {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// The direction of a channel code (character 15). ISO/TS 13499 measures `X`, `Y`, `Z` in
/// the SAE J211 sign convention: for the vehicle and the occupant's body parts x points
/// forward, y to the right, z down. A vehicle slowing down in a frontal crash therefore has a
/// negative X acceleration, and so has a belted occupant's chest riding down with it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// `X`: longitudinal, positive forward (SAE J211).
    X,
    /// `Y`: lateral, positive to the right (SAE J211).
    Y,
    /// `Z`: vertical, positive down (SAE J211).
    Z,
    /// `R`: the resultant, a magnitude (>= 0).
    Resultant,
    /// `1`, `2`, `3`: longitudinal, lateral, vertical in a sign convention that departs from
    /// SAE J211 (the test's documentation says which): no sign can be assumed.
    NonSae(char),
    /// `0` (undefined or other, e.g. along a belt's webbing) or a character ISO/TS 13499 does
    /// not define.
    Other(char),
}

impl Direction {
    fn from_code(c: char) -> Self {
        match c {
            'X' => Self::X,
            'Y' => Self::Y,
            'Z' => Self::Z,
            'R' => Self::Resultant,
            '1' | '2' | '3' => Self::NonSae(c),
            _ => Self::Other(c),
        }
    }
}

/// The quantity a physical dimension measures, with its SI unit (what the reader returns and
/// the writer writes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// `AC`: m/s^2.
    Acceleration,
    /// `DS` displacement, `DC` distance, `DV` displacement integrated from velocity: m.
    Length,
    /// `FO`: N.
    Force,
    /// `VE` velocity, `VA` integrated from acceleration, `VD` differentiated from
    /// displacement: m/s.
    Velocity,
    /// `TI`: s.
    Time,
}

impl Quantity {
    /// The quantity of the physical dimension `dimension` (characters 13-14 of a code), if
    /// the reader converts it.
    pub fn of_dimension(dimension: &str) -> Option<Self> {
        Some(match dimension {
            "AC" => Self::Acceleration,
            "DS" | "DC" | "DV" => Self::Length,
            "FO" => Self::Force,
            "VE" | "VA" | "VD" => Self::Velocity,
            "TI" => Self::Time,
            _ => return None,
        })
    }

    /// The SI unit as the writer spells it in a channel file's `Unit` (as pyisomme and
    /// ISO-MME viewers read it).
    pub fn si_unit(self) -> &'static str {
        match self {
            Self::Acceleration => "m/s**2",
            Self::Length => "m",
            Self::Force => "N",
            Self::Velocity => "m/s",
            Self::Time => "s",
        }
    }

    /// The factor from `unit` to this quantity's SI unit, or `None` for a unit the reader
    /// does not know for it. Spaces are ignored, the case matters (`g` is the standard
    /// gravity 9.80665 m/s^2 only for an acceleration).
    pub fn si_factor(self, unit: &str) -> Option<f64> {
        let unit: String = unit.chars().filter(|c| !c.is_whitespace()).collect();
        let factor = match (self, unit.as_str()) {
            (Self::Acceleration, "m/s**2" | "m/s^2" | "m/s2" | "m/(s*s)" | "m/s²") => 1.0,
            (Self::Acceleration, "g" | "G" | "g0" | "g_n") => STANDARD_GRAVITY,
            (Self::Length, "m") => 1.0,
            (Self::Length, "cm") => 1e-2,
            (Self::Length, "mm") => 1e-3,
            (Self::Force, "N") => 1.0,
            (Self::Force, "daN") => 10.0,
            (Self::Force, "kN") => 1e3,
            (Self::Velocity, "m/s") => 1.0,
            (Self::Velocity, "km/h") => 1.0 / 3.6,
            (Self::Velocity, "mm/s") => 1e-3,
            (Self::Time, "s") => 1.0,
            (Self::Time, "ms") => 1e-3,
            _ => return None,
        };
        Some(factor)
    }
}

/// The channels of a crash result, as the writer codes them: test object `1` (the vehicle),
/// position `1` (front left, the seat the model's occupant takes), fine locations `00` (the
/// occupant is a model, no dummy type), filter class `0` for the simulation's own
/// (unfiltered) signals and the CFC the project applies for the filtered ones. Each entry is
/// (code, name of the channel, what it holds).
pub const CRASH_CHANNELS: [(&str, &str, &str); 19] = [
    (
        "11HEAD000000ACX0",
        "HEAD ACCELERATION X",
        "head acceleration, forward positive (m/s^2)",
    ),
    (
        "11HEAD000000ACZ0",
        "HEAD ACCELERATION Z",
        "head acceleration, downward positive (m/s^2)",
    ),
    (
        "11HEAD000000ACR0",
        "HEAD ACCELERATION RESULTANT",
        "head acceleration, resultant of X and Z (m/s^2)",
    ),
    (
        "11CHST000000ACX0",
        "CHEST ACCELERATION X",
        "chest acceleration, forward positive (m/s^2)",
    ),
    (
        "11CHST000000ACZ0",
        "CHEST ACCELERATION Z",
        "chest acceleration, downward positive (m/s^2)",
    ),
    (
        "11CHST000000ACY0",
        "CHEST ACCELERATION Y",
        "chest acceleration, to the right positive (m/s^2; spatial models)",
    ),
    (
        "11CHST000000ACYC",
        "CHEST ACCELERATION Y CFC180",
        "the chest Y acceleration after CFC 180 (m/s^2; spatial models)",
    ),
    (
        "11CHST000000ACXC",
        "CHEST ACCELERATION X CFC180",
        "the chest X acceleration after CFC 180 (m/s^2)",
    ),
    (
        "11CHST000000ACZC",
        "CHEST ACCELERATION Z CFC180",
        "the chest Z acceleration after CFC 180 (m/s^2)",
    ),
    (
        "11CHST000000ACRC",
        "CHEST ACCELERATION RESULTANT CFC180",
        "resultant of the CFC 180 chest X and Z (and Y where the model declares it) accelerations (m/s^2)",
    ),
    (
        "11CHST000000DSX0",
        "CHEST DISPLACEMENT X",
        "the chest's forward excursion relative to the vehicle (m), not a chest deflection",
    ),
    (
        "11PELV000000ACX0",
        "PELVIS ACCELERATION X",
        "pelvis acceleration, forward positive (m/s^2)",
    ),
    (
        "11PELV000000ACZ0",
        "PELVIS ACCELERATION Z",
        "pelvis acceleration, downward positive (m/s^2)",
    ),
    (
        "11PELV000000ACR0",
        "PELVIS ACCELERATION RESULTANT",
        "pelvis acceleration, resultant of X and Z (m/s^2)",
    ),
    (
        "11SEBE0000B1FO00",
        "BELT FORCE AT RETRACTOR",
        "belt force at the retractor, the actuator's input u (N)",
    ),
    (
        "11SEBE0000B1FO0D",
        "BELT FORCE AT RETRACTOR CFC60",
        "the belt force at the retractor after CFC 60 (N)",
    ),
    (
        "11SEBE0000B1DS00",
        "BELT PAYOUT AT RETRACTOR",
        "belt paid out of the retractor since the start (m), reel-in negative",
    ),
    (
        "10VEHCCG0000ACX0",
        "VEHICLE ACCELERATION X",
        "vehicle acceleration at its centre of gravity, forward positive: -w cos(pulse angle) (m/s^2)",
    ),
    (
        "10VEHCCG0000ACY0",
        "VEHICLE ACCELERATION Y",
        "vehicle acceleration at its centre of gravity, to the right positive (m/s^2; oblique crashes)",
    ),
];
