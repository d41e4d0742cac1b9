//! A plain, straightforward implementation of the same step (array of structs, one loop over
//! bars scattering forces, one over particles), kept as the benchmark's yardstick and as an
//! independent check of the fast kernel.

/// One particle of the reference chain.
#[derive(Clone, Copy, Debug, Default)]
pub struct Particle {
    pub pos: [f64; 2],
    pub prev: [f64; 2],
    pub force: [f64; 2],
    pub fixed: bool,
}

/// Reference chain with the band-limited Scanlan force optional (`None` = no wind).
pub struct ReferenceChain {
    pub particles: Vec<Particle>,
    pub l0_m: f64,
    pub tension_n: f64,
    pub ea_n: f64,
    pub mass_kg: f64,
}

impl ReferenceChain {
    pub fn from_chain(ch: &crate::kernel::chain::Chain) -> Self {
        let n = ch.particles();
        let particles = (0..n)
            .map(|i| Particle {
                pos: [ch.x[i], ch.y[i]],
                prev: [ch.xp[i], ch.yp[i]],
                force: [0.0; 2],
                fixed: i == 0 || i == n - 1,
            })
            .collect();
        ReferenceChain {
            particles,
            l0_m: ch.l0_m,
            tension_n: ch.tension_n,
            ea_n: ch.k_n_per_m * ch.l0_m,
            mass_kg: ch.mass_kg,
        }
    }

    /// One step of paper eq. 20 with mass-proportional damping μ and per-particle extra
    /// transverse forces from `extra(i, y_n, y_{n−1})`.
    pub fn step(
        &mut self,
        dt_s: f64,
        mu_per_s: f64,
        mut extra: impl FnMut(usize, f64, f64) -> f64,
    ) {
        for p in self.particles.iter_mut() {
            p.force = [0.0, 0.0];
        }
        for j in 0..self.particles.len() - 1 {
            let (a, b) = (self.particles[j].pos, self.particles[j + 1].pos);
            let d = [b[0] - a[0], b[1] - a[1]];
            let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
            let n = self.tension_n + self.ea_n * (l - self.l0_m) / self.l0_m;
            let e = [d[0] / l, d[1] / l];
            for k in 0..2 {
                self.particles[j].force[k] += n * e[k];
                self.particles[j + 1].force[k] -= n * e[k];
            }
        }
        let den = 2.0 + mu_per_s * dt_s;
        for (i, p) in self.particles.iter_mut().enumerate() {
            if p.fixed {
                continue;
            }
            p.force[1] += extra(i, p.pos[1], p.prev[1]);
            for k in 0..2 {
                let next = 2.0 / den * dt_s * dt_s * p.force[k] / self.mass_kg
                    + 4.0 / den * p.pos[k]
                    - (2.0 - mu_per_s * dt_s) / den * p.prev[k];
                p.prev[k] = p.pos[k];
                p.pos[k] = next;
            }
        }
    }
}
