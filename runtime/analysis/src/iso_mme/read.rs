//! The reader: an ISO-MME test from its folder, its `.mme` file or a zip of the folder.

use std::collections::HashMap;
use std::io::{Cursor, Read};
use std::path::{Path, PathBuf};

use occupant_runtime::input_file::{self, MAX_INPUT_BYTES};

use super::code::{ChannelCode, CodePattern, Direction, Quantity};
use super::IsoMmeError;

/// An open ISO-MME test: its `.mme` header and the channel listing of `Channel/<test>.chn`.
/// Channel files are read when a channel is asked for.
#[derive(Debug)]
pub struct Test {
    name: String,
    source: Source,
    /// Where the test is, for messages.
    place: String,
    /// The `.mme` file's `key:value` fields in file order.
    header: Vec<(String, String)>,
    /// The `.chn` listing: (code, the channel file's member name or path).
    listing: Vec<(ChannelCode, String)>,
}

/// Where a test's files are.
#[derive(Debug)]
enum Source {
    /// A folder on disk (the one holding the `.mme`).
    Folder(PathBuf),
    /// A zip read whole: the archive's path and its members by lower-case name (name, bytes).
    Zip {
        path: PathBuf,
        members: HashMap<String, (String, Vec<u8>)>,
        /// The folder in the archive holding the `.mme` (`""` at the top, else ending in `/`).
        root: String,
    },
}

/// A channel's header fields as the `.chn` and its channel file give them.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelInfo {
    /// The channel code.
    pub code: ChannelCode,
    /// `Name of the channel` (empty when the file has none or `NOVALUE`).
    pub name: String,
    /// `Unit` as written in the file.
    pub unit: String,
    /// `Time of first sample` (s).
    pub t0: f64,
    /// `Sampling interval` (s).
    pub dt: f64,
    /// `Number of samples`.
    pub samples: usize,
    /// The channel file, as messages name it.
    pub file: String,
}

/// A channel read and converted to SI units (m/s^2, m, N, m/s, s).
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// Its header fields.
    pub info: ChannelInfo,
    /// The sample times t0 + k dt (s).
    pub times: Vec<f64>,
    /// The samples in SI units.
    pub values: Vec<f64>,
}

impl Channel {
    /// The channel's direction (the code's character 15), in the SAE J211 sign convention for
    /// X, Y and Z.
    pub fn direction(&self) -> Direction {
        self.info.code.direction()
    }

    /// The forward deceleration (m/s^2) of an `AC` channel in direction `X`: minus its values,
    /// positive when the body slows down (the project's pulse w and chest deceleration). Fails
    /// for another dimension or direction, naming the channel.
    pub fn forward_deceleration(&self) -> Result<Vec<f64>, IsoMmeError> {
        let values = self.acceleration(
            Direction::X,
            "X (SAE J211, forward positive), which a deceleration is read from",
        )?;
        Ok(values.iter().map(|a| -a).collect())
    }

    /// The values (m/s^2) of an `AC` channel in direction `Y` (SAE J211, to the right), as
    /// recorded: a two-axis record's lateral axis. Fails for another dimension or direction,
    /// naming the channel.
    pub fn lateral_acceleration(&self) -> Result<&[f64], IsoMmeError> {
        self.acceleration(
            Direction::Y,
            "Y (SAE J211, to the right), which a two-axis record's lateral axis is read from",
        )
    }

    /// The values of an `AC` channel in `direction`; otherwise an error naming the channel and
    /// `wanted`, the direction and what it is read for.
    fn acceleration(&self, direction: Direction, wanted: &str) -> Result<&[f64], IsoMmeError> {
        let code = &self.info.code;
        if code.physical_dimension() != "AC" || code.direction() != direction {
            return Err(IsoMmeError::Format {
                file: self.info.file.clone(),
                line: 1,
                problem: format!("channel {code} is not an acceleration in direction {wanted}"),
            });
        }
        Ok(&self.values)
    }
}

