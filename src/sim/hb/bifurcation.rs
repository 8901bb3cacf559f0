//! Bifurcations along a harmonic-balance curve, found between two accepted points of the
//! continuation and located on the curve between them:
//! - a **fold** (turning point): the tangent's Ω component changes sign between the points;
//!   located as the extremum of Ω along the curve (Brent's method on the chord parameter,
//!   each trial point corrected onto the curve on the plane normal to the chord). A saddle-node's
//!   multiplier passes +1 there, so a change of verdict in the same step is the fold's.
//! - the least stable Floquet multiplier μ through the unit circle, with hysteresis: the curve
//!   is taken as stable until a point's |μ| exceeds 1 + [`MULTIPLIER_TOLERANCE`] (the verdict's
//!   bound), and unstable until one's is at most 1, so |μ| hovering about 1 within the
//!   multipliers' own error marks nothing; located by regula falsi (Illinois) on ln|μ| along the
//!   step where that happens (where |μ| entered the band before it, on ln|μ| = ln(1 + tolerance)),
//!   and named by the crossing multiplier's angle: a complex pair e^{±iθ} leaving the
//!   unit circle is a **Neimark–Sacker** point (the motion turns quasi-periodic, with the second
//!   frequency θ/(2π) of Ω's), a real multiplier through −1 a **period doubling**, one through +1
//!   without a turn of the curve a **branch point** (a symmetry-breaking pitchfork).
//!
//! Each located bifurcation is reported as a point of the curve of its own, in continuation
//! order, with [`HbPoint::bifurcation`] set.

use std::cell::{Cell, RefCell};
use std::f64::consts::{PI, TAU};

use nalgebra::DVector;

use super::peak::maximise;
use super::stability::{self, MULTIPLIER_TOLERANCE};
use super::{Hb, HbPoint, Solved};

/// What happens to the periodic solution at a located point of the curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bifurcation {
    /// A turning point of the curve in Ω (saddle-node: a multiplier through +1).
    Fold,
    /// A complex pair of multipliers through the unit circle: quasi-periodic motion begins.
    NeimarkSacker,
    /// A multiplier through −1: a motion of twice the period begins.
    PeriodDoubling,
    /// A multiplier through +1 where the curve does not turn: another branch crosses.
    BranchPoint,
    /// The verdict changes where the crossing multiplier's angle is not known.
    StabilityChange,
}

impl Bifurcation {
    /// Every kind, in the order keys list them.
    pub const ALL: [Bifurcation; 5] = [
        Bifurcation::Fold,
        Bifurcation::NeimarkSacker,
        Bifurcation::PeriodDoubling,
        Bifurcation::BranchPoint,
        Bifurcation::StabilityChange,
    ];

    /// Its name in a figure's or the explorer's key.
    pub fn name(self) -> &'static str {
        match self {
            Bifurcation::Fold => "fold",
            Bifurcation::NeimarkSacker => "Neimark-Sacker",
            Bifurcation::PeriodDoubling => "period doubling",
            Bifurcation::BranchPoint => "branch point",
            Bifurcation::StabilityChange => "stability changes",
        }
    }

    /// The word the CSV column `bifurcation` writes.
    pub fn word(self) -> &'static str {
        match self {
            Bifurcation::Fold => "fold",
            Bifurcation::NeimarkSacker => "ns",
            Bifurcation::PeriodDoubling => "pd",
            Bifurcation::BranchPoint => "bp",
            Bifurcation::StabilityChange => "change",
        }
    }

    /// The bifurcation a crossing multiplier of angle `angle_rad` (|arg μ| in [0, π]) makes.
    pub fn of_angle(angle_rad: f64) -> Self {
        if !angle_rad.is_finite() {
            Bifurcation::StabilityChange
        } else if angle_rad < REAL_ANGLE {
            Bifurcation::BranchPoint
        } else if angle_rad > PI - REAL_ANGLE {
            Bifurcation::PeriodDoubling
        } else {
            Bifurcation::NeimarkSacker
        }
    }
}

/// A crossing multiplier within this angle [rad] of the real axis counts as real (the
/// eigenvalue solvers give a real one to ~1e-10; a Neimark–Sacker pair this close to +1 would
/// turn the motion quasi-periodic with a second frequency below 1.6e-4 of Ω's).
pub const REAL_ANGLE: f64 = 1e-3;

/// A crossing is bracketed to this share of the step (a step near a resonance spans 0.01 …
/// 0.05 Hz: 1e-6 of it is below the multipliers' own resolution of where |μ| = 1).
const CHORD_TOL: f64 = 1e-6;

/// Which side of the unit circle a multiplier modulus `mu` is clearly on: stable at most 1,
/// unstable beyond 1 + [`MULTIPLIER_TOLERANCE`], `None` between (the multipliers' own error
/// near 1, where |μ| hovering about 1 would otherwise mark a crossing at every step).
pub fn side(mu: f64) -> Option<bool> {
    if mu <= 1.0 {
        Some(true)
    } else if mu > 1.0 + MULTIPLIER_TOLERANCE {
        Some(false)
    } else {
        None
    }
}

