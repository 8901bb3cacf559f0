//! The cyclic (one-sector) reduction of a tuned shroud ring under engine-order excitation,
//! solved by harmonic balance at one frequency: in the travelling-wave steady state blade j+1
//! moves as blade j delayed by the inter-blade phase σ = 2π·eo/N, so harmonic h of a
//! neighbour is that of the blade times e^{∓ihσ}, and the whole ring costs one blade.
//!
//! With Y_h = a_h − i·b_h the complex amplitude of harmonic h of blade 1 (y = Re Y e^{ihτ}),
//! U_h = (1 − e^{−ihσ})·Y_h that of the gap to blade 2, and G_h that of the gap's friction force
//! g(τ) = Ft·s(u̇(τ)), the blade's balance is
//!
//!   (k + 4·kc·sin²(hσ/2) − h²Ω²m + ihΩb)·Y_h + (1 − e^{ihσ})·G_h = F0·δ_{h1},
//!
//! since the gap behind it carries the same force a sector earlier. G is evaluated on time
//! samples (alternating frequency–time) with its analytic Jacobian. Smooth friction laws only
//! (true stick needs the dynamic Lagrangian of [`super::balance`], not yet written for the
//! sector); odd harmonics, as for the couple. Not yet continued over a band or checked for
//! stability: a building block for the ring's `--mode hb`.

use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector};

use super::periodic_peak;
use crate::model::friction::Friction;
use crate::model::params::{Coupling, Model, ParamError, Params};

/// One blade of a tuned shroud ring, with what the reduction needs of the ring.
#[derive(Debug, Clone)]
pub struct Sector {
    mass_kg: f64,
    stiffness_n_m: f64,
    damping_ns_m: f64,
    coupling_n_m: f64,
    force_n: f64,
    ft_n: f64,
    friction: Friction,
    /// Inter-blade phase σ [rad].
    sigma_rad: f64,
    /// The odd harmonics 1, 3, …, H.
    harmonics: Vec<f64>,
    samples: usize,
    /// (sin hτ_j, cos hτ_j) per sample j, harmonic-minor: [j·nk + k].
    trig: Vec<(f64, f64)>,
}

/// The travelling-wave steady state at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct SectorSolution {
    /// Frequency [Hz].
    pub f_hz: f64,
    /// Cosine and sine coefficients (a_h, b_h) of blade 1, harmonic by harmonic [m].
    pub coefficients: Vec<f64>,
    /// max |y(τ)| of every blade [m] (all blades alike).
    pub blade_amplitude_m: f64,
    /// max |u(τ)| of every gap's relative displacement [m].
    pub gap_amplitude_m: f64,
    /// Newton iterations.
    pub iterations: usize,
}

/// A complex number (re, im) as the 2×2 real matrix acting on (a, b) with Y = a − i·b.
fn rotation(re: f64, im: f64) -> [[f64; 2]; 2] {
    [[re, im], [-im, re]]
}

fn apply(m: &[[f64; 2]; 2], v: [f64; 2]) -> [f64; 2] {
    [
        m[0][0] * v[0] + m[0][1] * v[1],
        m[1][0] * v[0] + m[1][1] * v[1],
    ]
}

impl Sector {
    /// The sector of `p`: a ring (`model = ring`, `coupling = shroud`), tuned (no mistuning),
    /// under a smooth law; `harmonics` odd, `samples` even and at least 2H + 2.
    pub fn new(p: &Params, harmonics: usize, samples: usize) -> Result<Self, ParamError> {
        p.validate()?;
        let bad = |key: &str, value: String, allowed: &str| ParamError::BadValue {
            key: key.into(),
            value,
            allowed: allowed.into(),
        };
        if p.model != Model::Ring || p.coupling != Coupling::Shroud {
            return Err(bad(
                "model",
                p.model.name().into(),
                "the cyclic reduction solves a ring with coupling = shroud",
            ));
        }
        let tuned = p.mistuning == 0.0
            && p.deltas
                .as_ref()
                .is_none_or(|d| d.iter().all(|&x| x == 0.0));
        if !tuned {
            return Err(bad(
                "mistuning",
                p.mistuning.to_string(),
                "0 (the cyclic reduction needs a tuned ring)",
            ));
        }
        let friction = p.friction();
        // (Without friction the law does not matter.)
        let sticks = friction.jumps_at_zero() || friction.tangential_stiffness().is_some();
        if sticks && p.ft_n[0] > 0.0 {
            return Err(bad(
                "law",
                p.law.name().into(),
                "a smooth law (modified with vr > 0, atan, tanh) for the cyclic reduction",
            ));
        }
        if harmonics.is_multiple_of(2) || samples < 2 * harmonics + 2 || !samples.is_multiple_of(2)
        {
            return Err(bad(
                "harmonics",
                format!("{harmonics} with {samples} samples"),
                "an odd H and an even number of at least 2 H + 2 samples",
            ));
        }
        let n = p.ring_blades() as f64;
        let harmonics: Vec<f64> = (0..harmonics.div_ceil(2))
            .map(|k| (2 * k + 1) as f64)
            .collect();
        let trig = (0..samples)
            .flat_map(|j| {
                let t = TAU * j as f64 / samples as f64;
                harmonics.iter().map(move |&h| (h * t).sin_cos())
            })
            .collect();
        Ok(Sector {
            mass_kg: p.mass_kg[0],
            stiffness_n_m: p.stiffness_n_m[0],
            damping_ns_m: p.damping_ns_m[0],
            coupling_n_m: p.kc_n_m,
            force_n: p.f0_n,
            ft_n: p.ft_n[0],
            friction,
            sigma_rad: TAU * p.engine_order() as f64 / n,
            harmonics,
            samples,
            trig,
        })
    }

