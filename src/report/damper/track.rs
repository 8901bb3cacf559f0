//! The damper curve's tuned peaks continued in the parameter (extremum tracking): each
//! resonance's maximum is a solution of the balance plus dA_j/dΩ = 0 (see
//! [`crate::sim::hb::extremum`]), followed from value to value of the axis.
//!
//! - Natural continuation in the parameter: each step's frequency and coefficients predicted
//!   linearly through the branch's last two points, the extremum solved there at fixed
//!   parameter ([`Hb::extremum_near`]), and accepted only within [`CONTINUITY`] of the
//!   prediction, else the step halved (so that a branch does not jump to a neighbouring
//!   maximum); steps double again after a success.
//! - Folds of the peak curve: a maximum that ends as the parameter goes on (it meets a
//!   minimum: its curvature falls to nothing) is located by the halving steps, to 2⁻¹⁶ of the
//!   axis's spacing; one that appears is found by the guard below and continued back to where
//!   it meets the maximum it split from (the two located apart by bisection of the parameter).
//! - A guard against a peak the branches do not hold (born between two values, or another
//!   resonance overtaking): at every value the first-harmonic scout's maxima
//!   ([`scout_maxima`], every value's in parallel first); one no branch explains seeds a
//!   branch of its own there, continued forward and back. The first value's maxima seed the
//!   first branches.
//!
//! The value's peak is the highest of the branches' maxima there (the envelope's highest point
//! is always one blade's own maximum).

use super::DamperSpec;
use crate::report::mistuning::peak::{ScoutMaximum, hb_settings, scout_maxima};
use crate::sim::hb::extremum::{SLOPE_STEP, Walk};
use crate::sim::hb::{Hb, HbPoint};
use crate::sim::run::RunError;

/// A fold of the peak curve: where one blade's resonance maximum meets a minimum of its
/// amplitude and ends as the parameter goes on (the curve of maxima turns back).
#[derive(Debug, Clone, PartialEq)]
pub struct PeakFold {
    /// The parameter's value there.
    pub value: f64,
    /// The frequency there [Hz].
    pub f_hz: f64,
    /// The blade's amplitude there [m].
    pub peak_m: f64,
    /// The blade (0-based).
    pub blade: usize,
    /// Whether the maximum appears there (it is found on the axis's later side), rather than
    /// ends.
    pub appears: bool,
}

/// A blade's maximum found at a value of the axis.
#[derive(Debug, Clone)]
pub struct Found {
    /// The blade (0-based).
    pub blade: usize,
    /// The solution there (no stability).
    pub point: HbPoint,
    /// The branch that found it (its index in seeding order).
    pub branch: usize,
}

/// The tracked maxima of a damper curve.
#[derive(Debug, Clone)]
pub struct Tracked {
    /// Per value of the axis, every maximum found there.
    pub at: Vec<Vec<Found>>,
    /// The folds of the branches, in the order met.
    pub folds: Vec<PeakFold>,
    /// Branches followed.
    pub branches: usize,
}

/// Two maxima of a blade closer than this many bandwidths are one.
const MERGED: f64 = 1e-4;

/// Halvings of the continuation's step before a maximum is taken to end (a fold located to
/// 2⁻¹⁶ of the axis's spacing).
const FOLD_BISECTIONS: usize = 16;

/// A continued maximum must fall within this many bandwidths of its prediction (plus a quarter
/// of the prediction's own move), else the step is halved: a longer jump would land on another
/// maximum.
const CONTINUITY: f64 = 0.02;

/// A followed maximum: its blade, its last two values and points, and its curvature.
#[derive(Debug, Clone)]
struct Branch {
    blade: usize,
    id: usize,
    /// (value, point, curvature d²A/dΩ²) at its last values, the latest last.
    last: Vec<(f64, HbPoint, f64)>,
}

/// The tracker of one damper curve.
pub struct Tracker {
    spec: DamperSpec,
    /// The tracked blades: the first alone on a tuned wheel (its blades move alike), else all.
    blades: Vec<usize>,
    /// The balance's bandwidth [Hz] (the frequency scale of every reach).
    bw_hz: f64,
    /// The axis's smallest spacing, and its direction (+1 increasing, −1 decreasing).
    spacing: f64,
    direction: f64,
    band_hz: (f64, f64),
    /// The balances of the last few parameter values solved at.
    recent: Vec<(f64, Hb)>,
    /// The branches still followed, what they found so far, and the next value to take.
    live: Vec<Branch>,
    out: Tracked,
    next: usize,
}

