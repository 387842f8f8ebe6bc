//! Input files read whole, the one place they are opened (pulse, signal, reference-response,
//! parameter and state files, the FMU's library): a path that is not a regular file (a
//! directory, a FIFO, a device) is refused before it is opened, since reading one could block
//! for ever or never end, and so is a file larger than [`MAX_INPUT_BYTES`].

use std::fs;
use std::io;
use std::path::Path;

/// The largest input file, in bytes: 256 MiB (a pulse file of the 1,000,000 samples a crash
/// takes is about 30 MB).
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// The bytes of the regular file `path` (a symbolic link to one is followed).
pub fn read_bytes(path: &Path) -> io::Result<Vec<u8>> {
    let meta = fs::metadata(path)?;
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a regular file (a directory, a FIFO or a device): refused",
        ));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "{} bytes, more than the limit of {} MiB for an input file",
                meta.len(),
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    fs::read(path)
}

/// The text of the regular file `path`, which must be UTF-8.
pub fn read_text(path: &Path) -> io::Result<String> {
    String::from_utf8(read_bytes(path)?).map_err(|e| {
        let line = 1 + e.as_bytes()[..e.utf8_error().valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("line {line}: not valid UTF-8"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_directory_is_refused_and_invalid_utf8_named_by_its_line() {
        let dir = std::env::temp_dir().join(format!("occupant-input-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let error = read_text(&dir).unwrap_err();
        assert!(error.to_string().contains("not a regular file"), "{error}");
        let file = dir.join("bad.csv");
        fs::write(&file, b"t [s]\n0\n\xff1\n").unwrap();
        let error = read_text(&file).unwrap_err();
        assert_eq!(error.to_string(), "line 3: not valid UTF-8");
        fs::write(&file, "t [s]\n0\n").unwrap();
        assert_eq!(read_text(&file).unwrap(), "t [s]\n0\n");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_refused_without_blocking() {
        let dir = std::env::temp_dir().join(format!("occupant-fifo-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("pulse.csv");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let error = read_text(&fifo).unwrap_err();
        assert!(error.to_string().contains("a FIFO"), "{error}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
