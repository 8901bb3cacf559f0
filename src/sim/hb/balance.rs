//! The harmonic-balance residual of a [`System`] and its analytic Jacobian.
//!
//! Unknowns Y = (X, Ω): the cosine and sine coefficients of every body's displacement at the odd
//! harmonics h = 1, 3, …, H, y_i(τ) = Σ_h a_ih cos hτ + b_ih sin hτ with τ = Ωt, then Ω [rad/s].
//! Only odd harmonics: the forcing is at 1× and every friction law is odd, so a periodic
//! response keeps the half-wave symmetry y(τ + π) = −y(τ). That would break with a static
//! preload or a law that is not odd (neither exists here), or where the symmetric solution
//! loses stability to one that is not (see [`super::stability`], which integrates the full
//! dynamics). Layout: X[k·2n + 2i] = a_i at harmonic h_k, X[k·2n + 2i + 1] = b_i.
//!
//! R = S(Ω) X − F + Σ_c W_cᵀ G_c: S holds K − h²Ω²M and ±hΩD per harmonic, F the forcing at
//! h = 1, and G_c the harmonics of contact c's friction force g_c(τ) (+G on body a, −G on body b,
//! as in the equations of motion). g_c is evaluated on N samples of one period
//! (alternating frequency–time):
//! - smooth laws (modified with vr > 0, atan, tanh, and the rise above vr): g = Ft·s(v);
//! - Coulomb with true stick (coulomb, modified with vr = 0, and sign, solved as coulomb) by the
//!   dynamic Lagrangian at velocity level: the force that would keep the contact's own body
//!   (the end that carries no other contact) in balance, plus ε times the relative velocity, is
//!   projected sample by sample onto [−Ft, Ft]. Where it fits, the contact is stuck and the
//!   converged solution has v = 0 there, with the constraint force; where it does not, the
//!   contact slips at ±Ft. No regularisation, no penalty stiffness.

use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector};

use super::aft::Aft;
use super::jenkins;
use crate::model::friction::Friction;
use crate::model::params::ParamError;
use crate::model::system::System;

/// One friction contact as the balance sees it.
#[derive(Debug, Clone)]
struct ContactTerm {
    a: usize,
    b: usize,
    ft: f64,
    /// For the dynamic Lagrangian: the contact's own body and the sign of g in its equation.
    own: usize,
    own_sign: f64,
}

/// The discretised balance of a system at odd harmonics 1 … H on N samples per period.
#[derive(Debug, Clone)]
pub struct Balance {
    n: usize,
    /// The sample tables of the harmonics 1, 3, …, H.
    aft: Aft,
    mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    /// Forcing at h = 1: (cosine, sine) amplitude on each body [N].
    force_cos: Vec<f64>,
    force_sin: Vec<f64>,
    contacts: Vec<ContactTerm>,
    friction: Friction,
    /// Whether the contacts stick (dynamic Lagrangian) rather than follow a smooth law.
    stick: bool,
    /// The Jenkins law's tangential stiffness kt [N/m] (its force is marched, not a law of v).
    jenkins: Option<f64>,
    /// The Lagrangian's velocity weight ε [N s/m].
    epsilon: f64,
}

/// Harmonic balance residual, Jacobian and the time-domain contact forces of one evaluation.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// R(Y), one entry per harmonic equation.
    pub residual: DVector<f64>,
    /// ∂R/∂Y, with the column of Ω last.
    pub jacobian: DMatrix<f64>,
    /// Each contact's friction force on every sample [N].
    pub force_n: Vec<Vec<f64>>,
}

