//! The stopping rules of the time loop, each a separate type: divergence, the steady test, the
//! decay test and cancellation; [`StopReason`](crate::run::outcome::StopReason) says which
//! ended a run.

use crate::run::observers::EnergyBooks;
use crate::run::outcome::Outcome;
use crate::run::probe::Peaks;
use std::sync::atomic::{AtomicBool, Ordering};

/// Divergence judged by growth of the vibration, not by a bound on a swing: a displacement that
/// is not finite, band-passed motion (the aeolian band, above f_ref/10) past the bound, or a
/// displacement past a twentieth of the span. A sagged span's slow swing, which the band-pass
/// removes, is not divergence (docs/physics.md §2.4).
#[derive(Clone, Copy, Debug)]
pub struct Divergence {
    /// The bound on the band-passed motion, m.
    pub bound_m: f64,
    /// The same in diameters (for the message).
    pub bound_diameters: f64,
    /// The bound on any displacement, m (a twentieth of the span).
    pub gross_bound_m: f64,
}

impl Divergence {
    /// The cause, if the envelope sample's `peaks` diverged.
    pub fn check(&self, peaks: Peaks, t_s: f64, step: u64) -> Option<String> {
        if !peaks.raw.is_finite() {
            return Some(format!(
                "non-finite displacement at t = {t_s:.4} s (step {step})"
            ));
        }
        if peaks.band > self.bound_m {
            return Some(format!(
                "band-passed amplitude {:.4e} m passed the bound {} D = {:.4e} m at t = {t_s:.4} s (time.divergence_bound_diameters)",
                peaks.band, self.bound_diameters, self.bound_m
            ));
        }
        (peaks.raw > self.gross_bound_m).then(|| {
            format!(
                "displacement {:.4e} m passed a twentieth of the span ({:.4e} m) at t = {t_s:.4} s",
                peaks.raw, self.gross_bound_m
            )
        })
    }
}

/// The decay test: the window amplitude fell in each of the last two windows and is below the
/// floor (`time.decay_floor_diameters` × D).
#[derive(Clone, Copy, Debug, Default)]
pub struct DecayDetector {
    /// The floor, m.
    pub floor_m: f64,
    last: Option<f64>,
    falls: u32,
}

impl DecayDetector {
    /// A detector with the floor `floor_m`.
    pub fn new(floor_m: f64) -> DecayDetector {
        DecayDetector {
            floor_m,
            ..DecayDetector::default()
        }
    }
    /// Takes a closed window's amplitude; returns whether the run has decayed.
    pub fn close_window(&mut self, amplitude_m: f64) -> bool {
        match self.last {
            Some(prev) if amplitude_m < prev => self.falls += 1,
            _ => self.falls = 0,
        }
        self.last = Some(amplitude_m);
        self.falls >= 2 && amplitude_m < self.floor_m
    }
}

/// Windows the steady test looks back over at most (docs/physics.md §2.4).
pub const STEADY_HISTORY: usize = 64;

/// How far apart the clamp amplitudes of the windows looked back over may be (relative to the
/// larger) for the clamp to be still: 2 %, the accuracy asked of the strain. As for a_eq, a
/// departure from the balance changes by at most this over τ_a, so at most 2 %/(e − 1) = 1.2 %
/// is left to come (docs/physics.md §2.4).
pub const CLAMP_TOLERANCE: f64 = 0.02;

/// What the steady test made of a closed window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Settled {
    /// Still moving: the energy, or the clamp, or the books.
    No,
    /// Steady: the energy and the clamp amplitude both flat over the look-back.
    Steady,
    /// The energy steady over the look-back, and over the whole history (the ring full), but the
    /// clamp amplitude still moving by more than [`CLAMP_TOLERANCE`]: a mixture of modes whose beat is slower than
    /// the windows (docs/physics.md §2.4).
    Wandering,
}

