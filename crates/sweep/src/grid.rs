//! Grid expansion: the product of a grid's dimensions, in a fixed order, with the "none"
//! damper rule.

use crate::spec::{Grid, Sweep};
use std::collections::{BTreeMap, HashSet};

/// One grid point: the scene keys it sets (fixed overrides and axis values), before resolving.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Index of its grid in the sweep.
    pub grid: usize,
    /// Scene key → value; the keys of one grid are distinct, so their order does not matter.
    pub values: BTreeMap<String, toml::Value>,
}

/// Every point of every grid, in order: grids in file order; within a grid, dimensions in order
/// (the `axes` sorted by path, then the `[[zip]]` groups), the last varying fastest.
///
/// The "none" rule: at a point whose `dampers.type` is "none", the other `dampers.*` keys are
/// dropped (there is no damper to place), and the points that become equal are kept once. So
/// `dampers.type = ["none", "FR-3"]` × `dampers.position_m = [1, 2]` is 3 points, not 4.
pub fn expand(sweep: &Sweep) -> Vec<Point> {
    shard_points(sweep, (0, 1))
}

/// The points of shard `k` of `n`, in order: those whose raw index (its position in the product
/// of all grids, before the "none" rule) is k mod n. Neither time nor memory depends on the
/// grid's size beyond the shard's points: nothing is materialized but them, and the "none" rule
/// and repeated values are decided per dimension index ([`GridIndex`]), not by a set of every
/// point seen.
pub fn shard_points(sweep: &Sweep, (k, n): (usize, usize)) -> Vec<Point> {
    let mut out = Vec::new();
    let mut offset = 0usize;
    for (gi, g) in sweep.grids.iter().enumerate() {
        let ix = GridIndex::new(g);
        // The first raw index of this grid that falls in shard k.
        let first = (k + n - offset % n) % n;
        let mut r = first;
        while r < ix.total {
            if let Some(idx) = ix.kept(r) {
                out.push(ix.point(gi, g, &idx));
            }
            r += n;
        }
        offset += ix.total;
    }
    out
}

/// The number of points of a sweep (after the "none" rule and repeated values), counted
/// without building them.
pub fn count_points(sweep: &Sweep) -> usize {
    sweep
        .grids
        .iter()
        .map(|g| {
            let ix = GridIndex::new(g);
            (0..ix.total).filter(|&r| ix.kept(r).is_some()).count()
        })
        .sum()
}

/// One grid's points by raw index. A point is kept when it is the first (in grid order) of the
/// points equal to it; as the order is lexicographic over the dimensions, that is when each
/// dimension's index is the first with the same values there: all the dimension's values for a
/// point with a damper, its values less the `dampers.*` keys (but `dampers.type`) at a "none"
/// point, which drops them.
pub struct GridIndex {
    lens: Vec<usize>,
    total: usize,
    /// Per dimension and index: the first index with the same values.
    first_full: Vec<Vec<bool>>,
    /// The same over the values a "none" point keeps.
    first_none: Vec<Vec<bool>>,
    /// Whether a point is "none": fixed by the grid's `set`, or by one dimension's index.
    none_fixed: bool,
    none_dim: Option<(usize, Vec<bool>)>,
}

fn kept_by_none(path: &str) -> bool {
    path == "dampers.type" || !path.starts_with("dampers.")
}

fn is_none(v: &toml::Value) -> bool {
    v.as_str() == Some("none")
}

impl GridIndex {
    /// The index of grid `g`.
    pub fn new(g: &Grid) -> GridIndex {
        let lens: Vec<usize> = g.dims.iter().map(|d| d.len()).collect();
        let total = lens.iter().product();
        let firsts = |keep: fn(&str) -> bool| -> Vec<Vec<bool>> {
            g.dims
                .iter()
                .map(|d| {
                    let mut seen: HashSet<String> = HashSet::new();
                    (0..d.len())
                        .map(|i| {
                            let key = d
                                .axes
                                .iter()
                                .filter(|a| keep(&a.path))
                                .map(|a| format!("{}={}", a.path, a.values[i]))
                                .collect::<Vec<_>>()
                                .join("\u{1f}");
                            seen.insert(key)
                        })
                        .collect()
                })
                .collect()
        };
        let none_dim = g.dims.iter().enumerate().find_map(|(di, d)| {
            let a = d.axes.iter().find(|a| a.path == "dampers.type")?;
            Some((di, a.values.iter().map(is_none).collect()))
        });
        let none_fixed = none_dim.is_none()
            && g.set
                .iter()
                .any(|f| f.path == "dampers.type" && is_none(&f.value));
        GridIndex {
            total,
            first_full: firsts(|_| true),
            first_none: firsts(kept_by_none),
            none_fixed,
            none_dim,
            lens,
        }
    }

    /// The dimension indices of raw index `r` if its point is kept.
    pub fn kept(&self, mut r: usize) -> Option<Vec<usize>> {
        let mut idx = vec![0usize; self.lens.len()];
        for k in (0..self.lens.len()).rev() {
            idx[k] = r % self.lens[k];
            r /= self.lens[k];
        }
        let none = self.none_fixed || self.none_dim.as_ref().is_some_and(|(d, v)| v[idx[*d]]);
        let first = if none {
            &self.first_none
        } else {
            &self.first_full
        };
        idx.iter()
            .enumerate()
            .all(|(d, &i)| first[d][i])
            .then_some(idx)
    }

    /// The point at dimension indices `idx` of grid `g` (number `gi`).
    pub fn point(&self, gi: usize, g: &Grid, idx: &[usize]) -> Point {
        let mut values: BTreeMap<String, toml::Value> = g
            .set
            .iter()
            .map(|f| (f.path.clone(), f.value.clone()))
            .collect();
        for (d, &i) in g.dims.iter().zip(idx) {
            for a in &d.axes {
                values.insert(a.path.clone(), a.values[i].clone());
            }
        }
        if values.get("dampers.type").is_some_and(is_none) {
            values.retain(|k, _| kept_by_none(k));
        }
        Point { grid: gi, values }
    }
}

/// A readable one-line form of a point, for error messages: `wind.speed_mps=2, dampers.type="FR-3"`.
pub fn describe(p: &Point) -> String {
    if p.values.is_empty() {
        return "the base scene".into();
    }
    p.values
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(", ")
}
