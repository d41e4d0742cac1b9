//! The axial-grid tier (`model.axial = "axial-grid"`, kernel/axial_grid.rs, docs/physics.md
//! §2.6): its energy conservation without wind and damping, its books against the energy's fall
//! with damping, the coarse grid's axial mode
//! frequencies against the exact discrete chain and the continuum c_ax·j/2L, its identity with
//! the string tier on one cell, a small free standing wave at the exact discrete string's
//! frequency, and its configuration. Run in release mode.

mod common;
use aeolian_solver::kernel::axial_grid::AxialGridChain;
use aeolian_solver::kernel::body::Body;
use aeolian_solver::kernel::chain::Chain;
use aeolian_solver::kernel::coef::{Coef, PowerSums};
use aeolian_solver::kernel::isa::Isa;
use aeolian_solver::kernel::loads::{NoLoads, NoWind};
use aeolian_solver::kernel::string::StringChain;
use aeolian_solver::{simulate, Scene, Status};
use common::period_s;
use std::f64::consts::PI;

const M: f64 = 1.688;
const EA: f64 = 6.3e10 * 531.68e-6;
const T25: f64 = 0.25 * 128_100.0;

fn c_t() -> f64 {
    (T25 / M).sqrt()
}

fn c_ax() -> f64 {
    (EA / M).sqrt()
}

/// A chain of `ne` bars on `l` m at rest on a beating mixture of modes n and n + 1 (the shape
/// whose stretch puts span-long components into the axial motion).
fn mixture(l: f64, ne: usize, n: usize, amp: f64) -> Chain {
    let mut ch = Chain::new(l, ne, T25, EA, M);
    for i in 1..ne {
        let s = ch.station_m(i) / l * PI;
        ch.y[i] = amp * ((n as f64 * s).sin() + 0.7 * ((n + 1) as f64 * s).sin());
    }
    ch.yp.copy_from_slice(&ch.y);
    ch
}

/// `steps` unforced steps of `b` with damping `mu_per_s`, each a measuring one if `measure`,
/// calling `see` after each; returns the power sums.
fn ring<B: Body>(
    b: &mut B,
    dt: f64,
    mu_per_s: f64,
    steps: usize,
    measure: bool,
    mut see: impl FnMut(&B),
) -> PowerSums {
    let co = Coef::new(dt, mu_per_s, b.chain().mass_kg);
    let mut fw = vec![0.0; b.chain().elements() - 1];
    let mut sums = PowerSums::default();
    for k in 0..steps {
        b.advance(
            Isa::detect(),
            &mut NoWind,
            &mut NoLoads,
            &mut fw,
            &co,
            k as f64 * dt,
            1,
            measure,
            &mut sums,
        );
        see(b);
    }
    sums
}

/// `steps` free, undamped steps of `b`, calling `see` after each.
fn free<B: Body>(b: &mut B, dt: f64, steps: usize, see: impl FnMut(&B)) {
    ring(b, dt, 0.0, steps, false, see);
}

/// The 200 m span of the overnight sample at 25 % RTS on λ/20 at 40 Hz: its bars and the mode
/// nearest 40 Hz.
fn span_200() -> (f64, usize, usize) {
    let (l, f) = (200.0, 40.0);
    let ne = (l / (c_t() / f / 20.0)).ceil() as usize;
    let n = (2.0 * l * f / c_t()).round() as usize;
    (l, ne, n)
}

