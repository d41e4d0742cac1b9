//! Recorders: the zero-to-peak envelope per window, decimated probe histories, and the dominant
//! frequency of the response. None of this runs on every step: the time loop calls it on its
//! sampling stride, outside the vectorised step.

use rustfft::{num_complex::Complex, FftPlanner};

/// A second-order Butterworth high-pass (bilinear transform), used twice in cascade (4th order)
/// so that the envelope measures the aeolian band and not the slow swinging of the low span
/// modes left by the start-up disturbance.
#[derive(Clone, Copy, Debug)]
struct HighPass {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
}

impl HighPass {
    fn new(fc_hz: f64, fs_hz: f64) -> HighPass {
        let w0 = 2.0 * std::f64::consts::PI * fc_hz / fs_hz;
        let alpha = w0.sin() / (2.0 * std::f64::consts::FRAC_1_SQRT_2);
        let cw = w0.cos();
        let a0 = 1.0 + alpha;
        HighPass {
            b0: (1.0 + cw) / 2.0 / a0,
            b1: -(1.0 + cw) / a0,
            b2: (1.0 + cw) / 2.0 / a0,
            a1: -2.0 * cw / a0,
            a2: (1.0 - alpha) / a0,
        }
    }
    /// One stage's output from its input x at n, n−1, n−2 and its own output at n−1, n−2, in
    /// one order of operations wherever it is taken.
    #[inline(always)]
    fn stage(&self, x: f64, x1: f64, x2: f64, y1: f64, y2: f64) -> f64 {
        self.b0 * x + self.b1 * x1 + self.b2 * x2 - self.a1 * y1 - self.a2 * y2
    }
}

/// The larger of `v` and `cur`, as a compare-and-select (one instruction); a NaN `v` leaves `cur`,
/// as `f64::max` would (the extremes start at −∞ and are never NaN).
#[inline(always)]
fn above(v: f64, cur: f64) -> f64 {
    if v > cur {
        v
    } else {
        cur
    }
}

/// The smaller of `v` and `cur` (see [`above`]).
#[inline(always)]
fn below(v: f64, cur: f64) -> f64 {
    if v < cur {
        v
    } else {
        cur
    }
}

/// |x|'s bit pattern: the largest is the largest magnitude, an integer maximum, which vectorises
/// where a float max or a finiteness flag would keep the loop scalar; ±∞ and NaN have the
/// largest patterns, so one reduction also detects them.
#[inline(always)]
fn abs_bits(x: f64) -> u64 {
    x.to_bits() & !(1u64 << 63)
}

/// The bit pattern of +∞.
const INF_BITS: u64 = 0x7FF0_0000_0000_0000;

/// [`Peaks`] from the largest raw and band bit patterns of [`abs_bits`].
fn peaks_of(max_bits: u64, band_bits: u64) -> Peaks {
    Peaks {
        raw: if max_bits >= INF_BITS {
            f64::NAN
        } else {
            f64::from_bits(max_bits)
        },
        band: f64::from_bits(band_bits.min(INF_BITS)),
    }
}

/// The largest magnitudes one envelope sample saw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peaks {
    /// Largest |raw value|; NaN if any value is not finite.
    pub raw: f64,
    /// Largest |band-passed value|.
    pub band: f64,
}

/// [`Envelope`]'s per-channel arrays for one pass ([`Envelope::channels`]).
struct Channels<'a> {
    /// The filter states, in the order of [`Envelope`]'s `st`.
    st: [&'a mut [f64]; 6],
    bmax: &'a mut [f64],
    bmin: &'a mut [f64],
    rmax: &'a mut [f64],
    rmin: &'a mut [f64],
    sq: &'a mut [f64],
}

