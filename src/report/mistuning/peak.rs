//! The resonance peak of one wheel: the largest steady amplitude of any blade over the band,
//! the blade and the frequency where it occurs, and every blade's amplitude there.
//!
//! - A wheel without friction (every Ft = 0) is linear: its blades' complex amplitudes come
//!   from the modes of the undamped wheel (the blades' damping is proportional to their mass),
//!   X(ω) = Φ·diag(1/(λ_r − ω² + iωβ))·Φᵀ·F, or from the complex N×N solve where the damping
//!   is not proportional.
//! - A frictional wheel is solved by harmonic balance (the full ring): its band scouted with
//!   the first harmonic alone, and only the maxima that can be the highest solved with the
//!   study's harmonics (see [`frictional_peak`]; [`traced_peak`] traces the whole curve with
//!   them, the reference and the fallback).
//!
//! Either way the band is scanned and every local maximum within [`CANDIDATE_SHARE`] of the
//! highest is refined by Brent's parabolic search at fixed frequency, so a peak is found to the
//! solver's tolerance rather than the scan's step: on a linear wheel each blade's own maxima
//! (its curve is smooth where the max over the blades is not), on a frictional one the
//! max-blade envelope's.

use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use crate::model::params::Params;
use crate::model::system::System;
use crate::model::topology;
use crate::sim::hb::peak::{CANDIDATE_SHARE, candidates, interpolated, maximise, refine_at};
use crate::sim::hb::{Hb, HbPoint, HbSettings};
use crate::sim::run::RunError;

/// The peak of a wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelPeak {
    /// The largest blade amplitude over the band [m].
    pub peak_m: f64,
    /// Its frequency [Hz].
    pub f_hz: f64,
    /// The blade that has it (0-based).
    pub blade: usize,
    /// Every blade's amplitude at that frequency [m].
    pub amplitudes_m: Vec<f64>,
    /// The stability of the periodic solution at the peak (see [`Verdict`]).
    pub verdict: Verdict,
}

/// The stability of a wheel's periodic solution at its peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// Stable, unstable, or `None` where it could not be judged.
    pub stable: Option<bool>,
    /// Whether multipliers 1 by structure (contacts that never slip) were set aside.
    pub neutral: bool,
    /// The largest Floquet multiplier modulus (`NaN` where not judged).
    pub multiplier: f64,
}

impl Verdict {
    /// Not judged.
    pub const NONE: Verdict = Verdict {
        stable: None,
        neutral: false,
        multiplier: f64::NAN,
    };

    /// The verdict of a linear wheel whose slowest free motion decays at `rate_per_s` [1/s],
    /// over the period of `f_hz`: the multiplier e^{−rate·T}.
    pub fn linear(rate_per_s: f64, f_hz: f64) -> Verdict {
        let multiplier = (-rate_per_s / f_hz).exp();
        Verdict {
            stable: Some(multiplier <= 1.0 + crate::sim::hb::stability::MULTIPLIER_TOLERANCE),
            neutral: false,
            multiplier,
        }
    }

    /// The verdict of a harmonic-balance point.
    pub fn of(pt: &HbPoint) -> Verdict {
        Verdict {
            stable: pt.stable,
            neutral: pt.neutral,
            multiplier: pt.multiplier,
        }
    }
}

/// Whether `p`'s wheel has no friction (every contact's Ft is 0), so that it is linear.
pub fn is_linear(p: &Params) -> bool {
    topology::build(p).max_ft_n() == 0.0
}

/// The peak of `p`'s wheel over its band: linear or by harmonic balance (see the module), a
/// ring's balance always the full ring's (so that the mistuning study's wheel of mistuning 0
/// is its tuned wheel to the last digit).
pub fn wheel_peak(p: &Params) -> Result<WheelPeak, RunError> {
    peak_with(p, true)
}

/// [`wheel_peak`] with the balance `p` asks for: a tuned ring by its cyclic reduction
/// (one sector) unless `reduction = full`, a couple as it is (the damper curve's wheels).
pub fn peak_as_set(p: &Params) -> Result<WheelPeak, RunError> {
    peak_with(p, false)
}

