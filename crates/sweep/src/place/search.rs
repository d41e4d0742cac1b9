//! The search for one candidate (docs/placement.md §2): the energy balance brackets, the time
//! domain decides; Brent (one damper per end) or Nelder–Mead (two) from argmin refine the
//! position on the worst case over the winds that can be the worst.
//!
//! Winds that cannot be the worst are not run at every position: after the first position has
//! every wind, the *active* winds are those within [`ACTIVE_FRACTION`] of its worst. The search
//! runs only them. At the optimum every other wind whose value, predicted from its run at the
//! first position scaled by the energy balance's change between the two positions, reaches
//! [`VERIFY_FRACTION`] of the objective is run; if one of them turns out the worst, it joins the
//! active winds and the search goes on from there. The rest are reported as predicted, with
//! their largest predicted share.

use super::ebm_map::{Bracket, EbmMap};
use super::evaluate::Runner;
use super::study::{Candidate, Method, Study};
use anyhow::Result;
use argmin::core::{CostFunction, Executor};
use argmin::solver::brent::BrentOpt;
use argmin::solver::neldermead::NelderMead;
use std::cell::RefCell;
use std::collections::BTreeMap;

/// A wind joins the active set when its value at the first position is at least this share of
/// that position's worst.
pub const ACTIVE_FRACTION: f64 = 0.7;
/// At the optimum, a wind not run there is run when its predicted value reaches this share of the
/// objective.
pub const VERIFY_FRACTION: f64 = 0.6;
/// Most Brent or Nelder–Mead iterations of one refinement on the time domain (each costs runs),
/// and on the energy balance alone (each costs milliseconds).
const MAX_ITERS: u64 = 12;
const MAX_ITERS_EBM: u64 = 100;
/// Most refinements (each new worst wind found at the optimum starts one more).
const MAX_ROUNDS: usize = 3;
/// A failed run's objective inside an optimiser (finite, so parabolic steps stay defined).
const FAILED: f64 = 1e30;

/// One position the time domain ran.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// Positions from the clamp, m.
    pub positions_m: Vec<f64>,
    /// Worst over the winds run there.
    pub worst: f64,
    /// How many of the study's winds were run there.
    pub winds_run: usize,
}

/// What the search found for one candidate.
#[derive(Clone, Debug)]
pub struct Found {
    pub positions_m: Vec<f64>,
    /// The worst case over the winds run at the optimum (time domain; the energy balance's with
    /// `method = "ebm"`).
    pub objective: f64,
    pub worst_wind_speed_mps: Option<f64>,
    /// The energy balance's worst case at `positions_m`.
    pub ebm_objective: f64,
    /// The energy balance's own optimum and value.
    pub ebm_positions_m: Vec<f64>,
    pub ebm_optimum: f64,
    /// Time-domain runs this candidate asked for (stored or computed).
    pub runs: usize,
    /// Winds run at the optimum; the others were predicted (see the module docs).
    pub winds_run_at_optimum: usize,
    pub winds_predicted: usize,
    /// The largest predicted value of a wind not run, as a share of the objective.
    pub largest_predicted_share: Option<f64>,
    /// Runs at the optimum that failed (their wind counts as infinitely bad).
    pub failed_at_optimum: usize,
    pub evaluations: Vec<Evaluation>,
    /// The energy balance's worst case along the first damper's position (the others at the
    /// optimum), for the plot.
    pub ebm_curve: Vec<(f64, f64)>,
}