impl Tracker {
    /// The tracker of `spec`'s axis (every value's wheel checked).
    pub fn new(spec: DamperSpec) -> Result<Self, RunError> {
        let values = spec.axis.values.clone();
        let p = spec.tuned(values[0])?;
        let hb = Hb::new(&p, hb_settings(&p))?;
        let (fa, fb) = p.frequency_range_hz();
        let n = crate::model::topology::blades(&p);
        // A tuned wheel's blades move alike (a chain's do not: its end blades have one
        // neighbour each).
        let blades = if crate::model::topology::is_wheel(&p) {
            vec![0]
        } else {
            (0..n).collect()
        };
        let spacing = values
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .filter(|d| *d > 0.0)
            .fold(f64::INFINITY, f64::min);
        Ok(Tracker {
            spec,
            blades,
            bw_hz: hb.bandwidth_hz(),
            spacing: if spacing.is_finite() { spacing } else { 1.0 },
            direction: if values[values.len() - 1] >= values[0] {
                1.0
            } else {
                -1.0
            },
            band_hz: (fa.min(fb), fa.max(fb)),
            recent: vec![(values[0], hb)],
            live: Vec::new(),
            out: Tracked {
                at: vec![Vec::new(); values.len()],
                folds: Vec::new(),
                branches: 0,
            },
            next: 0,
        })
    }

    /// The balance at parameter `value` (kept for the next few calls; its sample tables those
    /// of the first).
    fn hb(&mut self, value: f64) -> Option<&Hb> {
        if let Some(i) = self.recent.iter().position(|(v, _)| *v == value) {
            return Some(&self.recent[i].1);
        }
        let p = self.spec.tuned(value).ok()?;
        let hb = self.recent[0].1.retuned(&p).ok()?;
        if self.recent.len() >= 4 {
            self.recent.remove(1);
        }
        self.recent.push((value, hb));
        self.recent.last().map(|(_, h)| h)
    }

    /// Whether `f_hz` is inside the band.
    fn in_band(&self, f_hz: f64) -> bool {
        f_hz >= self.band_hz.0 && f_hz <= self.band_hz.1
    }

    /// The maximum of `blade`'s amplitude at `value` nearest `f_hz` (from `guess`) within
    /// `reach_hz`: the point and its curvature, `None` where there is no maximum there (a
    /// minimum found, outside the band, or no convergence).
    fn maximum(
        &mut self,
        value: f64,
        guess: &[f64],
        f_hz: f64,
        blade: usize,
        reach_hz: f64,
    ) -> Option<(HbPoint, f64)> {
        let walk = Walk {
            first_step_hz: 0.1 * self.bw_hz,
            reach_hz,
            slope_step_hz: SLOPE_STEP * self.bw_hz,
        };
        self.maximum_stepping(value, guess, f_hz, blade, walk)
    }

    /// [`Tracker::maximum`] walking as `walk` says.
    fn maximum_stepping(
        &mut self,
        value: f64,
        guess: &[f64],
        f_hz: f64,
        blade: usize,
        walk: Walk,
    ) -> Option<(HbPoint, f64)> {
        let hb = self.hb(value)?;
        let e = hb.extremum_near(guess, f_hz, blade, walk)?;
        (e.curvature < 0.0 && self.in_band(e.point.point.f_hz)).then_some((e.point, e.curvature))
    }

    /// The prediction of branch `b` at `value`: frequency and coefficients, linear in the
    /// parameter through its last two points (its last point where it has one).
    fn predict(b: &Branch, value: f64) -> (f64, Vec<f64>) {
        let n = b.last.len();
        let (v1, p1, _) = &b.last[n - 1];
        if n < 2 {
            return (p1.point.f_hz, p1.coefficients.clone());
        }
        let (v0, p0, _) = &b.last[n - 2];
        let w = (value - v1) / (v1 - v0);
        let guess = p1
            .coefficients
            .iter()
            .zip(&p0.coefficients)
            .map(|(a, z)| a + w * (a - z))
            .collect();
        (p1.point.f_hz + w * (p1.point.f_hz - p0.point.f_hz), guess)
    }

