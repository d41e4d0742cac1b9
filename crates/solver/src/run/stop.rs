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

#[cfg(test)]
mod tests {
    use super::*;

    fn books(wind_w: f64, dissipated_w: f64) -> EnergyBooks {
        EnergyBooks {
            wind_w,
            dissipated_w,
            damper_w: 0.0,
        }
    }

    #[test]
    fn steady_needs_three_windows_within_one_percent_and_balanced_books() {
        let mut s = SteadyDetector::default();
        let ok = books(1.0, 1.01);
        assert!(!s.close_window(1.000, &ok, 1.0));
        assert!(!s.close_window(1.005, &ok, 2.0));
        assert!(s.close_window(1.009, &ok, 3.0), "three windows within 1 %");
        assert_eq!(s.since_s, Some(3.0));
        assert!(s.close_window(1.010, &ok, 4.0));
        assert_eq!(s.since_s, Some(3.0), "the stretch keeps its start");
        // Books 3 % apart: not steady, and the stretch restarts.
        assert!(!s.close_window(1.010, &books(1.0, 1.03), 5.0));
        assert_eq!(s.since_s, None);
        // A 2 % jump between windows breaks it too.
        let mut s = SteadyDetector::default();
        for (k, a) in [1.0, 1.0, 1.02].iter().enumerate() {
            assert!(!s.close_window(*a, &ok, k as f64));
        }
    }

    #[test]
    fn divergence_is_a_non_finite_peak_or_one_past_the_bound() {
        let d = Divergence {
            bound_m: 0.25,
            bound_diameters: 10.0,
        };
        assert_eq!(d.check(0.2, 1.0, 10), None);
        assert!(d
            .check(0.3, 1.0, 10)
            .unwrap()
            .contains("passed the bound 10 D"));
        assert!(d.check(f64::NAN, 1.0, 10).unwrap().contains("non-finite"));
    }

    #[test]
    fn energy_books_balance_within_two_percent() {
        assert!(books(1.0, 0.985).balanced());
        assert!(!books(1.0, 0.97).balanced());
        assert!(books(0.0, 0.0).balanced());
        assert!((books(1.0, 0.5).balance_error() - 0.5).abs() < 1e-15);
        assert_eq!(books(0.0, 0.0).balance_error(), 0.0);
    }
}