/// Zero-to-peak envelope of several channels over a window: (max − min)/2 of the raw signal and
/// of its high-passed ("band") version, and the mean square of the band-passed signal.
pub struct Envelope {
    hp: HighPass,
    sample_interval_s: f64,
    /// Filter states per channel: input n−1, n−2; stage-1 output n−1, n−2; stage-2 output n−1, n−2.
    st: [Vec<f64>; 6],
    band_max: Vec<f64>,
    band_min: Vec<f64>,
    raw_max: Vec<f64>,
    raw_min: Vec<f64>,
    /// Σ of the squared band-passed values per channel over the open window.
    band_sq: Vec<f64>,
    samples: u64,
    /// A sample held back by [`Envelope::sample_paired_with`], to be filtered with the next one.
    held: Vec<f64>,
    holding: bool,
    /// Amplitudes of the last closed window.
    pub band_amp: Vec<f64>,
    pub raw_amp: Vec<f64>,
    /// Σ over the channels of each one's mean squared band-passed value over the last closed
    /// window, m².
    pub band_mean_square_sum: f64,
}

impl Envelope {
    /// `init` holds each channel's starting value (the filter starts at rest on it), `fc_hz` the
    /// high-pass corner and `fs_hz` the sampling rate.
    pub fn new(init: &[f64], fc_hz: f64, fs_hz: f64) -> Envelope {
        let n = init.len();
        let z = || vec![0.0; n];
        let mut e = Envelope {
            hp: HighPass::new(fc_hz, fs_hz),
            sample_interval_s: 1.0 / fs_hz,
            st: [init.to_vec(), init.to_vec(), z(), z(), z(), z()],
            band_max: z(),
            band_min: z(),
            raw_max: z(),
            raw_min: z(),
            band_sq: z(),
            samples: 0,
            held: z(),
            holding: false,
            band_amp: z(),
            raw_amp: z(),
            band_mean_square_sum: 0.0,
        };
        e.reset();
        e
    }

    /// Puts each channel's filter in the steady state of the harmonic past
    /// x(t) = A cos ωt + B sin ωt through its current value `y0` (t = 0) and its value `y_prev`
    /// one step `dt_s` earlier, at `f_hz`: a run started on a standing wave then has no filter
    /// start-up in its first window (docs/physics.md §2.4).
    pub fn start_on_wave(&mut self, y0: &[f64], y_prev: &[f64], dt_s: f64, f_hz: f64) {
        use num_complex::Complex64 as C;
        let h = self.hp;
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let delta = self.sample_interval_s;
        let z1 = C::from_polar(1.0, -w * delta);
        let hz = (h.b0 + h.b1 * z1 + h.b2 * z1 * z1) / (1.0 + h.a1 * z1 + h.a2 * z1 * z1);
        let (s, c) = (w * dt_s).sin_cos();
        for i in 0..y0.len() {
            let a = y0[i];
            let b = if s.abs() > 1e-300 {
                (a * c - y_prev[i]) / s
            } else {
                0.0
            };
            // x(t) = Re{X e^{jωt}}, X = A − jB; stage k multiplies X by H^k.
            let x = C::new(a, -b);
            let at = |v: C, lag: f64| (v * C::from_polar(1.0, -w * lag)).re;
            let (m, o) = (x * hz, x * hz * hz);
            self.st[0][i] = at(x, 0.0);
            self.st[1][i] = at(x, delta);
            self.st[2][i] = at(m, 0.0);
            self.st[3][i] = at(m, delta);
            self.st[4][i] = at(o, 0.0);
            self.st[5][i] = at(o, delta);
        }
    }

    fn reset(&mut self) {
        self.band_sq.fill(0.0);
        self.samples = 0;
        self.band_max.fill(f64::NEG_INFINITY);
        self.band_min.fill(f64::INFINITY);
        self.raw_max.fill(f64::NEG_INFINITY);
        self.raw_min.fill(f64::INFINITY);
    }

