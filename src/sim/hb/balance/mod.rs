//! The harmonic balance of a [`System`] over its sectors: the couple (one sector), a chain and
//! the wheel (N sectors; a tuned wheel also as one sector with a twisted seam, the cyclic
//! reduction that gives the whole wheel at the cost of one sector).
//!
//! Unknowns: the cosine and sine coefficients of every solved body's displacement at the odd
//! harmonics h = 1, 3, …, H, y(τ) = Σ_h a_h cos hτ + b_h sin hτ with τ = Ωt, and under the
//! stick laws every contact's force harmonics Λ. Only odd harmonics: the forcing is at 1× and
//! every friction law is odd, so a periodic response keeps the half-wave symmetry
//! y(τ + π) = −y(τ) (the monodromy of [`super::stability`] integrates the full dynamics and
//! sees a loss of it). R = S(Ω) X − F + Σ W_cᵀ G_c: S holds K − h²Ω²M and ±hΩD per harmonic,
//! F the forcing at h = 1, and G_c the harmonics of the force g_c(τ) of contact or coupling c
//! (+G on body a, −G on body b, as in the equations of motion).
//!
//! Sectors ([`crate::model::system::Sectors`]): each contact and coupling of sector s joins
//! bodies of sector s or s + 1. Under the cyclic reduction of a tuned wheel of N sectors with
//! engine order eo, sector s + 1 moves as sector s delayed by σ = 2π·eo/N,
//! y_{s+1}(τ) = y_s(τ − σ), so harmonic h of the sector after the last solved one is that of
//! sector 0 rotated by e^{−ih·S·σ} (the identity for S = N, a whole number of turns). Every
//! relative displacement U = R_a·Y_a − R_b·Y_b (R a rotation where an end lies across that
//! seam) carries a force G(U) that acts as R_aᴴ·G on one end and −R_bᴴ·G on the other.
//!
//! Friction per contact, by alternating frequency–time on the samples of one period
//! ([`super::aft`]):
//! - smooth laws: g = Ft·s(u̇);
//! - true stick (coulomb, modified with vr = 0, sign solved as coulomb): the mixed dynamic
//!   Lagrangian. Each contact's force harmonics Λ are unknowns, with the equations
//!   Λ − AFT[P(λ(τ) + ε·u̇(τ))] = 0, P the projection onto the slip force. Where the
//!   prediction fits, the contact is stuck and the converged u̇ is 0 there; elsewhere it slips
//!   at the slip force. No regularisation, no penalty stiffness. The AFT here integrates
//!   between the switches, located off the samples ([`super::projection`]).
//! - Jenkins (a spring kt in series with a slider Ft): the hysteresis marched over one period
//!   from the largest relative displacement, where the slider is known to slip forward.
//! - the 2-D contact (Jenkins along a plane inclined at α, slip limit μN with the normal load
//!   following the motion, open at N = 0; [`super::contact2d`]): its march breaks the
//!   half-wave symmetry, so this law alone takes every harmonic 1, 2, …, H and the mean
//!   ([`Aft::with_every_harmonic`]).
//!
//! Unknowns sector by sector (a wheel's in the order 0, S−1, 1, S−2, … so that its
//! neighbours are at most two blocks apart, an open structure's in order): the Jacobian is
//! banded and [`super::band`] factors it in O(S·block³) (N = 120 costs 120 sectors, not 120³).

use nalgebra::{DMatrix, DVector};

mod gap_force;
mod solution;
mod starts;

use super::aft::Aft;
use super::block::{Block, apply, complex, mul, transpose};
use super::jacobian::Jacobian;
use super::leaves::LeafBand;
use crate::model::excitation::cos_sin_turns;
use crate::model::friction::{Friction, Law, Normal};
use crate::model::params::ParamError;
use crate::model::system::{Seam, System};

/// Added to the diagonal of the stick laws' force rows in the Jacobian (not the residual):
/// small beside their unit scale, large beside round-off (see [`Balance::lagrangian`]).
const FORCE_PIVOT: f64 = 1e-9;

/// How the contacts' friction is solved.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Smooth,
    Stick,
    Jenkins(f64),
    Contact2d(f64, Normal),
}