impl Balance {
    /// The balance of `system` with odd harmonics up to `harmonics` and `samples` per period.
    pub fn new(system: &System, harmonics: usize, samples: usize) -> Result<Self, ParamError> {
        let aft = Aft::new(harmonics, samples)?;
        let n = system.dof();
        let (mass, damping, stiffness) = system.linear_matrices();
        let mut force_cos = vec![0.0; n];
        let mut force_sin = vec![0.0; n];
        for f in &system.forcing {
            let (c, s) = f.cos_sin_delay();
            force_cos[f.body] += f.amplitude_n * c;
            force_sin[f.body] += f.amplitude_n * s;
        }
        let jenkins = system.friction.tangential_stiffness();
        let stick = system.friction.jumps_at_zero() && jenkins.is_none();
        let mut degree = vec![0usize; n];
        for c in &system.contacts {
            degree[c.a] += 1;
            degree[c.b] += 1;
        }
        let mut contacts = Vec::new();
        for c in system.contacts.iter().filter(|c| c.ft_n > 0.0) {
            let (own, own_sign) = if degree[c.a] == 1 {
                (c.a, 1.0)
            } else if degree[c.b] == 1 {
                (c.b, -1.0)
            } else if stick {
                return Err(ParamError::BadValue {
                    key: "law".into(),
                    value: "a stick law".into(),
                    allowed: "harmonic balance with stick needs every contact to have an end \
                              that touches no other contact; use a smooth law"
                        .into(),
                });
            } else {
                (c.a, 1.0)
            };
            contacts.push(ContactTerm {
                a: c.a,
                b: c.b,
                ft: c.ft_n,
                own,
                own_sign,
            });
        }
        // ε of the order of the own body's m·ω0: the converged solution does not depend on it.
        let epsilon = (0..n)
            .map(|i| (mass[(i, i)] * stiffness[(i, i)]).sqrt())
            .fold(0.0, f64::max)
            .max(1e-9);
        Ok(Balance {
            n,
            aft,
            mass,
            damping,
            stiffness,
            force_cos,
            force_sin,
            contacts,
            friction: system.friction,
            stick,
            jenkins,
            epsilon,
        })
    }

    /// Number of bodies.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Number of harmonics kept (1, 3, …, H).
    pub fn harmonic_count(&self) -> usize {
        self.aft.count()
    }

    /// Length of X (without Ω).
    pub fn unknowns(&self) -> usize {
        2 * self.n * self.aft.count()
    }

    /// Samples per period.
    pub fn samples(&self) -> usize {
        self.aft.samples()
    }

    /// Whether contacts are solved with true stick.
    pub fn has_stick(&self) -> bool {
        self.stick
    }

    /// Index of a_i (cs = 0) or b_i (cs = 1) at harmonic k in X.
    #[inline]
    pub fn index(&self, k: usize, i: usize, cs: usize) -> usize {
        k * 2 * self.n + 2 * i + cs
    }

    /// The linear residual rows S(Ω)X − F of body `i` at harmonic `k`, and their derivatives
    /// by X (dense rows) and Ω, added with weight `w` into `out`, `d_out` and `d_omega`.
    #[allow(clippy::too_many_arguments)]
    fn linear_rows(
        &self,
        x: &[f64],
        omega: f64,
        k: usize,
        i: usize,
        w: f64,
        out: &mut [f64; 2],
        d_out: Option<(&mut [f64], &mut [f64])>,
        d_omega: &mut [f64; 2],
    ) {
        let h = self.aft.harmonics()[k];
        let (mut rc, mut rs) = (0.0, 0.0);
        let (mut dc_w, mut ds_w) = (0.0, 0.0);
        let mut rows = d_out;
        for j in 0..self.n {
            let (kij, mij, dij) = (
                self.stiffness[(i, j)],
                self.mass[(i, j)],
                self.damping[(i, j)],
            );
            if kij == 0.0 && mij == 0.0 && dij == 0.0 {
                continue;
            }
            let a = x[self.index(k, j, 0)];
            let b = x[self.index(k, j, 1)];
            let dyn_ = kij - h * h * omega * omega * mij;
            rc += dyn_ * a + h * omega * dij * b;
            rs += dyn_ * b - h * omega * dij * a;
            dc_w += -2.0 * h * h * omega * mij * a + h * dij * b;
            ds_w += -2.0 * h * h * omega * mij * b - h * dij * a;
            if let Some((row_c, row_s)) = rows.as_mut() {
                row_c[self.index(k, j, 0)] += w * dyn_;
                row_c[self.index(k, j, 1)] += w * h * omega * dij;
                row_s[self.index(k, j, 1)] += w * dyn_;
                row_s[self.index(k, j, 0)] -= w * h * omega * dij;
            }
        }
        if k == 0 {
            rc -= self.force_cos[i];
            rs -= self.force_sin[i];
        }
        out[0] += w * rc;
        out[1] += w * rs;
        d_omega[0] += w * dc_w;
        d_omega[1] += w * ds_w;
    }

