//! Standard output and standard error that never panic. A command's summary goes to stdout,
//! whose reader may have gone (`occupant crash | head`: a broken pipe, which ends the printing
//! quietly, the reader having what it wanted) or whose device may fail (`> /dev/full`: an
//! error); the progress and `wrote` lines go to stderr, where a failure has nowhere to be
//! reported and is ignored.

use std::fmt::Display;
use std::io::Write;

/// Writes `text` to standard output: a closed pipe is not an error, any other failure is.
pub fn print(text: impl Display) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    match write!(out, "{text}").and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("cannot write to standard output: {e}"))
        }
        _ => Ok(()),
    }
}

/// Writes `text` and a newline to standard error, ignoring failures.
pub fn note(text: impl Display) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}
