//! What a ring's harmonic-balance solution says: every blade's coefficients (the cyclic
//! reduction's sector delayed blade by blade), amplitudes, phases, the energy per period and
//! the state at τ = 0 that starts a time integration on it.

use std::f64::consts::{PI, TAU};

use super::super::{jenkins, periodic_peak};
use super::{Kind, RingBalance, apply, complex};
use crate::model::excitation::cos_sin_turns;

impl RingBalance {
    /// The ring's coefficients body by body in the order of [`RingBalance::system`] (blades
    /// 0 … N−1, then the elements): (a_h, b_h) per harmonic; the cyclic reduction's sector
    /// delayed by j·σ for blade j.
    pub fn expand(&self, x: &[f64]) -> Vec<Vec<f64>> {
        let nk = self.nk();
        let n = self.blades;
        let mut out = vec![vec![0.0; 2 * nk]; n * self.bodies];
        for j in 0..n {
            let (s, delay_turns) = if self.sectors == n {
                (j, 0.0)
            } else {
                (0, (j as f64 * self.seam_turns).fract())
            };
            for p in 0..self.bodies {
                let body = p * n + j;
                for (k, &h) in self.aft.harmonics().iter().enumerate() {
                    let (c, si) = cos_sin_turns((h * delay_turns).fract());
                    let y = [x[self.index(s, p, k, 0)], x[self.index(s, p, k, 1)]];
                    let v = apply(&complex(c, -si), y);
                    out[body][2 * k] = v[0];
                    out[body][2 * k + 1] = v[1];
                }
            }
        }
        out
    }

