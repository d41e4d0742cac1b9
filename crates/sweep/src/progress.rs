//! Progress on stderr: an indicatif bar on a terminal; a plain line every 10 s otherwise (a
//! batch job's log should not fill with bar redraws).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// How often the plain progress line is printed.
pub const LINE_EVERY: Duration = Duration::from_secs(10);

/// Runs done out of a total, with failures, rate and ETA.
pub struct Progress {
    bar: Option<ProgressBar>,
    label: String,
    total: u64,
    done: u64,
    failed: u64,
    start: Instant,
    last_line: Instant,
}

impl Progress {
    /// A progress display for `total` runs; `label` names the sweep (and shard).
    pub fn new(total: usize, label: &str) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(total as u64);
            let style = ProgressStyle::with_template("{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, {per_sec}, ETA {eta} {msg}").unwrap_or_else(|_| ProgressStyle::default_bar());
            b.set_style(style);
            b.set_prefix(label.to_string());
            b.set_message("0 failed");
            b.enable_steady_tick(Duration::from_millis(250));
            b
        });
        let now = Instant::now();
        Progress {
            bar,
            label: label.into(),
            total: total as u64,
            done: 0,
            failed: 0,
            start: now,
            last_line: now,
        }
    }

    /// Counts one finished run.
    pub fn inc(&mut self, failed: bool) {
        self.done += 1;
        self.failed += failed as u64;
        if let Some(b) = &self.bar {
            b.inc(1);
            if failed {
                b.set_message(format!("{} failed", self.failed));
            }
        }
    }

    /// When the plain line is next due (far away with a bar).
    pub fn next_due(&self) -> Instant {
        if self.bar.is_some() {
            Instant::now() + Duration::from_secs(3600)
        } else {
            self.last_line + LINE_EVERY
        }
    }

    /// Prints the plain line if it is due.
    pub fn maybe_print(&mut self) {
        if self.bar.is_none() && self.last_line.elapsed() >= LINE_EVERY {
            self.print_line();
        }
    }

    fn print_line(&mut self) {
        self.last_line = Instant::now();
        let t = self.start.elapsed().as_secs_f64();
        let rate = if t > 0.0 { self.done as f64 / t } else { 0.0 };
        let eta = if rate > 0.0 {
            format!(
                "{:.0} s",
                (self.total - self.done.min(self.total)) as f64 / rate
            )
        } else {
            "-".into()
        };
        eprintln!(
            "{}: {}/{} runs, {rate:.2} runs/s, ETA {eta}, {} failed",
            self.label, self.done, self.total, self.failed
        );
    }

    /// Ends the display (the bar is cleared; the plain form prints a last line).
    pub fn finish(&mut self) {
        match &self.bar {
            Some(b) => b.finish_and_clear(),
            None => {
                if self.done > 0 {
                    self.print_line()
                }
            }
        }
    }
}
