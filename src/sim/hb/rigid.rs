//! Stability of a harmonic-balance solution with rigid-stick contacts (coulomb, and the
//! stick laws that solve as it) from the exact monodromy of its linearisation, without time
//! integration.
//!
//! Each contact is stuck (its bodies move together: u̇ = 0, the force whatever keeps them so,
//! |g| ≤ Ft) or slips at g = ±Ft. With a slip force that does not change with the speed
//! (rise = 0), the linearised motion about the periodic solution has constant coefficients
//! between switches, state z = (δy, δẏ):
//! - the stuck set S constrains C·δẏ = 0 (C the stuck contacts' rows w_cᵀ = e_a − e_b), and
//!   δÿ = −P·M⁻¹(K·δy + D·δẏ), P = I − M⁻¹Cᵀ(C·M⁻¹·Cᵀ)⁻¹C, the mass-weighted projection that
//!   keeps the constraint;
//! - a slipping contact's force stays ±Ft, so it adds nothing.
//!
//! The switches are found by marching the solution's own motion (its harmonics, between the
//! samples, by false position): a slipping contact's u̇ reaching 0, where it sticks if the force
//! that keeps it stuck is within Ft and else reverses; a stuck contact's force reaching Ft,
//! where it slips. At a switch the perturbed motion switches a little earlier or later; the
//! saltation S = I + (f⁺ − f⁻)·nᵀ/(nᵀf⁻), n = (0, w_c) the switch's normal, takes that into
//! account. Into stick it projects δẏ onto the new constraint (a plastic impact in the
//! perturbation); at a reversal the slip force changes sign and S is the jump of the
//! acceleration; out of stick the force is continuous, f⁺ = f⁻ and S = I. The monodromy is
//! Φ = Π S_i·exp(A_i·Δt_i) and its spectral radius the largest Floquet multiplier; a contact
//! stuck all period keeps any offset (multiplier 1), as the full dynamics does.

use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector};

use super::aft::Aft;
use super::expm;
use super::stability::{spectral_radius, spectral_radius_beside, symmetric_pseudo_inverse};
use super::switching::locate_root;
use crate::model::system::System;

/// A reversal whose relative acceleration across it is below this share of the bodies'
/// largest grazes (u̇ touches 0): its saltation, the slip force's jump 2Ft/m over w·a⁻, says
/// more about the harmonics' wiggle than the motion (a 24-blade wheel at H = 7 had one at 7e-5,
/// a multiplier 1.42 where the integrated monodromy, and H = 15, give 0.9972), so the caller
/// integrates instead.
const GRAZING: f64 = 1e-3;

/// The march looks for switches on at least this many samples per period (more than the
/// balance's own: a contact that slips and sticks again within 1/1024 of a period was missed
/// at the balance's 256 and 1024, a multiplier 11.8 and 2.1 where the integration gives
/// 0.99774); the switches themselves are then located between them.
pub const MARCH_SAMPLES: usize = 4096;

/// More switches than this per contact and period: not a motion this method follows (the
/// caller integrates instead).
const MAX_SWITCHES_PER_CONTACT: usize = 16;

/// One contact's state along the solution.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    /// No friction force (Ft = 0): never sticks.
    Free,
    /// Stuck.
    Stuck,
    /// Slipping with the force's sign (that of u̇).
    Slipping(f64),
}

/// The solution's motion and the system's matrices: what the march evaluates.
struct March<'a> {
    system: &'a System,
    harmonics: &'a [f64],
    coefficients: &'a [Vec<f64>],
    omega: f64,
    inv_mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    /// Per body, the harmonics of the linear forces F − K·y − D·ẏ [N] (the layout of the
    /// coefficients).
    linear_h: Vec<Vec<f64>>,
    /// On every sample j, body by body (j·n + i): the velocities [m/s] and the linear forces
    /// F − K·y − D·ẏ [N] (the forcing, restoring and damping forces).
    velocity: Vec<f64>,
    linear: Vec<f64>,
}