    /// Residual and Jacobian at X, Ω.
    pub fn evaluate(&self, x: &[f64], omega: f64) -> Evaluation {
        let m = self.unknowns();
        let mut residual = DVector::zeros(m);
        let mut jacobian = DMatrix::zeros(m, m + 1);
        // Linear part.
        let mut row_c = vec![0.0; m];
        let mut row_s = vec![0.0; m];
        for k in 0..self.aft.count() {
            for i in 0..self.n {
                row_c.iter_mut().for_each(|v| *v = 0.0);
                row_s.iter_mut().for_each(|v| *v = 0.0);
                let mut out = [0.0; 2];
                let mut d_omega = [0.0; 2];
                self.linear_rows(
                    x,
                    omega,
                    k,
                    i,
                    1.0,
                    &mut out,
                    Some((&mut row_c, &mut row_s)),
                    &mut d_omega,
                );
                let (ic, is) = (self.index(k, i, 0), self.index(k, i, 1));
                residual[ic] = out[0];
                residual[is] = out[1];
                for col in 0..m {
                    jacobian[(ic, col)] = row_c[col];
                    jacobian[(is, col)] = row_s[col];
                }
                jacobian[(ic, m)] = d_omega[0];
                jacobian[(is, m)] = d_omega[1];
            }
        }
        // Friction, contact by contact, by alternating frequency–time.
        let mut forces = Vec::with_capacity(self.contacts.len());
        for c in &self.contacts {
            let (g, gh, dgh) = self.contact_force(c, x, omega);
            let nk = self.aft.count();
            for k in 0..nk {
                for (body, sign) in [(c.a, 1.0), (c.b, -1.0)] {
                    for cs in 0..2 {
                        let r = self.index(k, body, cs);
                        residual[r] += sign * gh[2 * k + cs];
                        let d = &dgh[(2 * k + cs) * (m + 1)..(2 * k + cs + 1) * (m + 1)];
                        for col in 0..=m {
                            jacobian[(r, col)] += sign * d[col];
                        }
                    }
                }
            }
            forces.push(g);
        }
        Evaluation {
            residual,
            jacobian,
            force_n: forces,
        }
    }

    /// The relative velocity of contact `c` on every sample [m/s].
    fn relative_velocity(&self, c: &ContactTerm, x: &[f64], omega: f64) -> Vec<f64> {
        let ns = self.aft.samples();
        let hs = ns / 2;
        let mut v = vec![0.0; ns];
        for (k, &h) in self.aft.harmonics().iter().enumerate() {
            let da = x[self.index(k, c.a, 0)] - x[self.index(k, c.b, 0)];
            let db = x[self.index(k, c.a, 1)] - x[self.index(k, c.b, 1)];
            let (wa, wb) = (-omega * h * da, omega * h * db);
            let (co, si) = (self.aft.cos(k), self.aft.sin(k));
            for j in 0..hs {
                v[j] += wa * si[j] + wb * co[j];
            }
        }
        // Odd harmonics only: v(τ + π) = −v(τ).
        for j in 0..hs {
            v[hs + j] = -v[j];
        }
        v
    }

