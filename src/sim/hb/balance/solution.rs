//! What a harmonic-balance solution says: every body's coefficients (the cyclic reduction's
//! sector delayed sector by sector), amplitudes, phases, the energy per period and the state
//! at τ = 0 that starts a time integration on it.

use std::f64::consts::{PI, TAU};

use super::super::block::{apply, complex};
use super::super::{contact2d, jenkins, periodic_peak};
use super::{Balance, Kind};
use crate::model::excitation::cos_sin_turns;
use crate::model::friction::ContactPeriod;

impl Balance {
    /// Every body's coefficients in system order: (a_h, b_h) per harmonic; under the cyclic
    /// reduction sector s is sector 0 delayed by s·σ.
    pub fn expand(&self, x: &[f64]) -> Vec<Vec<f64>> {
        let nk = self.nk();
        self.expansion
            .iter()
            .map(|&(solved, delay_turns)| {
                let at = self.bodies[solved].at;
                let mut out = vec![0.0; 2 * nk];
                for (k, &h) in self.aft.harmonics().iter().enumerate() {
                    let (c, si) = cos_sin_turns((h * delay_turns).fract());
                    let v = apply(&complex(c, -si), [x[at + 2 * k], x[at + 2 * k + 1]]);
                    out[2 * k] = v[0];
                    out[2 * k + 1] = v[1];
                }
                out
            })
            .collect()
    }