    /// Branch `b` continued to `value` (natural continuation of the extremum in the
    /// parameter): steps from its last value, each the maximum nearest the prediction and
    /// accepted only where it lies within [`CONTINUITY`] of it, the step halved where not and
    /// doubled again after a success. Its maximum at `value` (the branch's last points
    /// updated), or where it ends first: the fold there when the maximum's curvature has
    /// fallen to under a fifth of its value at the start (the maximum meets a minimum),
    /// `None` where it was lost otherwise.
    fn advance(&mut self, b: &mut Branch, value: f64) -> Result<(HbPoint, f64), Option<PeakFold>> {
        let start = b.last.last().expect("a branch has a point").clone();
        let span = value - start.0;
        let smallest = self.spacing * 0.5f64.powi(FOLD_BISECTIONS as i32);
        // A branch with one point has no slope to predict with: its first steps are short.
        let mut h = if b.last.len() < 2 { 0.25 * span } else { span };
        loop {
            let (v_last, p_last, _) = b.last.last().expect("a point").clone();
            let target = if (value - v_last).abs() <= h.abs() * (1.0 + 1e-12) {
                value
            } else {
                v_last + h
            };
            let (f_pred, guess) = Self::predict(b, target);
            let moved = (f_pred - p_last.point.f_hz).abs();
            let tolerance = CONTINUITY * self.bw_hz + 0.25 * moved;
            let f_start = f_pred.clamp(self.band_hz.0, self.band_hz.1);
            let found = self
                .maximum(
                    target,
                    &guess,
                    f_start,
                    b.blade,
                    tolerance + 0.5 * self.bw_hz,
                )
                .filter(|(pt, _)| (pt.point.f_hz - f_pred).abs() <= tolerance);
            match found {
                Some((pt, c)) => {
                    b.last.push((target, pt.clone(), c));
                    if b.last.len() > 2 {
                        b.last.remove(0);
                    }
                    if target == value {
                        return Ok((pt, c));
                    }
                    h = (2.0 * h).abs().min(span.abs()).copysign(span);
                }
                None if h.abs() > smallest => h *= 0.5,
                None => {
                    let (v, pt, c) = b.last.last().expect("a point").clone();
                    let fold = (c.abs() < 0.2 * start.2.abs()).then(|| PeakFold {
                        value: v,
                        f_hz: pt.point.f_hz,
                        peak_m: pt.point.amp_m[b.blade],
                        blade: b.blade,
                        appears: span * self.direction < 0.0,
                    });
                    return Err(fold);
                }
            }
        }
    }

    /// Every blade's maxima over the axis: each value's scout (every value's in parallel
    /// first) seeds a branch at each maximum no branch explains; each branch is continued
    /// value to value (natural continuation of the extremum in the parameter) until its
    /// maximum ends (a fold, located) or leaves the band. `done` is called as each value is
    /// passed.
    pub fn run(mut self, done: &(dyn Fn() + Sync)) -> Tracker {
        use rayon::prelude::*;
        let values = self.spec.axis.values.clone();
        let blades = self.blades.clone();
        let spec = &self.spec;
        let scouts: Vec<_> = values
            .par_iter()
            .map(|&v| spec.tuned(v).ok().and_then(|q| scout_maxima(&q, &blades)))
            .collect();
        for scout in scouts {
            self.step(scout);
            done();
        }
        self
    }

    /// Whether every value has been taken.
    pub fn is_done(&self) -> bool {
        self.next >= self.spec.axis.values.len()
    }

    /// Values taken so far.
    pub fn taken(&self) -> usize {
        self.next
    }

    /// The maxima found so far at each value.
    pub fn found(&self) -> &Tracked {
        &self.out
    }

    /// The next value's step with its scout made here: the indices of the values whose
    /// maxima changed (this one, and earlier ones a branch continued back reached).
    pub fn step_next(&mut self) -> Vec<usize> {
        let Some(&v) = self.spec.axis.values.get(self.next) else {
            return Vec::new();
        };
        let scout = self
            .spec
            .tuned(v)
            .ok()
            .and_then(|q| scout_maxima(&q, &self.blades));
        self.step(scout)
    }