    /// Feeds one sample per channel with the loop compiled for `isa`. Returns the largest
    /// magnitudes seen, which the caller uses to detect divergence.
    pub fn sample_with(&mut self, isa: crate::kernel::isa::Isa, v: &[f64]) -> Peaks {
        #[inline(always)]
        fn body(e: &mut Envelope, v: &[f64]) -> Peaks {
            e.sample(v)
        }
        let e = self;
        isa_dispatch!(isa, body [] (e: &mut Envelope, v: &[f64]) -> Peaks)
    }

    /// As [`Envelope::sample_with`], filtering two samples in one pass: every other call keeps
    /// `v` back and returns only its raw magnitudes (band 0), the next filters both, as two
    /// calls of `sample_with` would, bit for bit, and returns their largest magnitudes. Each
    /// channel's states and extremes are then loaded and stored once for two samples (the pass
    /// is bound by those loads and stores, not by its arithmetic). A window closes only after
    /// [`Envelope::flush_with`].
    pub fn sample_paired_with(&mut self, isa: crate::kernel::isa::Isa, v: &[f64]) -> Peaks {
        debug_assert_eq!(v.len(), self.held.len(), "one value a channel");
        #[inline(always)]
        fn body(e: &mut Envelope, v: &[f64]) -> Peaks {
            if e.holding {
                let held = e.take_held();
                let p = e.sample_pair(&held, v);
                e.put_back(held);
                p
            } else {
                e.holding = true;
                let n = v.len();
                let held = &mut e.held[..n];
                let mut max_bits = 0u64;
                for i in 0..n {
                    held[i] = v[i];
                    max_bits = max_bits.max(abs_bits(v[i]));
                }
                peaks_of(max_bits, 0)
            }
        }
        let e = self;
        isa_dispatch!(isa, body [] (e: &mut Envelope, v: &[f64]) -> Peaks)
    }

    /// Filters a sample held back by [`Envelope::sample_paired_with`], if there is one, and
    /// returns its magnitudes (zero if none was held), for the divergence check.
    pub fn flush_with(&mut self, isa: crate::kernel::isa::Isa) -> Peaks {
        if !self.holding {
            return peaks_of(0, 0);
        }
        let held = self.take_held();
        let p = self.sample_with(isa, &held);
        self.put_back(held);
        p
    }

    /// The held sample, which it then no longer is; [`Envelope::put_back`] returns its buffer.
    /// (A helper taking a closure instead ran the closure as a function of its own, outside its
    /// caller's instruction-set copy: as baseline x86-64 code, 33 % of an axial-grid run's CPU.)
    #[inline(always)]
    fn take_held(&mut self) -> Vec<f64> {
        self.holding = false;
        std::mem::take(&mut self.held)
    }

    /// Returns the buffer [`Envelope::take_held`] took.
    #[inline(always)]
    fn put_back(&mut self, held: Vec<f64>) {
        self.held = held;
    }

    /// Feeds one sample per channel (see [`Envelope::sample_with`]).
    #[inline(always)]
    pub fn sample(&mut self, v: &[f64]) -> Peaks {
        let h = self.hp;
        let n = v.len();
        self.samples += 1;
        let Channels {
            st: [x1, x2, m1, m2, o1, o2],
            bmax,
            bmin,
            rmax,
            rmin,
            sq,
        } = self.channels(n);
        let mut max_bits = 0u64;
        let mut band_bits = 0u64;
        for i in 0..n {
            let x = v[i];
            let m = h.stage(x, x1[i], x2[i], m1[i], m2[i]);
            let o = h.stage(m, m1[i], m2[i], o1[i], o2[i]);
            // The newest over the oldest; the states' halves are swapped after the loop.
            x2[i] = x;
            m2[i] = m;
            o2[i] = o;
            bmax[i] = above(o, bmax[i]);
            bmin[i] = below(o, bmin[i]);
            rmax[i] = above(x, rmax[i]);
            rmin[i] = below(x, rmin[i]);
            sq[i] += o * o;
            max_bits = max_bits.max(abs_bits(x));
            band_bits = band_bits.max(abs_bits(o));
        }
        let st = &mut self.st;
        st.swap(0, 1);
        st.swap(2, 3);
        st.swap(4, 5);
        peaks_of(max_bits, band_bits)
    }