/// One end of a contact or coupling: a solved body, and whether it lies across the seam (its
/// harmonics then rotated by the seam's delay).
#[derive(Debug, Clone, Copy)]
struct End {
    body: usize,
    seam: bool,
}

/// A solved contact, and the position of its force unknowns in X (stick laws only).
#[derive(Debug, Clone, Copy)]
struct Gap {
    /// The system's contact (its sector-0 counterpart under the cyclic reduction).
    contact: usize,
    a: End,
    b: End,
    ft: f64,
    lambda: Option<usize>,
}

/// A solved coupling: a linear spring and damper between two ends.
#[derive(Debug, Clone, Copy)]
struct Spring {
    a: End,
    b: End,
    stiffness_n_m: f64,
    damping_ns_m: f64,
}

/// A solved body: where its coefficients start in X, and its linear data.
#[derive(Debug, Clone, Copy)]
struct Solved {
    at: usize,
    mass: f64,
    stiffness: f64,
    damping: f64,
    /// Forcing at h = 1: (cosine, sine) amplitude [N].
    force: [f64; 2],
}

/// The rank of each of `count` items among its sector's `members`.
fn rank_in_sector(members: &[Vec<usize>], count: usize) -> Vec<usize> {
    let mut rank = vec![0; count];
    for sector in members {
        for (r, &i) in sector.iter().enumerate() {
            rank[i] = r;
        }
    }
    rank
}

/// The harmonic balance of a system over S of its N sectors.
#[derive(Debug, Clone)]
pub struct Balance {
    /// The sample tables (shared by balances of one wheel at other parameter values).
    aft: std::sync::Arc<Aft>,
    /// The whole system (for the linear guesses and the synthesis of every body).
    system: System,
    /// Sectors of the system (N) and solved (S: N, or 1 under the cyclic reduction).
    total_sectors: usize,
    sectors: usize,
    bodies: Vec<Solved>,
    gaps: Vec<Gap>,
    springs: Vec<Spring>,
    kind: Kind,
    friction: Friction,
    epsilon: f64,
    /// Per harmonic: the identity, and the rotation e^{−ih·S·σ} of an end across the seam.
    identity: Vec<Block>,
    seam: Vec<Block>,
    /// Length of X, of its banded core (the leaves follow) and the core's band half-width.
    unknowns: usize,
    core: usize,
    bandwidth: usize,
    /// Per leaf ([`System::leaf_hosts`]: a matrix blade's modal body), in X's order after the
    /// core: its host's first unknown.
    hosts: Vec<usize>,
    /// Per system body, its natural frequency with its host held where it is a leaf [rad/s].
    leaf_frequencies: Vec<Option<f64>>,
    /// Per system body: the solved body it is, or is a delayed copy of, and that delay in
    /// turns (0 where every sector is solved).
    expansion: Vec<(usize, f64)>,
    /// Per system body and contact: its counterpart in sector 0 (itself where every sector is
    /// solved).
    counterpart_body: Vec<usize>,
    counterpart_contact: Vec<usize>,
    /// Per system contact: the delay of its sector behind sector 0 in turns under the cyclic
    /// reduction (0 where every sector is solved).
    contact_delay_turns: Vec<f64>,
    /// [`Balance::march_aft`], made when first asked for.
    march_aft: std::sync::OnceLock<Aft>,
}

/// Residual, Jacobian and the contact forces on the samples.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// R(X, Ω).
    pub residual: DVector<f64>,
    /// ∂R/∂(X, Ω).
    pub jacobian: Jacobian,
    /// Each solved contact's friction force on every sample, sector by sector [N].
    pub force_n: Vec<Vec<f64>>,
}

impl Balance {
    /// The balance of `system` with odd harmonics up to `harmonics` and `samples` per period
    /// (every harmonic up to `harmonics` and the mean under the 2-D law), over all its sectors
    /// (`cyclic = false`) or, for a tuned wheel, over one sector with the twisted seam
    /// (`cyclic = true`).
    pub fn new(
        system: &System,
        harmonics: usize,
        samples: usize,
        cyclic: bool,
    ) -> Result<Self, ParamError> {
        let aft = if system.friction.law() == Law::Contact2d {
            Aft::with_every_harmonic(harmonics, samples)?
        } else {
            Aft::new(harmonics, samples)?
        };
        Self::with_tables(system, std::sync::Arc::new(aft), cyclic)
    }