/// [`wheel_peak`], the full ring's balance forced where `full_ring`.
fn peak_with(p: &Params, full_ring: bool) -> Result<WheelPeak, RunError> {
    p.validate()?;
    if is_linear(p) {
        Ok(LinearWheel::new(p).peak(p))
    } else {
        frictional_peak(p, full_ring)
    }
}

/// The amplitudes of the blades at one frequency, and the envelope (their max).
fn envelope(amplitudes: &[f64]) -> (f64, usize) {
    amplitudes.iter().copied().enumerate().fold(
        (0.0, 0),
        |(a, i), (j, v)| if v > a { (v, j) } else { (a, i) },
    )
}

/// A linear wheel's steady response, ready to evaluate at any frequency.
pub struct LinearWheel {
    blades: usize,
    kind: LinearKind,
}

enum LinearKind {
    /// Modes: blade rows of Φ (mass-normalised), λ_r, β and the modal forces Φᵀ·F.
    Modal {
        shapes: DMatrix<f64>,
        lambda: Vec<f64>,
        beta: f64,
        forces: Vec<(f64, f64)>,
    },
    /// The matrices, for the complex solve.
    Direct {
        m: DMatrix<f64>,
        c: DMatrix<f64>,
        k: DMatrix<f64>,
        f: Vec<(f64, f64)>,
    },
}

/// The forcing phasors of `system`: A·e^{−iφ} per body (0 where unforced).
fn forcing_phasors(system: &System) -> Vec<(f64, f64)> {
    let mut f = vec![(0.0, 0.0); system.dof()];
    for g in &system.forcing {
        let (c, s) = g.cos_sin_delay();
        f[g.body].0 += g.amplitude_n * c;
        f[g.body].1 -= g.amplitude_n * s;
    }
    f
}

impl LinearWheel {
    /// The wheel of `p` with its friction left out (exact when every Ft is 0).
    pub fn new(p: &Params) -> Self {
        let system = topology::build(p);
        let blades = topology::blades(p);
        let (m, c, k) = system.linear_matrices();
        let f = forcing_phasors(&system);
        let n = system.dof();
        let diagonal =
            |a: &DMatrix<f64>| (0..n).all(|i| (0..n).all(|j| i == j || a[(i, j)] == 0.0));
        let beta = c[(0, 0)] / m[(0, 0)];
        let proportional = diagonal(&m)
            && (0..n).all(|i| {
                (0..n).all(|j| {
                    let want = if i == j { beta * m[(i, i)] } else { 0.0 };
                    (c[(i, j)] - want).abs() <= 1e-12 * c[(0, 0)].abs()
                })
            });
        if !proportional {
            return LinearWheel {
                blades,
                kind: LinearKind::Direct { m, c, k, f },
            };
        }
        // K̃ = M^{-1/2} K M^{-1/2}; its eigenvectors ψ give Φ = M^{-1/2} Ψ.
        let inv_sqrt: Vec<f64> = (0..n).map(|i| 1.0 / m[(i, i)].sqrt()).collect();
        let kt = DMatrix::from_fn(n, n, |i, j| inv_sqrt[i] * k[(i, j)] * inv_sqrt[j]);
        let eig = SymmetricEigen::new(kt);
        let phi = DMatrix::from_fn(n, n, |i, r| inv_sqrt[i] * eig.eigenvectors[(i, r)]);
        let forces = (0..n)
            .map(|r| {
                (0..n).fold((0.0, 0.0), |(a, b), i| {
                    (a + phi[(i, r)] * f[i].0, b + phi[(i, r)] * f[i].1)
                })
            })
            .collect();
        LinearWheel {
            blades,
            kind: LinearKind::Modal {
                shapes: phi.rows(0, blades).into_owned(),
                lambda: eig.eigenvalues.iter().copied().collect(),
                beta,
                forces,
            },
        }
    }

