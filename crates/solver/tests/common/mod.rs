//! Helpers shared by the solver's integration tests.

/// Mean period of `y` from its upward zero crossings (linear interpolation between samples), s.
pub fn period_s(y: &[f64], dt: f64) -> f64 {
    let mut first = None;
    let mut last = 0.0;
    let mut count = 0usize;
    for k in 1..y.len() {
        if y[k - 1] < 0.0 && y[k] >= 0.0 {
            let t = (k as f64 - 1.0 + y[k - 1] / (y[k - 1] - y[k])) * dt;
            if first.is_none() {
                first = Some(t);
            } else {
                count += 1;
            }
            last = t;
        }
    }
    assert!(count >= 10, "only {count} periods");
    (last - first.unwrap()) / count as f64
}