    /// Feeds the samples `a` then `b` in one pass: the same operations in the same order as
    /// two calls of [`Envelope::sample`], so the same bits.
    #[inline(always)]
    fn sample_pair(&mut self, a: &[f64], b: &[f64]) -> Peaks {
        let h = self.hp;
        let n = b.len();
        let a = &a[..n];
        self.samples += 2;
        let Channels {
            st: [x1, x2, m1, m2, o1, o2],
            bmax,
            bmin,
            rmax,
            rmin,
            sq,
        } = self.channels(n);
        let mut max_bits = 0u64;
        let mut band_bits = 0u64;
        for i in 0..n {
            let (xa, xb) = (a[i], b[i]);
            let (px1, pm1, po1) = (x1[i], m1[i], o1[i]);
            let ma = h.stage(xa, px1, x2[i], pm1, m2[i]);
            let oa = h.stage(ma, pm1, m2[i], po1, o2[i]);
            let mb = h.stage(xb, xa, px1, ma, pm1);
            let ob = h.stage(mb, ma, pm1, oa, po1);
            // Newest (b) at n−1, a at n−2: no swap.
            (x1[i], x2[i]) = (xb, xa);
            (m1[i], m2[i]) = (mb, ma);
            (o1[i], o2[i]) = (ob, oa);
            bmax[i] = above(ob, above(oa, bmax[i]));
            bmin[i] = below(ob, below(oa, bmin[i]));
            rmax[i] = above(xb, above(xa, rmax[i]));
            rmin[i] = below(xb, below(xa, rmin[i]));
            sq[i] = (sq[i] + oa * oa) + ob * ob;
            max_bits = max_bits.max(abs_bits(xa)).max(abs_bits(xb));
            band_bits = band_bits.max(abs_bits(oa)).max(abs_bits(ob));
        }
        peaks_of(max_bits, band_bits)
    }

    /// The first `n` channels' filter states and window sums, as slices of one length (so the
    /// loops over them keep no bounds checks).
    fn channels(&mut self, n: usize) -> Channels<'_> {
        let [x1, x2, m1, m2, o1, o2] = &mut self.st;
        Channels {
            st: [
                &mut x1[..n],
                &mut x2[..n],
                &mut m1[..n],
                &mut m2[..n],
                &mut o1[..n],
                &mut o2[..n],
            ],
            bmax: &mut self.band_max[..n],
            bmin: &mut self.band_min[..n],
            rmax: &mut self.raw_max[..n],
            rmin: &mut self.raw_min[..n],
            sq: &mut self.band_sq[..n],
        }
    }

    /// Closes the window: stores each channel's amplitudes and starts a new window.
    pub fn close_window(&mut self) {
        debug_assert!(
            !self.holding,
            "a held sample must be flushed before the window closes"
        );
        let samples = self.samples.max(1) as f64;
        self.band_mean_square_sum = self.band_sq.iter().sum::<f64>() / samples;
        for i in 0..self.band_amp.len() {
            self.band_amp[i] = 0.5 * (self.band_max[i] - self.band_min[i]).max(0.0);
            self.raw_amp[i] = 0.5 * (self.raw_max[i] - self.raw_min[i]).max(0.0);
        }
        self.reset();
    }

    /// (largest band amplitude, its channel) of the last closed window.
    pub fn band_peak(&self) -> (f64, usize) {
        peak_of(&self.band_amp)
    }
    /// Largest raw amplitude of the last closed window.
    pub fn raw_peak(&self) -> f64 {
        peak_of(&self.raw_amp).0
    }
}

fn peak_of(v: &[f64]) -> (f64, usize) {
    v.iter().enumerate().fold(
        (0.0, 0),
        |(m, k), (i, &a)| if a > m { (a, i) } else { (m, k) },
    )
}