/// A trial point whose ln|μ| is this close to the level is the crossing (the integrated
/// monodromy resolves |μ| to ~1e-6, Hill's method near a crossing to ~1e-5).
const MULTIPLIER_RESOLUTION: f64 = 1e-7;

/// Most trial points of one crossing's regula falsi.
const MAX_TRIALS: usize = 60;

impl Hb {
    /// The bifurcation between the accepted solutions `a` (with unit tangent `t_a` and
    /// multiplier modulus `ma`) and `b` (tangent `t_b`, its point `pb`), given the stability
    /// the curve had up to `a` (`state`; `None` before it is known): a fold where the tangent's
    /// Ω turns, else where `b` is clearly on the other side ([`side`]); and the stability the
    /// curve has from `b` on.
    pub(super) fn bifurcation_between(
        &self,
        (a, t_a, ma): (&DVector<f64>, &DVector<f64>, f64),
        (b, t_b, pb): (&DVector<f64>, &DVector<f64>, &HbPoint),
        state: Option<bool>,
    ) -> (Option<HbPoint>, Option<bool>) {
        let m = self.balance.unknowns();
        let now = pb.stable.and_then(|_| side(pb.multiplier));
        if t_a[m] * t_b[m] < 0.0 {
            // A saddle-node turns the stability over, as far as `b` does not say.
            return (
                self.fold_between(a, b, t_a[m].signum()),
                now.or(state.map(|s| !s)),
            );
        }
        match (state, now) {
            (Some(before), Some(after)) if before != after => {
                // Into instability from the band (1, 1 + tolerance]: where |μ| leaves it.
                let level = if ma.ln() * pb.multiplier.ln() < 0.0 {
                    0.0
                } else {
                    MULTIPLIER_TOLERANCE.ln_1p()
                };
                (self.crossing_between(a, ma, b, pb, level), now)
            }
            _ => (None, now.or(state)),
        }
    }

    /// The solution on the curve between `a` and `b` at chord parameter `u`: Newton from
    /// a + u(b − a) on the plane through it normal to the chord.
    fn on_chord(&self, a: &DVector<f64>, b: &DVector<f64>, u: f64) -> Option<Solved> {
        let m = self.balance.unknowns();
        let mut normal = DVector::zeros(m + 1);
        for c in 0..=m {
            normal[c] = self.metric[c] * (b[c] - a[c]) / self.scale[c];
        }
        let norm = normal.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        normal /= norm;
        let predicted = a + (b - a) * u;
        self.correct_on(&predicted, &normal)
    }

    /// The fold between `a` and `b`, where the curve left `a` moving towards `direction`·Ω:
    /// the extremum of Ω along the chord.
    fn fold_between(&self, a: &DVector<f64>, b: &DVector<f64>, direction: f64) -> Option<HbPoint> {
        let m = self.balance.unknowns();
        // The best trial point so far, and whether a trial point failed (which abandons the
        // fold; it stands in as lower than both ends).
        let best: RefCell<Option<(f64, Solved)>> = RefCell::new(None);
        let failed = Cell::new(false);
        let low = (direction * a[m]).min(direction * b[m]) - 1.0;
        let mut height = |u: f64| -> f64 {
            let Some(s) = self.on_chord(a, b, u) else {
                failed.set(true);
                return low;
            };
            let h = direction * s.y[m];
            let mut best = best.borrow_mut();
            if best.as_ref().is_none_or(|(bh, _)| h > *bh) {
                *best = Some((h, s));
            }
            h
        };
        // A bracket (u₋, u₀, u₊) with h(u₀) above both: the highest of the ends and a few trial
        // points between; where that is an end, the curve, which leaves a rising and reaches b
        // falling, peaks within the first trial's distance of it: halve towards it.
        let mut us = vec![0.0];
        let mut hs = vec![direction * a[m]];
        for i in 1..8 {
            us.push(i as f64 / 8.0);
            hs.push(height(i as f64 / 8.0));
        }
        us.push(1.0);
        hs.push(direction * b[m]);
        let top = (0..us.len()).max_by(|&i, &j| hs[i].total_cmp(&hs[j]))?;
        let (mut lo, mut mid, mut hi) = match top {
            0 => (0.0, 0.0625, 0.125),
            t if t == us.len() - 1 => (0.875, 0.9375, 1.0),
            t => (us[t - 1], us[t], us[t + 1]),
        };
        let mut h_mid = if top == 0 || top == us.len() - 1 {
            height(mid)
        } else {
            hs[top]
        };
        let ends = (hs[0], hs[us.len() - 1]);
        for _ in 0..40 {
            if failed.get() || h_mid > ends.0.max(ends.1) {
                break;
            }
            if top == 0 {
                hi = mid;
                mid = 0.5 * (lo + mid);
            } else {
                lo = mid;
                mid = 0.5 * (mid + hi);
            }
            h_mid = height(mid);
        }
        if failed.get() || h_mid <= ends.0.max(ends.1) {
            return None;
        }
        let _ = maximise(&mut height, lo, mid, hi, h_mid);
        let (h, s) = best.into_inner()?;
        (!failed.get() && h > ends.0 && h > ends.1).then(|| {
            let mut pt = self.point(&s);
            pt.bifurcation = Some(super::Bifurcation::Fold);
            pt
        })
    }

