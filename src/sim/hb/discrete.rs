//! The two discretisations a harmonic-balance run continues, behind one interface: the
//! couples' [`Balance`] (dense) and the ring's [`RingBalance`] (one sector or every blade,
//! banded). Continuation ([`super::Hb`]) sees only unknowns, residuals, Jacobians, starts and
//! reported points.

use std::f64::consts::TAU;

use nalgebra::DVector;

use super::balance::Balance;
use super::jacobian::Jacobian;
use super::ring::RingBalance;
use super::{HbSettings, hill, periodic_peak, stability};
use crate::model::system::System;
use crate::sim::period::PeriodPoint;

/// What is solved.
#[derive(Debug, Clone)]
pub enum Discretised {
    /// A couple (any system whose contacts each have an end of their own).
    Couple {
        /// The balance.
        balance: Box<Balance>,
        /// Its system (for the stability).
        system: Box<System>,
    },
    /// A ring.
    Ring(Box<RingBalance>),
}

/// One evaluation: residual, Jacobian and each contact's friction force on the samples.
#[derive(Debug, Clone)]
pub struct Eval {
    /// R(X, Ω).
    pub residual: DVector<f64>,
    /// ∂R/∂(X, Ω).
    pub jacobian: Jacobian,
    /// Friction forces on the samples [N].
    pub force_n: Vec<Vec<f64>>,
}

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

impl Discretised {
    /// Length of X.
    pub fn unknowns(&self) -> usize {
        match self {
            Discretised::Couple { balance, .. } => balance.unknowns(),
            Discretised::Ring(r) => r.unknowns(),
        }
    }

    /// The system solved.
    pub fn system(&self) -> &System {
        match self {
            Discretised::Couple { system, .. } => system,
            Discretised::Ring(r) => r.system(),
        }
    }

    /// The state at τ = 0 of the solution `x` at Ω, every body in system order: displacements
    /// [m], velocities [m/s], and each contact's friction force [N] (the Jenkins springs'
    /// state; zero under the other laws), to start a time integration on the solution.
    pub fn state_at_zero(&self, x: &[f64], omega: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        match self {
            Discretised::Couple { balance, system } => {
                let (y0, v0) = balance.state_at_zero(x, omega);
                let g0 = if balance.is_jenkins() {
                    let e = balance.evaluate(x, omega);
                    e.force_n.iter().map(|g| g[0]).collect()
                } else {
                    vec![0.0; system.contacts.len()]
                };
                (y0, v0, g0)
            }
            Discretised::Ring(r) => {
                let (y0, v0) = r.state_at_zero(x, omega);
                (y0, v0, r.contact_forces_at_zero(x))
            }
        }
    }

    /// Whether unknown `i` is a force [N] rather than a displacement [m].
    pub fn is_force(&self, i: usize) -> bool {
        match self {
            Discretised::Couple { .. } => false,
            Discretised::Ring(r) => r.is_force(i),
        }
    }

    /// Residual and Jacobian at X, Ω.
    pub fn evaluate(&self, x: &[f64], omega: f64) -> Eval {
        match self {
            Discretised::Couple { balance, .. } => {
                let e = balance.evaluate(x, omega);
                Eval {
                    residual: e.residual,
                    jacobian: Jacobian::Dense(e.jacobian),
                    force_n: e.force_n,
                }
            }
            Discretised::Ring(r) => {
                let e = r.evaluate(x, omega);
                Eval {
                    residual: e.residual,
                    jacobian: Jacobian::Banded {
                        x: e.jacobian,
                        omega: e.d_omega,
                    },
                    force_n: e.force_n,
                }
            }
        }
    }

    /// Linear starts at Ω: contacts free, then contacts stuck.
    pub fn guesses(&self, omega: f64) -> Vec<Vec<f64>> {
        match self {
            Discretised::Couple { balance, .. } => [false, true]
                .iter()
                .map(|&stuck| balance.linear_guess(omega, stuck))
                .collect(),
            Discretised::Ring(r) => r.linear_guesses(omega),
        }
    }

    /// Largest Σ_h |Y_h| over the bodies [m].
    pub fn amplitude(&self, x: &[f64]) -> f64 {
        match self {
            Discretised::Couple { balance: b, .. } => (0..b.dof())
                .map(|i| {
                    (0..b.harmonic_count())
                        .map(|k| x[b.index(k, i, 0)].hypot(x[b.index(k, i, 1)]))
                        .sum::<f64>()
                })
                .fold(0.0, f64::max),
            Discretised::Ring(r) => r.amplitude(x),
        }
    }

