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
use super::bloch::{Split, Wave};
use super::expm;
use super::stability::{Leading, leading_beside, symmetric_pseudo_inverse};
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
}

/// The largest Floquet multiplier modulus of the periodic solution with the odd-harmonic body
/// coefficients of `split` ((a_h, b_h) per harmonic of `aft`; the march looks for switches on
/// `aft`'s samples: the balance's `Balance::march_aft`) at Ω, whose contacts' friction forces
/// at τ = 0 are `force_at_zero` (every contact in system order, as the balance solved them:
/// |g| < Ft stuck), for a rigid-stick law with a constant slip force; `settle` where those
/// forces are the balance's near, not at, τ = 0 (a wheel's sectors under the cyclic
/// reduction: `Balance::contact_forces_at_start`), see [`march`]. `split` is the system split
/// into the Bloch waves of a cell where it is a tuned wheel ([`Split::new`]), moving with the
/// solution. `None` where this method does not apply (a slip force that changes with the
/// speed, a singular mass or constraint, a grazing switch, switches without end, every contact
/// of a split wheel stuck at once): the caller then integrates.
pub fn largest_multiplier(
    split: &Split,
    aft: &Aft,
    force_at_zero: &[f64],
    omega: f64,
    settle: bool,
) -> Option<f64> {
    multiplier(split, aft, force_at_zero, omega, settle, false).map(|(mu, _)| mu.modulus)
}

/// The largest multiplier modulus of the motion beside the contacts stuck all period (each
/// keeps its relative displacement: ℓ·Φ = ℓ for ℓ = (R_c, 0), a multiplier 1 by structure),
/// and how many such contacts there are (their copies round a split wheel counted once per
/// wave solved); `None` as for [`largest_multiplier`].
pub fn motion_multiplier(
    split: &Split,
    aft: &Aft,
    force_at_zero: &[f64],
    omega: f64,
    settle: bool,
) -> Option<(Leading, usize)> {
    multiplier(split, aft, force_at_zero, omega, settle, true)
}

/// [`largest_multiplier`], or where `beside` [`motion_multiplier`]: each wave's monodromy
/// over one step of the cell's turn, turned back, its spectral radius (beside the contacts
/// stuck all period) to the power of the steps.
fn multiplier(
    split: &Split,
    aft: &Aft,
    force_at_zero: &[f64],
    omega: f64,
    settle: bool,
    beside: bool,
) -> Option<(Leading, usize)> {
    let timeline = march(split, aft, force_at_zero, omega, settle)?;
    let stuck = if beside {
        timeline.stuck_all_period()
    } else {
        Vec::new()
    };
    let steps = split.steps(&timeline.events());
    split.largest(|q, wave| {
        let phi = monodromy(wave, &split.cell, &timeline, omega, TAU / steps as f64)?;
        let g = split.unturn(q, wave, phi, &[], steps);
        let rows = wave.stacked(&stuck);
        let mut conserved = DMatrix::zeros(rows.nrows(), 2 * wave.dof);
        conserved.view_mut((0, 0), rows.shape()).copy_from(&rows);
        let mu = split.over_period(q, leading_beside(g, &conserved)?, steps);
        Some((mu, stuck.len()))
    })
}

/// The contacts' switches along one period of the motion, marched on the split's cell (the
/// whole system where it does not split). With `settle`, the modes at τ = 0 read from
/// `force_at_zero` are only a first guess (forces near, not on, their own samples): one
/// period is marched first and the modes it ends with start the timeline.
fn march(
    split: &Split,
    aft: &Aft,
    force_at_zero: &[f64],
    omega: f64,
    settle: bool,
) -> Option<Timeline> {
    let cell = &split.cell;
    if cell.friction.rise_s_m() != 0.0 {
        return None;
    }
    // The odd harmonics 1, 3, 5, … in order (what the march's recurrence takes).
    if (0..aft.count()).any(|k| aft.harmonics()[k] != (2 * k + 1) as f64) {
        return None;
    }
    let march = March::new(cell, aft, &split.coefficients, omega)?;
    // The modes at τ = 0 as the balance solved them.
    let modes: Vec<Mode> = (cell.contacts.iter())
        .zip(split.of_contacts(force_at_zero)?)
        .map(|(ct, g0)| match g0 {
            _ if ct.ft_n <= 0.0 => Mode::Free,
            g0 if g0.abs() < ct.ft_n * (1.0 - 1e-9) => Mode::Stuck,
            g0 => Mode::Slipping(g0.signum()),
        })
        .collect();
    let mut state = Contacts {
        armed: vec![true; modes.len()],
        modes,
    };
    if settle {
        march.period(&mut state)?;
    }
    let timeline = march.period(&mut state)?;
    // Into stick with every contact of the wheel stuck at once, the g copies' saltations no
    // longer add up (each joins the clusters the others close): no one linear map.
    if split.count() > 1 && timeline.closes_the_wheel() {
        return None;
    }
    Some(timeline)
}