/// Snaps a position to the millimetre (the searches' positions, and so their run ids, are
/// reproducible).
fn snap(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// The nearest allowed configuration: each position in the candidate's range, sorted, two at one
/// end at least `spacing` apart, snapped to the millimetre.
pub fn project(c: &Candidate, spacing: f64, xs: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = xs.iter().map(|x| x.clamp(c.min_m, c.max_m)).collect();
    v.sort_by(f64::total_cmp);
    if v.len() == 2 && v[1] - v[0] < spacing {
        let mid = 0.5 * (v[0] + v[1]);
        let (mut a, mut b) = (mid - 0.5 * spacing, mid + 0.5 * spacing);
        if a < c.min_m {
            b += c.min_m - a;
            a = c.min_m;
        }
        if b > c.max_m {
            a -= b - c.max_m;
            b = c.max_m;
        }
        v = vec![a, b];
    }
    let s: Vec<f64> = v.iter().map(|&x| snap(x)).collect();
    if s.len() == 2 && s[1] - s[0] < spacing - 1e-9 {
        // Snapping took the pair under the spacing by a fraction of a millimetre.
        return vec![s[0], snap(s[0] + spacing).max(s[1])];
    }
    s
}

/// The search's state: the time domain (or none, for the energy balance alone), what each
/// position gave at each wind.
struct Ctx<'s, 't> {
    study: &'s Study,
    cand: usize,
    map: &'s EbmMap<'s>,
    td: Option<&'t mut dyn Runner>,
    /// Positions (mm-snapped, as bits) → wind → objective.
    seen: BTreeMap<Vec<u64>, BTreeMap<usize, f64>>,
    active: Vec<usize>,
    /// Scale of the costs the optimisers see (the first worst case), so tolerances are relative.
    scale: f64,
}

fn key(xs: &[f64]) -> Vec<u64> {
    xs.iter().map(|x| x.to_bits()).collect()
}

/// The positions a [`key`] stands for.
fn unkey(k: &[u64]) -> Vec<f64> {
    k.iter().map(|b| f64::from_bits(*b)).collect()
}

/// Winds not run at a position, with their predicted values there.
type Predicted = Vec<(usize, f64)>;

/// The points with every active wind run, with what each wind gave there.
fn complete<'a>(
    seen: &'a BTreeMap<Vec<u64>, BTreeMap<usize, f64>>,
    active: &'a [usize],
) -> impl Iterator<Item = (&'a Vec<u64>, &'a BTreeMap<usize, f64>)> + 'a {
    seen.iter()
        .filter(move |(_, m)| active.iter().all(|w| m.contains_key(w)))
}

/// The worst of some values (0 for none; infinite when one is).
fn worst_of(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, f64::max)
}

impl Ctx<'_, '_> {
    /// The values at `xs` for `winds` (running what is missing).
    fn values(&mut self, xs: &[f64], winds: &[usize]) -> Result<Vec<f64>> {
        let have = self.seen.get(&key(xs)).cloned().unwrap_or_default();
        let missing: Vec<usize> = winds
            .iter()
            .copied()
            .filter(|w| !have.contains_key(w))
            .collect();
        if !missing.is_empty() {
            let got: Vec<f64> = match self.td.as_deref_mut() {
                Some(td) => td
                    .eval(self.cand, xs, &missing)?
                    .iter()
                    .map(|f| f.objective())
                    .collect(),
                None => {
                    let all = self.map.per_wind(xs);
                    missing.iter().map(|&w| all[w]).collect()
                }
            };
            let e = self.seen.entry(key(xs)).or_default();
            for (w, v) in missing.iter().zip(got) {
                e.insert(*w, v);
            }
        }
        let e = &self.seen[&key(xs)];
        Ok(winds.iter().map(|w| e[w]).collect())
    }

    /// The worst over the active winds at (the projection of) `xs`, lazily on the time domain:
    /// the winds are run one at a time, the likeliest worst first (by their order at the best
    /// point so far), and once one exceeds the best point's worst the point cannot be the best,
    /// so the rest are not run and that value (a lower bound of the worst) is returned.
    fn active_worst(&mut self, xs: &[f64]) -> Result<f64> {
        let xs = project(
            &self.study.candidates[self.cand],
            self.study.spacing_min_m,
            xs,
        );
        let active = self.active.clone();
        if self.td.is_none() {
            return Ok(worst_of(self.values(&xs, &active)?));
        }
        let (order, bound) = match self.best_active() {
            Some((k, v)) => {
                let m = &self.seen[&k];
                let mut o = active.clone();
                o.sort_by(|a, b| m[b].total_cmp(&m[a]).then(a.cmp(b)));
                (o, v)
            }
            None => (active, f64::INFINITY),
        };
        let mut worst: f64 = 0.0;
        for w in order {
            worst = worst.max(self.values(&xs, &[w])?[0]);
            if worst > bound {
                break;
            }
        }
        Ok(worst)
    }

    /// The point with every active wind run whose worst over them is lowest, and that worst.
    fn best_active(&self) -> Option<(Vec<u64>, f64)> {
        complete(&self.seen, &self.active)
            .map(|(k, m)| (k.clone(), worst_of(self.active.iter().map(|w| m[w]))))
            .min_by(|a, b| a.1.total_cmp(&b.1).then_with(|| a.0.cmp(&b.0)))
    }