/// A ring buffer of the last `capacity` samples of several channels, for the frequency estimate.
pub struct Ring {
    channels: usize,
    capacity: usize,
    data: Vec<f64>,
    head: usize,
    count: usize,
    /// Sample rate, Hz.
    pub rate_hz: f64,
}

impl Ring {
    pub fn new(channels: usize, capacity: usize, rate_hz: f64) -> Ring {
        Ring {
            channels,
            capacity,
            data: vec![0.0; channels * capacity],
            head: 0,
            count: 0,
            rate_hz,
        }
    }
    pub fn push(&mut self, v: &[f64]) {
        let row = self.head * self.channels;
        self.data[row..row + self.channels].copy_from_slice(&v[..self.channels]);
        self.head = (self.head + 1) % self.capacity;
        self.count = (self.count + 1).min(self.capacity);
    }
    /// The last `n` samples of channel `c`, oldest first.
    fn series(&self, c: usize, n: usize) -> Vec<f64> {
        let n = n.min(self.count);
        (0..n)
            .map(|k| {
                self.data[((self.head + self.capacity - n + k) % self.capacity) * self.channels + c]
            })
            .collect()
    }
    pub fn len(&self) -> usize {
        self.count
    }
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

/// Dominant frequency of the last `n` samples, summed over channels (so a node at one point does
/// not hide the motion), ignoring frequencies below `f_low_hz`. A Hann-windowed FFT finds the
/// peak bin; the peak of the windowed spectrum is then refined between the neighbouring bins by
/// golden-section search, which resolves a single tone far below the bin width.
/// Returns (frequency, bin width) or None when there is nothing to measure.
pub fn dominant_frequency(ring: &Ring, n: usize, f_low_hz: f64) -> Option<(f64, f64)> {
    Spectrum::of(ring, n)?.dominant(f_low_hz)
}

/// The Hann-windowed series of a ring's last samples and their power spectrum summed over the
/// channels: what [`dominant_frequency`] searches, made once for any number of searches.
pub struct Spectrum {
    series: Vec<Vec<f64>>,
    n: usize,
    power: Vec<f64>,
    fs: f64,
    df: f64,
}

impl Spectrum {
    /// The last `n` samples of `ring` (None below 16).
    pub fn of(ring: &Ring, n: usize) -> Option<Spectrum> {
        let n = n.min(ring.len());
        if n < 16 {
            return None;
        }
        let fs = ring.rate_hz;
        let window: Vec<f64> = (0..n)
            .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / (n - 1) as f64).cos())
            .collect();
        let series: Vec<Vec<f64>> = (0..ring.channels)
            .map(|c| {
                let s = ring.series(c, n);
                let mean = s.iter().sum::<f64>() / n as f64;
                s.iter().zip(&window).map(|(v, w)| (v - mean) * w).collect()
            })
            .collect();
        let nfft = (4 * n).next_power_of_two();
        let fft = FftPlanner::<f64>::new().plan_fft_forward(nfft);
        let mut power = vec![0.0; nfft / 2];
        let mut buf = vec![Complex::new(0.0, 0.0); nfft];
        for s in &series {
            buf.iter_mut().for_each(|c| *c = Complex::new(0.0, 0.0));
            for (b, &v) in buf.iter_mut().zip(s) {
                b.re = v;
            }
            fft.process(&mut buf);
            for (p, c) in power.iter_mut().zip(&buf) {
                *p += c.norm_sqr();
            }
        }
        Some(Spectrum {
            series,
            n,
            power,
            fs,
            df: fs / nfft as f64,
        })
    }

    /// (dominant frequency, bin width) above `f_low_hz`, Hz (see [`dominant_frequency`]).
    pub fn dominant(&self, f_low_hz: f64) -> Option<(f64, f64)> {
        let (fs, df, n) = (self.fs, self.df, self.n);
        let k_low = ((f_low_hz / df).ceil() as usize).max(1);
        let (kmax, pmax) =
            self.power
                .iter()
                .enumerate()
                .skip(k_low)
                .fold(
                    (0, 0.0),
                    |(k, m), (i, &p)| if p > m { (i, p) } else { (k, m) },
                );
        if pmax <= 0.0 || kmax == 0 {
            return None;
        }
        let mut dtft = Dtft::new(n, self.series.len());
        let mut at = |f: f64| dtft.power(&self.series, 2.0 * std::f64::consts::PI * f / fs);
        let (mut a, mut b) = ((kmax as f64 - 1.0) * df, (kmax as f64 + 1.0) * df);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut fc, mut fd) = (at(c), at(d));
        for _ in 0..40 {
            if fc > fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = at(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = at(d);
            }
        }
        Some((0.5 * (a + b), fs / n as f64))
    }
}

