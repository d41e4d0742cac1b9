//! The one random generator of the crate: splitmix64, fixed and documented, so a seed means the
//! same start forever.

/// One draw of splitmix64 as a uniform number in [0, 1). Used by `initial.kind = "random"` and
/// the wake oscillator's initial q.
pub fn splitmix64_unit(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}