/// The contacts' modes along the march, and which may switch (see [`March::period`]).
struct Contacts {
    modes: Vec<Mode>,
    armed: Vec<bool>,
}

/// One period's switches: the modes at τ = 0 and each switch in order.
struct Timeline {
    start: Vec<Mode>,
    switches: Vec<Switch>,
}

/// A contact's switch at phase τ from one mode to another; `normal` = w_c·a⁻, the relative
/// acceleration [m/s²] just before it (where u̇ reaches 0: into stick or a reversal).
struct Switch {
    tau: f64,
    contact: usize,
    before: Mode,
    after: Mode,
    normal: f64,
}

impl Timeline {
    /// Each switch's instant, contact and modes, for [`Split::steps`].
    fn events(&self) -> Vec<(f64, usize, (Mode, Mode))> {
        (self.switches.iter())
            .map(|s| (s.tau, s.contact, (s.before, s.after)))
            .collect()
    }

    /// The contacts stuck at τ = 0 that never switch.
    fn stuck_all_period(&self) -> Vec<usize> {
        (0..self.start.len())
            .filter(|&c| {
                self.start[c] == Mode::Stuck && !self.switches.iter().any(|s| s.contact == c)
            })
            .collect()
    }

    /// Whether a switch into stick leaves every contact that has friction stuck.
    fn closes_the_wheel(&self) -> bool {
        let mut modes = self.start.clone();
        self.switches.iter().any(|s| {
            modes[s.contact] = s.after;
            s.after == Mode::Stuck
                && s.before != Mode::Stuck
                && modes.iter().all(|m| matches!(m, Mode::Stuck | Mode::Free))
                && modes.contains(&Mode::Stuck)
        })
    }
}

impl March<'_> {
    /// One period's march from τ = 0 with the contacts' modes in `state` (left as they are
    /// at τ = 2π): its switches.
    fn period(&self, state: &mut Contacts) -> Option<Timeline> {
        let (system, n) = (self.system, self.n());
        let Contacts { modes, armed } = state;
        let start = modes.clone();
        let samples = self.velocity.len() / n.max(1);
        let step = TAU / samples as f64;
        let mut k = self.constraint(modes)?;
        let mut tau = 0.0;
        let mut found = Vec::new();
        let max_switches = MAX_SWITCHES_PER_CONTACT * system.contacts.len().max(1);
        // A contact switches only after its margin was positive on a sample since its last
        // switch: the solution's own u̇ is zero in stick only on the samples, so a contact
        // just out of stick may start with the wrong sign for a moment.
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
            if found.len() >= max_switches {
                return None;
            }
            tau = at;
            let before = modes[c];
            let (_, linear) = self.at(at);
            let after = match before {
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
            modes[c] = after;
            armed[c] = false;
            let k_after = self.constraint(modes)?;
            let mut normal = 0.0;
            if before != Mode::Stuck {
                // Into stick or a reversal: the acceleration jumps. Into stick the jump is the
                // constraint's, of the order of w_c·a⁻ itself; at a reversal it is the slip
                // force's 2Ft/m whatever w_c·a⁻, so a grazing one is refused sooner.
                let a_before = self.acceleration(&k, &linear);
                let a_after = self.acceleration(&k_after, &linear);
                normal = self.w(c).dot(&a_before);
                let least = if after != Mode::Stuck { GRAZING } else { 1e-9 };
                if normal.abs() <= least * a_before.amax().max(a_after.amax()) {
                    return None;
                }
            }
            found.push(Switch {
                tau: at,
                contact: c,
                before,
                after,
                normal,
            });
            k = k_after;
        }
        Some(Timeline {
            start,
            switches: found,
        })
    }
}