    /// Every blade's steady amplitude |X_j| [m] at `f_hz`.
    pub fn amplitudes_m(&self, f_hz: f64) -> Vec<f64> {
        let w = TAU * f_hz;
        match &self.kind {
            LinearKind::Modal {
                shapes,
                lambda,
                beta,
                forces,
            } => {
                // z_r = q_r / (λ_r − ω² + iωβ)
                let z: Vec<(f64, f64)> = lambda
                    .iter()
                    .zip(forces)
                    .map(|(&l, &(qr, qi))| {
                        let (dr, di) = (l - w * w, w * beta);
                        let d2 = dr * dr + di * di;
                        ((qr * dr + qi * di) / d2, (qi * dr - qr * di) / d2)
                    })
                    .collect();
                (0..self.blades)
                    .map(|j| {
                        let (mut re, mut im) = (0.0, 0.0);
                        for (r, &(zr, zi)) in z.iter().enumerate() {
                            let s = shapes[(j, r)];
                            re += s * zr;
                            im += s * zi;
                        }
                        re.hypot(im)
                    })
                    .collect()
            }
            LinearKind::Direct { m, c, k, f } => {
                let x = complex_solve(m, c, k, f, w);
                x[..self.blades].iter().map(|(a, b)| a.hypot(*b)).collect()
            }
        }
    }

    /// The frequency of the highest blade maximum of a scan (every blade's amplitudes at each
    /// of `fs`, in increasing order): each blade's own local maxima within [`CANDIDATE_SHARE`]
    /// of the scan's highest amplitude, refined by [`maximise`] on that blade's curve. Each
    /// blade's curve is smooth where the envelope (their max) is not: at small mistuning close
    /// modes put a blade's maximum between two points where another blade leads, and the
    /// envelope's own search would climb the other blade's.
    fn refine_blades(&self, fs: &[f64], scan: &[Vec<f64>]) -> f64 {
        let top = scan.iter().flatten().copied().fold(0.0, f64::max);
        let mut best = (f64::NEG_INFINITY, fs[0]);
        for j in 0..self.blades {
            let curve: Vec<f64> = scan.iter().map(|a| a[j]).collect();
            for i in candidates(&curve, 0.0) {
                if curve[i] < CANDIDATE_SHARE * top {
                    continue;
                }
                let (f, a) = if i == 0 || i + 1 == curve.len() {
                    (fs[i], curve[i])
                } else {
                    let mut at = |f: f64| self.amplitudes_m(f)[j];
                    maximise(&mut at, fs[i - 1], fs[i], fs[i + 1], curve[i])
                };
                if a > best.0 {
                    best = (a, f);
                }
            }
        }
        best.1
    }