    /// Where the least stable multiplier crosses the unit circle between `a` (multiplier
    /// modulus `ma`) and `b` (whose point is `pb`): the root of ln|μ| − `level` by regula falsi
    /// with the Illinois rule, named by the crossing multiplier's angle.
    fn crossing_between(
        &self,
        a: &DVector<f64>,
        ma: f64,
        b: &DVector<f64>,
        pb: &HbPoint,
        level: f64,
    ) -> Option<HbPoint> {
        let f = |pt: &HbPoint| pt.multiplier.ln() - level;
        let (mut lo, mut hi) = ((0.0, ma.ln() - level), (1.0, f(pb)));
        if lo.1 * hi.1 > 0.0 {
            return None;
        }
        let mut nearest: Option<(f64, HbPoint)> = None;
        let mut side = 0i8;
        for _ in 0..MAX_TRIALS {
            if hi.0 - lo.0 < CHORD_TOL {
                break;
            }
            let u = ((lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1)).clamp(lo.0, hi.0);
            let u = if u <= lo.0 || u >= hi.0 {
                0.5 * (lo.0 + hi.0)
            } else {
                u
            };
            let s = self.on_chord(a, b, u)?;
            let pt = self.point(&s);
            // (A trial point without a verdict abandons the crossing.)
            pt.stable?;
            let fu = f(&pt);
            if nearest.as_ref().is_none_or(|(g, _)| fu.abs() < g.abs()) {
                nearest = Some((fu, pt));
            }
            if fu.abs() < MULTIPLIER_RESOLUTION {
                break;
            }
            // Illinois: the end kept twice in a row has its value halved.
            if fu * lo.1 > 0.0 {
                lo = (u, fu);
                if side == -1 {
                    hi.1 *= 0.5;
                }
                side = -1;
            } else {
                hi = (u, fu);
                if side == 1 {
                    lo.1 *= 0.5;
                }
                side = 1;
            }
        }
        let (_, mut pt) = nearest?;
        let angle = if pt.multiplier_angle_rad.is_finite() {
            pt.multiplier_angle_rad
        } else {
            // The route that judged it did not give the angle (a wave of a split wheel turned
            // by its cell): the whole system's integrated monodromy does.
            let w = TAU * pt.point.f_hz;
            let (y0, v0, g0) = self.balance.state_at_zero(&pt.coefficients, w);
            stability::leading_multiplier(self.balance.system(), &y0, &v0, &g0, w, self.dt_s)
                .map_or(f64::NAN, |l| l.angle_rad)
        };
        pt.bifurcation = Some(super::Bifurcation::of_angle(angle));
        Some(pt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::hb::stability::Leading;
    use nalgebra::Complex;

    #[test]
    fn a_crossing_is_named_by_its_multiplier_s_angle() {
        assert_eq!(Bifurcation::of_angle(0.0), Bifurcation::BranchPoint);
        assert_eq!(
            Bifurcation::of_angle(0.5 * REAL_ANGLE),
            Bifurcation::BranchPoint
        );
        assert_eq!(Bifurcation::of_angle(0.06), Bifurcation::NeimarkSacker);
        assert_eq!(Bifurcation::of_angle(PI - 0.01), Bifurcation::NeimarkSacker);
        assert_eq!(Bifurcation::of_angle(PI), Bifurcation::PeriodDoubling);
        assert_eq!(
            Bifurcation::of_angle(f64::NAN),
            Bifurcation::StabilityChange
        );
    }

    #[test]
    fn a_multiplier_s_angle_folds_into_zero_to_pi() {
        // e^{λT} with Im λ·T = 2π − 0.3 is the pair at ±0.3; −1 is π; a half-period map's ±i
        // squared is −1.
        let mu = Leading::of_exponent(Complex::new(0.0, TAU - 0.3), 1.0);
        assert!((mu.angle_rad - 0.3).abs() < 1e-12 && (mu.modulus - 1.0).abs() < 1e-15);
        assert!((Leading::of_exponent(Complex::new(0.0, -PI), 1.0).angle_rad - PI).abs() < 1e-12);
        let half = Leading {
            modulus: 0.9,
            angle_rad: 0.5 * PI,
        };
        let whole = half.powi(2);
        assert!((whole.angle_rad - PI).abs() < 1e-12 && (whole.modulus - 0.81).abs() < 1e-15);
        assert!(half.without_angle().angle_rad.is_nan());
    }
}