    /// The best position seen with every active wind run, and its worst case over every wind
    /// run there (a point known to be bad at another wind is not the best).
    fn best(&self) -> Option<(Vec<f64>, f64)> {
        complete(&self.seen, &self.active)
            .map(|(k, m)| (unkey(k), worst_of(m.values().copied())))
            .min_by(|a, b| {
                a.1.total_cmp(&b.1)
                    .then_with(|| a.0.partial_cmp(&b.0).unwrap())
            })
    }
}

/// The optimisers' view of the search: a cost of the positions, errors kept aside.
struct Problem<'c, 's, 't> {
    ctx: &'c RefCell<Ctx<'s, 't>>,
    error: &'c RefCell<Option<anyhow::Error>>,
}

impl Problem<'_, '_, '_> {
    fn cost_of(&self, xs: &[f64]) -> f64 {
        if self.error.borrow().is_some() {
            return FAILED;
        }
        let mut ctx = self.ctx.borrow_mut();
        match ctx.active_worst(xs) {
            Ok(v) if v.is_finite() => v / ctx.scale,
            Ok(_) => FAILED,
            Err(e) => {
                *self.error.borrow_mut() = Some(e);
                FAILED
            }
        }
    }
}

impl CostFunction for Problem<'_, '_, '_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, argmin::core::Error> {
        Ok(self.cost_of(&[*x]))
    }
}

/// Nelder–Mead's view: two positions.
struct Problem2<'c, 's, 't>(Problem<'c, 's, 't>);

impl CostFunction for Problem2<'_, '_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(self.0.cost_of(x))
    }
}

