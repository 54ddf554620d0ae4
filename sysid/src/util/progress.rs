//! Training progress: the [`Progress`] trait every trainer reports to, [`Quiet`] (nowhere), and
//! [`TerminalProgress`], a one-line bar (epoch, error) redrawn on stderr at most ten times a
//! second, and nothing at all when stderr is not a terminal (CI logs, pipes).

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// Receives training progress (a terminal progress bar in the CLI, nothing in tests).
pub trait Progress {
    /// A training run of at most `total` epochs starts.
    fn start(&mut self, what: &str, total: usize);
    /// An epoch ended with this error.
    fn epoch(&mut self, epoch: usize, error: f64);
    /// The run ended.
    fn finish(&mut self);
}

/// Progress that goes nowhere.
#[derive(Debug, Default, Clone, Copy)]
pub struct Quiet;

impl Progress for Quiet {
    fn start(&mut self, _: &str, _: usize) {}
    fn epoch(&mut self, _: usize, _: f64) {}
    fn finish(&mut self) {}
}

/// Draws a progress bar on stderr when it is a terminal.
#[derive(Debug)]
pub struct TerminalProgress {
    enabled: bool,
    what: String,
    total: usize,
    last: Option<Instant>,
}

impl TerminalProgress {
    /// A bar that shows only when stderr is a terminal.
    pub fn auto() -> TerminalProgress {
        TerminalProgress {
            enabled: std::io::stderr().is_terminal(),
            what: String::new(),
            total: 0,
            last: None,
        }
    }

    /// The bar for `epoch` of `total`: `what [####......] epoch/total error e`.
    fn line(&self, epoch: usize, error: f64) -> String {
        let width = 30usize;
        let done = (epoch.min(self.total) * width)
            .checked_div(self.total)
            .unwrap_or(0);
        let bar: String = (0..width)
            .map(|i| if i < done { '#' } else { '.' })
            .collect();
        format!(
            "{:<12} [{bar}] {epoch:>5}/{:<5} error {error:.4e}",
            self.what, self.total
        )
    }

    fn draw(&self, epoch: usize, error: f64) {
        let mut err = std::io::stderr().lock();
        let _ = write!(err, "\r{}", self.line(epoch, error));
        let _ = err.flush();
    }
}

impl Progress for TerminalProgress {
    fn start(&mut self, what: &str, total: usize) {
        self.what = what.to_owned();
        self.total = total;
        self.last = None;
    }

    fn epoch(&mut self, epoch: usize, error: f64) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        if self
            .last
            .is_none_or(|t| now.duration_since(t) >= Duration::from_millis(100))
        {
            self.last = Some(now);
            self.draw(epoch, error);
        }
    }

    fn finish(&mut self) {
        if self.enabled && self.last.is_some() {
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r{:<80}\r", "");
            let _ = err.flush();
        }
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bar_fills_with_the_epochs_and_stays_quiet_off_a_terminal() {
        let mut p = TerminalProgress::auto();
        p.start("mlp", 200);
        assert_eq!(
            p.line(100, 0.0125),
            "mlp          [###############...............]   100/200   error 1.2500e-2"
        );
        assert!(
            p.line(500, 1.0)
                .contains("[##############################]")
        );
        // Test runs capture stderr: not a terminal, so nothing is drawn or remembered.
        if !std::io::stderr().is_terminal() {
            p.epoch(1, 1.0);
            assert!(p.last.is_none());
        }
        p.finish();
    }
}