    /// The largest Σ_h |Y_h| over the bodies (the continuation's amplitude measure).
    pub fn amplitude(&self, x: &[f64]) -> f64 {
        let nk = self.nk();
        self.bodies
            .iter()
            .map(|b| {
                (0..nk)
                    .map(|k| x[b.at + 2 * k].hypot(x[b.at + 2 * k + 1]))
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    }

    /// Largest share of the highest harmonic in Σ h²(a² + b²) over the bodies.
    pub fn top_harmonic_share(&self, x: &[f64]) -> f64 {
        let nk = self.nk();
        let mut top: f64 = 0.0;
        for b in &self.bodies {
            let e = |k: usize| {
                let h = self.aft.harmonics()[k];
                h * h * (x[b.at + 2 * k].powi(2) + x[b.at + 2 * k + 1].powi(2))
            };
            let total: f64 = (0..nk).map(e).sum();
            if total > 0.0 {
                top = top.max(e(self.aft.highest()) / total);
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

    /// max |y| of body `body` over the period [m], as [`Balance::amplitudes`] gives it: from
    /// the solved body it repeats (a sector of the cyclic reduction is the first one shifted in
    /// time, with the same max), synthesising that body alone.
    pub fn body_amplitude(&self, x: &[f64], body: usize) -> f64 {
        let at = self.bodies[self.expansion[body].0].at;
        periodic_peak(&self.aft.synthesise(&x[at..at + 2 * self.nk()]))
    }

    /// max |y| of every body and max |y_a − y_b| of every contact, in system order [m]. Under
    /// the cyclic reduction every sector is the first one shifted in time, with the same max
    /// over the period: the first sector's values, repeated. A leaf's is left 0: a matrix
    /// blade's modal body is a modal coordinate, no displacement a study shows (synthesising
    /// them was a sixth of a 40-DOF beam couple's curve).
    pub fn amplitudes(&self, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let sec = &self.system.sectors;
        let shown = self.sectors;
        let coefficients = self.expand(x);
        let y: Vec<Option<Vec<f64>>> = (0..coefficients.len())
            .map(|b| {
                let synthesised = sec.of_body[b] < shown && self.leaf_frequencies[b].is_none();
                synthesised.then(|| self.aft.synthesise(&coefficients[b]))
            })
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
                if sec.of_contact[i] >= shown {
                    return 0.0;
                }
                let (ya, yb) = (y[c.a].as_ref(), y[c.b].as_ref());
                match (ya, yb) {
                    (Some(ya), Some(yb)) => {
                        let u: Vec<f64> = ya.iter().zip(yb).map(|(p, q)| p - q).collect();
                        periodic_peak(&u)
                    }
                    // The contact reaches the next sector: its relative motion from the
                    // coefficients.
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
        if shown < self.total_sectors {
            for b in 0..amp.len() {
                amp[b] = amp[self.counterpart_body[b]];
            }
            for i in 0..arel.len() {
                arel[i] = arel[self.counterpart_contact[i]];
            }
        }
        (amp, arel)
    }

    /// First-harmonic phase of every body against the force cos θ [deg] (a wheel's blade j's
    /// own force lags by j·σ; the phase is the response's).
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

    /// Work per period over the whole system [J]: input by the forcing, viscous dissipation,
    /// and friction dissipation from the contact forces of an evaluation.
    pub fn energy_per_period(&self, x: &[f64], omega: f64, force_n: &[Vec<f64>]) -> [f64; 3] {
        let per_sector = (self.total_sectors / self.sectors) as f64;
        let nk = self.nk();
        let mut input = 0.0;
        let mut viscous = 0.0;
        for body in &self.bodies {
            if body.force != [0.0; 2] {
                let (a, b) = (x[body.at], x[body.at + 1]);
                input += PI * (body.force[0] * b - body.force[1] * a);
            }
            for k in 0..nk {
                let h = self.aft.harmonics()[k];
                let (a, b) = (x[body.at + 2 * k], x[body.at + 2 * k + 1]);
                viscous += PI * omega * h * h * body.damping * (a * a + b * b);
            }
        }
        let mut friction = 0.0;
        let dt = TAU / (omega * self.aft.samples() as f64);
        for (g, gs) in self.gaps.iter().zip(force_n) {
            let u = self.gap_displacement(x, g.a, g.b);
            if let Some(slot) = g.lambda {
                // The force the bodies feel is Λ (the balance's force harmonics, integrated
                // between the switches): ∫ λ·u̇ dt = π·Σ h·(Λ_c·b_h − Λ_s·a_h).
                for (k, &h) in self.aft.harmonics().iter().enumerate() {
                    let (lc, ls) = (x[slot + 2 * k], x[slot + 2 * k + 1]);
                    friction += PI * h * (lc * u[2 * k + 1] - ls * u[2 * k]);
                }
                continue;
            }
            let v = self.aft.velocity(&u, omega);
            friction += gs.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>() * dt;
        }
        [
            input * per_sector,
            viscous * per_sector,
            friction * per_sector,
        ]
    }

    /// Under the 2-D law, each contact's period in system order: its normal-load range and the
    /// shares stuck, slipping and open (under the cyclic reduction sector 0's, repeated: the
    /// others are it delayed); empty under the other laws.
    pub fn contact_periods(&self, x: &[f64]) -> Vec<ContactPeriod> {
        let Kind::Contact2d(kt, n) = self.kind else {
            return Vec::new();
        };
        let coefficients = self.expand(x);
        let of = |c: usize| {
            let ct = &self.system.contacts[c];
            let u: Vec<f64> = coefficients[ct.a]
                .iter()
                .zip(&coefficients[ct.b])
                .map(|(p, q)| p - q)
                .collect();
            contact2d::march(&self.aft.synthesise(&u), ct.ft_n, kt, &n).period()
        };
        // Sector 0's contacts marched (every contact where every sector is solved), the others
        // their counterparts'.
        let counterpart = &self.counterpart_contact;
        let mut periods: Vec<ContactPeriod> = (0..self.system.contacts.len())
            .map(|c| {
                if counterpart[c] == c {
                    of(c)
                } else {
                    ContactPeriod::default()
                }
            })
            .collect();
        for c in 0..periods.len() {
            periods[c] = periods[counterpart[c]];
        }
        periods
    }

    /// Each contact's friction force at τ = 0, in system order [N] (the Jenkins springs'
    /// state, a 2-D contact's tangential force T; zero under the other laws).
    fn contact_forces_at_zero(&self, x: &[f64]) -> Vec<f64> {
        if !matches!(self.kind, Kind::Jenkins(_) | Kind::Contact2d(..)) {
            return vec![0.0; self.system.contacts.len()];
        }
        let y = self.synthesise_all(x);
        self.system
            .contacts
            .iter()
            .map(|c| {
                let u: Vec<f64> = y[c.a].iter().zip(&y[c.b]).map(|(p, q)| p - q).collect();
                match self.kind {
                    Kind::Jenkins(kt) => jenkins::hysteresis(&u, c.ft_n, kt).g[0],
                    Kind::Contact2d(kt, n) => contact2d::march(&u, c.ft_n, kt, &n).tangential_n[0],
                    _ => 0.0,
                }
            })
            .collect()
    }

    /// Every contact's friction force at τ = 0 in system order (zero where Ft = 0), from an
    /// evaluation's `force_n` on the samples, and whether each is exact. Under the cyclic
    /// reduction a contact of sector s is sector 0's delayed by s·σ: its force at τ = 0 is
    /// sector 0's at the nearest sample to −s·σ, exact where s·σ falls on a sample.
    pub fn contact_forces_at_start(&self, force_n: &[Vec<f64>]) -> Option<(Vec<f64>, bool)> {
        if force_n.len() != self.gaps.len() {
            return None;
        }
        let samples = self.aft.samples();
        let mut all = vec![0.0; self.system.contacts.len()];
        let mut exact = true;
        for (c, g0) in all.iter_mut().enumerate() {
            let solved = if self.sectors == self.total_sectors {
                c
            } else {
                self.counterpart_contact[c]
            };
            let Some(g) = self.gaps.iter().position(|g| g.contact == solved) else {
                continue;
            };
            let shift = self.contact_delay_turns[c] * samples as f64;
            exact &= (shift - shift.round()).abs() < 1e-9;
            // f_c(0) = f_0(−2π·delay): sample −shift of sector 0's.
            let shift = shift.round() as usize % samples;
            *g0 = force_n[g][(samples - shift) % samples];
        }
        Some((all, exact))
    }

    /// The state at τ = 0 of the solution X at Ω, every body in system order: displacements
    /// [m], velocities [m/s], and each contact's friction force [N] (the Jenkins springs'
    /// state, a 2-D contact's tangential force; zero under the other laws), to start a time
    /// integration on the solution.
    pub fn state_at_zero(&self, x: &[f64], omega: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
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
        (y0, v0, self.contact_forces_at_zero(x))
    }
}