    /// The peak over `p`'s band: a scan at a quarter of the narrowest half-power bandwidth,
    /// then every blade's candidate maxima refined on its own curve.
    pub fn peak(&self, p: &Params) -> WheelPeak {
        let (fa, fb) = p.frequency_range_hz();
        let (lo, hi) = (fa.min(fb), fa.max(fb));
        let bandwidth_hz = match &self.kind {
            LinearKind::Modal { beta, .. } => beta / TAU,
            LinearKind::Direct { m, c, .. } => {
                (0..m.nrows())
                    .filter(|&i| c[(i, i)] > 0.0)
                    .map(|i| c[(i, i)] / m[(i, i)])
                    .fold(f64::INFINITY, f64::min)
                    / TAU
            }
        };
        let step = if bandwidth_hz.is_finite() && bandwidth_hz > 0.0 {
            0.25 * bandwidth_hz
        } else {
            1e-3 * (hi - lo).max(1e-9)
        };
        let n = (((hi - lo) / step).ceil() as usize).clamp(2, 200_000);
        let fs: Vec<f64> = (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .collect();
        let scan: Vec<Vec<f64>> = fs.iter().map(|&f| self.amplitudes_m(f)).collect();
        let best = self.refine_blades(&fs, &scan);
        let amplitudes_m = self.amplitudes_m(best);
        let (peak_m, blade) = envelope(&amplitudes_m);
        WheelPeak {
            peak_m,
            f_hz: best,
            blade,
            amplitudes_m,
            verdict: Verdict::linear(self.slowest_decay_per_s(), best),
        }
    }

    /// The decay rate of the wheel's slowest free motion, −max Re λ over the eigenvalues of
    /// the damped wheel [1/s]: modally (λ² + βλ + ω_r² = 0) or from the state matrix.
    pub fn slowest_decay_per_s(&self) -> f64 {
        match &self.kind {
            LinearKind::Modal { lambda, beta, .. } => lambda
                .iter()
                .map(|&w2| {
                    let disc = beta * beta - 4.0 * w2;
                    if disc < 0.0 {
                        0.5 * beta
                    } else {
                        0.5 * (beta - disc.sqrt())
                    }
                })
                .fold(f64::INFINITY, f64::min),
            LinearKind::Direct { m, c, k, .. } => {
                let n = m.nrows();
                let Some(inv) = m.clone().try_inverse() else {
                    return f64::NAN;
                };
                let mut a = DMatrix::zeros(2 * n, 2 * n);
                a.view_mut((0, n), (n, n)).fill_with_identity();
                a.view_mut((n, 0), (n, n)).copy_from(&(-(&inv * k)));
                a.view_mut((n, n), (n, n)).copy_from(&(-(&inv * c)));
                a.complex_eigenvalues()
                    .iter()
                    .map(|l| -l.re)
                    .fold(f64::INFINITY, f64::min)
            }
        }
    }
}

/// The complex solve (K − ω²M + iωC)·X = F, as the real 2n system [[A, −B], [B, A]].
pub fn complex_solve(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
    f: &[(f64, f64)],
    w: f64,
) -> Vec<(f64, f64)> {
    let n = m.nrows();
    let a = k - m * (w * w);
    let b = c * w;
    let big = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => -b[(i, j - n)],
        (false, true) => b[(i - n, j)],
        (false, false) => a[(i - n, j - n)],
    });
    let rhs = DVector::from_fn(2 * n, |i, _| if i < n { f[i].0 } else { f[i - n].1 });
    let x = big
        .lu()
        .solve(&rhs)
        .unwrap_or_else(|| DVector::zeros(2 * n));
    (0..n).map(|i| (x[i], x[i + n])).collect()
}

/// Harmonic-balance settings of the study: the key's H and samples, no stability.
pub fn hb_settings(p: &Params) -> HbSettings {
    HbSettings {
        stability: false,
        ..HbSettings::of(p)
    }
}

/// Samples per period of the first-harmonic scout (see [`frictional_peak`]).
pub const SCOUT_SAMPLES: usize = 64;

/// Local maxima of the scout's coarse curve within this share of its highest are scanned
/// again and refined: lower than [`CANDIDATE_SHARE`], since a coarse step may pass a sharp
/// maximum well below its top, and a scout's refinement costs little.
pub const SCOUT_SHARE: f64 = 0.7;

/// The bound assumed, and checked, on the relative difference between the scout's amplitude
/// and the study's own near a maximum (measured on 300 `ring-mistuning` wheels: at most 1.1e-3,
/// median 3e-4; at 32 samples per period it reached 9.4e-3).
pub const SCOUT_MARGIN: f64 = 0.005;

/// The peak of a frictional wheel (the full ring's harmonic balance), found in three passes:
///
/// 1. the scout: the wheel's curve over the band with the first harmonic alone at
///    [`SCOUT_SAMPLES`] per period, with coarse steps (an evaluation costs a fraction of one
///    with H harmonics: the Jacobian's band is H + 1 times narrower);
/// 2. every local maximum of the scout's envelope within [`CANDIDATE_SHARE`] of its highest
///    scanned again between its neighbours ([`rescan`]: two maxima one coarse step apart are
///    told apart there), and each maximum of that scan refined on the scout (Brent's method at
///    fixed frequency);
/// 3. each refined maximum that can still be the highest when every amplitude may be
///    [`SCOUT_MARGIN`] off (within (1 − M)/(1 + M) of the scout's highest) solved with the
///    study's harmonics and samples (Newton from the scout's coefficients) and refined again
///    about the scout's frequency.
///
/// Where the study's amplitude at a maximum differs from the scout's by more than
/// [`SCOUT_MARGIN`] (the scout then cannot be trusted to rank the maxima), or the scout stops,
/// the curve is traced with the study's own harmonics instead ([`traced_peak`]).
fn frictional_peak(p: &Params, full_ring: bool) -> Result<WheelPeak, RunError> {
    let mut q = p.clone();
    q.full_ring_hb |= full_ring;
    let solver = Hb::new(&q, hb_settings(&q))?;
    let best = match scouted_peak(&q, &solver) {
        Some(best) => best,
        None => traced(&q, &solver)?,
    };
    Ok(judged(&q, &solver, &best))
}

