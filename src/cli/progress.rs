//! A one-line progress bar on stderr for the long simulations of `circle`
//! and `simulate`.

use std::io::{IsTerminal, Write as _};
use std::time::{Duration, Instant};

/// A one-line progress indicator on stderr, shown only when stderr is a
/// terminal and the work takes long enough to be worth it.
pub struct Progress {
    label: &'static str,
    total: usize,
    enabled: bool,
    started: Instant,
    last: Instant,
    shown: bool,
}

impl Progress {
    /// Progress over `total` units of work.
    pub fn new(label: &'static str, total: usize) -> Self {
        let now = Instant::now();
        Self {
            label,
            total: total.max(1),
            enabled: std::io::stderr().is_terminal(),
            started: now,
            last: now,
            shown: false,
        }
    }

    /// `done` units finished.
    pub fn update(&mut self, done: usize) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        // Nothing for short runs; then at most 10 redraws a second.
        if now - self.started < Duration::from_millis(300)
            || now - self.last < Duration::from_millis(100)
        {
            return;
        }
        self.last = now;
        self.shown = true;
        let pct = 100.0 * done as f64 / self.total as f64;
        let width = 30;
        let filled = ((pct / 100.0) * width as f64) as usize;
        let bar: String = "#".repeat(filled.min(width)) + &"-".repeat(width - filled.min(width));
        let mut err = std::io::stderr();
        let _ = write!(err, "\r{:<14} [{bar}] {pct:5.1} %", self.label);
        let _ = err.flush();
    }

    /// Clears the line.
    pub fn finish(&mut self) {
        if self.shown {
            let mut err = std::io::stderr();
            let _ = write!(err, "\r{:60}\r", "");
            let _ = err.flush();
            self.shown = false;
        }
    }
}
