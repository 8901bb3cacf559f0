//! The resonance peak of one wheel: the largest steady amplitude of any blade over the band,
//! the blade and the frequency where it occurs, and every blade's amplitude there.
//!
//! - A wheel without friction (every Ft = 0) is linear: its blades' complex amplitudes come
//!   from the modes of the undamped wheel (the blades' damping is proportional to their mass),
//!   X(ω) = Φ·diag(1/(λ_r − ω² + iωβ))·Φᵀ·F, or from the complex N×N solve where the damping
//!   is not proportional.
//! - A frictional wheel is traced by harmonic balance (the full ring), with coarser steps than
//!   a drawn curve needs.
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
use crate::sim::hb::peak::{CANDIDATE_SHARE, candidates, maximise, refine_at};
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
}

/// Whether `p`'s wheel has no friction (every contact's Ft is 0), so that it is linear.
pub fn is_linear(p: &Params) -> bool {
    topology::build(p).max_ft_n() == 0.0
}

/// The peak of `p`'s wheel over its band: linear or by harmonic balance (see the module).
pub fn wheel_peak(p: &Params) -> Result<WheelPeak, RunError> {
    p.validate()?;
    if is_linear(p) {
        Ok(LinearWheel::new(p).peak(p))
    } else {
        frictional_peak(p)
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

/// The peak of a frictional wheel: the full ring's harmonic balance over the band with coarse
/// steps (fine ones if the coarse continuation stops), then each candidate maximum refined at fixed frequency (Newton from the coefficients
/// interpolated between its neighbours), where the curve runs forward in frequency there.
fn frictional_peak(p: &Params) -> Result<WheelPeak, RunError> {
    let mut q = p.clone();
    q.full_ring_hb = true;
    let hb = Hb::new(&q, hb_settings(&q))?;
    let solver = hb.clone();
    // Coarse steps first; where they fail (a step the corrector cannot take), the fine ones.
    let curve: Vec<HbPoint> = match hb.clone().coarse().collect::<Result<_, _>>() {
        Ok(c) => c,
        Err(_) => hb.collect::<Result<_, _>>()?,
    };
    // The blades are the ring's first bodies; an element ring's friction elements follow them
    // and are no blade's amplitude.
    let blades = topology::blades(p);
    let amp = |pt: &HbPoint| -> Vec<f64> { pt.point.amp_m[..blades].to_vec() };
    let env: Vec<f64> = curve.iter().map(|c| envelope(&amp(c)).0).collect();
    let mut best: Option<WheelPeak> = None;
    let mut consider = |pt: &HbPoint| {
        let amplitudes_m = amp(pt);
        let (a, blade) = envelope(&amplitudes_m);
        if best.as_ref().is_none_or(|b| a > b.peak_m) {
            best = Some(WheelPeak {
                peak_m: a,
                f_hz: pt.point.f_hz,
                blade,
                amplitudes_m,
            });
        }
    };
    for i in candidates(&env, CANDIDATE_SHARE) {
        consider(&curve[i]);
        if let Some(pt) = refine_at(&solver, &curve, i, &|pt: &HbPoint| envelope(&amp(pt)).0) {
            consider(&pt);
        }
    }
    best.ok_or_else(|| {
        RunError::Sim(crate::sim::SimError::Stopped {
            f_hz: p.f_start_hz,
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