/// The peak at `pt` with its stability ([`Hb::judge`]), the amplitudes those of `pt`.
pub fn judged(q: &Params, solver: &Hb, pt: &HbPoint) -> WheelPeak {
    let verdict = solver.judge(pt).map_or(Verdict::NONE, |j| Verdict::of(&j));
    WheelPeak {
        verdict,
        ..peak_of(q, pt)
    }
}

/// The blades' amplitudes of a point: the ring's first bodies (an element ring's friction
/// elements follow them and are no blade's amplitude).
fn blade_amplitudes(p: &Params, pt: &HbPoint) -> Vec<f64> {
    pt.point.amp_m[..topology::blades(p)].to_vec()
}

/// The largest blade amplitude of a point [m]: the wheel's response whose peak is sought.
fn largest_blade(p: &Params, pt: &HbPoint) -> f64 {
    envelope(&blade_amplitudes(p, pt)).0
}

/// The peak at `pt`, not judged.
fn peak_of(p: &Params, pt: &HbPoint) -> WheelPeak {
    let amplitudes_m = blade_amplitudes(p, pt);
    let (peak_m, blade) = envelope(&amplitudes_m);
    WheelPeak {
        peak_m,
        f_hz: pt.point.f_hz,
        blade,
        amplitudes_m,
        verdict: Verdict::NONE,
    }
}

/// Keeps the higher of `best` and `pt` (by their largest blade amplitude).
fn keep_higher(p: &Params, best: &mut Option<HbPoint>, pt: &HbPoint) {
    if best
        .as_ref()
        .is_none_or(|b| largest_blade(p, pt) > largest_blade(p, b))
    {
        *best = Some(pt.clone());
    }
}

/// The scout of `q` (the first harmonic at [`SCOUT_SAMPLES`] a period, no stability) and its
/// curve over the band in coarse steps; `None` where it stops.
fn scout_curve(q: &Params) -> Option<(Hb, Vec<HbPoint>)> {
    let settings = HbSettings {
        harmonics: 1,
        samples: SCOUT_SAMPLES.min(hb_settings(q).samples),
        stability: false,
    };
    let scout = Hb::new(q, settings).ok()?;
    let curve: Vec<HbPoint> = scout.clone().coarse().collect::<Result<_, _>>().ok()?;
    Some((scout, curve))
}

/// The passes of [`frictional_peak`]: the peak's point; `None` where the curve must be traced
/// instead.
fn scouted_peak(q: &Params, solver: &Hb) -> Option<HbPoint> {
    if hb_settings(q).harmonics <= 1 {
        return None;
    }
    let (scout, curve) = scout_curve(q)?;
    let response = |pt: &HbPoint| largest_blade(q, pt);
    let env: Vec<f64> = curve.iter().map(response).collect();
    // Pass 2: the scout's own maxima, each coarse one's stretch scanned again finely (two
    // maxima one coarse step apart are told apart there) and every maximum refined.
    let mut maxima: Vec<HbPoint> = Vec::new();
    for i in candidates(&env, SCOUT_SHARE) {
        let stretch = rescan(&scout, &curve, i);
        let env_s: Vec<f64> = stretch.iter().map(response).collect();
        for j in candidates(&env_s, CANDIDATE_SHARE) {
            let pt = refine_at(&scout, &stretch, j, &response);
            maxima.push(pt.unwrap_or_else(|| stretch[j].clone()));
        }
    }
    let top = maxima.iter().map(response).fold(0.0, f64::max);
    let share = (1.0 - SCOUT_MARGIN) / (1.0 + SCOUT_MARGIN);
    // Pass 3: those that can still be the highest, with the study's harmonics.
    let mut best = None;
    for m in maxima.iter().filter(|m| response(m) >= share * top) {
        let pt = refine_about(q, solver, &scout, m)?;
        keep_higher(q, &mut best, &pt);
    }
    best
}