    /// The reported quantities of the solution X at Ω with friction forces `force_n`.
    pub fn describe(
        &self,
        x: &[f64],
        omega: f64,
        force_n: &[Vec<f64>],
        settings: &HbSettings,
        dt_s: f64,
    ) -> Described {
        match self {
            Discretised::Couple { balance, system } => {
                describe_couple(balance, system, x, omega, force_n, settings, dt_s)
            }
            Discretised::Ring(r) => describe_ring(r, x, omega, force_n, settings, dt_s),
        }
    }
}

fn describe_couple(
    b: &Balance,
    system: &System,
    x: &[f64],
    omega: f64,
    force_n: &[Vec<f64>],
    settings: &HbSettings,
    dt_s: f64,
) -> Described {
    let n = b.dof();
    // Max |·| over the period on the balance's samples, refined between them by the vertex of
    // the parabola through the largest sample and its neighbours.
    let y: Vec<Vec<f64>> = (0..n).map(|i| b.synthesise(x, i)).collect();
    let amp_m: Vec<f64> = y.iter().map(|yi| periodic_peak(yi)).collect();
    let arel_m: Vec<f64> = system
        .contacts
        .iter()
        .map(|c| {
            let u: Vec<f64> = y[c.a].iter().zip(&y[c.b]).map(|(p, q)| p - q).collect();
            periodic_peak(&u)
        })
        .collect();
    let phase_deg: Vec<f64> = (0..n)
        .map(|i| {
            let (a1, b1) = (x[b.index(0, i, 0)], x[b.index(0, i, 1)]);
            if a1 == 0.0 && b1 == 0.0 {
                0.0
            } else {
                (-b1).atan2(a1).to_degrees()
            }
        })
        .collect();
    // The convergence indicator: per body, the highest harmonic's share of Σ h²(a² + b²) (the
    // kinetic energy of the harmonics); the largest over the bodies, so that a light friction
    // element's sharp motion is not hidden behind the blades' near-sine one.
    let energy = |k: usize, i: usize| -> f64 {
        let h = (2 * k + 1) as f64;
        h * h * (x[b.index(k, i, 0)].powi(2) + x[b.index(k, i, 1)].powi(2))
    };
    let top = (0..n)
        .map(|i| {
            let total: f64 = (0..b.harmonic_count()).map(|k| energy(k, i)).sum();
            if total > 0.0 {
                energy(b.harmonic_count() - 1, i) / total
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max);
    let mu = settings.stability.then(|| {
        // Hill's method where the friction is smooth; the monodromy of the event-driven
        // integrator where contacts stick.
        if b.is_jenkins() {
            // The Jenkins springs' state at τ = 0 is each contact's force on sample 0; the
            // integrator carries it.
            let (y0, v0) = b.state_at_zero(x, omega);
            let g0: Vec<f64> = force_n.iter().map(|g| g[0]).collect();
            stability::wide_largest_multiplier(system, &y0, &v0, &g0, omega, dt_s)
        } else if b.has_stick() {
            stability::largest_multiplier(system, b, x, omega, dt_s)
        } else {
            hill::largest_multiplier(system, b, x, omega, settings.harmonics)
        }
    });
    let (stable, multiplier) = verdict(mu.flatten());
    Described {
        point: PeriodPoint {
            f_hz: omega / TAU,
            t_s: 0.0,
            amp_m,
            arel_m,
            phase_deg,
        },
        stable,
        multiplier,
        top_harmonic_share: top,
        energy_j: b.energy_per_period(x, omega, force_n),
    }
}

fn describe_ring(
    r: &RingBalance,
    x: &[f64],
    omega: f64,
    force_n: &[Vec<f64>],
    settings: &HbSettings,
    dt_s: f64,
) -> Described {
    let (amp_m, arel_m) = r.amplitudes(x);
    // The whole ring's monodromy, also under the cyclic reduction: the travelling wave may
    // lose stability to motion that is not a travelling wave (localised, another nodal
    // diameter), which one sector cannot show.
    let mu = settings.stability.then(|| {
        let (y0, v0) = r.state_at_zero(x, omega);
        let g0 = r.contact_forces_at_zero(x);
        stability::wide_largest_multiplier(r.system(), &y0, &v0, &g0, omega, dt_s)
    });
    let (stable, multiplier) = verdict(mu.flatten());
    Described {
        point: PeriodPoint {
            f_hz: omega / TAU,
            t_s: 0.0,
            amp_m,
            arel_m,
            phase_deg: r.phases_deg(x),
        },
        stable,
        multiplier,
        top_harmonic_share: r.top_harmonic_share(x),
        energy_j: r.energy_per_period(x, omega, force_n),
    }
}

/// Stable when the largest multiplier modulus is within the tolerance of 1.
fn verdict(mu: Option<f64>) -> (Option<bool>, f64) {
    match mu {
        Some(mu) => (Some(mu <= 1.0 + stability::MULTIPLIER_TOLERANCE), mu),
        None => (None, f64::NAN),
    }
}