    /// [`Balance::new`] on sample tables made already (another balance's, [`Balance::tables`]).
    pub fn with_tables(
        system: &System,
        aft: std::sync::Arc<Aft>,
        cyclic: bool,
    ) -> Result<Self, ParamError> {
        let sec = &system.sectors;
        let n = sec.count.max(1);
        let engine_order = match sec.seam {
            Seam::Cyclic { engine_order } => Some(engine_order),
            Seam::Open => None,
        };
        if cyclic && !system.is_cyclic_symmetric() {
            return Err(ParamError::BadValue {
                key: "mistuning".into(),
                value: "a mistuned wheel".into(),
                allowed: "0 (the cyclic reduction needs a tuned ring; the full ring solves any)"
                    .into(),
            });
        }
        let mut system = system.clone();
        if system.friction.law() == Law::Sign {
            // The plain sign law is solved as Coulomb with true stick: its chatter is an
            // artifact of fixed-step integration that a periodic solution does not have. The
            // monodromy then integrates true stick too (under the sign law it would chatter).
            let f = system.friction;
            system.friction = Friction::new(Law::Coulomb, f.vr_m_s(), f.rise_s_m());
        }
        let friction = system.friction;
        let kind = match (friction.tangential_stiffness(), friction.contact2d()) {
            (Some(kt), _) => Kind::Jenkins(kt),
            (None, Some((kt, normal))) => Kind::Contact2d(kt, normal),
            (None, None) if friction.jumps_at_zero() => Kind::Stick,
            (None, None) => Kind::Smooth,
        };
        if matches!(kind, Kind::Contact2d(..)) == aft.is_odd() {
            return Err(ParamError::BadValue {
                key: "harmonics".into(),
                value: if aft.is_odd() {
                    "odd only"
                } else {
                    "every harmonic"
                }
                .into(),
                allowed:
                    "every harmonic and the mean for the contact2d law, odd ones for the others"
                        .into(),
            });
        }
        let sectors = if cyclic { 1 } else { n };
        // Where each sector's block goes: a wheel's interleaved, an open structure's in order.
        let position: Vec<usize> = (0..sectors)
            .map(|s| match engine_order {
                None => s,
                Some(_) if 2 * s < sectors => 2 * s,
                Some(_) => 2 * (sectors - 1 - s) + 1,
            })
            .collect();
        let mut by_position = vec![0; sectors];
        for (s, &q) in position.iter().enumerate() {
            by_position[q] = s;
        }
        let nk = aft.count();
        // The rank of each body among its sector's bodies, and each sector's bodies.
        let members = sec.members(&sec.of_body);
        let local = rank_in_sector(&members, system.bodies.len());
        let active: Vec<Vec<usize>> = (0..sectors)
            .map(|s| {
                (0..system.contacts.len())
                    .filter(|&c| {
                        sec.of_contact[c] == s
                            && (system.contacts[c].ft_n > 0.0
                                || matches!(kind, Kind::Contact2d(..)))
                    })
                    .collect()
            })
            .collect();
        // Blocks in position order: the sector's bodies but its leaves, then its contacts'
        // forces; the leaves after them all, each beside its host in the Jacobian's structure.
        let host_of = system.leaf_hosts();
        let mut body_at = vec![vec![0; 0]; sectors];
        let mut lambda_at = vec![vec![0; 0]; sectors];
        let mut at = 0;
        for &s in &by_position {
            for &b in &members[s] {
                body_at[s].push(at);
                if host_of[b].is_none() {
                    at += 2 * nk;
                }
            }
            if kind == Kind::Stick {
                for _ in &active[s] {
                    lambda_at[s].push(at);
                    at += 2 * nk;
                }
            }
        }
        let core = at;
        let mut hosts = Vec::new();
        for s in 0..sectors {
            for (l, &b) in members[s].iter().enumerate() {
                if let Some(host) = host_of[b] {
                    body_at[s][l] = at;
                    hosts.push(body_at[s][local[host]]);
                    at += 2 * nk;
                }
            }
        }
        let unknowns = at;
        let mut bodies = Vec::new();
        let mut solved_index = vec![vec![0; 0]; sectors];
        for s in 0..sectors {
            for (l, &b) in members[s].iter().enumerate() {
                let body = &system.bodies[b];
                let mut force = [0.0; 2];
                for f in system.forcing.iter().filter(|f| f.body == b) {
                    let (c, si) = f.cos_sin_delay();
                    force[0] += f.amplitude_n * c;
                    force[1] += f.amplitude_n * si;
                }
                solved_index[s].push(bodies.len());
                bodies.push(Solved {
                    at: body_at[s][l],
                    mass: body.mass_kg,
                    stiffness: body.stiffness_n_m,
                    damping: body.damping_ns_m,
                    force,
                });
            }
        }
        // An end of a term of sector s: body `b` of sector s or of the next sector.
        let end = |s: usize, b: usize| -> End {
            let sb = sec.of_body[b];
            if sb == s {
                End {
                    body: solved_index[s][local[b]],
                    seam: false,
                }
            } else {
                debug_assert_eq!(sb, (s + 1) % n, "a term reaches past the next sector");
                let next = s + 1;
                if next < sectors {
                    End {
                        body: solved_index[next][local[b]],
                        seam: false,
                    }
                } else {
                    End {
                        body: solved_index[0][local[b]],
                        seam: true,
                    }
                }
            }
        };
        let mut gaps = Vec::new();
        for s in 0..sectors {
            for (q, &c) in active[s].iter().enumerate() {
                let contact = &system.contacts[c];
                gaps.push(Gap {
                    contact: c,
                    a: end(s, contact.a),
                    b: end(s, contact.b),
                    ft: contact.ft_n,
                    lambda: lambda_at[s].get(q).copied(),
                });
            }
        }
        let mut springs = Vec::new();
        for s in 0..sectors {
            for (c, coupling) in system.couplings.iter().enumerate() {
                let linear = coupling.stiffness_n_m != 0.0 || coupling.damping_ns_m != 0.0;
                if sec.of_coupling[c] == s && linear {
                    springs.push(Spring {
                        a: end(s, coupling.a),
                        b: end(s, coupling.b),
                        stiffness_n_m: coupling.stiffness_n_m,
                        damping_ns_m: coupling.damping_ns_m,
                    });
                }
            }
        }
        let eo = engine_order.unwrap_or(0) % n as u64;
        // The delay of one sector behind the one before, eo/N in turns.
        let sector_turns = eo as f64 / n as f64;
        let expansion = (0..system.bodies.len())
            .map(|b| {
                let s = sec.of_body[b];
                if cyclic {
                    (solved_index[0][local[b]], (s as f64 * sector_turns).fract())
                } else {
                    (solved_index[s][local[b]], 0.0)
                }
            })
            .collect();
        let counterpart_body = (0..system.bodies.len())
            .map(|b| members[0][local[b]])
            .collect();
        // (Only read under the cyclic reduction, where every sector has sector 0's contacts.)
        let contact_members = sec.members(&sec.of_contact);
        let counterpart_contact = rank_in_sector(&contact_members, system.contacts.len())
            .iter()
            .enumerate()
            .map(|(c, &rank)| contact_members[0].get(rank).copied().unwrap_or(c))
            .collect();
        let contact_delay_turns = (0..system.contacts.len())
            .map(|c| {
                if cyclic {
                    (sec.of_contact[c] as f64 * sector_turns).fract()
                } else {
                    0.0
                }
            })
            .collect();
        // The seam's delay S·σ in turns, reduced in whole numbers (0 for every sector solved).
        let seam_turns = (eo * sectors as u64 % n as u64) as f64 / n as f64;
        let identity = vec![complex(1.0, 0.0); nk];
        let seam = aft
            .harmonics()
            .iter()
            .map(|&h| {
                let (c, si) = cos_sin_turns((h * seam_turns).fract());
                complex(c, -si)
            })
            .collect();
        // ε of the order of a body's m·ω0: the converged solution does not depend on it.
        let epsilon = bodies
            .iter()
            .map(|b| (b.mass * b.stiffness).sqrt())
            .fold(0.0, f64::max)
            .max(1e-9);
        let mut balance = Balance {
            aft,
            total_sectors: n,
            sectors,
            bodies,
            gaps,
            springs,
            kind,
            friction,
            epsilon,
            identity,
            seam,
            unknowns,
            core,
            bandwidth: 0,
            hosts,
            leaf_frequencies: system.leaf_frequencies(),
            expansion,
            counterpart_body,
            counterpart_contact,
            contact_delay_turns,
            march_aft: std::sync::OnceLock::new(),
            system,
        };
        balance.bandwidth = balance.reach();
        Ok(balance)
    }