    /// The next value: the live branches continued to it, then the scout's maxima no branch
    /// explains seeding branches (continued back too); the indices of the values whose maxima
    /// changed.
    fn step(&mut self, scout: Option<(Hb, Vec<ScoutMaximum>)>) -> Vec<usize> {
        let k = self.next;
        let values = self.spec.axis.values.clone();
        let Some(&value) = values.get(k) else {
            return Vec::new();
        };
        self.next += 1;
        let before: Vec<usize> = self.out.at.iter().map(|f| f.len()).collect();
        let mut out = std::mem::replace(
            &mut self.out,
            Tracked {
                at: Vec::new(),
                folds: Vec::new(),
                branches: 0,
            },
        );
        let mut live = std::mem::take(&mut self.live);
        // The live branches, continued to this value.
        let mut still = Vec::new();
        for mut b in std::mem::take(&mut live) {
            match self.advance(&mut b, value) {
                Ok((pt, _)) => {
                    out.at[k].push(Found {
                        blade: b.blade,
                        point: pt,
                        branch: b.id,
                    });
                    still.push(b);
                }
                Err(fold) => out.folds.extend(fold),
            }
        }
        // Two branches that met the same maximum: one goes on.
        // Two branches that reached the same maximum: the two met between the values
        // (merged into one); the first goes on.
        let mut kept: Vec<Branch> = Vec::new();
        for b in still {
            let at = |x: &Branch| x.last[x.last.len() - 1].1.point.f_hz;
            match kept
                .iter()
                .find(|o| o.blade == b.blade && self.same(at(o), at(&b)))
            {
                Some(o) if k > 0 => {
                    let (id_a, id_b) = (o.id, b.id);
                    out.at[k].retain(|f| f.branch != id_b);
                    if let Some(f) =
                        self.meeting(b.blade, &out.at[k - 1], values[k - 1], (id_a, id_b), value)
                    {
                        out.folds.push(f);
                    }
                }
                Some(_) => {}
                None => kept.push(b),
            }
        }
        live = kept;
        // The guard: the scout's maxima no branch explains seed branches.
        if let (Some((scout, maxima)), Some(hb)) = (&scout, self.hb(value).cloned()) {
            for m in maxima {
                let bw = self.bw_hz;
                let explained = out.at[k].iter().any(|f| {
                    f.blade == m.blade
                        && f.point.point.f_hz >= m.bracket_hz.0 - bw
                        && f.point.point.f_hz <= m.bracket_hz.1 + bw
                });
                if explained {
                    continue;
                }
                let guess = hb.lift(scout, &m.coefficients);
                let reach = (m.bracket_hz.1 - m.bracket_hz.0) + 4.0 * bw;
                match self.maximum(value, &guess, m.f_hz, m.blade, reach) {
                    Some((pt, c)) => {
                        let twin = out.at[k].iter().any(|f| {
                            f.blade == m.blade
                                && (f.point.point.f_hz - pt.point.f_hz).abs() < 1e-6 * bw
                        });
                        if twin {
                            continue;
                        }
                        let id = out.branches;
                        out.branches += 1;
                        out.at[k].push(Found {
                            blade: m.blade,
                            point: pt.clone(),
                            branch: id,
                        });
                        let b = Branch {
                            blade: m.blade,
                            id,
                            last: vec![(value, pt, c)],
                        };
                        if k > 0 {
                            self.back(b.clone(), k, &mut out);
                        }
                        live.push(b);
                    }
                    // A maximum at an end of the band (the resonance outside it), or none
                    // found: the scout's point solved with the study's harmonics.
                    None => {
                        if let Some(pt) = hb.solve_point(&guess, m.f_hz) {
                            out.at[k].push(Found {
                                blade: m.blade,
                                point: pt,
                                branch: usize::MAX,
                            });
                        }
                    }
                }
            }
        }
        self.out = out;
        self.live = live;
        (0..values.len())
            .filter(|&j| j == k || self.out.at[j].len() != before[j])
            .collect()
    }

    /// A branch seeded at value `k` (a maximum the earlier values' branches did not hold)
    /// continued back towards the axis's start, its maxima recorded at the values it is found
    /// at, until it ends (where it appeared: its fold located).
    fn back(&mut self, mut b: Branch, k: usize, out: &mut Tracked) {
        let values = self.spec.axis.values.clone();
        for j in (0..k).rev() {
            match self.advance(&mut b, values[j]) {
                Ok((pt, _)) => {
                    let twin = out.at[j]
                        .iter()
                        .find(|f| {
                            f.blade == b.blade && self.same(f.point.point.f_hz, pt.point.f_hz)
                        })
                        .map(|f| f.branch);
                    if let Some(holder) = twin {
                        // An earlier branch holds this maximum: the two split from one
                        // between this value and the next.
                        if let Some(f) = self.meeting(
                            b.blade,
                            &out.at[j + 1],
                            values[j + 1],
                            (holder, b.id),
                            values[j],
                        ) {
                            out.folds.push(f);
                        }
                        return;
                    }
                    out.at[j].push(Found {
                        blade: b.blade,
                        point: pt,
                        branch: b.id,
                    });
                }
                Err(fold) => {
                    out.folds.extend(fold);
                    return;
                }
            }
        }
    }