    /// Contact `c`'s friction force on every sample, its harmonics (cos, sin per harmonic, as
    /// 2k + cs) and their derivatives by Y (rows of length m + 1).
    fn contact_force(
        &self,
        c: &ContactTerm,
        x: &[f64],
        omega: f64,
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let m = self.unknowns();
        let ns = self.aft.samples();
        let nk = self.aft.count();
        let hs = ns / 2;
        if let Some(kt) = self.jenkins {
            return self.jenkins_force(c, x, kt);
        }
        let v = self.relative_velocity(c, x, omega);
        let mut g = vec![0.0; ns];
        // Every per-sample quantity below is computed on the first half period: g is odd,
        // g(τ + π) = −g(τ), and the weights are even. Per sample: the slope of g along the relative velocity (smooth laws, and the rise of
        // a slipping stick law), and whether the sample is stuck (dynamic Lagrangian).
        let mut slope = vec![0.0; ns];
        let mut stuck = vec![0.0; ns];
        let mut dpc = vec![vec![0.0; m + 1]; nk];
        let mut dps = vec![vec![0.0; m + 1]; nk];
        if !self.stick {
            for j in 0..hs {
                g[j] = c.ft * self.friction.s(v[j]);
                slope[j] = c.ft * self.friction.ds_dv(v[j]);
            }
        } else {
            // Dynamic Lagrangian: the predicted force −s·R_lin,own + ε·V, harmonic by harmonic …
            let mut pc = vec![0.0; nk];
            let mut ps = vec![0.0; nk];
            for k in 0..nk {
                let h = self.aft.harmonics()[k];
                let mut out = [0.0; 2];
                let mut d_omega = [0.0; 2];
                {
                    let (rc_x, rc_w) = dpc[k].split_at_mut(m);
                    let (rs_x, rs_w) = dps[k].split_at_mut(m);
                    self.linear_rows(
                        x,
                        omega,
                        k,
                        c.own,
                        -c.own_sign,
                        &mut out,
                        Some((rc_x, rs_x)),
                        &mut d_omega,
                    );
                    rc_w[0] += d_omega[0];
                    rs_w[0] += d_omega[1];
                }
                pc[k] = out[0];
                ps[k] = out[1];
                // + ε·V̂: V̂_cos = Ω h Δb, V̂_sin = −Ω h Δa.
                let eps = self.epsilon;
                let da = x[self.index(k, c.a, 0)] - x[self.index(k, c.b, 0)];
                let db = x[self.index(k, c.a, 1)] - x[self.index(k, c.b, 1)];
                pc[k] += eps * omega * h * db;
                ps[k] -= eps * omega * h * da;
                for (body, sign) in [(c.a, 1.0), (c.b, -1.0)] {
                    dpc[k][self.index(k, body, 1)] += eps * omega * h * sign;
                    dps[k][self.index(k, body, 0)] -= eps * omega * h * sign;
                }
                dpc[k][m] += eps * h * db;
                dps[k][m] -= eps * h * da;
            }
            // … synthesised on the samples and projected onto the friction cone.
            let mut arg = vec![0.0; ns];
            for k in 0..nk {
                let (co, si) = (self.aft.cos(k), self.aft.sin(k));
                for j in 0..hs {
                    arg[j] += pc[k] * co[j] + ps[k] * si[j];
                }
            }
            for j in 0..hs {
                let limit = c.ft * self.friction.coulomb_slip(v[j].abs());
                if arg[j].abs() <= limit {
                    g[j] = arg[j];
                    stuck[j] = 1.0;
                } else {
                    let sg = arg[j].signum();
                    g[j] = sg * limit;
                    slope[j] = c.ft * self.friction.ds_dv(v[j]) * v[j].signum() * sg;
                }
            }
        }
        // Harmonics of g, and the Jacobian from the spectra of the weights.
        let scale = 2.0 / ns as f64;
        let mut gh = vec![0.0; 2 * nk];
        let mut dgh = vec![0.0; 2 * nk * (m + 1)];
        for j in 0..hs {
            g[hs + j] = -g[j];
        }
        // Under Coulomb friction without rise the slope vanishes on every sample: its terms are
        // skipped.
        let sloped = slope[..hs].iter().any(|&w| w != 0.0);
        let weighted_v: Vec<f64> = if sloped {
            (0..hs).map(|j| slope[j] * v[j]).collect()
        } else {
            Vec::new()
        };
        let (cw, sw) = if sloped {
            self.aft.spectrum(&slope)
        } else {
            self.aft.zero_spectrum()
        };
        let (cm, sm) = if self.stick {
            self.aft.indicator_spectrum(&stuck)
        } else {
            (Vec::new(), Vec::new())
        };
        for k in 0..nk {
            let (co, si) = (self.aft.cos(k), self.aft.sin(k));
            let (mut gc, mut gs, mut uc, mut us) = (0.0, 0.0, 0.0, 0.0);
            if sloped {
                for j in 0..hs {
                    gc += co[j] * g[j];
                    gs += si[j] * g[j];
                    uc += co[j] * weighted_v[j];
                    us += si[j] * weighted_v[j];
                }
            } else {
                for j in 0..hs {
                    gc += co[j] * g[j];
                    gs += si[j] * g[j];
                }
            }
            // Both halves of the period contribute alike.
            let (gc, gs, uc, us) = (2.0 * gc, 2.0 * gs, 2.0 * uc, 2.0 * us);
            gh[2 * k] = scale * gc;
            gh[2 * k + 1] = scale * gs;
            let (row_c, row_s) = dgh[2 * k * (m + 1)..(2 * k + 2) * (m + 1)].split_at_mut(m + 1);
            // Along the relative velocity: dv_j = Σ_l Ω h_l (−sin_lj dΔa_l + cos_lj dΔb_l)
            // + (v_j/Ω) dΩ.
            for l in 0..nk {
                let hl = self.aft.harmonics()[l];
                let [cc, cs, sc, ss] = self.aft.products(&cw, &sw, k, l);
                for (body, sign) in [(c.a, 1.0), (c.b, -1.0)] {
                    let (ia, ib) = (self.index(l, body, 0), self.index(l, body, 1));
                    row_c[ia] += sign * scale * omega * hl * -cs;
                    row_c[ib] += sign * scale * omega * hl * cc;
                    row_s[ia] += sign * scale * omega * hl * -ss;
                    row_s[ib] += sign * scale * omega * hl * sc;
                }
                if self.stick {
                    let [mcc, mcs, msc, mss] = self.aft.products(&cm, &sm, k, l);
                    for col in 0..=m {
                        let (p_c, p_s) = (dpc[l][col], dps[l][col]);
                        if p_c != 0.0 || p_s != 0.0 {
                            row_c[col] += scale * (mcc * p_c + mcs * p_s);
                            row_s[col] += scale * (msc * p_c + mss * p_s);
                        }
                    }
                }
            }
            if omega != 0.0 {
                row_c[m] += scale * uc / omega;
                row_s[m] += scale * us / omega;
            }
        }
        (g, gh, dgh)
    }

