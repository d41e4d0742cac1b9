//! [`LineVec`]: a fixed-length `f64` array one chosen entry of which starts a 64-byte cache line,
//! for the arrays the vector loops stream (the chain's, the wind's state).

use std::ops::{Deref, DerefMut};

/// f64 entries in a 64-byte cache line (one AVX-512 vector).
const LINE: usize = 8;

/// `len` f64 whose entry `lead` starts a 64-byte cache line, so that a vector loop from `lead`
/// reads and writes it without splitting lines: an AVX-512 load or store that is not aligned
/// splits one (docs/performance.md, the kernel). A slice through `Deref`; its length is fixed.
/// A clone is placed afresh, so it keeps the alignment; `std::mem::swap` of two with the same
/// `lead` keeps both.
pub struct LineVec {
    buf: Vec<f64>,
    off: usize,
    len: usize,
    lead: usize,
}

impl LineVec {
    /// A copy of `v` with entry `lead` at the start of a line.
    pub fn from_slice(lead: usize, v: &[f64]) -> Self {
        let mut l = Self::filled(lead, v.len(), 0.0);
        l.copy_from_slice(v);
        l
    }
    /// `len` zeros with entry `lead` at the start of a line.
    pub fn zeros(lead: usize, len: usize) -> Self {
        Self::filled(lead, len, 0.0)
    }
    /// `len` copies of `value` with entry `lead` at the start of a line.
    pub fn filled(lead: usize, len: usize, value: f64) -> Self {
        let buf = vec![value; len + LINE - 1];
        // An f64 allocation is at least 8-byte aligned: entry `lead` is 0..=7 entries from a line.
        let at = buf.as_ptr() as usize / std::mem::size_of::<f64>() + lead;
        let off = (LINE - at % LINE) % LINE;
        LineVec {
            buf,
            off,
            len,
            lead,
        }
    }
    /// The entry that starts a cache line.
    pub fn lead(&self) -> usize {
        self.lead
    }
}

impl Deref for LineVec {
    type Target = [f64];
    #[inline(always)]
    fn deref(&self) -> &[f64] {
        &self.buf[self.off..self.off + self.len]
    }
}

impl DerefMut for LineVec {
    #[inline(always)]
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.buf[self.off..self.off + self.len]
    }
}

impl<'a> IntoIterator for &'a LineVec {
    type Item = &'a f64;
    type IntoIter = std::slice::Iter<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl<'a> IntoIterator for &'a mut LineVec {
    type Item = &'a mut f64;
    type IntoIter = std::slice::IterMut<'a, f64>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter_mut()
    }
}

impl Clone for LineVec {
    fn clone(&self) -> Self {
        LineVec::from_slice(self.lead, self)
    }
}

impl std::fmt::Debug for LineVec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl PartialEq for LineVec {
    fn eq(&self, other: &Self) -> bool {
        **self == **other
    }
}

/// A per-particle state kept at two steps, n−1 and n−2, as two [`LineVec`]s: a step reads the
/// one and writes its newest values over the other ([`LinePair::split`]), then
/// [`LinePair::rotate`] makes the written one the newer. Rotating flips an index: no array
/// moves, nor the two vectors' headers, whose `std::mem::swap` the compiler made through a
/// store that the next load could not forward from (a stall every step, docs/performance.md).
pub struct LinePair {
    v: [LineVec; 2],
    newer: usize,
}

impl LinePair {
    /// Both steps' values `len` zeros, entry `lead` at the start of a line.
    pub fn zeros(lead: usize, len: usize) -> Self {
        LinePair {
            v: [LineVec::zeros(lead, len), LineVec::zeros(lead, len)],
            newer: 0,
        }
    }
    /// The first `n` values at step n−1 (to read) and at step n−2 (to overwrite with step n's).
    #[inline(always)]
    pub fn split(&mut self, n: usize) -> (&[f64], &mut [f64]) {
        let [a, b] = &mut self.v;
        let (newer, older) = if self.newer == 0 { (a, b) } else { (b, a) };
        (&newer[..n], &mut older[..n])
    }
    /// After a step: the values it wrote become the newer (step n−1 of the next step).
    #[inline(always)]
    pub fn rotate(&mut self) {
        self.newer ^= 1;
    }
}

#[cfg(test)]
mod tests {
    use super::{LinePair, LineVec};

    #[test]
    fn a_pair_reads_what_the_step_before_wrote() {
        let mut p = LinePair::zeros(0, 5);
        for step in 1..=4 {
            let (newer, older) = p.split(5);
            // Two steps back is what the step before last wrote (zeros at the start).
            let two_back = if step > 2 { (step - 2) as f64 } else { 0.0 };
            let one_back = if step > 1 { (step - 1) as f64 } else { 0.0 };
            assert!(older.iter().all(|&v| v == two_back));
            assert!(newer.iter().all(|&v| v == one_back));
            older.fill(step as f64);
            p.rotate();
        }
    }

    #[test]
    fn lead_starts_a_line_and_clones_keep_it() {
        for lead in 0..10 {
            for len in [lead + 1, lead + 9, 301] {
                let v: Vec<f64> = (0..len).map(|i| i as f64).collect();
                let l = LineVec::from_slice(lead, &v);
                let c = l.clone();
                for a in [&l, &c] {
                    assert_eq!(a.as_ptr().wrapping_add(lead) as usize % 64, 0);
                    assert_eq!(&a[..], &v[..]);
                }
            }
        }
    }
}
