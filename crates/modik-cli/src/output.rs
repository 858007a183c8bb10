//! Standard output: what a closed or full one does to a command.

use std::io::{ErrorKind, Write as _};

use anyhow::Result;

/// Standard output was closed by its reader (`modik rank | head -c 10`):
/// the command ends quietly with [`CLOSED_STATUS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StdoutClosed;

impl std::fmt::Display for StdoutClosed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("standard output was closed by its reader")
    }
}

impl std::error::Error for StdoutClosed {}

/// The exit status of a program ended by `SIGPIPE` (128 + 13), which a
/// shell reports for `yes | head`.
pub const CLOSED_STATUS: u8 = 141;

/// `text` with its control characters escaped (`\u{1b}` for ESC, `\u{7}`
/// for BEL, `\n` …), so that names from a user's files cannot move the
/// cursor or ring the terminal's bell.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().collect()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// Writes `bytes` to standard output and flushes it.
///
/// # Errors
/// [`StdoutClosed`] when the reader has gone; any other failure (a full
/// disk behind `> file`) as "cannot write to standard output: …".
pub fn write_stdout(bytes: &[u8]) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(error) if error.kind() == ErrorKind::BrokenPipe => Err(StdoutClosed.into()),
        Err(error) => Err(anyhow::Error::new(error).context("cannot write to standard output")),
    }
}