    /// The residual's rounding floor [N] at displacements of `x_ref` [m]: a body's equation
    /// sums stiffness terms of up to k_max·x_ref that cancel (a matrix blade's contact body
    /// carries its modes' strain in springs that nearly balance its own ground stiffness), so
    /// below about 2⁸·ε·k_max·x_ref no Newton step can reduce it (k_max the largest row sum
    /// of |K|, or a contact's tangential stiffness).
    pub fn rounding_floor(&self, x_ref: f64) -> f64 {
        let k_max = (self.system.stiffness_rows(false).iter())
            .map(|row| row.iter().map(|(_, k)| k.abs()).sum::<f64>())
            .fold(
                self.system.friction.tangential_stiffness().unwrap_or(0.0),
                f64::max,
            );
        256.0 * f64::EPSILON * k_max * x_ref
    }

    /// The band half-width: the largest distance between two unknowns one term joins.
    fn reach(&self) -> usize {
        let span = 2 * self.nk();
        let mut w = span - 1;
        let mut widen = |starts: &[usize]| {
            let lo = starts.iter().min().copied().unwrap_or(0);
            let hi = starts.iter().max().copied().unwrap_or(0);
            w = w.max(hi + span - 1 - lo);
        };
        for g in &self.gaps {
            let mut starts = vec![self.bodies[g.a.body].at, self.bodies[g.b.body].at];
            starts.extend(g.lambda);
            widen(&starts);
        }
        for k in &self.springs {
            let ends = [self.bodies[k.a.body].at, self.bodies[k.b.body].at];
            // A leaf's coupling lies in its own blocks, not in the band.
            if ends.iter().all(|&at| at < self.core) {
                widen(&ends);
            }
        }
        w.min(self.core.max(1) - 1)
    }