    /// The largest Σ_h |Y_h| over the bodies (the continuation's amplitude measure).
    pub fn amplitude(&self, x: &[f64]) -> f64 {
        let nk = self.nk();
        (0..self.sectors)
            .flat_map(|s| (0..self.bodies).map(move |p| (s, p)))
            .map(|(s, p)| {
                (0..nk)
                    .map(|k| x[self.index(s, p, k, 0)].hypot(x[self.index(s, p, k, 1)]))
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    }

    /// Largest share of the highest harmonic in Σ h²(a² + b²) over the bodies.
    pub fn top_harmonic_share(&self, x: &[f64]) -> f64 {
        let nk = self.nk();
        let mut top: f64 = 0.0;
        for s in 0..self.sectors {
            for p in 0..self.bodies {
                let e = |k: usize| {
                    let h = self.aft.harmonics()[k];
                    h * h * (x[self.index(s, p, k, 0)].powi(2) + x[self.index(s, p, k, 1)].powi(2))
                };
                let total: f64 = (0..nk).map(e).sum();
                if total > 0.0 {
                    top = top.max(e(nk - 1) / total);
                }
            }
        }
        top
    }

    /// Every body's displacement over the samples of one period, in system order [m].
    pub fn synthesise_all(&self, x: &[f64]) -> Vec<Vec<f64>> {
        self.expand(x)
            .iter()
            .map(|c| self.aft.synthesise(c))
            .collect()
    }

    /// max |y| of every body and max |y_a − y_b| of every contact, in system order [m]. Under
    /// the cyclic reduction every blade (element, gap) is the first one shifted in time, with
    /// the same max over the period: the first sector's values, repeated.
    pub fn amplitudes(&self, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.blades;
        let per_gap = self.system.contacts.len() / n;
        let shown = if self.sectors == n { n } else { 1 };
        let coefficients = self.expand(x);
        let y: Vec<Option<Vec<f64>>> = (0..coefficients.len())
            .map(|b| (b % n < shown).then(|| self.aft.synthesise(&coefficients[b])))
            .collect();
        let mut amp: Vec<f64> = y
            .iter()
            .map(|v| v.as_deref().map_or(0.0, periodic_peak))
            .collect();
        let mut arel: Vec<f64> = self
            .system
            .contacts
            .iter()
            .enumerate()
            .map(|(i, c)| {
                if i / per_gap >= shown {
                    return 0.0;
                }
                let (ya, yb) = (y[c.a].as_ref(), y[c.b].as_ref());
                match (ya, yb) {
                    (Some(ya), Some(yb)) => {
                        let u: Vec<f64> = ya.iter().zip(yb).map(|(p, q)| p - q).collect();
                        periodic_peak(&u)
                    }
                    // The gap reaches the next blade: its relative motion from the coefficients.
                    _ => {
                        let u: Vec<f64> = coefficients[c.a]
                            .iter()
                            .zip(&coefficients[c.b])
                            .map(|(p, q)| p - q)
                            .collect();
                        periodic_peak(&self.aft.synthesise(&u))
                    }
                }
            })
            .collect();
        if shown == 1 {
            for b in 0..amp.len() {
                amp[b] = amp[b - b % n];
            }
            for i in 0..arel.len() {
                arel[i] = arel[i % per_gap];
            }
        }
        (amp, arel)
    }

    /// First-harmonic phase of every body against its blade's force cos θ [deg] (blade j's
    /// own force lags by j·σ; the phase is the response's, as for the couple).
    pub fn phases_deg(&self, x: &[f64]) -> Vec<f64> {
        self.expand(x)
            .iter()
            .map(|c| {
                if c[0] == 0.0 && c[1] == 0.0 {
                    0.0
                } else {
                    (-c[1]).atan2(c[0]).to_degrees()
                }
            })
            .collect()
    }

    /// Work per period over the whole ring [J]: input by the forcing, viscous dissipation, and
    /// friction dissipation from the gap forces of an evaluation.
    pub fn energy_per_period(&self, x: &[f64], omega: f64, force_n: &[Vec<f64>]) -> [f64; 3] {
        let per_sector = (self.blades / self.sectors) as f64;
        let nk = self.nk();
        let mut input = 0.0;
        let mut viscous = 0.0;
        for s in 0..self.sectors {
            let (a, b) = (x[self.index(s, 0, 0, 0)], x[self.index(s, 0, 0, 1)]);
            input += PI * (self.force[s][0] * b - self.force[s][1] * a);
            for p in 0..self.bodies {
                let d = self.damping[s * self.bodies + p];
                for k in 0..nk {
                    let h = self.aft.harmonics()[k];
                    let (a, b) = (x[self.index(s, p, k, 0)], x[self.index(s, p, k, 1)]);
                    viscous += PI * omega * h * h * d * (a * a + b * b);
                }
            }
        }
        let mut friction = 0.0;
        let dt = TAU / (omega * self.aft.samples() as f64);
        let mut f = force_n.iter();
        for s in 0..self.sectors {
            for g in &self.gaps {
                let u = self.gap_displacement(x, s, g);
                let v = self.aft.velocity(&u, omega);
                if let Some(gs) = f.next() {
                    friction += gs.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>() * dt;
                }
            }
        }
        [
            input * per_sector,
            viscous * per_sector,
            friction * per_sector,
        ]
    }

    /// Each contact's friction force at τ = 0, in system order [N] (the Jenkins springs' state
    /// to start a time integration on the solution).
    pub fn contact_forces_at_zero(&self, x: &[f64]) -> Vec<f64> {
        let y = self.synthesise_all(x);
        self.system
            .contacts
            .iter()
            .map(|c| {
                let u: Vec<f64> = y[c.a].iter().zip(&y[c.b]).map(|(p, q)| p - q).collect();
                match self.kind {
                    Kind::Jenkins(kt) => jenkins::hysteresis(&u, c.ft_n, kt).g[0],
                    _ => 0.0,
                }
            })
            .collect()
    }

    /// The state at τ = 0 of every body in system order: displacements [m], velocities [m/s].
    pub fn state_at_zero(&self, x: &[f64], omega: f64) -> (Vec<f64>, Vec<f64>) {
        let full = self.expand(x);
        let h = self.aft.harmonics();
        let y0 = full
            .iter()
            .map(|c| (0..h.len()).map(|k| c[2 * k]).sum())
            .collect();
        let v0 = full
            .iter()
            .map(|c| (0..h.len()).map(|k| omega * h[k] * c[2 * k + 1]).sum())
            .collect();
        (y0, v0)
    }
}