/// The motion under one set of contact modes: the stuck contacts, the projection P of the
/// accelerations, the map G = (C·M⁻¹·Cᵀ)⁻¹·C·M⁻¹ from the other forces to the stuck
/// contacts' forces, and the slipping contacts' forces on the bodies.
struct Constraint {
    stuck: Vec<usize>,
    projection: DMatrix<f64>,
    force: DMatrix<f64>,
    slip: DVector<f64>,
}

impl<'a> March<'a> {
    /// The march along the solution of odd-harmonic body `coefficients` at Ω: the system's
    /// matrices, and the solution's velocities and linear forces on every sample from the
    /// sample tables; `None` for a singular mass.
    fn new(
        system: &'a System,
        aft: &'a Aft,
        coefficients: &'a [Vec<f64>],
        omega: f64,
    ) -> Option<Self> {
        let (mass, damping, stiffness) = system.linear_matrices();
        let delays: Vec<(f64, f64)> = system.forcing.iter().map(|f| f.cos_sin_delay()).collect();
        let (n, ns, nk) = (system.dof(), aft.samples(), aft.count());
        // The linear forces' harmonics: −K·Y − D·Ẏ, Ẏ at h having (hΩ·b, −hΩ·a), and the
        // forcing at h = 1: cos(τ − φ) = cos τ·cos φ + sin τ·sin φ.
        let mut linear_h = vec![vec![0.0; 2 * nk]; n];
        for (i, fi) in linear_h.iter_mut().enumerate() {
            for (k, &h) in aft.harmonics().iter().enumerate() {
                for (l, cl) in coefficients.iter().enumerate() {
                    let (a, b) = (cl[2 * k], cl[2 * k + 1]);
                    let (kil, dil) = (stiffness[(i, l)], damping[(i, l)] * h * omega);
                    fi[2 * k] -= kil * a + dil * b;
                    fi[2 * k + 1] -= kil * b - dil * a;
                }
            }
        }
        for (fo, &(c, s)) in system.forcing.iter().zip(&delays) {
            linear_h[fo.body][0] += fo.amplitude_n * c;
            linear_h[fo.body][1] += fo.amplitude_n * s;
        }
        let (mut velocity, mut linear) = (vec![0.0; n * ns], vec![0.0; n * ns]);
        for i in 0..n {
            let (v, f) = (
                aft.velocity(&coefficients[i], omega),
                aft.synthesise(&linear_h[i]),
            );
            for j in 0..ns {
                velocity[j * n + i] = v[j];
                linear[j * n + i] = f[j];
            }
        }
        Some(March {
            system,
            harmonics: aft.harmonics(),
            coefficients,
            omega,
            inv_mass: mass.try_inverse()?,
            damping,
            stiffness,
            linear_h,
            velocity,
            linear,
        })
    }
}