    /// The balance of `system` (built from `p`) with `settings`' harmonics and samples: a
    /// tuned wheel by its cyclic reduction (one sector), unless `p` asks for the full ring.
    pub fn of(
        p: &crate::model::params::Params,
        system: &System,
        settings: super::HbSettings,
    ) -> Result<Self, ParamError> {
        let cyclic = system.is_cyclic_symmetric() && !p.full_ring_hb;
        Self::new(system, settings.harmonics, settings.samples, cyclic)
    }

    /// [`Balance::of`] with the sample tables of `like` (a balance of the same harmonics and
    /// samples): the same wheel at another parameter value without making the tables again.
    pub fn of_like(
        p: &crate::model::params::Params,
        system: &System,
        like: &Balance,
    ) -> Result<Self, ParamError> {
        let cyclic = system.is_cyclic_symmetric() && !p.full_ring_hb;
        Self::with_tables(system, like.aft.clone(), cyclic)
    }

    /// The same balance without its forcing (the free motion of a nonlinear mode).
    pub fn without_forcing(mut self) -> Self {
        self.bodies.iter_mut().for_each(|b| b.force = [0.0; 2]);
        self
    }

    /// Length of X (without Ω).
    pub fn unknowns(&self) -> usize {
        self.unknowns
    }

    /// Number of sectors solved: 1 for the cyclic reduction, N otherwise.
    pub fn sectors(&self) -> usize {
        self.sectors
    }

    /// The whole system.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// Per system body, its natural frequency with its host held where it is a leaf
    /// ([`System::leaf_frequencies`]) [rad/s].
    pub fn leaf_frequencies(&self) -> &[Option<f64>] {
        &self.leaf_frequencies
    }

    /// Whether contacts are solved with true stick.
    pub fn has_stick(&self) -> bool {
        self.kind == Kind::Stick
    }

    /// Whether the contacts follow the 2-D law (normal load, contact angle, lift-off).
    pub fn is_contact2d(&self) -> bool {
        matches!(self.kind, Kind::Contact2d(..))
    }

    /// Whether the contacts follow the Jenkins law.
    pub fn is_jenkins(&self) -> bool {
        matches!(self.kind, Kind::Jenkins(_))
    }

