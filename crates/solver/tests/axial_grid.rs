//! The axial-grid tier (`model.axial = "axial-grid"`, kernel/axial_grid.rs).

use aeolian_solver::kernel::axial_grid::AxialGridChain;
use aeolian_solver::kernel::body::Body;
use aeolian_solver::kernel::chain::Chain;
use aeolian_solver::kernel::coef::{Coef, PowerSums};
use aeolian_solver::kernel::isa::Isa;
use aeolian_solver::kernel::loads::{NoLoads, NoWind};

const M: f64 = 1.688;
const EA: f64 = 6.3e10 * 531.68e-6;
const T25: f64 = 0.25 * 128_100.0;

/// A chain of `ne` bars on `l` m with two neighbouring modes mixed (a beating mixture).
fn mixture(l: f64, ne: usize, n: usize, amp: f64) -> Chain {
    let mut ch = Chain::new(l, ne, T25, EA, M);
    for i in 1..ne {
        let s = ch.station_m(i) / l * std::f64::consts::PI;
        ch.y[i] = amp * ((n as f64 * s).sin() + 0.7 * ((n + 1) as f64 * s).sin());
    }
    ch.yp.copy_from_slice(&ch.y);
    ch
}

fn free(b: &mut AxialGridChain, dt: f64, steps: usize) -> (Vec<f64>, f64, f64) {
    let (mut tmin, mut tmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let co = Coef::new(dt, 0.0, b.c.mass_kg);
    let mut fw = vec![0.0; b.c.elements() - 1];
    let mut sums = PowerSums::default();
    let mut e = Vec::new();
    for k in 0..steps {
        b.advance(Isa::detect(), &mut NoWind, &mut NoLoads, &mut fw, &co, k as f64 * dt, 1, false, &mut sums);
        e.push(b.energy_j(dt));
        for &t in &b.tension_n {
            tmin = tmin.min(t);
            tmax = tmax.max(t);
        }
    }
    (e, tmin / T25, tmax / T25)
}

#[test]
fn probe_energy() {
    let (l, f) = (200.0, 40.0);
    let c = (T25 / M).sqrt();
    let dx = c / f / 20.0;
    let ne = (l / dx).ceil() as usize;
    let n = (2.0 * l * f / c).round() as usize;
    let cax = (EA / M).sqrt();
    for &amp in &[0.005, 0.01, 0.02] { for &cells in &[1usize, 8, 72] {
        for &fac in &[1.0, 0.5, 0.2] {
            let dt = fac * 0.8 * (l / ne as f64) / c;
            let mut b = AxialGridChain::new(mixture(l, ne, n, amp), EA, cells, dt, cax);
            let (e, tmin, tmax) = free(&mut b, dt, (3.0 / dt) as usize);
            let e0 = e[0];
            let mx = e.iter().fold(0.0f64, |m, v| m.max((v / e0 - 1.0).abs()));
            let ymax = b.c.y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            print!("amp {amp} ");
            println!("cells {cells} dt {dt:.2e} sub {} e0 {e0:.3} maxrel {mx:.3e} ymax {ymax:.4} T/H0 {tmin:.3}..{tmax:.3}", b.sub_steps);
        }
    }
}
}