/// The linearised motion of one wave under one set of stuck contacts: the projection P of
/// the velocities onto the constraint R_S·δẏ = 0 and P·M⁻¹.
struct Stuck {
    projection: DMatrix<f64>,
    compliance: DMatrix<f64>,
}

impl Stuck {
    /// The stuck set of `modes` on `wave`; `None` for a constraint that is not finite.
    fn of(wave: &Wave, modes: &[Mode]) -> Option<Self> {
        let n = wave.dof;
        let stuck: Vec<usize> = (0..modes.len())
            .filter(|&c| modes[c] == Mode::Stuck)
            .collect();
        if stuck.is_empty() {
            return Some(Stuck {
                projection: DMatrix::identity(n, n),
                compliance: wave.inv_mass.clone(),
            });
        }
        let c = wave.stacked(&stuck);
        let cm = &c * &wave.inv_mass;
        // A closed ring of stuck contacts has one constraint too many (in the wave q = 0):
        // inverted on its range.
        let inverse = symmetric_pseudo_inverse(&cm * c.transpose())?;
        let projection = DMatrix::identity(n, n) - cm.transpose() * inverse * c;
        let compliance = &projection * &wave.inv_mass;
        Some(Stuck {
            projection,
            compliance,
        })
    }

    /// e^{A·dt} of the linearised motion over `dt` [s].
    fn propagator(&self, wave: &Wave, dt: f64, omega: f64) -> DMatrix<f64> {
        let n = wave.dof;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n))
            .copy_from(&(-(&self.compliance * &wave.stiffness)));
        a.view_mut((n, n), (n, n))
            .copy_from(&(-(&self.compliance * &wave.damping)));
        expm::exp_mechanical(&(a * dt), n, omega)
    }
}

/// The monodromy Φ over (δy, δẏ) of `wave` along `timeline` (marched on `cell`) at Ω, from
/// τ = 0 to `horizon` (the period, or the step of the cell's turn [`Split::steps`]):
/// Φ = Π S_i·exp(A_i·Δt_i). A perturbation that moves a stuck contact's bodies apart is
/// stopped at once: it slips for a time and a distance that vanish with it, its bodies'
/// momentum shared (the velocities projected onto the constraint). The saltations act on the
/// velocities: into stick of contact c the plastic projection δẏ ↦ (I − U·(R_c·U)⁺·R_c)·δẏ
/// with U = P·M⁻¹·R_cᵀ (the acceleration's jump a⁺ − a⁻ = −u·(w·a⁻)/(w·u) over w·a⁻); at a
/// reversal the slip force's jump 2·s·Ft·P·M⁻¹·R_cᵀ over w·a⁻; out of stick none (the force
/// is continuous).
fn monodromy(
    wave: &Wave,
    cell: &System,
    timeline: &Timeline,
    omega: f64,
    horizon: f64,
) -> Option<DMatrix<f64>> {
    let n = wave.dof;
    let mut modes = timeline.start.clone();
    let mut k = Stuck::of(wave, &modes)?;
    let mut phi = DMatrix::<f64>::identity(2 * n, 2 * n);
    phi.view_mut((n, n), (n, n)).copy_from(&k.projection);
    let mut since = 0.0;
    for s in timeline.switches.iter().take_while(|s| s.tau < horizon) {
        phi = k.propagator(wave, (s.tau - since) / omega, omega) * phi;
        since = s.tau;
        let r = &wave.rows[s.contact];
        let jump = match (s.before, s.after) {
            (Mode::Slipping(_), Mode::Stuck) => {
                let u = &k.compliance * r.transpose();
                let g = symmetric_pseudo_inverse(r * &u)?;
                Some(-(u * g))
            }
            (Mode::Slipping(sign), Mode::Slipping(_)) => {
                let ft = cell.contacts[s.contact].ft_n;
                Some(&k.compliance * r.transpose() * (2.0 * sign * ft / s.normal))
            }
            _ => None,
        };
        if let Some(jump) = jump {
            // δẏ ↦ δẏ + jump·R_c·δẏ.
            let velocities = phi.rows(n, n).into_owned();
            let kick = jump * (r * &velocities);
            phi.rows_mut(n, n).copy_from(&(velocities + kick));
        }
        modes[s.contact] = s.after;
        k = Stuck::of(wave, &modes)?;
    }
    Some(k.propagator(wave, (horizon - since) / omega, omega) * phi)
}