    /// Unknowns: (a_h, b_h) per harmonic.
    pub fn unknowns(&self) -> usize {
        2 * self.harmonics.len()
    }

    /// The gap's relative displacement (p_h, q_h) per harmonic from the blade's X.
    fn gap(&self, x: &[f64]) -> Vec<f64> {
        let mut u = vec![0.0; x.len()];
        for (k, &h) in self.harmonics.iter().enumerate() {
            let (s, c) = (h * self.sigma_rad).sin_cos();
            // 1 − e^{−ihσ} = (1 − cos hσ) + i sin hσ
            let m = rotation(1.0 - c, s);
            let v = apply(&m, [x[2 * k], x[2 * k + 1]]);
            u[2 * k] = v[0];
            u[2 * k + 1] = v[1];
        }
        u
    }

    /// Residual and Jacobian by X at Ω.
    pub fn evaluate(&self, x: &[f64], omega: f64) -> (DVector<f64>, DMatrix<f64>) {
        let m = self.unknowns();
        let nk = self.harmonics.len();
        let ns = self.samples;
        let u = self.gap(x);
        // The gap's velocity, force and slope on the samples.
        let mut g = vec![0.0; ns];
        let mut slope = vec![0.0; ns];
        for j in 0..ns {
            let basis = &self.trig[j * nk..(j + 1) * nk];
            let v: f64 = (0..nk)
                .map(|k| {
                    let (s, c) = basis[k];
                    self.harmonics[k] * omega * (-u[2 * k] * s + u[2 * k + 1] * c)
                })
                .sum();
            g[j] = self.ft_n * self.friction.s(v);
            slope[j] = self.ft_n * self.friction.ds_dv(v);
        }
        // Harmonics of g and their derivatives by the gap's (p, q).
        let scale = 2.0 / ns as f64;
        let mut gh = vec![0.0; m];
        let mut dg = DMatrix::<f64>::zeros(m, m);
        for j in 0..ns {
            let basis = &self.trig[j * nk..(j + 1) * nk];
            for k in 0..nk {
                let (sk, ck) = basis[k];
                gh[2 * k] += scale * g[j] * ck;
                gh[2 * k + 1] += scale * g[j] * sk;
                if slope[j] == 0.0 {
                    continue;
                }
                for l in 0..nk {
                    let hl = self.harmonics[l];
                    let (sl, cl) = basis[l];
                    let w = scale * slope[j] * hl * omega;
                    dg[(2 * k, 2 * l)] += w * ck * -sl;
                    dg[(2 * k, 2 * l + 1)] += w * ck * cl;
                    dg[(2 * k + 1, 2 * l)] += w * sk * -sl;
                    dg[(2 * k + 1, 2 * l + 1)] += w * sk * cl;
                }
            }
        }
        // Assemble: L X + B G(U) − F, with B = 1 − e^{ihσ} and U = A X, A = 1 − e^{−ihσ}.
        let mut r = DVector::<f64>::zeros(m);
        let mut jac = DMatrix::<f64>::zeros(m, m);
        let mut a_blocks = Vec::with_capacity(nk);
        let mut b_blocks = Vec::with_capacity(nk);
        for (k, &h) in self.harmonics.iter().enumerate() {
            let (s, c) = (h * self.sigma_rad).sin_cos();
            a_blocks.push(rotation(1.0 - c, s));
            b_blocks.push(rotation(1.0 - c, -s));
            let coupling = 4.0 * self.coupling_n_m * (0.5 * h * self.sigma_rad).sin().powi(2);
            let lin = rotation(
                self.stiffness_n_m + coupling - h * h * omega * omega * self.mass_kg,
                h * omega * self.damping_ns_m,
            );
            let xv = apply(&lin, [x[2 * k], x[2 * k + 1]]);
            let gv = apply(&b_blocks[k], [gh[2 * k], gh[2 * k + 1]]);
            r[2 * k] = xv[0] + gv[0];
            r[2 * k + 1] = xv[1] + gv[1];
            if k == 0 {
                r[0] -= self.force_n;
            }
            for (i, row) in lin.iter().enumerate() {
                for (jj, &v) in row.iter().enumerate() {
                    jac[(2 * k + i, 2 * k + jj)] += v;
                }
            }
        }
        // B · dG/dU · A, block by block.
        for k in 0..nk {
            for l in 0..nk {
                let d = [
                    [dg[(2 * k, 2 * l)], dg[(2 * k, 2 * l + 1)]],
                    [dg[(2 * k + 1, 2 * l)], dg[(2 * k + 1, 2 * l + 1)]],
                ];
                let (bk, al) = (&b_blocks[k], &a_blocks[l]);
                for i in 0..2 {
                    for jj in 0..2 {
                        let mut v = 0.0;
                        for p in 0..2 {
                            for q in 0..2 {
                                v += bk[i][p] * d[p][q] * al[q][jj];
                            }
                        }
                        jac[(2 * k + i, 2 * l + jj)] += v;
                    }
                }
            }
        }
        (r, jac)
    }