impl March<'_> {
    fn n(&self) -> usize {
        self.system.dof()
    }

    /// w_c: contact c's relative displacement u_c = w_cᵀ·y.
    fn w(&self, c: usize) -> DVector<f64> {
        let ct = &self.system.contacts[c];
        let mut w = DVector::zeros(self.n());
        w[ct.a] += 1.0;
        w[ct.b] -= 1.0;
        w
    }

    /// The velocities [m/s] and the linear forces [N] at phase τ (between the samples).
    fn at(&self, tau: f64) -> (DVector<f64>, DVector<f64>) {
        let n = self.n();
        let (mut v, mut f) = (DVector::zeros(n), DVector::zeros(n));
        // e^{ihτ} for h = 1, 3, 5, …, each from the one before times e^{2iτ}.
        let (s1, c1) = tau.sin_cos();
        let (s2, c2) = (2.0 * s1 * c1, c1 * c1 - s1 * s1);
        let (mut s, mut c) = (s1, c1);
        for (k, &h) in self.harmonics.iter().enumerate() {
            if k > 0 {
                (s, c) = (s * c2 + c * s2, c * c2 - s * s2);
            }
            for i in 0..n {
                let (a, b) = (self.coefficients[i][2 * k], self.coefficients[i][2 * k + 1]);
                v[i] += self.omega * h * (b * c - a * s);
                let (fa, fb) = (self.linear_h[i][2 * k], self.linear_h[i][2 * k + 1]);
                f[i] += fa * c + fb * s;
            }
        }
        (v, f)
    }

    fn constraint(&self, modes: &[Mode]) -> Option<Constraint> {
        let n = self.n();
        let stuck: Vec<usize> = (0..modes.len())
            .filter(|&c| modes[c] == Mode::Stuck)
            .collect();
        let mut slip = DVector::zeros(n);
        for (c, m) in modes.iter().enumerate() {
            if let Mode::Slipping(sign) = *m {
                let ct = &self.system.contacts[c];
                slip[ct.a] -= sign * ct.ft_n;
                slip[ct.b] += sign * ct.ft_n;
            }
        }
        if stuck.is_empty() {
            return Some(Constraint {
                stuck,
                projection: DMatrix::identity(n, n),
                force: DMatrix::zeros(0, n),
                slip,
            });
        }
        let mut c = DMatrix::zeros(stuck.len(), n);
        for (r, &q) in stuck.iter().enumerate() {
            c.set_row(r, &self.w(q).transpose());
        }
        let cm = &c * &self.inv_mass;
        // A closed ring of stuck contacts has one constraint too many: its forces are those of
        // least norm (a stuck loop's circulating force is not determined by the motion).
        let inverse = symmetric_pseudo_inverse(&cm * c.transpose())?;
        let force = &inverse * &cm;
        let projection = DMatrix::identity(n, n) - cm.transpose() * inverse * c;
        Some(Constraint {
            stuck,
            projection,
            force,
            slip,
        })
    }

    /// Stuck contact c's force under `k`, from the linear forces `linear` [N].
    fn stuck_force(&self, c: usize, k: &Constraint, linear: &[f64]) -> f64 {
        let r = k.stuck.iter().position(|&q| q == c).expect("stuck contact");
        (0..self.n())
            .map(|i| k.force[(r, i)] * (linear[i] + k.slip[i]))
            .sum()
    }

    /// How far contact c is from its next switch (positive until it switches), from the
    /// velocities and linear forces of one instant: a slipping contact's speed in its
    /// direction, a stuck one's margin Ft − |g|.
    fn margin(&self, c: usize, modes: &[Mode], k: &Constraint, v: &[f64], linear: &[f64]) -> f64 {
        let ct = &self.system.contacts[c];
        match modes[c] {
            Mode::Free => 1.0,
            Mode::Slipping(sign) => sign * (v[ct.a] - v[ct.b]),
            Mode::Stuck => ct.ft_n - self.stuck_force(c, k, linear).abs(),
        }
    }

    /// [`March::margin`] on sample j.
    fn margin_on_sample(&self, j: usize, c: usize, modes: &[Mode], k: &Constraint) -> f64 {
        let n = self.n();
        let (v, f) = (&self.velocity[j * n..][..n], &self.linear[j * n..][..n]);
        self.margin(c, modes, k, v, f)
    }

    /// [`March::margin`] at phase τ.
    fn margin_at(&self, tau: f64, c: usize, modes: &[Mode], k: &Constraint) -> f64 {
        let (v, f) = self.at(tau);
        self.margin(c, modes, k, v.as_slice(), f.as_slice())
    }

    /// Accelerations under `k`, from the linear forces `linear` [N] of one instant.
    fn acceleration(&self, k: &Constraint, linear: &DVector<f64>) -> DVector<f64> {
        &k.projection * (&self.inv_mass * (linear + &k.slip))
    }

    /// e^{A·dt} of the linearised motion under the stuck set of `k` over `dt` [s].
    fn propagator(&self, k: &Constraint, dt: f64) -> DMatrix<f64> {
        expm::exp_mechanical(&(self.generator(k) * dt), self.n(), self.omega)
    }

    /// The generator A of the linearised motion under the stuck set of `k`.
    fn generator(&self, k: &Constraint) -> DMatrix<f64> {
        let n = self.n();
        let pm = &k.projection * &self.inv_mass;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n))
            .copy_from(&(-(&pm * &self.stiffness)));
        a.view_mut((n, n), (n, n))
            .copy_from(&(-(&pm * &self.damping)));
        a
    }
}