/// Refines around `start` inside `bracket` on the active winds.
fn refine(ctx: &RefCell<Ctx>, start: &[f64], bracket: &Bracket) -> Result<()> {
    let error = RefCell::new(None);
    let tol = ctx.borrow().study.tolerance_m;
    let iters = if ctx.borrow().td.is_some() {
        MAX_ITERS
    } else {
        MAX_ITERS_EBM
    };
    let problem = Problem { ctx, error: &error };
    if start.len() == 1 {
        let (lo, hi) = (
            bracket.lo_m[0].min(start[0] - tol),
            bracket.hi_m[0].max(start[0] + tol),
        );
        let c = &ctx.borrow().study.candidates[ctx.borrow().cand].clone();
        let (lo, hi) = (lo.max(c.min_m), hi.min(c.max_m));
        // Brent's answer is within 3·tol of a local minimum: tol = tolerance/3.
        let solver = BrentOpt::new(lo, hi).set_tolerance(1e-8, tol / 3.0);
        Executor::new(problem, solver)
            .configure(|s| s.max_iters(iters))
            .run()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    } else {
        let d = (0.25 * (bracket.hi_m[0] - bracket.lo_m[0])).max(4.0 * tol);
        let simplex = vec![
            start.to_vec(),
            vec![start[0] + d, start[1]],
            vec![start[0], start[1] + d],
        ];
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(1e-3)
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        Executor::new(Problem2(problem), solver)
            .configure(|s| s.max_iters(iters))
            .run()
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    match error.into_inner() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// Verification at `best` (see the module docs): runs the winds not run there whose prediction
/// reaches [`VERIFY_FRACTION`] of its worst; returns those that turned out worse than that worst,
/// and the winds left predicted with their predicted values.
fn verify(
    ctx: &RefCell<Ctx>,
    best: &[f64],
    v0: &[f64],
    ebm0: &[f64],
) -> Result<(Vec<usize>, Predicted)> {
    let ebm_b = ctx.borrow().map.per_wind(best);
    let have = ctx.borrow().seen[&key(best)].clone();
    let worst_b = worst_of(have.values().copied());
    let mut to_run = Vec::new();
    let mut predicted = Vec::new();
    for w in 0..v0.len() {
        if have.contains_key(&w) {
            continue;
        }
        let ratio = if ebm0[w] > 0.0 && ebm0[w].is_finite() {
            ebm_b[w] / ebm0[w]
        } else {
            1.0
        };
        let p = v0[w] * ratio;
        if !p.is_finite() || p >= VERIFY_FRACTION * worst_b {
            to_run.push(w);
        } else {
            predicted.push((w, p));
        }
    }
    let got = if to_run.is_empty() {
        vec![]
    } else {
        ctx.borrow_mut().values(best, &to_run)?
    };
    let new_worst = to_run
        .iter()
        .zip(&got)
        .filter(|(_, v)| **v > worst_b)
        .map(|(w, _)| *w)
        .collect();
    Ok((new_worst, predicted))
}

/// Searches one candidate. `td` is the time domain (`None` with `method = "ebm"`).
pub fn search(study: &Study, cand: usize, td: Option<&mut dyn Runner>) -> Result<Found> {
    let c = &study.candidates[cand];
    let map = EbmMap::new(study, c)?;
    let brackets = map.brackets();
    let all: Vec<usize> = (0..study.winds_mps.len()).collect();
    let first = brackets.first().cloned().unwrap_or_else(|| Bracket {
        at_m: (0..c.per_end)
            .map(|j| c.min_m + j as f64 * study.spacing_min_m)
            .collect(),
        value: f64::INFINITY,
        lo_m: vec![c.min_m; c.per_end],
        hi_m: vec![c.max_m; c.per_end],
    });
    let x0 = project(c, study.spacing_min_m, &first.at_m);
    let method = if td.is_some() {
        study.method
    } else {
        Method::Ebm
    };
    let ctx = RefCell::new(Ctx {
        study,
        cand,
        map: &map,
        td,
        seen: BTreeMap::new(),
        active: all.clone(),
        scale: 1.0,
    });

    // The first position, every wind: the active winds.
    let v0 = ctx.borrow_mut().values(&x0, &all)?;
    let worst0 = worst_of(v0.iter().copied());
    {
        let mut cx = ctx.borrow_mut();
        cx.scale = if worst0.is_finite() && worst0 > 0.0 {
            worst0
        } else {
            1.0
        };
        if method == Method::TimeDomain {
            cx.active = all
                .iter()
                .copied()
                .filter(|&w| !v0[w].is_finite() || v0[w] >= ACTIVE_FRACTION * worst0)
                .collect();
        }
    }
    let active0 = ctx.borrow().active.clone();
    // The brackets: the first as found, the others from their minima snapped into the range.
    let mut bracket_list: Vec<(Vec<f64>, Bracket)> = vec![(x0.clone(), first.clone())];
    for b in brackets.iter().skip(1) {
        bracket_list.push((project(c, study.spacing_min_m, &b.at_m), b.clone()));
    }
    // The other brackets' minima on the active winds; the search starts from the best.
    let mut start = 0;
    let mut best_v = ctx.borrow_mut().active_worst(&x0)?;
    for (i, (xb, _)) in bracket_list.iter().enumerate().skip(1) {
        let v = ctx.borrow_mut().active_worst(xb)?;
        if v < best_v {
            best_v = v;
            start = i;
        }
    }

    let ebm0 = map.per_wind(&x0);
    // Refine a bracket, verify at its optimum, and refine again while a wind not yet run there
    // turns out the worst. Then, if the best position found lies in a bracket not yet refined
    // (another bracket's start looked better on the active winds, but not on all of them),
    // refine that one too, from the first position's active winds.
    let mut refined: Vec<usize> = Vec::new();
    let mut next = Some((bracket_list[start].0.clone(), start));
    let mut verified: Vec<(Vec<f64>, Predicted)> = vec![(x0.clone(), vec![])];
    while let Some((from, bi)) = next.take() {
        let mut predicted: Predicted = Vec::new();
        refined.push(bi);
        let mut from = from;
        let mut round = 0;
        let best = loop {
            refine(&ctx, &from, &bracket_list[bi].1)?;
            let best = ctx
                .borrow()
                .best()
                .expect("the start has every active wind")
                .0;
            if method == Method::Ebm {
                break best;
            }
            let (new_worst, pred) = verify(&ctx, &best, &v0, &ebm0)?;
            predicted = pred;
            round += 1;
            if new_worst.is_empty() || round >= MAX_ROUNDS {
                break best;
            }
            let mut cx = ctx.borrow_mut();
            cx.active.extend(new_worst);
            cx.active.sort();
            cx.active.dedup();
            drop(cx);
            from = best;
        };
        verified.push((best.clone(), predicted));
        let inside = |b: &Bracket| {
            best.iter()
                .zip(b.lo_m.iter().zip(&b.hi_m))
                .all(|(x, (lo, hi))| *lo - 1e-9 <= *x && *x <= *hi + 1e-9)
        };
        if let Some(j) =
            (0..bracket_list.len()).find(|j| !refined.contains(j) && inside(&bracket_list[*j].1))
        {
            ctx.borrow_mut().active = active0.clone();
            next = Some((best.clone(), j));
        }
    }
    // The answer: of the points verified (every wind run or predicted low), the lowest.
    let (best, predicted) = {
        let cx = ctx.borrow();
        let worst = |k: &Vec<f64>| {
            cx.seen
                .get(&key(k))
                .map_or(f64::INFINITY, |m| worst_of(m.values().copied()))
        };
        verified
            .into_iter()
            .min_by(|a, b| worst(&a.0).total_cmp(&worst(&b.0)))
            .expect("the first position is verified")
    };

    let cx = ctx.into_inner();
    let at = &cx.seen[&key(&best)];
    let (worst_w, objective) = at
        .iter()
        .map(|(w, v)| (*w, *v))
        .fold((None, 0.0), |acc, (w, v)| {
            if v > acc.1 || acc.0.is_none() {
                (Some(w), v)
            } else {
                acc
            }
        });
    let failed_at_optimum = at.values().filter(|v| !v.is_finite()).count();
    let evaluations: Vec<Evaluation> = cx
        .seen
        .iter()
        .map(|(k, m)| Evaluation {
            positions_m: unkey(k),
            worst: worst_of(m.values().copied()),
            winds_run: m.len(),
        })
        .collect();
    let runs = cx.td.as_deref().map_or(0, |td| td.runs_spent(cand));
    let (ebm_positions_m, ebm_optimum) = ebm_optimum(&map, cand, study, &brackets);
    let ebm_curve: Vec<(f64, f64)> = {
        let n = 200;
        (0..=n)
            .map(|i| {
                let x = c.min_m + (c.max_m - c.min_m) * i as f64 / n as f64;
                let mut xs = best.clone();
                xs[0] = x;
                if xs.len() == 2 && xs[1] - x < study.spacing_min_m {
                    return (x, f64::NAN);
                }
                (x, map.worst(&xs))
            })
            .filter(|p| p.1.is_finite())
            .collect()
    };
    let largest_predicted_share = predicted
        .iter()
        .map(|(_, p)| p / objective)
        .fold(None, |a: Option<f64>, s| Some(a.map_or(s, |a| a.max(s))));
    Ok(Found {
        ebm_objective: map.worst(&best),
        positions_m: best,
        objective,
        worst_wind_speed_mps: worst_w.map(|w| study.winds_mps[w]),
        ebm_positions_m,
        ebm_optimum,
        runs,
        winds_run_at_optimum: at.len(),
        winds_predicted: predicted.len(),
        largest_predicted_share,
        failed_at_optimum,
        evaluations,
        ebm_curve,
    })
}

/// The energy balance's own optimum: its best bracket refined by the same optimiser on the
/// balance alone.
fn ebm_optimum(map: &EbmMap, cand: usize, study: &Study, brackets: &[Bracket]) -> (Vec<f64>, f64) {
    let Some(b) = brackets.first() else {
        return (vec![], f64::NAN);
    };
    let c = &study.candidates[cand];
    let ctx = RefCell::new(Ctx {
        study,
        cand,
        map,
        td: None,
        seen: BTreeMap::new(),
        active: (0..study.winds_mps.len()).collect(),
        scale: if b.value.is_finite() && b.value > 0.0 {
            b.value
        } else {
            1.0
        },
    });
    let x0 = project(c, study.spacing_min_m, &b.at_m);
    let _ = ctx.borrow_mut().active_worst(&x0);
    if refine(&ctx, &x0, b).is_err() {
        return (x0, b.value);
    }
    let best = ctx.borrow().best();
    best.unwrap_or((x0, b.value))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cand() -> Candidate {
        Candidate {
            name: "FR-3 ×2".into(),
            kind: "FR-3".into(),
            per_end: 2,
            min_m: 0.5,
            max_m: 3.0,
            extra: toml::Table::new(),
        }
    }

    #[test]
    fn projection_keeps_two_dampers_apart_inside_the_range() {
        let c = cand();
        assert_eq!(project(&c, 0.5, &[2.0, 1.0]), vec![1.0, 2.0]);
        assert_eq!(project(&c, 0.5, &[1.0, 1.2]), vec![0.85, 1.35]);
        assert_eq!(project(&c, 0.5, &[0.4, 0.45]), vec![0.5, 1.0]);
        assert_eq!(project(&c, 0.5, &[3.2, 2.9]), vec![2.5, 3.0]);
        assert_eq!(project(&c, 0.5, &[1.23456]), vec![1.235]);
    }
}
