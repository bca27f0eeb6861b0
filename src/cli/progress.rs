//! Progress on stderr: a bar on a terminal (indicatif), and a plain line
//! every few seconds when stderr is not a terminal (batch logs, Slurm).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A progress bar on stderr (hidden when quiet or not a terminal).
pub fn bar(len: u64, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template("{bar:40} {percent:>3}% elapsed {elapsed} left {eta} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    pb
}

/// `mii run`'s progress (a fraction) on a bar.
pub struct BarProgress(pub ProgressBar);

impl crate::run::Progress for BarProgress {
    fn update(&self, fraction: f64) {
        self.0.set_position((fraction * 1000.0).round() as u64);
    }
}

/// Plain progress lines for logs: `done/total conditions, rate, ETA`, at
/// most one every `every`.
pub struct LogLines {
    total: usize,
    every: Duration,
    started: Instant,
    last: Mutex<Instant>,
    enabled: bool,
}

impl LogLines {
    /// Lines about `total` items, when `enabled`.
    pub fn new(total: usize, every: Duration, enabled: bool) -> Self {
        let now = Instant::now();
        Self {
            total,
            every,
            started: now,
            last: Mutex::new(now),
            enabled,
        }
    }

    /// `done` items are finished: print a line when one is due.
    pub fn update(&self, done: usize) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        let mut last = self
            .last
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if now.duration_since(*last) < self.every && done < self.total {
            return;
        }
        *last = now;
        let elapsed = now.duration_since(self.started).as_secs_f64();
        let rate = done as f64 / elapsed.max(1e-9);
        let eta = (self.total.saturating_sub(done)) as f64 / rate.max(1e-9);
        eprintln!(
            "progress: {done}/{} conditions ({:.1}%), {rate:.1}/s, elapsed {elapsed:.0} s, ETA {eta:.0} s",
            self.total,
            100.0 * done as f64 / self.total.max(1) as f64
        );
    }
}

/// Progress of a sweep or merge over `total` conditions: the bar on a
/// terminal, plain lines every 5 s otherwise, neither when quiet.
/// [`ConditionProgress::add`] is what the engine calls as conditions finish
/// (from any thread).
pub struct ConditionProgress {
    bar: ProgressBar,
    lines: LogLines,
    done: std::sync::atomic::AtomicUsize,
}

impl ConditionProgress {
    /// For `total` conditions.
    pub fn new(total: usize, quiet: bool) -> Self {
        Self {
            bar: bar(total as u64, quiet),
            lines: LogLines::new(
                total,
                Duration::from_secs(5),
                !quiet && !std::io::stderr().is_terminal(),
            ),
            done: std::sync::atomic::AtomicUsize::new(0),
        }
    }

    /// `n` more conditions are finished.
    pub fn add(&self, n: usize) {
        let d = self.done.fetch_add(n, std::sync::atomic::Ordering::Relaxed) + n;
        self.bar.inc(n as u64);
        self.lines.update(d);
    }

    /// Clear the bar (the outcome is printed next).
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
