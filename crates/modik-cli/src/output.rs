//! Standard output: what a closed or full one does to a command.

use std::io::{self, ErrorKind, Write as _};
use std::path::Path;

use anyhow::Result;

use crate::atomic::AtomicFile;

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

/// Whether the program was started with standard output closed (`modik
/// rank >&-`). Rust's runtime opens `/dev/null` read–write on a closed
/// standard descriptor before `main`, so the writes would succeed and go
/// nowhere; a shell's `> /dev/null` opens it write-only. (Linux: read from
/// `/proc/self`; elsewhere, or if that cannot be read, not detected.
/// `1<> /dev/null` is taken for a closed standard output.)
pub fn stdout_was_closed() -> bool {
    /// `O_ACCMODE` and `O_RDWR` of Linux's `open(2)` flags.
    const ACCESS_MODE: u32 = 0o3;
    const READ_WRITE: u32 = 0o2;
    let is_null = std::fs::read_link("/proc/self/fd/1").is_ok_and(|p| p == Path::new("/dev/null"));
    let read_write = std::fs::read_to_string("/proc/self/fdinfo/1").is_ok_and(|info| {
        info.lines()
            .find_map(|line| line.strip_prefix("flags:"))
            .and_then(|flags| u32::from_str_radix(flags.trim(), 8).ok())
            .is_some_and(|flags| flags & ACCESS_MODE == READ_WRITE)
    });
    is_null && read_write
}

/// Writes `bytes` to standard output and flushes it.
///
/// # Errors
/// [`StdoutClosed`] when the reader has gone; any other failure as "cannot
/// write to standard output: …".
pub fn write_stdout(bytes: &[u8]) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .map_err(stdout_error)
}

/// A failed write to standard output: [`StdoutClosed`] when the reader has
/// gone, any other failure (a full disk behind `> file`) as "cannot write to
/// standard output: …".
fn stdout_error(error: io::Error) -> anyhow::Error {
    if error.kind() == ErrorKind::BrokenPipe {
        StdoutClosed.into()
    } else {
        anyhow::Error::new(error).context("cannot write to standard output")
    }
}

/// Where a streamed result goes: a file written atomically, or standard
/// output.
#[derive(Debug)]
pub enum Sink {
    /// `-o FILE`.
    File(AtomicFile),
    /// Standard output, buffered.
    Stdout(io::BufWriter<io::Stdout>),
}

impl Sink {
    /// The file, or standard output when `None`.
    ///
    /// # Errors
    /// As [`AtomicFile::create`].
    pub fn open(file: Option<&Path>) -> Result<Self> {
        Ok(match file {
            Some(file) => Self::File(AtomicFile::create(file)?),
            None => Self::Stdout(io::BufWriter::new(io::stdout())),
        })
    }

    /// Ends the output: commits the file, or flushes standard output.
    ///
    /// # Errors
    /// As [`AtomicFile::commit`], or a failed write to standard output
    /// ([`StdoutClosed`] when its reader has gone).
    pub fn finish(self) -> Result<()> {
        match self {
            Self::File(file) => file.commit(),
            Self::Stdout(mut out) => out.flush().map_err(stdout_error),
        }
    }

    /// A failed write to this output, as [`Sink::finish`] reports it.
    pub fn error(&self, error: io::Error) -> anyhow::Error {
        match self {
            Self::File(file) => {
                anyhow::Error::new(error).context(format!("cannot write {}", file.path().display()))
            }
            Self::Stdout(_) => stdout_error(error),
        }
    }
}

impl io::Write for Sink {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        match self {
            Self::File(file) => file.write(bytes),
            Self::Stdout(out) => out.write(bytes),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self {
            Self::File(file) => file.flush(),
            Self::Stdout(out) => out.flush(),
        }
    }
}