    /// [`Balance::contact_force`] of a Jenkins contact: the hysteresis marched over the period
    /// of the relative displacement u = y_a − y_b; no dependence on Ω.
    fn jenkins_force(&self, c: &ContactTerm, x: &[f64], kt: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let m = self.unknowns();
        let nk = self.aft.count();
        let u: Vec<f64> = (0..2 * nk)
            .map(|i| x[self.index(i / 2, c.a, i % 2)] - x[self.index(i / 2, c.b, i % 2)])
            .collect();
        let (g, gh, dg) = jenkins::force(&self.aft, &u, c.ft, kt);
        let mut dgh = vec![0.0; 2 * nk * (m + 1)];
        for r in 0..2 * nk {
            let row = &mut dgh[r * (m + 1)..(r + 1) * (m + 1)];
            for l in 0..2 * nk {
                let d = dg[(r, l)];
                row[self.index(l / 2, c.a, l % 2)] += d;
                row[self.index(l / 2, c.b, l % 2)] -= d;
            }
        }
        (g, gh, dgh)
    }

    /// Whether the contacts follow the Jenkins law.
    pub fn is_jenkins(&self) -> bool {
        self.jenkins.is_some()
    }

    /// Displacement of body `i` on every sample [m].
    pub fn synthesise(&self, x: &[f64], i: usize) -> Vec<f64> {
        let ns = self.aft.samples();
        let mut y = vec![0.0; ns];
        for k in 0..self.aft.count() {
            let (a, b) = (x[self.index(k, i, 0)], x[self.index(k, i, 1)]);
            for (j, yj) in y.iter_mut().enumerate() {
                *yj += a * self.aft.cos(k)[j] + b * self.aft.sin(k)[j];
            }
        }
        y
    }

    /// The state at τ = 0 of the solution X at Ω: each body's displacement [m] and velocity
    /// [m/s], the start of a time integration on the periodic solution.
    pub fn state_at_zero(&self, x: &[f64], omega: f64) -> (Vec<f64>, Vec<f64>) {
        let (mut y0, mut v0) = (vec![0.0; self.n], vec![0.0; self.n]);
        for i in 0..self.n {
            for (k, &h) in self.aft.harmonics().iter().enumerate() {
                y0[i] += x[self.index(k, i, 0)];
                v0[i] += omega * h * x[self.index(k, i, 1)];
            }
        }
        (y0, v0)
    }

