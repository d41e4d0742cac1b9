//! The stopping rules of the time loop, each a separate type: divergence, the steady test and
//! cancellation; [`StopReason`] says which ended a run.

use crate::run::observers::EnergyBooks;
use std::sync::atomic::{AtomicBool, Ordering};

/// Why a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum StopReason {
    /// It reached `time.duration_s`.
    Duration,
    /// It became steady with `time.stop_when_steady`.
    Steady,
    /// It diverged: the cause.
    Diverged(String),
    /// It was cancelled: when.
    Cancelled(String),
}

/// Divergence: a displacement that is not finite, or an amplitude past the bound.
#[derive(Clone, Copy, Debug)]
pub struct Divergence {
    /// The bound, m.
    pub bound_m: f64,
    /// The same in diameters (for the message).
    pub bound_diameters: f64,
}

impl Divergence {
    /// The cause, if `peak_m` (the envelope's running peak, NaN for non-finite) diverged.
    pub fn check(&self, peak_m: f64, t_s: f64, step: u64) -> Option<String> {
        if !peak_m.is_finite() {
            return Some(format!(
                "non-finite displacement at t = {t_s:.4} s (step {step})"
            ));
        }
        (peak_m > self.bound_m).then(|| {
            format!(
                "amplitude {peak_m:.4e} m passed the bound {} D = {:.4e} m at t = {t_s:.4} s",
                self.bound_diameters, self.bound_m
            )
        })
    }
}

/// The steady test: the span-max band amplitude within 1 % over three consecutive windows and
/// the wind input within 2 % of the dissipation over the last (docs/physics.md §2).
#[derive(Clone, Copy, Debug, Default)]
pub struct SteadyDetector {
    /// The last three window amplitudes, newest last; `count` of them are filled.
    last: [f64; 3],
    count: usize,
    /// The time the current steady stretch began, s.
    pub since_s: Option<f64>,
}

impl SteadyDetector {
    /// Takes a closed window's amplitude and books at time `t_s`; returns whether steady now.
    pub fn close_window(&mut self, amplitude_m: f64, books: &EnergyBooks, t_s: f64) -> bool {
        self.last = [self.last[1], self.last[2], amplitude_m];
        self.count = (self.count + 1).min(3);
        let within = |a: f64, b: f64| (a - b).abs() <= 0.01 * a.max(b);
        let steady = self.count >= 3
            && within(self.last[2], self.last[1])
            && within(self.last[1], self.last[0])
            && books.balanced();
        if steady {
            self.since_s.get_or_insert(t_s);
        } else {
            self.since_s = None;
        }
        steady
    }
}

/// Cancellation from outside (Ctrl-C in a sweep), checked once per window.
#[derive(Clone, Copy, Default)]
pub struct Cancel<'a>(pub Option<&'a AtomicBool>);

impl Cancel<'_> {
    /// Whether the flag is set.
    pub fn requested(&self) -> bool {
        self.0.is_some_and(|f| f.load(Ordering::Relaxed))
    }
}