impl Test {
    /// Opens the test at `path`: a folder holding one `.mme` file (at its top or in one
    /// subfolder), the `.mme` file itself, or a `.zip` of the folder (stored or deflated
    /// members; the members may sit in one top folder). Reads the `.mme` and the `.chn`.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, IsoMmeError> {
        let path = path.as_ref();
        let is_zip = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("zip"));
        if is_zip {
            return Self::open_zip(path);
        }
        let mme = if path.is_dir() {
            find_mme_in_folder(path)?
        } else {
            path.to_path_buf()
        };
        let name = stem(&mme.to_string_lossy());
        let folder = mme.parent().unwrap_or(Path::new("")).to_path_buf();
        let mme_text = read_disk(&mme)?;
        let source = Source::Folder(folder.clone());
        Self::from_parts(name, source, folder.display().to_string(), &mme, &mme_text)
    }

    fn open_zip(path: &Path) -> Result<Self, IsoMmeError> {
        let place = path.display().to_string();
        let bytes = input_file::read_bytes(path).map_err(|source| IsoMmeError::Io {
            file: place.clone(),
            source,
        })?;
        let zip_error = |problem: String| IsoMmeError::Zip {
            file: place.clone(),
            problem,
        };
        let mut archive = zip::ZipArchive::new(Cursor::new(bytes))
            .map_err(|e| zip_error(format!("not a readable zip archive: {e}")))?;
        let mut members = HashMap::new();
        let mut total = 0u64;
        for i in 0..archive.len() {
            let mut member = archive
                .by_index(i)
                .map_err(|e| zip_error(format!("member {i}: {e}")))?;
            if member.is_dir() {
                continue;
            }
            let name = member
                .name()
                .map_err(|e| zip_error(format!("member {i}: {e}")))?
                .replace('\\', "/");
            // The sizes in the archive may lie: read at most what is left of the limit.
            let left = MAX_INPUT_BYTES - total;
            let mut data = Vec::new();
            (&mut member)
                .take(left + 1)
                .read_to_end(&mut data)
                .map_err(|e| zip_error(format!("{name}: cannot extract: {e}")))?;
            total += data.len() as u64;
            if total > MAX_INPUT_BYTES {
                return Err(zip_error(format!(
                    "more than {} MiB extracted, the limit for an input: refused",
                    MAX_INPUT_BYTES >> 20
                )));
            }
            members.insert(name.to_lowercase(), (name, data));
        }
        let mut mmes: Vec<&String> = members
            .values()
            .map(|(name, _)| name)
            .filter(|n| n.to_lowercase().ends_with(".mme"))
            .collect();
        mmes.sort();
        let mme = match mmes.as_slice() {
            [one] => (*one).clone(),
            [] => {
                return Err(IsoMmeError::Layout {
                    place,
                    problem: "no .mme file in the archive: not an ISO-MME test".into(),
                })
            }
            many => {
                return Err(IsoMmeError::Layout {
                    place,
                    problem: format!(
                        "{} .mme files in the archive ({}): one test per archive",
                        many.len(),
                        many.iter()
                            .map(|s| s.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                })
            }
        };
        let root = match mme.rfind('/') {
            Some(i) => mme[..=i].to_string(),
            None => String::new(),
        };
        let source = Source::Zip {
            path: path.to_path_buf(),
            members,
            root,
        };
        let mme_text = source.read(&mme)?;
        Self::from_parts(stem(&mme), source, place, Path::new(&mme), &mme_text)
    }

    fn from_parts(
        name: String,
        source: Source,
        place: String,
        mme: &Path,
        mme_text: &str,
    ) -> Result<Self, IsoMmeError> {
        let mme_file = source.label(&mme.to_string_lossy());
        let header = key_values(mme_text, &mme_file)?;
        let chn = source.channel_member(&format!("{name}.chn"));
        let listing = match source.find(&chn) {
            // A test without channels (only photos or movies) has no .chn.
            None => Vec::new(),
            Some(chn) => {
                let text = source.read(&chn)?;
                parse_listing(&text, &source.label(&chn), &name, &source)?
            }
        };
        Ok(Self {
            name,
            source,
            place,
            header,
            listing,
        })
    }

    /// The test's name: the `.mme` file's stem, which names its channel files.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The value of the `.mme` field `key` (e.g. `Data format edition number`,
    /// `Laboratory name`), trimmed; the first if it repeats.
    pub fn field(&self, key: &str) -> Option<&str> {
        self.header
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The channel codes in the order of the `.chn`.
    pub fn codes(&self) -> Vec<&ChannelCode> {
        self.listing.iter().map(|(code, _)| code).collect()
    }

    /// The header of every channel (each channel file's header read, not its samples).
    pub fn channels(&self) -> Result<Vec<ChannelInfo>, IsoMmeError> {
        self.listing
            .iter()
            .map(|(code, member)| {
                let text = self.source.read(member)?;
                Ok(parse_channel_header(&text, &self.source.label(member), code)?.0)
            })
            .collect()
    }

    /// The one channel whose code matches `pattern` (a code in full, `?` for any one
    /// character), read and converted to SI. Fails listing the test's codes if none matches,
    /// the matches if several do.
    pub fn channel(&self, pattern: &str) -> Result<Channel, IsoMmeError> {
        let parsed = CodePattern::parse(pattern)?;
        let matches: Vec<&(ChannelCode, String)> = self
            .listing
            .iter()
            .filter(|(code, _)| code.matches(&parsed))
            .collect();
        let [(code, member)] = matches.as_slice() else {
            return Err(IsoMmeError::Channel {
                test: self.place.clone(),
                pattern: parsed.to_string(),
                matches: matches.iter().map(|(c, _)| c.to_string()).collect(),
                codes: self.listing.iter().map(|(c, _)| c.to_string()).collect(),
            });
        };
        let text = self.source.read(member)?;
        read_channel(&text, &self.source.label(member), code)
    }
}

impl Source {
    /// The member or path of the channel file `file` (a plain name) in `Channel/`.
    fn channel_member(&self, file: &str) -> String {
        match self {
            Source::Folder(folder) => folder.join("Channel").join(file).display().to_string(),
            Source::Zip { root, .. } => format!("{root}Channel/{file}"),
        }
    }

    /// The name under which `member` exists, matched case-insensitively (ISO-MME tests come
    /// from systems that write `.CHN`, `.chn`, `CHANNEL` or `Channel`).
    fn find(&self, member: &str) -> Option<String> {
        match self {
            Source::Zip { members, .. } => members
                .get(&member.to_lowercase())
                .map(|(name, _)| name.clone()),
            Source::Folder(_) => {
                let path = Path::new(member);
                if path.is_file() {
                    return Some(member.to_string());
                }
                let (parent, file) = (path.parent()?, path.file_name()?.to_str()?);
                let dir = find_entry(parent.parent()?, parent.file_name()?.to_str()?)?;
                let found = find_entry(&dir, file)?;
                Some(found.display().to_string())
            }
        }
    }

    /// The text of `member` (a name [`Source::find`] gave or one to look up).
    fn read(&self, member: &str) -> Result<String, IsoMmeError> {
        let label = self.label(member);
        let Some(found) = self.find(member) else {
            return Err(IsoMmeError::Io {
                file: label,
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            });
        };
        match self {
            Source::Folder(_) => read_disk(Path::new(&found)),
            Source::Zip { members, .. } => {
                let (_, bytes) = &members[&found.to_lowercase()];
                String::from_utf8(bytes.clone()).map_err(|e| {
                    let line = 1 + bytes[..e.utf8_error().valid_up_to()]
                        .iter()
                        .filter(|&&b| b == b'\n')
                        .count();
                    IsoMmeError::Format {
                        file: label,
                        line,
                        problem: "not valid UTF-8".into(),
                    }
                })
            }
        }
    }

    /// How messages name `member`.
    fn label(&self, member: &str) -> String {
        match self {
            Source::Folder(_) => member.to_string(),
            Source::Zip { path, .. } => format!("{}:{member}", path.display()),
        }
    }
}

/// The entry of `dir` named `name` case-insensitively.
fn find_entry(dir: &Path, name: &str) -> Option<PathBuf> {
    let exact = dir.join(name);
    if exact.exists() {
        return Some(exact);
    }
    std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .find(|e| e.file_name().to_string_lossy().eq_ignore_ascii_case(name))
        .map(|e| e.path())
}

/// The one `.mme` file of `folder`, at its top or else in its subfolders (one level).
fn find_mme_in_folder(folder: &Path) -> Result<PathBuf, IsoMmeError> {
    let mmes = |dir: &Path| -> Vec<PathBuf> {
        let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.is_file() && p.extension().is_some_and(|e| e.eq_ignore_ascii_case("mme")))
            .collect();
        found.sort();
        found
    };
    let mut found = mmes(folder);
    if found.is_empty() {
        let mut subdirs: Vec<PathBuf> = std::fs::read_dir(folder)
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect();
        subdirs.sort();
        found = subdirs.iter().flat_map(|d| mmes(d)).collect();
    }
    let place = folder.display().to_string();
    match found.len() {
        1 => Ok(found.remove(0)),
        0 => Err(IsoMmeError::Layout {
            place,
            problem: "no .mme file in the folder: not an ISO-MME test".into(),
        }),
        n => Err(IsoMmeError::Layout {
            place,
            problem: format!("{n} .mme files in the folder: give the test's .mme file"),
        }),
    }
}

fn read_disk(path: &Path) -> Result<String, IsoMmeError> {
    input_file::read_text(path).map_err(|source| IsoMmeError::Io {
        file: path.display().to_string(),
        source,
    })
}

/// The stem of a file name or member path (after the last `/`, before the last `.`).
fn stem(name: &str) -> String {
    let file = Path::new(name)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    match file.rfind('.') {
        Some(i) => file[..i].to_string(),
        None => file,
    }
}

/// `key:value` split at the first colon, both trimmed, if `line` is one (a key that is not
/// empty).
fn key_value(line: &str) -> Option<(&str, &str)> {
    let (key, value) = line.split_once(':')?;
    let key = key.trim();
    (!key.is_empty()).then_some((key, value.trim()))
}

/// Every non-blank line of a `.mme` or `.chn` file as `key:value`; any other line is refused.
fn key_values(text: &str, file: &str) -> Result<Vec<(String, String)>, IsoMmeError> {
    occupant_runtime::csv_io::content_lines(text)
        .map(|(line, content)| {
            key_value(content)
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .ok_or_else(|| IsoMmeError::Format {
                    file: file.to_string(),
                    line,
                    problem: format!("`{}` is not a `name:value` line", content.trim()),
                })
        })
        .collect()
}

/// The channels of a `.chn`: its `Name of channel NNN: CODE[ / name]` lines, each the channel
/// file `<test>.NNN`; `Number of channels` must count them.
fn parse_listing(
    text: &str,
    file: &str,
    test: &str,
    source: &Source,
) -> Result<Vec<(ChannelCode, String)>, IsoMmeError> {
    let error = |line: usize, problem: String| IsoMmeError::Format {
        file: file.to_string(),
        line,
        problem,
    };
    let mut listing = Vec::new();
    let mut declared = None;
    let mut last_line = 0;
    for (line, content) in occupant_runtime::csv_io::content_lines(text) {
        last_line = line;
        let (key, value) = key_value(content)
            .ok_or_else(|| error(line, format!("`{}` is not a `name:value` line", content)))?;
        if key == "Number of channels" {
            let n: usize = value
                .parse()
                .map_err(|_| error(line, format!("`{value}` is not a number of channels")))?;
            declared = Some((line, n));
        } else if let Some(number) = key.strip_prefix("Name of channel ") {
            let number = number.trim();
            if number.is_empty() || !number.bytes().all(|b| b.is_ascii_digit()) {
                return Err(error(line, format!("`{number}` is not a channel number")));
            }
            let code_text = value
                .split(['/', ' ', '\t'])
                .next()
                .unwrap_or_default()
                .trim();
            let code = ChannelCode::parse(code_text).map_err(|e| error(line, e.to_string()))?;
            listing.push((code, source.channel_member(&format!("{test}.{number}"))));
        }
    }
    if let Some((line, n)) = declared {
        if n != listing.len() {
            return Err(error(
                line,
                format!(
                    "`Number of channels` is {n} but {} channels are listed",
                    listing.len()
                ),
            ));
        }
    } else if !listing.is_empty() {
        return Err(error(last_line + 1, "no `Number of channels` line".into()));
    }
    Ok(listing)
}

/// A channel file's header (the `key:value` lines before the first sample) as a
/// [`ChannelInfo`], with the 0-based index of the first sample line and the unit's factor to
/// SI; `listed` is the code the `.chn` gives for the file, which its `Channel code` must be.
fn parse_channel_header(
    text: &str,
    file: &str,
    listed: &ChannelCode,
) -> Result<(ChannelInfo, usize, f64), IsoMmeError> {
    let error = |line: usize, problem: String| IsoMmeError::Format {
        file: file.to_string(),
        line,
        problem,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut fields: HashMap<&str, (usize, &str)> = HashMap::new();
    let mut data_start = text.lines().count();
    for (i, content) in text.lines().enumerate() {
        if content.trim().is_empty() {
            continue;
        }
        match key_value(content) {
            Some((key, value)) => {
                fields.entry(key).or_insert((i + 1, value));
            }
            None => {
                data_start = i;
                break;
            }
        }
    }
    let end = data_start + 1;
    let field = |key: &str| -> Result<(usize, &str), IsoMmeError> {
        fields
            .get(key)
            .copied()
            .filter(|(_, v)| !v.is_empty() && !v.eq_ignore_ascii_case("NOVALUE"))
            .ok_or_else(|| error(end, format!("no `{key}` in the channel header")))
    };
    let number = |key: &str| -> Result<(usize, f64), IsoMmeError> {
        let (line, value) = field(key)?;
        value
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .map(|v| (line, v))
            .ok_or_else(|| error(line, format!("`{key}` `{value}` is not a finite number")))
    };
    let (line, code_text) = field("Channel code")?;
    let code = ChannelCode::parse(code_text).map_err(|e| error(line, e.to_string()))?;
    if &code != listed {
        return Err(error(
            line,
            format!("channel code {code}, but the .chn lists this file as {listed}"),
        ));
    }
    if let Some(&(line, reference)) = fields.get("Reference channel") {
        if reference.eq_ignore_ascii_case("explicit") {
            return Err(error(
                line,
                "an explicit time channel (`Reference channel: explicit`) is not supported: \
                 only sampled channels (implicit)"
                    .into(),
            ));
        }
    }
    let (unit_line, unit) = field("Unit")?;
    let Some(quantity) = Quantity::of_dimension(code.physical_dimension()) else {
        return Err(error(
            line,
            format!(
                "physical dimension {} of {code} is not one the reader converts (AC, DS, DC, \
                 DV, FO, VE, VA, VD, TI)",
                code.physical_dimension()
            ),
        ));
    };
    let factor = quantity.si_factor(unit).ok_or_else(|| {
        error(
            unit_line,
            format!(
                "unknown unit `{unit}` for physical dimension {} (SI: {})",
                code.physical_dimension(),
                quantity.si_unit()
            ),
        )
    })?;
    let (_, t0) = number("Time of first sample")?;
    let (dt_line, dt) = number("Sampling interval")?;
    if dt <= 0.0 {
        return Err(error(
            dt_line,
            format!("`Sampling interval` {dt} s is not positive"),
        ));
    }
    let (n_line, n) = number("Number of samples")?;
    if n < 1.0 || n.fract() != 0.0 {
        return Err(error(
            n_line,
            format!("`Number of samples` {n} is not a positive whole number"),
        ));
    }
    let name = fields
        .get("Name of the channel")
        .map(|(_, v)| *v)
        .filter(|v| !v.eq_ignore_ascii_case("NOVALUE"))
        .unwrap_or_default();
    let info = ChannelInfo {
        code,
        name: name.to_string(),
        unit: unit.to_string(),
        t0,
        dt,
        samples: n as usize,
        file: file.to_string(),
    };
    Ok((info, data_start, factor))
}

/// A channel file read whole: its header, then exactly `Number of samples` lines of one
/// finite number each (blank lines skipped).
fn read_channel(text: &str, file: &str, listed: &ChannelCode) -> Result<Channel, IsoMmeError> {
    let (info, data_start, factor) = parse_channel_header(text, file, listed)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut values = Vec::with_capacity(info.samples);
    let mut last_line = data_start;
    for (i, content) in text.lines().enumerate().skip(data_start) {
        let content = content.trim();
        last_line = i + 1;
        if content.is_empty() {
            continue;
        }
        let value = content
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| IsoMmeError::Format {
                file: file.to_string(),
                line: i + 1,
                problem: format!("`{content}` is not a finite number (one sample per line)"),
            })?;
        values.push(value * factor);
    }
    if values.len() != info.samples {
        return Err(IsoMmeError::Format {
            file: file.to_string(),
            line: last_line + 1,
            problem: format!(
                "{} samples, but `Number of samples` is {}",
                values.len(),
                info.samples
            ),
        });
    }
    let times = (0..info.samples)
        .map(|k| info.t0 + k as f64 * info.dt)
        .collect();
    Ok(Channel {
        info,
        times,
        values,
    })
}