/// The largest Floquet multiplier modulus of the periodic solution with the odd-harmonic body
/// `coefficients` ((a_h, b_h) per harmonic of `aft`, every body in system order; the march
/// looks for switches on `aft`'s samples: the balance's `Balance::march_aft`) at Ω, whose
/// contacts' friction forces on the samples are `force_n` (every contact in system order, as
/// the balance solved them: |g| < Ft stuck), for a rigid-stick law with a constant slip force;
/// `settle` where those forces' τ = 0 is near, not on, a sample of the balance (a wheel's
/// sectors under the cyclic reduction), see [`monodromy`]. `None` where this method does not apply (a slip force that changes with the speed, a
/// singular mass or constraint, a grazing switch, switches without end): the caller then
/// integrates.
pub fn largest_multiplier(
    system: &System,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    force_n: &[Vec<f64>],
    omega: f64,
    settle: bool,
) -> Option<f64> {
    let (phi, _) = monodromy(system, aft, coefficients, force_n, omega, settle)?;
    spectral_radius(phi)
}

/// The largest multiplier modulus of the motion beside the contacts stuck all period (each
/// keeps its relative displacement: ℓ·Φ = ℓ for ℓ = (w_c, 0), a multiplier 1 by structure),
/// and how many such contacts there are; `None` as for [`largest_multiplier`].
pub fn motion_multiplier(
    system: &System,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    force_n: &[Vec<f64>],
    omega: f64,
    settle: bool,
) -> Option<(f64, usize)> {
    let (phi, stuck) = monodromy(system, aft, coefficients, force_n, omega, settle)?;
    let n = system.dof();
    let mut conserved = DMatrix::zeros(stuck.len(), 2 * n);
    for (r, &c) in stuck.iter().enumerate() {
        let ct = &system.contacts[c];
        conserved[(r, ct.a)] += 1.0;
        conserved[(r, ct.b)] -= 1.0;
    }
    Some((spectral_radius_beside(phi, &conserved)?, stuck.len()))
}

/// The monodromy Φ over (δy, δẏ) and the contacts stuck all period. With `settle`, the modes
/// at τ = 0 read from `force_n` are only a first guess (forces near, not on, their own
/// samples): one period is marched first and the modes it ends with start the monodromy's.
fn monodromy(
    system: &System,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    force_n: &[Vec<f64>],
    omega: f64,
    settle: bool,
) -> Option<(DMatrix<f64>, Vec<usize>)> {
    if system.friction.rise_s_m() != 0.0 || force_n.len() != system.contacts.len() {
        return None;
    }
    // The odd harmonics 1, 3, 5, … in order (what the march's recurrence takes).
    if (0..aft.count()).any(|k| aft.harmonics()[k] != (2 * k + 1) as f64) {
        return None;
    }
    let march = March::new(system, aft, coefficients, omega)?;
    // The modes at τ = 0 as the balance solved them.
    let modes: Vec<Mode> = system
        .contacts
        .iter()
        .zip(force_n)
        .map(|(ct, g)| match g.first().copied() {
            _ if ct.ft_n <= 0.0 => Mode::Free,
            Some(g0) if g0.abs() < ct.ft_n * (1.0 - 1e-9) => Mode::Stuck,
            Some(g0) => Mode::Slipping(g0.signum()),
            None => Mode::Free,
        })
        .collect();
    let mut state = Contacts {
        armed: vec![true; modes.len()],
        modes,
    };
    if settle {
        march.period(&mut state, false)?;
    }
    let (phi, switched) = march.period(&mut state, true)?;
    let stuck = (0..state.modes.len())
        .filter(|&c| state.modes[c] == Mode::Stuck && !switched[c])
        .collect();
    Some((phi, stuck))
}

/// The contacts' modes along the march, and which may switch (see [`March::period`]).
struct Contacts {
    modes: Vec<Mode>,
    armed: Vec<bool>,
}