    /// The sample tables.
    pub fn aft(&self) -> &Aft {
        &self.aft
    }

    /// The balance's harmonics on the finer grid the rigid-stick march looks for switches on
    /// ([`super::rigid::MARCH_SAMPLES`] per period, or the balance's own if more), made once.
    pub fn march_aft(&self) -> &Aft {
        self.march_aft.get_or_init(|| {
            Aft::new(
                2 * self.aft.count() - 1,
                super::rigid::MARCH_SAMPLES.max(self.aft.samples()),
            )
            .expect("the balance's harmonics on more samples")
        })
    }

    fn nk(&self) -> usize {
        self.aft.count()
    }

    /// Index of (a_h, b_h) of an end at harmonic k in X.
    #[inline]
    fn index(&self, e: End, k: usize, cs: usize) -> usize {
        self.bodies[e.body].at + 2 * k + cs
    }

    /// Each solved body's first unknown in X (its a_1; b_1 follows, then the higher
    /// harmonics) and its mass [kg], in solved order.
    pub fn solved_bodies(&self) -> Vec<(usize, f64)> {
        self.bodies.iter().map(|b| (b.at, b.mass)).collect()
    }

    /// Each solved body's first-harmonic forcing (cosine, sine amplitude) [N], in solved order.
    pub fn solved_forces(&self) -> Vec<[f64; 2]> {
        self.bodies.iter().map(|b| b.force).collect()
    }

    /// The solved body that system body `body` is (or, under the cyclic reduction, is a delayed
    /// copy of).
    pub fn solved_of(&self, body: usize) -> usize {
        self.expansion[body].0
    }

    /// Whether X index `i` is a force (Λ) rather than a displacement.
    pub fn is_force(&self, i: usize) -> bool {
        let span = 2 * self.nk();
        !self.bodies.iter().any(|b| (b.at..b.at + span).contains(&i))
    }

    /// An end's rotation per harmonic (the seam's delay, or none).
    fn rotation(&self, e: End) -> &[Block] {
        if e.seam { &self.seam } else { &self.identity }
    }

    /// The relative displacement U = R_a·Y_a − R_b·Y_b across two ends, per harmonic.
    fn gap_displacement(&self, x: &[f64], a: End, b: End) -> Vec<f64> {
        let nk = self.nk();
        let (ra, rb) = (self.rotation(a), self.rotation(b));
        let mut u = vec![0.0; 2 * nk];
        for k in 0..nk {
            let ya = [x[self.index(a, k, 0)], x[self.index(a, k, 1)]];
            let yb = [x[self.index(b, k, 0)], x[self.index(b, k, 1)]];
            let (pa, pb) = (apply(&ra[k], ya), apply(&rb[k], yb));
            u[2 * k] = pa[0] - pb[0];
            u[2 * k + 1] = pa[1] - pb[1];
        }
        u
    }

    /// Residual and Jacobian at X, Ω.
    pub fn evaluate(&self, x: &[f64], omega: f64) -> Evaluation {
        self.evaluate_with(x, omega, None)
    }