    /// The travelling-wave steady state at `f_hz`, by Newton with backtracking from the free
    /// (frictionless) linear response; `None` if it does not converge.
    pub fn solve(&self, f_hz: f64) -> Option<SectorSolution> {
        let omega = TAU * f_hz;
        let m = self.unknowns();
        // Free linear start: Y_1 = F0 / (k + 4 kc sin²(σ/2) − mΩ² + iΩb).
        let zr = self.stiffness_n_m
            + 4.0 * self.coupling_n_m * (0.5 * self.sigma_rad).sin().powi(2)
            - omega * omega * self.mass_kg;
        let zi = omega * self.damping_ns_m;
        let d = zr * zr + zi * zi;
        let mut x = DVector::<f64>::zeros(m);
        // Y = F0 (zr − i zi)/d = a − i b.
        x[0] = self.force_n * zr / d;
        x[1] = self.force_n * zi / d;
        let tol = 1e-10 * self.force_n.abs().max(self.ft_n).max(1e-12);
        let (mut r, mut jac) = self.evaluate(x.as_slice(), omega);
        for it in 0..60 {
            if r.norm() <= tol {
                return Some(self.solution(f_hz, x.as_slice(), it));
            }
            let dx = jac.clone().lu().solve(&(-&r))?;
            let before = r.norm();
            let mut step = 1.0;
            loop {
                let trial = &x + &dx * step;
                let (rt, jt) = self.evaluate(trial.as_slice(), omega);
                if rt.norm() < before || step < 1e-6 {
                    x = trial;
                    r = rt;
                    jac = jt;
                    break;
                }
                step *= 0.5;
            }
        }
        (r.norm() <= tol).then(|| self.solution(f_hz, x.as_slice(), 60))
    }

    fn solution(&self, f_hz: f64, x: &[f64], iterations: usize) -> SectorSolution {
        let u = self.gap(x);
        let nk = self.harmonics.len();
        let synthesise = |c: &[f64]| -> Vec<f64> {
            (0..self.samples)
                .map(|j| {
                    let basis = &self.trig[j * nk..(j + 1) * nk];
                    (0..nk)
                        .map(|k| c[2 * k] * basis[k].1 + c[2 * k + 1] * basis[k].0)
                        .sum()
                })
                .collect()
        };
        SectorSolution {
            f_hz,
            coefficients: x.to_vec(),
            blade_amplitude_m: periodic_peak(&synthesise(x)),
            gap_amplitude_m: periodic_peak(&synthesise(&u)),
            iterations,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_jacobian_matches_finite_differences() {
        let mut p = Params::default();
        for (k, v) in [
            ("model", "ring"),
            ("blades", "12"),
            ("eo", "5"),
            ("kc", "300"),
            ("law", "tanh"),
            ("vr", "0.05"),
            ("ft", "0.3"),
        ] {
            p.set(k, v).unwrap();
        }
        let s = Sector::new(&p, 5, 256).unwrap();
        let x: Vec<f64> = (0..s.unknowns())
            .map(|i| 1e-3 / (1.0 + i as f64) * if i % 3 == 0 { -1.0 } else { 1.0 })
            .collect();
        let w = TAU * 112.4;
        let (r0, jac) = s.evaluate(&x, w);
        for c in 0..x.len() {
            let h = 1e-9;
            let mut xp = x.clone();
            xp[c] += h;
            let mut xm = x.clone();
            xm[c] -= h;
            let (rp, _) = s.evaluate(&xp, w);
            let (rm, _) = s.evaluate(&xm, w);
            for r in 0..x.len() {
                let fd = (rp[r] - rm[r]) / (2.0 * h);
                let scale = jac.column(c).amax().max(1.0);
                assert!(
                    (fd - jac[(r, c)]).abs() < 1e-5 * scale,
                    "({r}, {c}): {fd} vs {}",
                    jac[(r, c)]
                );
            }
        }
        assert!(r0.norm() > 0.0);
    }
}
