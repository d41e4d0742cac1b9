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
    let mut out = Vec::new();
    for (gi, g) in sweep.grids.iter().enumerate() {
        expand_grid(gi, g, &mut out);
    }
    out
}

fn expand_grid(gi: usize, g: &Grid, out: &mut Vec<Point>) {
    let n: usize = g.dims.iter().map(|d| d.len()).product();
    let mut seen: HashSet<String> = HashSet::new();
    let mut idx = vec![0usize; g.dims.len()];
    for _ in 0..n {
        let mut values: BTreeMap<String, toml::Value> = g
            .set
            .iter()
            .map(|f| (f.path.clone(), f.value.clone()))
            .collect();
        for (d, &i) in g.dims.iter().zip(&idx) {
            for a in &d.axes {
                values.insert(a.path.clone(), a.values[i].clone());
            }
        }
        if values.get("dampers.type").and_then(|v| v.as_str()) == Some("none") {
            values.retain(|k, _| k == "dampers.type" || !k.starts_with("dampers."));
        }
        // A canonical text of the point for the duplicate check (BTreeMap order is fixed).
        let key = values
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join("\u{1f}");
        if seen.insert(key) {
            out.push(Point { grid: gi, values });
        }
        // Odometer increment, last dimension fastest.
        for k in (0..idx.len()).rev() {
            idx[k] += 1;
            if idx[k] < g.dims[k].len() {
                break;
            }
            idx[k] = 0;
        }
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
