//! Progress of a long run on stderr: a bar on a terminal, a plain line every
//! few seconds elsewhere (a pipe, a file, CI), nothing with `--quiet`.

use std::io::IsTerminal as _;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long a run goes before its progress appears.
const SHOW_AFTER: Duration = Duration::from_secs(1);

/// How often a plain progress line is printed when stderr is not a
/// terminal.
const LINE_EVERY: Duration = Duration::from_secs(5);

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Display {
    /// A bar, on a terminal.
    Bar,
    /// A plain line every [`LINE_EVERY`], elsewhere.
    Lines,
    /// Nothing (`--quiet`).
    Quiet,
}

/// Progress of a run over a known number of items.
///
/// Shown only once the run has lasted [`SHOW_AFTER`], so short runs stay
/// clean: on a terminal as a bar, elsewhere as a line such as
/// `ranking: 12000/64000 (18.8 %), 2400/s, about 21 s left`, then again
/// every [`LINE_EVERY`].
#[derive(Debug)]
pub struct Progress {
    bar: ProgressBar,
    what: String,
    total: u64,
    started: Instant,
    display: Display,
    shown: bool,
    last_line: Instant,
}

impl Progress {
    /// Progress over `total` items labelled `what`; nothing is shown when
    /// `quiet`.
    pub fn new(total: u64, what: &str, quiet: bool) -> Self {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{msg} {wide_bar} {human_pos}/{human_len} (eta {eta})")
        {
            bar.set_style(style);
        }
        bar.set_message(what.to_owned());
        let display = match (quiet, std::io::stderr().is_terminal()) {
            (true, _) => Display::Quiet,
            (false, true) => Display::Bar,
            (false, false) => Display::Lines,
        };
        let started = Instant::now();
        Self {
            bar,
            what: what.to_owned(),
            total,
            started,
            display,
            shown: false,
            last_line: started,
        }
    }

    /// Records that `done` items are finished.
    pub fn set(&mut self, done: u64) {
        match self.display {
            Display::Quiet => {}
            Display::Bar => {
                if !self.shown && self.started.elapsed() >= SHOW_AFTER {
                    self.bar.set_draw_target(ProgressDrawTarget::stderr());
                    self.shown = true;
                }
                self.bar.set_position(done);
            }
            Display::Lines => {
                if let Some(line) = self.line_due(done, Instant::now()) {
                    eprintln!("{line}");
                }
            }
        }
    }

    /// The plain progress line after `done` items at `now`, when one is due:
    /// the first after [`SHOW_AFTER`], then one every [`LINE_EVERY`].
    fn line_due(&mut self, done: u64, now: Instant) -> Option<String> {
        let due = if self.shown {
            now.duration_since(self.last_line) >= LINE_EVERY
        } else {
            now.duration_since(self.started) >= SHOW_AFTER
        };
        if !due {
            return None;
        }
        self.shown = true;
        self.last_line = now;
        Some(self.line(done, now))
    }

    /// The plain progress line after `done` items at `now`.
    fn line(&self, done: u64, now: Instant) -> String {
        let seconds = now.duration_since(self.started).as_secs_f64();
        let rate = done as f64 / seconds;
        let percent = 100.0 * done as f64 / self.total.max(1) as f64;
        let left = if rate > 0.0 {
            format!(
                ", about {:.0} s left",
                self.total.saturating_sub(done) as f64 / rate
            )
        } else {
            String::new()
        };
        format!(
            "{}: {done}/{} ({percent:.1} %), {rate:.0}/s{left}",
            self.what, self.total
        )
    }

    /// Removes the bar from the terminal.
    pub fn finish(self) {
        self.bar.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_come_after_a_second_then_every_five_seconds() {
        let mut progress = Progress::new(1000, "tracking", false);
        progress.display = Display::Lines;
        let start = progress.started;
        let at = |seconds: f64| start + Duration::from_secs_f64(seconds);
        assert_eq!(progress.line_due(10, at(0.5)), None);
        assert_eq!(
            progress.line_due(250, at(1.25)).as_deref(),
            Some("tracking: 250/1000 (25.0 %), 200/s, about 4 s left")
        );
        assert_eq!(progress.line_due(400, at(3.0)), None);
        assert_eq!(progress.line_due(600, at(6.0)), None);
        assert!(progress.line_due(700, at(6.25)).is_some());
    }
}