/// The steady test (docs/physics.md §2.4): the window amplitude it is given (the time loop gives
/// the energy-equivalent a_eq) within 1 % over three consecutive windows, the wind input within
/// 2 % of the dissipation over the last, and no trend: where the span's relaxation time τ_a (the
/// time its dissipation takes the amplitude down by a factor e, 2E/P_diss) is longer than three
/// windows, every window over the last τ_a (⌈τ_a/window⌉ + 1 windows, at most [`STEADY_HISTORY`])
/// within 1 % of the newest. A slow drift passes from window to window; it shows over the time a
/// departure from the balance takes to die out. The clamp amplitude (the strain's source) must be
/// flat in the same way over the same windows, within [`CLAMP_TOLERANCE`]: a mixture can hold its energy while its modes
/// trade places, and its strain with them.
#[derive(Clone, Copy, Debug)]
pub struct SteadyDetector {
    /// The window amplitudes, a ring: the newest at `head − 1`; `count` of them are filled.
    hist: [f64; STEADY_HISTORY],
    /// The window clamp amplitudes, the same ring.
    clamp: [f64; STEADY_HISTORY],
    /// The window lateral a_eq (3-D; zeros in a plane run), the same ring.
    lateral: [f64; STEADY_HISTORY],
    head: usize,
    count: usize,
    /// The time the current steady stretch began, s.
    pub since_s: Option<f64>,
    /// The windows the last test looked back over (3 to [`STEADY_HISTORY`]).
    pub windows_needed: usize,
    /// The last verdict.
    pub last: Settled,
    /// Consecutive windows, up to the newest, whose energy passed the test.
    energy_run: usize,
}

impl Default for SteadyDetector {
    fn default() -> Self {
        SteadyDetector {
            hist: [0.0; STEADY_HISTORY],
            clamp: [0.0; STEADY_HISTORY],
            lateral: [0.0; STEADY_HISTORY],
            head: 0,
            count: 0,
            since_s: None,
            windows_needed: 3,
            last: Settled::No,
            energy_run: 0,
        }
    }
}

impl Settled {
    /// Whether it is [`Settled::Steady`].
    pub fn is_steady(self) -> bool {
        self == Settled::Steady
    }
}