impl March<'_> {
    /// One period's march from τ = 0 with the contacts' modes in `state` (left as they are
    /// at τ = 2π): the monodromy (the identity unless `accumulate`) and which contacts
    /// switched.
    fn period(&self, state: &mut Contacts, accumulate: bool) -> Option<(DMatrix<f64>, Vec<bool>)> {
        let (system, n) = (self.system, self.n());
        let omega = self.omega;
        let Contacts { modes, armed } = state;
        let samples = self.velocity.len() / n.max(1);
        let step = TAU / samples as f64;
        let mut k = self.constraint(modes)?;
        // A perturbation that moves a stuck contact's bodies apart is stopped at once: it
        // slips for a time and a distance that vanish with it, its bodies' momentum shared
        // (the velocities projected onto the constraint).
        let mut phi = DMatrix::<f64>::identity(2 * n, 2 * n);
        if accumulate {
            phi.view_mut((n, n), (n, n)).copy_from(&k.projection);
        }
        // The march is at τ; the stuck set last changed at `since`.
        let (mut tau, mut since) = (0.0, 0.0);
        let mut switches = 0;
        let max_switches = MAX_SWITCHES_PER_CONTACT * system.contacts.len().max(1);
        // A contact switches only after its margin was positive on a sample since its last
        // switch: the solution's own u̇ is zero in stick only on the samples, so a contact
        // just out of stick may start with the wrong sign for a moment.
        let mut switched = vec![false; modes.len()];
        let mut margins = vec![0.0; modes.len()];
        let mut j = 1;
        while j <= samples {
            let end = (j as f64 * step).min(TAU);
            for (c, m) in margins.iter_mut().enumerate() {
                *m = self.margin_on_sample(j % samples, c, modes, &k);
            }
            // The first contact to switch before `end`, and where.
            let first = (0..modes.len())
                .filter(|&c| armed[c] && margins[c] <= 0.0)
                .map(|c| {
                    let at = locate_root(tau, end, |t| self.margin_at(t, c, modes, &k));
                    (at, c)
                })
                .min_by(|a, b| a.0.total_cmp(&b.0));
            let Some((at, c)) = first else {
                tau = end;
                for (a, m) in armed.iter_mut().zip(&margins) {
                    *a |= *m > 0.0;
                }
                j += 1;
                continue;
            };
            switches += 1;
            if switches > max_switches {
                return None;
            }
            // The motion since the last switch, under one stuck set.
            if accumulate {
                phi = self.propagator(&k, (at - since) / omega) * phi;
            }
            (tau, since) = (at, at);
            let before = modes[c];
            let (_, linear) = self.at(at);
            let after_mode = match before {
                Mode::Stuck => Mode::Slipping(self.stuck_force(c, &k, linear.as_slice()).signum()),
                Mode::Slipping(sign) => {
                    // Stuck, if the force that keeps it stuck is within Ft; else it reverses.
                    let mut trial = modes.clone();
                    trial[c] = Mode::Stuck;
                    let k_trial = self.constraint(&trial)?;
                    let g = self.stuck_force(c, &k_trial, linear.as_slice());
                    if g.abs() <= system.contacts[c].ft_n {
                        Mode::Stuck
                    } else {
                        Mode::Slipping(-sign)
                    }
                }
                Mode::Free => unreachable!("a free contact never switches"),
            };
            modes[c] = after_mode;
            armed[c] = false;
            switched[c] = true;
            let k_after = self.constraint(modes)?;
            if before != Mode::Stuck && accumulate {
                // Into stick or a reversal: the acceleration jumps,
                // S = I + (a⁺ − a⁻)·w_cᵀ/(w_c·a⁻) on the velocities.
                let w = self.w(c);
                let a_before = self.acceleration(&k, &linear);
                let a_after = self.acceleration(&k_after, &linear);
                let normal = w.dot(&a_before);
                // Into stick the jump a⁺ − a⁻ is the constraint's, of the order of w·a⁻ itself;
                // at a reversal it is the slip force's 2Ft/m whatever w·a⁻.
                let reverses = after_mode != Mode::Stuck;
                let least = if reverses { GRAZING } else { 1e-9 };
                if normal.abs() <= least * a_before.amax().max(a_after.amax()) {
                    return None;
                }
                let jump = (a_after - a_before) / normal;
                let mut s = DMatrix::<f64>::identity(2 * n, 2 * n);
                for r in 0..n {
                    for q in 0..n {
                        s[(n + r, n + q)] += jump[r] * w[q];
                    }
                }
                phi = s * phi;
            }
            k = k_after;
        }
        if accumulate {
            phi = self.propagator(&k, (TAU - since) / omega) * phi;
        }
        Some((phi, switched))
    }
}