/// A maximum of one blade's amplitude on the first-harmonic scout's curve (see
/// [`scout_maxima`]).
#[derive(Debug, Clone)]
pub struct ScoutMaximum {
    /// The blade (0-based).
    pub blade: usize,
    /// Its frequency on the scout's curve [Hz].
    pub f_hz: f64,
    /// The frequencies of the curve's points either side [Hz]: the maximum lies between.
    pub bracket_hz: (f64, f64),
    /// The blade's amplitude there [m] (the scout's).
    pub amplitude_m: f64,
    /// The scout's coefficients there (lift them with [`Hb::lift`]).
    pub coefficients: Vec<f64>,
}

/// The scout of `q` (the first harmonic at [`SCOUT_SAMPLES`], coarse steps) and the local
/// maxima of each of `blades`' own amplitudes along its curve within [`SCOUT_SHARE`] of the
/// highest amplitude of any blade, each coarse maximum's stretch scanned again ([`rescan`]) so
/// that two maxima one coarse step apart are told apart; `None` where the scout stops.
pub fn scout_maxima(q: &Params, blades: &[usize]) -> Option<(Hb, Vec<ScoutMaximum>)> {
    let (scout, curve) = scout_curve(q)?;
    let top = curve
        .iter()
        .map(|pt| largest_blade(q, pt))
        .fold(0.0, f64::max);
    let mut out = Vec::new();
    for &j in blades {
        let env: Vec<f64> = curve.iter().map(|pt| pt.point.amp_m[j]).collect();
        for i in candidates(&env, 0.0) {
            if env[i] < SCOUT_SHARE * top {
                continue;
            }
            let stretch = rescan(&scout, &curve, i);
            let env_s: Vec<f64> = stretch.iter().map(|pt| pt.point.amp_m[j]).collect();
            for k in candidates(&env_s, CANDIDATE_SHARE) {
                let f = |k: usize| stretch[k].point.f_hz;
                out.push(ScoutMaximum {
                    blade: j,
                    f_hz: f(k),
                    bracket_hz: (f(k.saturating_sub(1)), f((k + 1).min(stretch.len() - 1))),
                    amplitude_m: env_s[k],
                    coefficients: stretch[k].coefficients.clone(),
                });
            }
        }
    }
    Some((scout, out))
}

/// Points between which a coarse curve brackets its maximum `i`: its neighbours and
/// [`RESCAN_POINTS`] more evenly between them (Newton from the coefficients interpolated
/// between the coarse points), in frequency order; the coarse points alone where the curve does
/// not run forward in frequency about i.
fn rescan(hb: &Hb, curve: &[HbPoint], i: usize) -> Vec<HbPoint> {
    let (lo, hi) = (i.saturating_sub(1), (i + 1).min(curve.len() - 1));
    let f = |j: usize| curve[j].point.f_hz;
    if !(f(lo) < f(i) && f(i) < f(hi)) {
        return curve[lo..=hi].to_vec();
    }
    let mut out = vec![curve[lo].clone()];
    for r in 1..=RESCAN_POINTS {
        let x = f(lo) + (f(hi) - f(lo)) * r as f64 / (RESCAN_POINTS + 1) as f64;
        if let Some(pt) = hb.solve_point(&interpolated(curve, i, x), x) {
            out.push(pt);
        }
    }
    out.push(curve[hi].clone());
    out
}

/// Points added between a coarse maximum's neighbours by [`rescan`].
const RESCAN_POINTS: usize = 7;