impl SteadyDetector {
    /// Its section of the outcome: whether the run ended steady, and since when.
    pub fn report(&self, o: &mut Outcome) {
        o.steady = self.since_s.is_some();
        o.steady_time_s = self.since_s;
    }
    /// The ring `r`'s value `k` windows back (0: the newest).
    fn back(&self, r: &[f64; STEADY_HISTORY], k: usize) -> f64 {
        r[(self.head + STEADY_HISTORY - 1 - k) % STEADY_HISTORY]
    }
    /// The clamp amplitudes the strain is judged on: the windows the last test looked back over
    /// (every window held, on a wandering stop, `wandering_stop`), m. Empty before the first
    /// window.
    pub fn clamp_windows_m(&self, wandering_stop: bool) -> impl Iterator<Item = f64> + '_ {
        let n = if wandering_stop && self.last == Settled::Wandering {
            self.count
        } else {
            self.windows_needed.min(self.count)
        };
        (0..n).map(|k| self.back(&self.clamp, k))
    }
    /// The clamp amplitude the strain is given from, m: the newest window's; on a wandering stop
    /// (`wandering_stop`) the greatest over the history (what a recorder over that time reads as
    /// its largest).
    pub fn clamp_for_strain_m(&self, wandering_stop: bool) -> f64 {
        if wandering_stop && self.last == Settled::Wandering {
            self.clamp_windows_m(true).fold(0.0, f64::max)
        } else {
            self.back(&self.clamp, 0)
        }
    }
    /// Takes a closed window's amplitude, clamp amplitude, lateral a_eq (0 in a plane run) and
    /// books at time `t_s`, with the span's relaxation time in windows `relax_windows` (τ_a over
    /// the window length; infinite where nothing dissipates); returns the verdict.
    pub fn close_window(
        &mut self,
        amplitude_m: f64,
        clamp_m: f64,
        lateral_m: f64,
        books: &EnergyBooks,
        t_s: f64,
        relax_windows: f64,
    ) -> Settled {
        self.hist[self.head] = amplitude_m;
        self.clamp[self.head] = clamp_m;
        // A sideways motion under 1 % of the vertical a_eq is held at that floor, which follows
        // a_eq: too small to judge, it neither blocks nor passes the test on its own.
        self.lateral[self.head] = lateral_m.max(0.01 * amplitude_m);
        self.head = (self.head + 1) % STEADY_HISTORY;
        self.count = (self.count + 1).min(STEADY_HISTORY);
        // `need` windows span need − 1 window spacings: one more than τ_a's windows.
        let need = if relax_windows.is_nan() {
            STEADY_HISTORY
        } else {
            (relax_windows.ceil() + 1.0).clamp(3.0, STEADY_HISTORY as f64) as usize
        };
        self.windows_needed = need;
        let flat = |r: &[f64; STEADY_HISTORY], tol: f64| {
            let within = |a: f64, b: f64| (a - b).abs() <= tol * a.max(b);
            let newest = self.back(r, 0);
            within(self.back(r, 0), self.back(r, 1))
                && within(self.back(r, 1), self.back(r, 2))
                && (need <= 3 || (2..need).all(|k| within(newest, self.back(r, k))))
        };
        // The sideways motion (3-D) is watched as the energy is: a whirl still growing, or
        // still handing energy back, is neither steady nor a settled mixture.
        let energy = self.count >= need
            && flat(&self.hist, 0.01)
            && flat(&self.lateral, 0.01)
            && books.balanced();
        let clamp_still = flat(&self.clamp, CLAMP_TOLERANCE);
        self.energy_run = if energy { self.energy_run + 1 } else { 0 };
        // Wandering only once every window the ring holds lies in the energy's steady stretch
        // (the first steady window's look-back and every window since): its strain is then
        // judged on a settled energy, not on the approach to it.
        let settled_history = self.energy_run + need > STEADY_HISTORY;
        self.last = match (energy, clamp_still) {
            (true, true) => Settled::Steady,
            (true, false) if settled_history => Settled::Wandering,
            _ => Settled::No,
        };
        if self.last == Settled::Steady {
            self.since_s.get_or_insert(t_s);
        } else {
            self.since_s = None;
        }
        self.last
    }
}