    /// Whether two maxima of a blade at one value are the same one (within [`MERGED`]
    /// bandwidths).
    fn same(&self, f_a: f64, f_b: f64) -> bool {
        (f_a - f_b).abs() < MERGED * self.bw_hz
    }

    /// Where the maxima of branches `ids` of `blade`, both among `apart` (their points at
    /// value `v_apart`), have become one by `v_met`: the parameter bisected between, each trial both
    /// maxima sought from their last points, apart while their frequencies differ by more
    /// than [`MERGED`] bandwidths. `None` where either is not among `apart`.
    fn meeting(
        &mut self,
        blade: usize,
        apart: &[Found],
        v_apart: f64,
        ids: (usize, usize),
        v_met: f64,
    ) -> Option<PeakFold> {
        let of = |id: usize| apart.iter().find(|f| f.branch == id && f.blade == blade);
        let (a, b) = (of(ids.0)?, of(ids.1)?);
        let (mut lo, mut hi) = (v_apart, v_met);
        let (mut pa, mut pb) = ((a.point.clone(), f64::NAN), (b.point.clone(), f64::NAN));
        for _ in 0..FOLD_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            // Short steps: the two maxima and the minimum between them are close, and the
            // slope's difference step must not span them.
            let gap = (pa.0.point.f_hz - pb.0.point.f_hz).abs();
            let walk = Walk {
                first_step_hz: gap / 16.0,
                reach_hz: 2.0 * gap,
                slope_step_hz: (gap / 32.0).min(SLOPE_STEP * self.bw_hz),
            };
            let (xa, xb) = (pa.0.coefficients.clone(), pb.0.coefficients.clone());
            let ma = self.maximum_stepping(mid, &xa, pa.0.point.f_hz, blade, walk);
            let mb = self.maximum_stepping(mid, &xb, pb.0.point.f_hz, blade, walk);
            match (ma, mb) {
                (Some(x), Some(y)) if !self.same(x.0.point.f_hz, y.0.point.f_hz) => {
                    lo = mid;
                    pa = x;
                    pb = y;
                }
                _ => hi = mid,
            }
        }
        // The maximum that ends there is the flatter one (its curvature goes to 0 as it meets
        // the minimum between them).
        let flat = if pa.1.abs() <= pb.1.abs() || pb.1.is_nan() {
            &pa.0
        } else {
            &pb.0
        };
        Some(PeakFold {
            value: lo,
            f_hz: flat.point.f_hz,
            peak_m: flat.point.amp_m[blade],
            blade,
            appears: (v_met - v_apart) * self.direction < 0.0,
        })
    }

    /// The highest maximum at `value` of the branches found at a neighbouring value
    /// (`near`): each continued there at fixed parameter from its point.
    pub fn peak_at(&mut self, value: f64, near: &[Found]) -> Option<HbPoint> {
        let mut best: Option<HbPoint> = None;
        for f in near.iter().filter(|f| f.branch != usize::MAX) {
            let reach = 6.0 * self.bw_hz;
            let x = f.point.coefficients.clone();
            if let Some((pt, _)) = self.maximum(value, &x, f.point.point.f_hz, f.blade, reach) {
                let a = pt.point.amp_m[f.blade];
                if best.as_ref().is_none_or(|b| a > largest(b, &self.blades)) {
                    best = Some(pt);
                }
            }
        }
        best
    }

    /// The balance of the tuned wheel at `value`, for judging a point found there.
    pub fn balance_at(&mut self, value: f64) -> Option<&Hb> {
        self.hb(value)
    }
}

/// The largest amplitude of the tracked blades at a point [m].
pub fn largest(pt: &HbPoint, blades: &[usize]) -> f64 {
    blades
        .iter()
        .map(|&j| pt.point.amp_m[j])
        .fold(0.0, f64::max)
}