#[test]
fn energy_is_conserved_without_wind_and_damping_to_second_order_in_the_step() {
    // The potential Σ_J Δa (H0 e_J + ½ EA e_J²) plus the transverse and axial kinetic energy
    // is a constant of the undamped, unforced motion; the scheme keeps it to O(Δt²): the largest
    // relative departure over 3 s (≈ 120 periods of the mixture, ≈ 20 of the span's first axial
    // mode) falls about fourfold with every halving of the step, and stays bounded (no drift).
    let (l, ne, n) = (span_200().0, span_200().1, span_200().2);
    let limit = l / ne as f64 / c_t();
    let mut last = f64::NAN;
    for (k, fac) in [0.5, 0.25, 0.125].into_iter().enumerate() {
        let dt = fac * limit;
        let mut b = AxialGridChain::new(mixture(l, ne, n, 0.005), EA, 36, dt, c_ax());
        let e0 = b.energy_j(dt);
        let mut worst = 0.0f64;
        let mut axial = 0.0f64;
        free(&mut b, dt, (3.0 / dt) as usize, |b| {
            worst = worst.max((b.energy_j(dt) / e0 - 1.0).abs());
            axial = axial.max(b.u.iter().fold(0.0f64, |m, u| m.max(u.abs())));
        });
        // The mixture does move the axial grid (the coupling the tier is for).
        assert!(axial > 1e-5, "axial motion {axial} m");
        assert!(worst < 0.02, "Δt = {dt:e}: energy off by {worst:e}");
        if k > 0 {
            let ratio = worst / last;
            assert!(
                (0.15..0.35).contains(&ratio),
                "Δt = {dt:e}: energy error {worst:e}, {ratio:.3} of the last"
            );
        }
        last = worst;
    }
    assert!(last < 1.5e-3, "{last:e}");
}

#[test]
fn the_books_count_the_axial_nodes_dissipation() {
    // Energy balance: with damping μ and nothing driving it, the energy the books say the
    // self-damping took over 0.5 s must equal the fall of the tier's energy (energy_j, which the
    // test above holds constant without damping). On a straight span ringing on its first axial
    // mode (c_ax/2L ≈ 11 Hz) all of the motion is axial (y stays 0), so books that counted only
    // the transverse velocities would say nothing was dissipated.
    let (l, ne, _) = span_200();
    let dt = 0.25 * l / ne as f64 / c_t();
    let mut ch = Chain::new(l, ne, T25, EA, M);
    ch.yp.copy_from_slice(&ch.y);
    let cells = 36;
    let mut b = AxialGridChain::new(ch, EA, cells, dt, c_ax());
    for j in 0..=cells {
        let u = 1.0e-3 * (PI * j as f64 / cells as f64).sin();
        b.u[j] = u;
        b.up[j] = u;
    }
    let e0 = b.energy_j(dt);
    let sums = ring(&mut b, dt, 1.0, (0.5 / dt) as usize, true, |_| {});
    let lost = e0 - b.energy_j(dt);
    let booked = sums.self_damping_w * dt;
    // e^{−μt}: about 39 % of the energy goes in 0.5 s.
    assert!(lost > 0.3 * e0, "lost {lost:e} of {e0:e} J");
    assert!(
        (booked / lost - 1.0).abs() < 1.0e-3,
        "booked {booked:e} J against the energy's fall {lost:e} J"
    );
    assert!(
        b.chain().y.iter().all(|&y| y == 0.0),
        "the span stays straight"
    );
}

#[test]
fn the_coarse_grid_axial_modes_ring_at_the_discrete_and_continuum_frequencies() {
    // No transverse motion (y = 0, so no stretch): the axial grid alone, started on its mode j
    // at rest. Its period against the exact discrete one (lumped nodes m·Δa, springs EA/Δa, the
    // central difference at the sub-step): ω_j = (2c/Δa) sin(jπΔa/2L), sin(ω̃Δt_a/2) = ω_jΔt_a/2;
    // and against the continuum c_ax·j/2L within the grid's dispersion (jπΔa/L)²/24.
    let (l, ne, cells) = (300.0, 1800, 60);
    let da = l / cells as f64;
    let dt = 0.6 * (l / ne as f64) / c_t();
    for j in [1usize, 2, 3, 7] {
        let mut b = AxialGridChain::new(Chain::new(l, ne, T25, EA, M), EA, cells, dt, c_ax());
        for k in 1..cells {
            let u = 1e-4 * (j as f64 * PI * k as f64 / cells as f64).sin();
            b.u[k] = u;
            b.up[k] = u;
        }
        let probe = cells / (2 * j);
        let mut u = Vec::new();
        free(
            &mut b,
            dt,
            (30.0 * 2.0 * l / (j as f64 * c_ax()) / dt) as usize,
            |b| u.push(b.u[probe]),
        );
        let f = 1.0 / period_s(&u, dt);
        let dta = dt / b.sub_steps as f64;
        let w = 2.0 * c_ax() / da * (j as f64 * PI * da / (2.0 * l)).sin();
        let f_discrete = 2.0 * (w * dta / 2.0).asin() / dta / (2.0 * PI);
        let f_continuum = c_ax() * j as f64 / (2.0 * l);
        let disp = (j as f64 * PI * da / l).powi(2) / 24.0;
        assert!(
            (f / f_discrete - 1.0).abs() < 2e-4,
            "mode {j}: {f} Hz against the discrete {f_discrete} Hz"
        );
        assert!(
            (f / f_continuum - 1.0).abs() < 1.2 * disp + 2e-4,
            "mode {j}: {f} Hz against the continuum {f_continuum} Hz"
        );
        // The transverse motion stays zero (no stretch, no transverse force).
        assert!(b.c.y.iter().all(|&y| y == 0.0));
    }
}