/// The study's maximum near the scout's maximum `m`: Newton from its coefficients at its
/// frequency and at δ either side, then Brent's method between them; δ starts at a tenth of
/// the resonance's half-power bandwidth and grows until the middle point is the highest.
/// `None` where Newton fails or the study's amplitude differs from the scout's by more than
/// [`SCOUT_MARGIN`].
fn refine_about(q: &Params, solver: &Hb, scout: &Hb, m: &HbPoint) -> Option<HbPoint> {
    let response = |pt: &HbPoint| largest_blade(q, pt);
    let guess = solver.lift(scout, &m.coefficients);
    let f = m.point.f_hz;
    let middle = solver.solve_point(&guess, f)?;
    let a = response(m);
    if (response(&middle) - a).abs() > SCOUT_MARGIN * a {
        return None;
    }
    let mut delta = 0.1 * solver.bandwidth_hz();
    for _ in 0..4 {
        let below = solver.solve_point(&middle.coefficients, f - delta)?;
        let above = solver.solve_point(&middle.coefficients, f + delta)?;
        if response(&middle) >= response(&below).max(response(&above)) {
            let local = [below, middle, above];
            return Some(refine_at(solver, &local, 1, &response).unwrap_or_else(|| {
                let [_, middle, _] = local;
                middle
            }));
        }
        delta *= 4.0;
    }
    None
}

/// The peak of a frictional wheel from its whole curve traced with the study's harmonics: the
/// highest of [`traced_maxima`]. The reference of [`wheel_peak`]'s scout, and its fallback.
pub fn traced_peak(p: &Params) -> Result<WheelPeak, RunError> {
    p.validate()?;
    let mut q = p.clone();
    q.full_ring_hb = true;
    let solver = Hb::new(&q, hb_settings(&q))?;
    let best = traced(&q, &solver)?;
    Ok(judged(&q, &solver, &best))
}

/// Every maximum of a frictional wheel's envelope within [`CANDIDATE_SHARE`] of the highest:
/// its whole curve traced with the study's harmonics (coarse steps; fine ones if the coarse
/// continuation stops), each local maximum refined at fixed frequency (Newton from the
/// coefficients interpolated between its neighbours) where the curve runs forward in frequency
/// there. In curve order.
pub fn traced_maxima(p: &Params) -> Result<Vec<WheelPeak>, RunError> {
    p.validate()?;
    let mut q = p.clone();
    q.full_ring_hb = true;
    let hb = Hb::new(&q, hb_settings(&q))?;
    Ok(maxima_of(&q, &hb)?
        .iter()
        .map(|pt| peak_of(&q, pt))
        .collect())
}

/// The points of [`traced_maxima`] of the wheel `q` (its full ring asked for) with its
/// balance `hb`.
fn maxima_of(q: &Params, hb: &Hb) -> Result<Vec<HbPoint>, RunError> {
    let (solver, hb) = (hb, hb.clone());
    let curve: Vec<HbPoint> = match hb.clone().coarse().collect::<Result<_, _>>() {
        Ok(c) => c,
        Err(_) => hb.collect::<Result<_, _>>()?,
    };
    let response = |pt: &HbPoint| largest_blade(q, pt);
    let env: Vec<f64> = curve.iter().map(response).collect();
    Ok(candidates(&env, CANDIDATE_SHARE)
        .into_iter()
        .map(|i| {
            let mut best = None;
            keep_higher(q, &mut best, &curve[i]);
            if let Some(pt) = refine_at(solver, &curve, i, &response) {
                keep_higher(q, &mut best, &pt);
            }
            best.expect("a point was kept")
        })
        .collect())
}

/// The point of [`traced_peak`] of the wheel `q` (its full ring asked for) with its balance
/// `hb`.
fn traced(q: &Params, hb: &Hb) -> Result<HbPoint, RunError> {
    maxima_of(q, hb)?
        .into_iter()
        .reduce(|a, b| {
            if largest_blade(q, &b) > largest_blade(q, &a) {
                b
            } else {
                a
            }
        })
        .ok_or_else(|| {
            RunError::Sim(crate::sim::SimError::Stopped {
                f_hz: q.f_start_hz,
                why: "the harmonic balance gave no point".into(),
            })
        })
}

/// Checks that `p`'s wheel can be solved: its parameters, and for a frictional wheel the
/// harmonic balance's settings.
pub fn check(p: &Params) -> Result<(), crate::model::params::ParamError> {
    p.validate()?;
    if !is_linear(p) {
        let mut q = p.clone();
        q.full_ring_hb = true;
        Hb::new(&q, hb_settings(&q))?;
    }
    Ok(())
}