/// |Σ_k x_k e^{-iwk}|² summed over the channels, by the Goertzel-free phasor recursion. The
/// phasors are made once per frequency and the channels summed [`ABREAST`] at a time, each in its
/// own order: the same result, bit for bit, as each channel on its own recursion, without that
/// recursion's latency on every channel.
struct Dtft {
    pr: Vec<f64>,
    pi: Vec<f64>,
    powers: Vec<f64>,
}

/// Channels summed side by side in [`Dtft::power`].
const ABREAST: usize = 4;

impl Dtft {
    fn new(n: usize, channels: usize) -> Dtft {
        Dtft {
            pr: vec![0.0; n],
            pi: vec![0.0; n],
            powers: vec![0.0; channels],
        }
    }
    fn power(&mut self, series: &[Vec<f64>], w: f64) -> f64 {
        let (c, s) = (w.cos(), w.sin());
        let (mut pr, mut pi) = (1.0, 0.0);
        for (r, i) in self.pr.iter_mut().zip(self.pi.iter_mut()) {
            (*r, *i) = (pr, pi);
            let npr = pr * c - pi * s;
            pi = pr * s + pi * c;
            pr = npr;
        }
        for (xs, out) in series.chunks(ABREAST).zip(self.powers.chunks_mut(ABREAST)) {
            match xs.len() {
                4 => abreast::<4>(xs, &self.pr, &self.pi, out),
                3 => abreast::<3>(xs, &self.pr, &self.pi, out),
                2 => abreast::<2>(xs, &self.pr, &self.pi, out),
                _ => abreast::<1>(xs, &self.pr, &self.pi, out),
            }
        }
        self.powers.iter().sum()
    }
}

/// |Σ_k x_k (pr_k − i pi_k)|² of each of the `B` channels `xs` into `out`.
#[inline(always)]
fn abreast<const B: usize>(xs: &[Vec<f64>], pr: &[f64], pi: &[f64], out: &mut [f64]) {
    let n = pr.len();
    let pi = &pi[..n];
    let xs: [&[f64]; B] = std::array::from_fn(|j| &xs[j][..n]);
    let (mut re, mut im) = ([0.0f64; B], [0.0f64; B]);
    for k in 0..n {
        for j in 0..B {
            let v = xs[j][k];
            re[j] += v * pr[k];
            im[j] -= v * pi[k];
        }
    }
    for j in 0..B {
        out[j] = re[j] * re[j] + im[j] * im[j];
    }
}

#[cfg(test)]
mod envelope_tests {
    use super::Envelope;

