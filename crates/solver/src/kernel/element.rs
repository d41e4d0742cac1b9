//! The bar element: axial force from the pure deformation, in total form (paper eq. 18).

/// Force of one bar on its left particle, given the bar vector `(dx, dy)` = x_B − x_A.
///
/// `N = T0 + EA·(l − l0)/l0` along the current unit vector e = (dx, dy)/l: the rigid-body part of
/// the motion drops out because only the length enters (paper eq. 18, docs/physics.md §2). Returns
/// `N·e` (the force on A; B gets the opposite). `k_n_per_m` is EA/l0.
#[inline(always)]
pub fn bar_force(dx: f64, dy: f64, t0_n: f64, k_n_per_m: f64, l0_m: f64) -> (f64, f64) {
    let l = (dx * dx + dy * dy).sqrt();
    let s = (t0_n + k_n_per_m * (l - l0_m)) / l;
    (s * dx, s * dy)
}

/// Forces `N·e` of all bars of a chain (pass 1 of the step). `fx.len() == x.len() − 1`.
#[inline(always)]
pub fn chain_forces(
    x: &[f64],
    y: &[f64],
    fx: &mut [f64],
    fy: &mut [f64],
    t0_n: f64,
    k_n_per_m: f64,
    l0_m: f64,
) {
    let n = fx.len();
    let (xa, xb, ya, yb) = (&x[..n], &x[1..n + 1], &y[..n], &y[1..n + 1]);
    let fy = &mut fy[..n];
    for j in 0..n {
        let (a, b) = bar_force(xb[j] - xa[j], yb[j] - ya[j], t0_n, k_n_per_m, l0_m);
        fx[j] = a;
        fy[j] = b;
    }
}

/// Strain energy stored in one bar, J: ∫N dl = T0 (l − l0) + ½ (EA/l0)(l − l0)².
pub fn bar_energy(dx: f64, dy: f64, t0_n: f64, k_n_per_m: f64, l0_m: f64) -> f64 {
    let e = (dx * dx + dy * dy).sqrt() - l0_m;
    t0_n * e + 0.5 * k_n_per_m * e * e
}