    /// [`Balance::evaluate`], or with every contact's friction replaced by a linear spring
    /// `spring` [N/m] (force unknowns then equal to the spring's force).
    fn evaluate_with(&self, x: &[f64], omega: f64, spring: Option<f64>) -> Evaluation {
        let m = self.unknowns();
        let nk = self.nk();
        let w = self.bandwidth;
        let mut r = DVector::zeros(m);
        let mut jac = LeafBand::zeros(self.core, w, 2 * nk, &self.hosts);
        let mut d_omega = DVector::zeros(m);
        let h = self.aft.harmonics().to_vec();
        // Linear part: each body to ground, and its forcing.
        for body in &self.bodies {
            let (mk, kk, dk) = (body.mass, body.stiffness, body.damping);
            // Per harmonic the dynamic stiffness k − (hΩ)²m + i·hΩ·d.
            let blocks: Vec<Block> = (h.iter())
                .map(|&h| complex(kk - h * h * omega * omega * mk, h * omega * dk))
                .collect();
            for (k, block) in blocks.iter().enumerate() {
                let (ia, ib) = (body.at + 2 * k, body.at + 2 * k + 1);
                let (a, b) = (x[ia], x[ib]);
                let [ra, rb] = apply(block, [a, b]);
                r[ia] += ra;
                r[ib] += rb;
                d_omega[ia] += -2.0 * h[k] * h[k] * omega * mk * a + h[k] * dk * b;
                d_omega[ib] += -2.0 * h[k] * h[k] * omega * mk * b - h[k] * dk * a;
                if k == 0 && body.force != [0.0; 2] {
                    r[ia] -= body.force[0];
                    r[ib] -= body.force[1];
                }
            }
            jac.add_harmonics(body.at, body.at, blocks);
        }
        // The couplings (disk springs kc; a matrix blade's springs and dampers): a linear
        // force k·U + d·U̇ between their ends, harmonic k of U̇ being hω(b cos − a sin).
        for c in &self.springs {
            let (kc, dc) = (c.stiffness_n_m, c.damping_ns_m);
            let u = self.gap_displacement(x, c.a, c.b);
            // Per harmonic the complex stiffness kc + i·hω·dc: harmonics do not mix.
            let blocks: Vec<Block> = h.iter().map(|&h| complex(kc, h * omega * dc)).collect();
            let mut gh = vec![0.0; 2 * nk];
            for k in 0..nk {
                let g = apply(&blocks[k], [u[2 * k], u[2 * k + 1]]);
                gh[2 * k] = g[0];
                gh[2 * k + 1] = g[1];
            }
            if dc != 0.0 {
                let mut dgw = vec![0.0; 2 * nk];
                for k in 0..nk {
                    dgw[2 * k] = h[k] * dc * u[2 * k + 1];
                    dgw[2 * k + 1] = -h[k] * dc * u[2 * k];
                }
                self.scatter_ends(&mut d_omega, c.a, c.b, &dgw);
            }
            self.scatter_ends(&mut r, c.a, c.b, &gh);
            self.scatter_harmonicwise(&mut jac, c.a, c.b, &blocks);
        }
        // Friction, contact by contact.
        let mut forces = Vec::new();
        for g in &self.gaps {
            let u = self.gap_displacement(x, g.a, g.b);
            if let Some(k) = spring {
                self.spring_gap(g, k, &u, x, &mut r, &mut jac);
                continue;
            }
            let f = match (self.kind, g.lambda) {
                (Kind::Smooth, _) => {
                    let c = self.smooth(&u, omega, g.ft);
                    self.scatter(&mut r, &mut jac, g.a, g.b, &c.gh, &c.dg);
                    self.scatter_ends(&mut d_omega, g.a, g.b, &c.dg_domega);
                    c.g
                }
                (Kind::Jenkins(kt), _) => {
                    let c = self.jenkins(&u, g.ft, kt);
                    self.scatter(&mut r, &mut jac, g.a, g.b, &c.gh, &c.dg);
                    c.g
                }
                (Kind::Contact2d(kt, n), _) => {
                    let (march, gh, dg) = super::contact2d::force(&self.aft, &u, g.ft, kt, &n);
                    self.scatter(&mut r, &mut jac, g.a, g.b, &gh, &dg);
                    march.g
                }
                (Kind::Stick, Some(slot)) => {
                    self.lagrangian(x, omega, g, slot, &u, &mut r, &mut jac, &mut d_omega)
                }
                (Kind::Stick, None) => unreachable!("stick contacts carry force unknowns"),
            };
            forces.push(f);
        }
        Evaluation {
            residual: r,
            jacobian: Jacobian {
                x: jac,
                omega: d_omega,
            },
            force_n: forces,
        }
    }