    /// `sample`'s peak is the largest |value| of this sample (the bit-pattern max), and any
    /// non-finite value, of either sign, makes it NaN.
    #[test]
    fn sample_peak_and_non_finite_detection() {
        let mut e = Envelope::new(&[0.0; 11], 1.0, 100.0);
        let mut v = [
            0.5, -3.25, 2.0, 0.0, -0.0, 1e-300, 3.0, -1.0, 0.25, 0.125, 2.5,
        ];
        assert_eq!(e.sample(&v).raw, 3.25);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            v[9] = bad;
            assert!(e.sample(&v).raw.is_nan(), "{bad}");
        }
    }

    /// Two samples filtered in one pass give the bits of two single samples: every state,
    /// extreme, sum and peak, over an odd count of samples (the last one flushed alone) and
    /// windows that close after a held sample and after a pair.
    #[test]
    fn paired_samples_give_the_bits_of_single_samples() {
        use crate::kernel::isa::Isa;
        let n = 13;
        let signal = |k: usize, i: usize| {
            let t = k as f64 * 1.3e-3;
            1e-3 * (2.0 * std::f64::consts::PI * (31.0 + i as f64) * t + 0.1 * i as f64).sin()
                + 2e-4 * (2.0 * std::f64::consts::PI * 0.7 * t).cos()
        };
        let init: Vec<f64> = (0..n).map(|i| signal(0, i)).collect();
        for isa in [Isa::Baseline, Isa::detect()] {
            let (mut one, mut two) = (
                Envelope::new(&init, 3.1, 770.0),
                Envelope::new(&init, 3.1, 770.0),
            );
            let mut v = vec![0.0; n];
            let mut holding = false;
            for k in 1..=301 {
                v.iter_mut()
                    .enumerate()
                    .for_each(|(i, x)| *x = signal(k, i));
                let p1 = one.sample_with(isa, &v);
                let p2 = two.sample_paired_with(isa, &v);
                // A held sample's own raw peak; a pair's, the larger of its two samples'.
                if holding {
                    assert!(p2.raw >= p1.raw && p2.band >= p1.band, "peaks at {k}");
                } else {
                    assert_eq!(p1.raw.to_bits(), p2.raw.to_bits(), "raw peak at {k}");
                }
                holding = !holding;
                if k % 37 == 0 || k % 50 == 0 || k == 301 {
                    two.flush_with(isa);
                    holding = false;
                    one.close_window();
                    two.close_window();
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&one.band_amp), bits(&two.band_amp), "at {k}");
                    assert_eq!(bits(&one.raw_amp), bits(&two.raw_amp), "at {k}");
                    assert_eq!(
                        one.band_mean_square_sum.to_bits(),
                        two.band_mean_square_sum.to_bits()
                    );
                    for j in 0..6 {
                        assert_eq!(bits(&one.st[j]), bits(&two.st[j]), "state {j} at {k}");
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod wave_start_tests {
    use super::*;

    /// A sine that has always been there reads its own amplitude and mean square in the first
    /// window when the filters start on it, and not when they start at rest.
    #[test]
    fn filters_started_on_the_wave_have_no_start_up() {
        let (f, fs, a, fc) = (15.3, 64.0 * 15.3 * 1.07, 1.0e-3, 1.53);
        let dt = 1.0 / fs;
        let x = |t: f64| a * (2.0 * std::f64::consts::PI * f * t).cos();
        let run = |on_wave: bool| {
            let mut e = Envelope::new(&[x(0.0)], fc, fs);
            if on_wave {
                e.start_on_wave(&[x(0.0)], &[x(-dt)], dt, f);
            }
            for k in 1..=(fs * 1.0) as usize {
                e.sample(&[x(k as f64 * dt)]);
            }
            e.close_window();
            (
                e.band_amp[0],
                2.0 * (2.0 * e.band_mean_square_sum).sqrt() / 2.0,
            )
        };
        let (amp, eq) = run(true);
        // |H| of the 4th-order high-pass a decade above its corner is 1 − 5e-9.
        assert!((amp / a - 1.0).abs() < 1e-3, "amplitude {amp:e}");
        // √2·rms of a sine over 1 s (15.3 periods): within 1/(4π·15.3) of the amplitude.
        assert!((eq / a - 1.0).abs() < 0.006, "√2 rms {eq:e}");
        let (amp_rest, _) = run(false);
        assert!(
            amp_rest / a - 1.0 > 0.05,
            "at rest the start-up shows: {amp_rest:e}"
        );
    }
}
