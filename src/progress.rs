//! A progress line for the long commands (`fit`, `sensitivity`, `robustness`): what is done of
//! the expected total, a bar and the elapsed time, rewritten in place on stderr. Only when
//! stderr is a terminal: in a log or a pipe the commands stay quiet.

use std::io::{IsTerminal, Write};
use std::time::Instant;

/// Width of the bar, characters.
const BAR: usize = 24;

/// One command's progress line.
pub struct Progress {
    label: &'static str,
    shown: bool,
    start: Instant,
}

impl Progress {
    /// A line headed `label` (the command), shown when stderr is a terminal.
    pub fn new(label: &'static str) -> Self {
        Progress {
            label,
            shown: std::io::stderr().is_terminal(),
            start: Instant::now(),
        }
    }

    /// Shows `done` of `total` items (`what`, e.g. "scenarios"), with `detail` after them.
    pub fn show(&self, done: usize, total: usize, what: &str, detail: &str) {
        if !self.shown {
            return;
        }
        let line = line(
            self.label,
            done,
            total,
            what,
            detail,
            self.start.elapsed().as_secs_f64(),
        );
        let mut err = std::io::stderr().lock();
        // A progress line that cannot be written is not worth failing the analysis for.
        let _ = write!(err, "\r\x1b[2K{line}");
        let _ = err.flush();
    }

    /// Ends the line, so that what follows starts on a line of its own.
    pub fn finish(&self) {
        if self.shown {
            crate::console::note("");
        }
    }
}

/// The text of a progress line: `fit: [######----] 7/50 steps, 89 replays, 12 s`.
fn line(label: &str, done: usize, total: usize, what: &str, detail: &str, seconds: f64) -> String {
    let filled = (BAR * done.min(total)).checked_div(total).unwrap_or(0);
    let bar = format!("{}{}", "#".repeat(filled), "-".repeat(BAR - filled));
    let detail = if detail.is_empty() {
        String::new()
    } else {
        format!(", {detail}")
    };
    format!("{label}: [{bar}] {done}/{total} {what}{detail}, {seconds:.0} s")
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_bar_fills_in_proportion() {
        assert_eq!(
            super::line("robustness", 6, 24, "scenarios", "", 3.2),
            "robustness: [######------------------] 6/24 scenarios, 3 s"
        );
        assert_eq!(
            super::line("fit", 50, 50, "steps", "89 replays", 12.0),
            format!("fit: [{}] 50/50 steps, 89 replays, 12 s", "#".repeat(24))
        );
        assert!(super::line("x", 1, 0, "items", "", 0.0).contains("[------------------------] 1/0"));
    }
}