    /// Displacement of body `i` at phase τ [m].
    pub fn displacement(&self, x: &[f64], i: usize, tau: f64) -> f64 {
        self.aft
            .harmonics()
            .iter()
            .enumerate()
            .map(|(k, &h)| {
                let (s, c) = (h * tau).sin_cos();
                x[self.index(k, i, 0)] * c + x[self.index(k, i, 1)] * s
            })
            .sum()
    }

    /// The linear responses at Ω with every contact free (friction left out) or every contact
    /// stuck (the contact's bodies glued), first harmonic only.
    pub fn linear_guess(&self, omega: f64, stuck: bool) -> Vec<f64> {
        let n = self.n;
        let nc = if stuck { self.contacts.len() } else { 0 };
        let size = 2 * n + 2 * nc;
        let mut a = DMatrix::<f64>::zeros(size, size);
        let mut rhs = DVector::<f64>::zeros(size);
        for i in 0..n {
            for j in 0..n {
                let dyn_ = self.stiffness[(i, j)] - omega * omega * self.mass[(i, j)];
                let d = omega * self.damping[(i, j)];
                a[(2 * i, 2 * j)] = dyn_;
                a[(2 * i, 2 * j + 1)] = d;
                a[(2 * i + 1, 2 * j + 1)] = dyn_;
                a[(2 * i + 1, 2 * j)] = -d;
            }
            rhs[2 * i] = self.force_cos[i];
            rhs[2 * i + 1] = self.force_sin[i];
        }
        for (q, c) in self.contacts.iter().take(nc).enumerate() {
            for cs in 0..2 {
                let r = 2 * n + 2 * q + cs;
                // Constraint: relative displacement zero; its multiplier acts on both bodies.
                a[(r, 2 * c.a + cs)] = 1.0;
                a[(r, 2 * c.b + cs)] = -1.0;
                a[(2 * c.a + cs, r)] = 1.0;
                a[(2 * c.b + cs, r)] = -1.0;
            }
        }
        let sol = a.lu().solve(&rhs).unwrap_or_else(|| DVector::zeros(size));
        let mut x = vec![0.0; self.unknowns()];
        for i in 0..n {
            x[self.index(0, i, 0)] = sol[2 * i];
            x[self.index(0, i, 1)] = sol[2 * i + 1];
        }
        x
    }

    /// Work per period [J]: (input by the forcing, viscous dissipation, friction dissipation,
    /// from the friction forces `force_n` on the samples).
    pub fn energy_per_period(&self, x: &[f64], omega: f64, force_n: &[Vec<f64>]) -> [f64; 3] {
        let pi = std::f64::consts::PI;
        let mut input = 0.0;
        for i in 0..self.n {
            let (a, b) = (x[self.index(0, i, 0)], x[self.index(0, i, 1)]);
            input += pi * (self.force_cos[i] * b - self.force_sin[i] * a);
        }
        // ∫ ẏᵀ D ẏ dt = π Ω Σ_h h² (aᵀ D a + bᵀ D b).
        let mut viscous = 0.0;
        for (k, &h) in self.aft.harmonics().iter().enumerate() {
            for i in 0..self.n {
                for j in 0..self.n {
                    let d = self.damping[(i, j)];
                    if d == 0.0 {
                        continue;
                    }
                    let (ai, bi) = (x[self.index(k, i, 0)], x[self.index(k, i, 1)]);
                    let (aj, bj) = (x[self.index(k, j, 0)], x[self.index(k, j, 1)]);
                    viscous += pi * omega * h * h * d * (ai * aj + bi * bj);
                }
            }
        }
        let mut friction = 0.0;
        for (c, g) in self.contacts.iter().zip(force_n) {
            let v = self.relative_velocity(c, x, omega);
            let dt = TAU / (omega * self.aft.samples() as f64);
            friction += g.iter().zip(&v).map(|(g, v)| g * v).sum::<f64>() * dt;
        }
        [input, viscous, friction]
    }
}