    /// Adds a gap force G(U) (harmonics `gh`, derivative `dg` by U) into the residual and the
    /// Jacobian: R_aᴴ·G on end a, −R_bᴴ·G on end b, with dU = R_a·dY_a − R_b·dY_b.
    fn scatter(
        &self,
        r: &mut DVector<f64>,
        jac: &mut LeafBand,
        a: End,
        b: End,
        gh: &[f64],
        dg: &DMatrix<f64>,
    ) {
        let nk = self.nk();
        self.scatter_ends(r, a, b, gh);
        let rows = [(a, self.rotation(a), 1.0), (b, self.rotation(b), -1.0)];
        for (er, rot_r, sign_r) in &rows {
            for (ec, rot_c, sign_c) in &rows {
                for k in 0..nk {
                    let rt = transpose(&rot_r[k]);
                    for l in 0..nk {
                        let d = [
                            [dg[(2 * k, 2 * l)], dg[(2 * k, 2 * l + 1)]],
                            [dg[(2 * k + 1, 2 * l)], dg[(2 * k + 1, 2 * l + 1)]],
                        ];
                        // (A law whose harmonics do not mix has zero blocks off k = l.)
                        if d == [[0.0; 2]; 2] {
                            continue;
                        }
                        let b = mul(&mul(&rt, &d), &rot_c[l]);
                        let f = sign_r * sign_c;
                        for i in 0..2 {
                            for j in 0..2 {
                                if b[i][j] != 0.0 {
                                    jac.add(
                                        self.index(*er, k, i),
                                        self.index(*ec, l, j),
                                        f * b[i][j],
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// Adds the Jacobian of a linear force between two ends whose derivative by U is
    /// `blocks`, one 2×2 block per harmonic (a coupling: its harmonics do not mix), as
    /// [`Balance::scatter`] does for any derivative.
    fn scatter_harmonicwise(&self, jac: &mut LeafBand, a: End, b: End, blocks: &[Block]) {
        let rows = [(a, self.rotation(a), 1.0), (b, self.rotation(b), -1.0)];
        for (er, rot_r, sign_r) in &rows {
            for (ec, rot_c, sign_c) in &rows {
                let f = sign_r * sign_c;
                let turned = blocks.iter().enumerate().map(|(k, d)| {
                    mul(&mul(&transpose(&rot_r[k]), d), &rot_c[k]).map(|row| row.map(|v| f * v))
                });
                jac.add_harmonics(self.index(*er, 0, 0), self.index(*ec, 0, 0), turned);
            }
        }
    }

    /// A contact as a linear spring k (see [`Balance::evaluate_with`]).
    fn spring_gap(
        &self,
        g: &Gap,
        k: f64,
        u: &[f64],
        x: &[f64],
        r: &mut DVector<f64>,
        jac: &mut LeafBand,
    ) {
        let nk = self.nk();
        let Some(slot) = g.lambda else {
            let gh: Vec<f64> = u.iter().map(|v| k * v).collect();
            let dg = DMatrix::from_diagonal_element(2 * nk, 2 * nk, k);
            self.scatter(r, jac, g.a, g.b, &gh, &dg);
            return;
        };
        // Force rows Λ − k·U; the force Λ on the ends.
        for (e, sign) in [(g.a, 1.0), (g.b, -1.0)] {
            let rot = self.rotation(e);
            for kk in 0..nk {
                let rt = transpose(&rot[kk]);
                let lam = [x[slot + 2 * kk], x[slot + 2 * kk + 1]];
                let v = apply(&rt, lam);
                for i in 0..2 {
                    let ri = self.index(e, kk, i);
                    r[ri] += sign * v[i];
                    for j in 0..2 {
                        jac.add(ri, slot + 2 * kk + j, sign * rt[i][j]);
                        jac.add(
                            slot + 2 * kk + i,
                            self.index(e, kk, j),
                            -sign * k * rot[kk][i][j],
                        );
                    }
                }
            }
        }
        for kk in 0..nk {
            for cs in 0..2 {
                let i = slot + 2 * kk + cs;
                r[i] += x[i] - k * u[2 * kk + cs];
                jac.add(i, i, 1.0);
            }
        }
    }

    /// Adds a gap quantity's harmonics `gh` into a vector over X: R_aᵀ·G on end a, −R_bᵀ·G on
    /// end b (a force into the residual, its derivative by Ω into the Ω column).
    fn scatter_ends(&self, v: &mut DVector<f64>, a: End, b: End, gh: &[f64]) {
        for (e, sign) in [(a, 1.0), (b, -1.0)] {
            let rot = self.rotation(e);
            for k in 0..self.nk() {
                let g = apply(&transpose(&rot[k]), [gh[2 * k], gh[2 * k + 1]]);
                v[self.index(e, k, 0)] += sign * g[0];
                v[self.index(e, k, 1)] += sign * g[1];
            }
        }
    }
}

#[cfg(test)]
mod tests;
