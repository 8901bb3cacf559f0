//! What a solved point of the balance reports: amplitudes, relative displacements, phases,
//! the convergence indicator, the energy per period and the stability.

use std::f64::consts::TAU;

use super::balance::Balance;
use super::{HbSettings, hill, rigid, stability, switching};
use crate::sim::period::PeriodPoint;

/// Hill's method up to this many bodies (its companion matrix has 2n(2K + 1) rows); the
/// monodromy of the integrator beyond (2n runs of one period, the whole wheel's stability,
/// localised losses of the travelling wave included).
pub const HILL_MAX_BODIES: usize = 3;

/// The exact switching monodromy of Jenkins contacts up to this many bodies: its matrix
/// exponentials cost (3n)³ at each of its ~4n switches, against the integrator's ~n² per
/// point (24 blades: 6 ms against 75–92 ms; they would meet near 90).
pub const SWITCHING_MAX_BODIES: usize = 48;

/// A solution's reported quantities.
pub struct Described {
    /// Amplitudes, relative displacements and phases.
    pub point: PeriodPoint,
    /// Stability and the largest multiplier modulus.
    pub stable: Option<bool>,
    /// Largest Floquet multiplier modulus.
    pub multiplier: f64,
    /// The convergence indicator.
    pub top_harmonic_share: f64,
    /// Work per period [J].
    pub energy_j: [f64; 3],
}

impl Balance {
    /// The reported quantities of the solution X at Ω with friction forces `force_n`,
    /// integrating the monodromy (where it is needed) with steps of about `dt_s`.
    pub fn describe(
        &self,
        x: &[f64],
        omega: f64,
        force_n: &[Vec<f64>],
        settings: &HbSettings,
        dt_s: f64,
    ) -> Described {
        let (amp_m, arel_m) = self.amplitudes(x);
        let mu = settings
            .stability
            .then(|| self.largest_multiplier(x, omega, force_n, settings.harmonics, dt_s));
        let (stable, multiplier) = verdict(mu.flatten());
        Described {
            point: PeriodPoint {
                f_hz: omega / TAU,
                t_s: 0.0,
                amp_m,
                arel_m,
                phase_deg: self.phases_deg(x),
            },
            stable,
            multiplier,
            top_harmonic_share: self.top_harmonic_share(x),
            energy_j: self.energy_per_period(x, omega, force_n),
        }
    }

    /// The largest Floquet multiplier modulus of the solution X at Ω with friction forces
    /// `force_n` on the samples: for Jenkins contacts on up to [`SWITCHING_MAX_BODIES`] bodies
    /// the exact monodromy of the switching linearisation (a wheel's whole, also under the cyclic reduction, since the
    /// travelling wave may lose stability to motion one sector cannot show); on a small system
    /// Hill's method with perturbation harmonics 0 … `harmonics` where the friction is smooth,
    /// the exact switching monodromy for rigid stick. Else (the other wheels; a slip force that
    /// changes with the speed) the monodromy of the event-driven integrator over one period.
    pub fn largest_multiplier(
        &self,
        x: &[f64],
        omega: f64,
        force_n: &[Vec<f64>],
        harmonics: usize,
        dt_s: f64,
    ) -> Option<f64> {
        let system = self.system();
        if self.is_jenkins() && system.dof() <= SWITCHING_MAX_BODIES {
            // Exact on any system: a wheel's from every sector's coefficients (the cyclic
            // reduction's expanded), so motion one sector cannot show is in it.
            let mu = switching::largest_multiplier(system, self.aft(), &self.expand(x), omega);
            if mu.is_some() {
                return mu;
            }
        }
        if system.dof() <= HILL_MAX_BODIES {
            let (aft, coefficients) = (self.aft(), self.expand(x));
            if !self.has_stick() {
                return hill::largest_multiplier(system, aft, &coefficients, omega, harmonics);
            }
            let exact = self.contact_force_samples(force_n).and_then(|forces| {
                rigid::largest_multiplier(system, aft, &coefficients, &forces, omega)
            });
            if exact.is_some() {
                return exact;
            }
        }
        let (y0, v0, g0) = self.state_at_zero(x, omega);
        stability::largest_multiplier(system, &y0, &v0, &g0, omega, dt_s)
    }
}

/// Stable when the largest multiplier modulus is within the tolerance of 1.
fn verdict(mu: Option<f64>) -> (Option<bool>, f64) {
    match mu {
        Some(mu) => (Some(mu <= 1.0 + stability::MULTIPLIER_TOLERANCE), mu),
        None => (None, f64::NAN),
    }
}