/// The span's relaxation time τ_a = 2E/P_diss in windows of `window_s`: E = m ω² L a_eq²/4 is
/// the energy of a standing wave of antinode amplitude a_eq at ω = 2π·`f_hz` on `length_m` of
/// conductor of `mass_kg_per_m`, P_diss the window's mean dissipation (docs/physics.md §2.4).
/// Infinite where nothing dissipates.
pub fn relaxation_windows(
    amplitude_m: f64,
    f_hz: f64,
    mass_kg_per_m: f64,
    length_m: f64,
    dissipated_w: f64,
    window_s: f64,
) -> f64 {
    let omega = 2.0 * std::f64::consts::PI * f_hz;
    let energy_j = mass_kg_per_m * omega * omega * length_m * amplitude_m * amplitude_m / 4.0;
    if dissipated_w > 0.0 {
        2.0 * energy_j / dissipated_w / window_s
    } else {
        f64::INFINITY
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
        assert!(!s.close_window(1.000, 1.000, 0.0, &ok, 1.0, 0.0).is_steady());
        assert!(!s.close_window(1.005, 1.005, 0.0, &ok, 2.0, 0.0).is_steady());
        assert!(
            s.close_window(1.009, 1.009, 0.0, &ok, 3.0, 0.0).is_steady(),
            "three windows within 1 %"
        );
        assert_eq!(s.since_s, Some(3.0));
        assert!(s.close_window(1.010, 1.010, 0.0, &ok, 4.0, 0.0).is_steady());
        assert_eq!(s.since_s, Some(3.0), "the stretch keeps its start");
        // Books 3 % apart: not steady, and the stretch restarts.
        assert!(!s
            .close_window(1.010, 1.010, 0.0, &books(1.0, 1.03), 5.0, 0.0)
            .is_steady());
        assert_eq!(s.since_s, None);
        // A 2 % jump between windows breaks it too.
        let mut s = SteadyDetector::default();
        for (k, a) in [1.0, 1.0, 1.02].iter().enumerate() {
            assert!(!s.close_window(*a, *a, 0.0, &ok, k as f64, 0.0).is_steady());
        }
    }

    /// A drift of 0.2 % a window passes window to window; over a relaxation time of ten windows
    /// it is 1.8 %, so the run is not steady; it is once the windows looked back over are flat.
    #[test]
    fn a_slow_drift_is_not_steady_over_the_relaxation_time() {
        let ok = books(1.0, 1.0);
        let mut s = SteadyDetector::default();
        for k in 0..40 {
            let a = 1.0 - 0.002 * k as f64;
            assert!(
                !s.close_window(a, a, 0.0, &ok, k as f64, 10.0).is_steady(),
                "window {k}: {a}"
            );
        }
        assert_eq!(s.windows_needed, 11);
        // With a relaxation time of three windows the same drift is steady at once.
        let mut s3 = SteadyDetector::default();
        for k in 0..3 {
            s3.close_window(
                1.0 - 0.002 * k as f64,
                1.0 - 0.002 * k as f64,
                0.0,
                &ok,
                k as f64,
                2.0,
            )
            .is_steady();
        }
        assert!(s3.since_s.is_some());
        // Flat at 0.92 from window 40: steady once the eleven windows looked back over (ten
        // spacings) are within 1 % of it, at window 46 (windows 36–39, 0.928–0.922, are within
        // 1 %; 35, 0.930, not).
        let mut steady_at = None;
        for k in 40..60 {
            if s.close_window(0.92, 0.92, 0.0, &ok, k as f64, 10.0)
                .is_steady()
                && steady_at.is_none()
            {
                steady_at = Some(k);
            }
        }
        assert_eq!(steady_at, Some(46));
        // Nothing dissipates: the whole history is asked for.
        let mut s = SteadyDetector::default();
        for k in 0..STEADY_HISTORY {
            let last = s
                .close_window(1.0, 1.0, 0.0, &ok, k as f64, f64::INFINITY)
                .is_steady();
            assert_eq!(last, k + 1 == STEADY_HISTORY, "window {k}");
        }
    }

    /// Energy flat, the clamp amplitude trading ±5 % over eight windows (a slow beat): never
    /// steady; once the whole history is held, a wandering stop whose strain comes from the
    /// greatest clamp window. A clamp flat within 2 % with the energy is steady at once; a
    /// growing lateral motion stops neither.
    #[test]
    fn a_wandering_clamp_is_not_steady_and_stops_only_on_the_full_history() {
        let ok = books(1.0, 1.0);
        let clamp = |k: usize| 1.0 + 0.05 * (2.0 * std::f64::consts::PI * k as f64 / 8.0).sin();
        let mut s = SteadyDetector::default();
        for k in 0..STEADY_HISTORY {
            let v = s.close_window(1.0, clamp(k), 0.0, &ok, k as f64, 10.0);
            let want = if k + 1 == STEADY_HISTORY {
                Settled::Wandering
            } else {
                Settled::No
            };
            assert_eq!(v, want, "window {k}");
        }
        assert_eq!(s.since_s, None, "a wandering stop is not steady");
        let max = (0..STEADY_HISTORY).map(clamp).fold(0.0, f64::max);
        assert_eq!(s.clamp_for_strain_m(true), max);
        assert_eq!(s.clamp_for_strain_m(false), clamp(STEADY_HISTORY - 1));
        assert_eq!(s.clamp_windows_m(true).count(), STEADY_HISTORY);
        assert_eq!(
            s.clamp_windows_m(false).count(),
            11,
            "the look-back, on any other stop"
        );
        // The energy falling 1 % a window for 60 windows, then flat, the clamp still moving: the
        // energy first passes at window 69 (its look-back 59–69, window 59 at 1.01 within 1 %),
        // and the wandering stop waits until the ring holds only that stretch, the first
        // look-back of eleven windows and 53 after it: window 122.
        let mut s = SteadyDetector::default();
        let mut wandering_at = None;
        for k in 0..200 {
            let a = if k < 60 {
                1.0 + 0.01 * (60 - k) as f64
            } else {
                1.0
            };
            if s.close_window(a, clamp(k), 0.0, &ok, k as f64, 10.0) == Settled::Wandering {
                wandering_at.get_or_insert(k);
            }
        }
        assert_eq!(wandering_at, Some(69 + 53));
        // A clamp within 1 % that follows the energy: steady on the third window.
        let mut s = SteadyDetector::default();
        let v: Vec<Settled> = (0..3)
            .map(|k| s.close_window(1.0, 0.2 * (1.0 + 0.004 * k as f64), 0.0, &ok, k as f64, 2.0))
            .collect();
        assert_eq!(v, [Settled::No, Settled::No, Settled::Steady]);
        assert_eq!(
            s.clamp_for_strain_m(true),
            0.2 * 1.008,
            "the newest window's"
        );
        // Energy and clamp flat, the lateral a_eq (3-D) growing 0.5 % a window (5 % over the
        // eleven windows a relaxation time of ten asks for): never steady
        // and never a wandering stop, however long it runs.
        let mut s = SteadyDetector::default();
        for k in 0..2 * STEADY_HISTORY {
            let lateral = 0.1 * 1.005f64.powi(k as i32);
            let v = s.close_window(1.0, 0.2, lateral, &ok, k as f64, 10.0);
            assert_eq!(v, Settled::No, "window {k}");
        }
    }

    #[test]
    fn the_relaxation_time_is_twice_the_energy_over_the_dissipation() {
        // m = 1.688 kg/m, f = 16 Hz, L = 300 m, a = 1 mm: E = m ω² L a²/4 = 1.688 · 10 106 · 300 · 1e-6 / 4 = 1.2794 J.
        let e = 1.688 * (2.0 * std::f64::consts::PI * 16.0f64).powi(2) * 300.0 * 1e-6 / 4.0;
        assert!((e - 1.2794).abs() < 1e-4, "{e}");
        let w = relaxation_windows(1e-3, 16.0, 1.688, 300.0, 0.5, 5.0);
        assert!((w - 2.0 * e / 0.5 / 5.0).abs() < 1e-12);
        assert_eq!(
            relaxation_windows(1e-3, 16.0, 1.688, 300.0, 0.0, 5.0),
            f64::INFINITY
        );
    }

    #[test]
    fn divergence_is_non_finite_band_motion_past_the_bound_or_a_gross_displacement() {
        let d = Divergence {
            bound_m: 0.25,
            bound_diameters: 10.0,
            gross_bound_m: 15.0,
        };
        let p = |raw: f64, band: f64| Peaks { raw, band };
        assert_eq!(d.check(p(0.2, 0.2), 1.0, 10), None);
        // A slow swing of 0.3 m with little band-passed motion is not divergence.
        assert_eq!(d.check(p(0.3, 0.02), 1.0, 10), None);
        assert!(d
            .check(p(0.3, 0.3), 1.0, 10)
            .unwrap()
            .contains("passed the bound 10 D"));
        assert!(d
            .check(p(16.0, 0.0), 1.0, 10)
            .unwrap()
            .contains("twentieth"));
        assert!(d
            .check(p(f64::NAN, 0.0), 1.0, 10)
            .unwrap()
            .contains("non-finite"));
    }

    #[test]
    fn decay_needs_two_falling_windows_below_the_floor() {
        let mut d = DecayDetector::new(1.0e-6);
        assert!(!d.close_window(5e-7), "one window is no trend");
        assert!(!d.close_window(4e-7));
        assert!(d.close_window(3e-7), "two falls below the floor");
        let mut d = DecayDetector::new(1.0e-6);
        for a in [4e-6, 2e-6, 1.5e-6] {
            assert!(!d.close_window(a), "above the floor");
        }
        assert!(d.close_window(0.9e-6));
        // A rise restarts the count.
        let mut d = DecayDetector::new(1.0e-6);
        for a in [5e-7, 4e-7, 4.5e-7, 4.4e-7] {
            assert!(!d.close_window(a));
        }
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