#[test]
fn one_cell_is_the_string_tier() {
    // With M = 1 there is no axial node and T = H0 + EA·(ℓ − L)/L: the string tier's
    // Kirchhoff–Carrier tension. The same start, the same steps: the same motion to round-off.
    let (l, ne, n) = span_200();
    let dt = 0.6 * (l / ne as f64) / c_t();
    let mut a = AxialGridChain::new(mixture(l, ne, n, 0.005), EA, 1, dt, c_ax());
    let mut s = StringChain::new(mixture(l, ne, n, 0.005), EA);
    assert_eq!(a.cells(), 1);
    let steps = (1.0 / dt) as usize;
    free(&mut a, dt, steps, |_| {});
    free(&mut s, dt, steps, |_| {});
    let scale = s.c.y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst =
        a.c.y
            .iter()
            .zip(&s.c.y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    assert!(worst < 1e-9 * scale, "{worst:e} m of {scale:e} m");
    assert!((a.tension_n[0] / s.tension_n - 1.0).abs() < 1e-12);
}

#[test]
fn a_small_free_standing_wave_rings_at_the_string_tiers_frequency() {
    // A single mode at 0.1 mm (its stretch uniform along the span to O(A²), so the axial grid
    // stays at rest): the exact discrete string's frequency under the central difference,
    // independent of the tier, and the string tier's own.
    let (l, ne, n) = span_200();
    let dx = l / ne as f64;
    let dt = 0.6 * dx / c_t();
    let shape = || {
        let mut ch = Chain::new(l, ne, T25, EA, M);
        for i in 1..ne {
            ch.y[i] = 1e-4 * (n as f64 * PI * ch.station_m(i) / l).sin();
        }
        ch.yp.copy_from_slice(&ch.y);
        ch
    };
    let probe = (ne as f64 / (2.0 * n as f64)).round() as usize;
    let steps = (0.5 / dt) as usize;
    let mut ya = Vec::new();
    let mut a = AxialGridChain::new(shape(), EA, 36, dt, c_ax());
    free(&mut a, dt, steps, |b| ya.push(b.c.y[probe]));
    let mut ys = Vec::new();
    let mut s = StringChain::new(shape(), EA);
    free(&mut s, dt, steps, |b| ys.push(b.c.y[probe]));
    let (fa, fs) = (1.0 / period_s(&ya, dt), 1.0 / period_s(&ys, dt));
    let w = 2.0 * c_t() / dx * (n as f64 * PI * dx / (2.0 * l)).sin();
    let exact = 2.0 * (w * dt / 2.0).asin() / dt / (2.0 * PI);
    assert!(
        (fa / exact - 1.0).abs() < 1e-4,
        "{fa} Hz against {exact} Hz"
    );
    assert!(
        (fa / fs - 1.0).abs() < 1e-5,
        "{fa} Hz against the string tier's {fs} Hz"
    );
}

fn scene(extra: &str) -> Result<Scene, String> {
    let time = if extra.contains("[time]") {
        ""
    } else {
        "[time]\nduration_s = 1.0\n"
    };
    let text = format!(
        "[conductor]\npreset = \"LGJ-500/45-paper\"\n[span]\nlength_m = 100.0\ntension_pct_rts = 18.0\n{time}{extra}"
    );
    Scene::from_toml_str(&text, "test.toml", &[]).map_err(|e| e.to_string())
}

#[test]
fn the_tier_is_named_configured_and_refused_where_it_does_not_apply() {
    let s = scene("[model]\naxial = \"axial-grid\"\n").unwrap();
    assert_eq!(s.model.axial.name(), "axial-grid");
    let o = simulate(&s);
    assert_eq!(o.status, Status::Ok, "{:?}", o.error);
    assert_eq!(o.axial_model, "axial-grid");
    // The default grid: 20 cells per axial wavelength at 2·f_ref, at least 8 (here, with the
    // Strouhal frequency at 3 m/s as f_ref, not clamped by the step).
    let s = scene("[model]\naxial = \"axial-grid\"\n[wind]\nspeed_mps = 3.0\n").unwrap();
    let m = aeolian_solver::run::tier::axial_cells(&s);
    let want = (20.0 * 100.0 * 2.0 * s.reference_frequency_hz()
        / s.conductor.axial_wave_speed_mps())
    .ceil()
    .max(8.0) as usize;
    assert_eq!(m, want);
    let s = scene("[model]\naxial = \"axial-grid\"\naxial_cells = 5\n[wind]\nspeed_mps = 3.0\n")
        .unwrap();
    assert_eq!(aeolian_solver::run::tier::axial_cells(&s), 5);
    let e = scene("[model]\naxial = \"axial-grid\"\naxial_cells = 0\n").unwrap_err();
    assert!(e.contains("model.axial_cells"), "{e}");
    let e = scene("[model]\naxial = \"quasi-static\"\naxial_cells = 5\n").unwrap_err();
    assert!(e.contains("model.axial_cells"), "{e}");
    let e = scene("[model]\naxial = \"axial-grid\"\n[mesh]\nelement_length_m = 1.0\n")
        .map(|_| ())
        .and_then(|_| scene("[model]\naxial = \"axial-grid\"\naxial_cells = 101\n[mesh]\nelement_length_m = 1.0\n").map(|_| ()))
        .unwrap_err();
    assert!(e.contains("model.axial_cells"), "{e}");
    // Cells finer than the step resolves (Δa < c_ax·Δt) are refused.
    let e = scene("[model]\naxial = \"axial-grid\"\naxial_cells = 90\n[mesh]\nelement_length_m = 1.0\n[time]\nduration_s = 1.0\nstep_s = 2.0e-3\n").unwrap_err();
    assert!(
        e.contains("model.axial_cells") && e.contains("too fine"),
        "{e}"
    );
    let text = "[conductor]\npreset = \"LGJ-500/45-paper\"\n[span]\nlength_m = 100.0\ntension_pct_rts = 18.0\ngravity = true\ndimensions = 3\n[time]\nduration_s = 1.0\n[model]\naxial = \"axial-grid\"\n";
    let e = Scene::from_toml_str(text, "g.toml", &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("model.axial") && e.contains("span.gravity"),
        "{e}"
    );
}

#[test]
fn the_cells_are_of_one_length_and_cover_the_span() {
    use aeolian_solver::kernel::axial_grid::cell_bounds;
    for (ne, want) in [
        (1600, 144),
        (100, 11),
        (100, 8),
        (100, 40),
        (7, 3),
        (10, 1),
        (10, 10),
    ] {
        let (m, b) = cell_bounds(ne, want);
        let q = ne / want;
        assert_eq!(b.len(), m + 1);
        assert_eq!((b[0], b[m]), (0, ne), "{ne} bars, {want} cells");
        assert!(m >= want, "{m} cells for {want} wanted");
        // Interior cells q bars; the ends share the remainder, each less than q more.
        for j in 1..m.saturating_sub(1) {
            assert_eq!(b[j + 1] - b[j], q, "cell {j} of {ne} bars, {want} cells");
        }
        let (first, last) = (b[1] - b[0], b[m] - b[m - 1]);
        if m > 1 {
            assert!(
                first >= q && last >= q && first + last - 2 * q < q,
                "{first} {last} {q}"
            );
            assert!(
                last - first <= 1,
                "the remainder split evenly: {first}, {last}"
            );
        }
    }
}
