//! The harmonic balance of a ring of blades with friction in every gap, over S sectors of the
//! wheel: S = N is the full ring (any mistuning), S = 1 the cyclic reduction of a tuned ring
//! (the whole wheel at the cost of one sector).
//!
//! A sector is blade s and what lies in the gap behind it towards blade s + 1: a shroud
//! contact, or a friction element with a contact to each blade, and the disk spring kc. In the
//! travelling-wave steady state under engine order eo, blade s + 1 moves as blade s delayed by
//! the inter-blade phase σ = 2π·eo/N, y_{s+1}(τ) = y_s(τ − σ), so harmonic h of the sector
//! after the last is that of sector 0 rotated by e^{−ih·S·σ} (the identity for S = N, a whole
//! number of turns). Every gap's relative displacement U = R_a·Y_a − R_b·Y_b (R a rotation where
//! an end lies across that seam) carries a force G(U) that acts as R_aᴴ·G on one end and
//! −R_bᴴ·G on the other.
//!
//! Friction per gap, by alternating frequency–time on the samples of one period ([`super::aft`]):
//! - smooth laws: g = Ft·s(u̇);
//! - true stick (coulomb, modified with vr = 0, sign solved as coulomb): the mixed dynamic
//!   Lagrangian. Each contact's force harmonics Λ are unknowns, with the equations
//!   Λ − AFT[P(λ(τ) + ε·u̇(τ))] = 0, P the projection onto the slip force. Where the
//!   prediction fits, the sample is stuck and the converged u̇ is 0 there; elsewhere the contact
//!   slips at the slip force. No regularisation.
//! - Jenkins (a spring kt in series with a slider Ft): the hysteresis marched over one period
//!   from the largest relative displacement, where the slider is known to slip forward.
//!
//! Unknowns sector by sector, sectors in the order 0, S−1, 1, S−2, … so that ring neighbours are
//! at most two blocks apart: the Jacobian is banded and [`super::band`] factors it in
//! O(S·block³) (N = 120 costs 120 sectors, not 120³).

use nalgebra::{DMatrix, DVector};

mod solution;

use super::aft::Aft;
use super::band::BandMatrix;
use super::jenkins;
use crate::model::excitation::cos_sin_turns;
use crate::model::friction::{Friction, Law};
use crate::model::params::{Coupling, Model, ParamError, Params};
use crate::model::system::System;
use crate::model::topology;

/// How the gaps' friction is solved.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Smooth,
    Stick,
    Jenkins(f64),
}

/// One end of a gap contact: a body of this sector (`next = false`) or of the next one.
#[derive(Debug, Clone, Copy)]
struct End {
    body: usize,
    next: bool,
}

/// A contact of a sector, and the position of its force unknowns among the sector's blocks
/// (stick laws only).
#[derive(Debug, Clone, Copy)]
struct Gap {
    a: End,
    b: End,
    ft: f64,
    lambda: Option<usize>,
}

impl Gap {
    /// A shroud gap: this sector's blade against the next sector's, with slip force `ft`.
    fn blade_to_blade(ft: f64) -> Self {
        Gap {
            a: End {
                body: 0,
                next: false,
            },
            b: End {
                body: 0,
                next: true,
            },
            ft,
            lambda: None,
        }
    }
}

/// A 2×2 block acting on (a, b) with Y = a − i·b: multiplication by the complex re + i·im.
type Block = [[f64; 2]; 2];

fn complex(re: f64, im: f64) -> Block {
    [[re, im], [-im, re]]
}

fn apply(m: &Block, v: [f64; 2]) -> [f64; 2] {
    [
        m[0][0] * v[0] + m[0][1] * v[1],
        m[1][0] * v[0] + m[1][1] * v[1],
    ]
}

fn transpose(m: &Block) -> Block {
    [[m[0][0], m[1][0]], [m[0][1], m[1][1]]]
}

fn mul(a: &Block, b: &Block) -> Block {
    let mut c = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

/// The harmonic balance of a ring over S sectors.
#[derive(Debug, Clone)]
pub struct RingBalance {
    aft: Aft,
    /// The ring's full description (for the linear guesses and the synthesis of every blade).
    system: System,
    blades: usize,
    sectors: usize,
    /// Bodies per sector: the blade, and the friction element of an element ring.
    bodies: usize,
    gaps: Vec<Gap>,
    kind: Kind,
    friction: Friction,
    epsilon: f64,
    coupling_n_m: f64,
    /// Mass, stiffness and damping of each body of each sector, [s·bodies + p].
    mass: Vec<f64>,
    stiffness: Vec<f64>,
    damping: Vec<f64>,
    /// Forcing of each sector's blade at h = 1: (cosine, sine) amplitude [N].
    force: Vec<[f64; 2]>,
    /// The seam's delay S·σ in turns (0 for the full ring).
    seam_turns: f64,
    /// Per harmonic: the identity, and the rotation e^{−ih·S·σ} of an end across the seam.
    identity: Vec<Block>,
    seam: Vec<Block>,
    /// Unknowns per sector and the position of each sector's block.
    block: usize,
    position: Vec<usize>,
}

/// Residual, Jacobian (banded by X, and the column by Ω) and the gap forces on the samples.
#[derive(Debug, Clone)]
pub struct RingEvaluation {
    /// R(X, Ω).
    pub residual: DVector<f64>,
    /// ∂R/∂X.
    pub jacobian: BandMatrix,
    /// ∂R/∂Ω.
    pub d_omega: DVector<f64>,
    /// Each gap contact's friction force on every sample, sector-major [N].
    pub force_n: Vec<Vec<f64>>,
}

impl RingBalance {
    /// The balance of the ring `p` over its full circumference (`cyclic = false`, every blade)
    /// or over one sector (`cyclic = true`, a tuned ring only).
    pub fn new(
        p: &Params,
        harmonics: usize,
        samples: usize,
        cyclic: bool,
    ) -> Result<Self, ParamError> {
        let bad = |key: &str, value: String, allowed: &str| ParamError::BadValue {
            key: key.into(),
            value,
            allowed: allowed.into(),
        };
        if p.model != Model::Ring {
            return Err(bad("model", p.model.name().into(), "ring"));
        }
        let aft = Aft::new(harmonics, samples)?;
        let n = p.ring_blades() as usize;
        let deltas = p.blade_deltas();
        let tuned = deltas.iter().all(|&d| d == 0.0);
        if cyclic && !tuned {
            return Err(bad(
                "mistuning",
                p.mistuning.to_string(),
                "0 (the cyclic reduction needs a tuned ring; the full ring solves any)",
            ));
        }
        let mut q = p.clone();
        if q.law == Law::Sign {
            q.law = Law::Coulomb;
        }
        let system = topology::build(&q);
        let friction = system.friction;
        let kind = match friction.tangential_stiffness() {
            Some(kt) => Kind::Jenkins(kt),
            None if friction.jumps_at_zero() => Kind::Stick,
            None => Kind::Smooth,
        };
        let element = p.coupling == Coupling::Element;
        let bodies = if element { 2 } else { 1 };
        let sectors = if cyclic { 1 } else { n };
        let mut gaps = if element {
            vec![
                Gap {
                    a: End {
                        body: 0,
                        next: false,
                    },
                    b: End {
                        body: 1,
                        next: false,
                    },
                    ft: p.ft_n[0],
                    lambda: None,
                },
                Gap {
                    a: End {
                        body: 0,
                        next: true,
                    },
                    b: End {
                        body: 1,
                        next: false,
                    },
                    ft: p.ft_n[1],
                    lambda: None,
                },
            ]
        } else {
            vec![Gap::blade_to_blade(p.ft_n[0])]
        };
        gaps.retain(|g| g.ft > 0.0);
        let mut lambdas = 0;
        if kind == Kind::Stick {
            for g in &mut gaps {
                g.lambda = Some(bodies + lambdas);
                lambdas += 1;
            }
        }
        let (mut mass, mut stiffness, mut damping) = (Vec::new(), Vec::new(), Vec::new());
        for s in 0..sectors {
            let mut push = |b: &crate::model::system::Body| {
                mass.push(b.mass_kg);
                stiffness.push(b.stiffness_n_m);
                damping.push(b.damping_ns_m);
            };
            push(&system.bodies[s]);
            if element {
                push(&system.bodies[n + s]);
            }
        }
        let force = (0..sectors)
            .map(|s| {
                let f = &system.forcing[s];
                let (c, si) = f.cos_sin_delay();
                [f.amplitude_n * c, f.amplitude_n * si]
            })
            .collect();
        let eo = p.engine_order() as usize % n.max(1);
        let seam_turns = if cyclic { eo as f64 / n as f64 } else { 0.0 };
        let identity = vec![complex(1.0, 0.0); aft.count()];
        let seam = aft
            .harmonics()
            .iter()
            .map(|&h| {
                // Delay by h·S·σ: multiplication by e^{−ihSσ} (the identity on the full ring).
                let (c, si) = cos_sin_turns((h * seam_turns).fract());
                complex(c, -si)
            })
            .collect();
        let block = 2 * aft.count() * (bodies + lambdas);
        let position = (0..sectors)
            .map(|s| {
                if 2 * s < sectors {
                    2 * s
                } else {
                    2 * (sectors - 1 - s) + 1
                }
            })
            .collect();
        let epsilon = (p.mass_kg[0] * p.stiffness_n_m[0]).sqrt().max(1e-9);
        Ok(RingBalance {
            aft,
            blades: n,
            sectors,
            bodies,
            gaps,
            kind,
            friction,
            epsilon,
            coupling_n_m: p.kc_n_m,
            mass,
            stiffness,
            damping,
            force,
            seam_turns,
            identity,
            seam,
            block,
            position,
            system,
        })
    }

    /// Length of X (without Ω).
    pub fn unknowns(&self) -> usize {
        self.block * self.sectors
    }

    /// Number of sectors solved: 1 for the cyclic reduction, N for the full ring.
    pub fn sectors(&self) -> usize {
        self.sectors
    }

    /// The ring's full description.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// Whether contacts are solved with true stick.
    pub fn has_stick(&self) -> bool {
        self.kind == Kind::Stick
    }

    /// The sample tables.
    pub fn aft(&self) -> &Aft {
        &self.aft
    }

    fn nk(&self) -> usize {
        self.aft.count()
    }

    /// Index of (a_h, b_h) of body `p` of sector `s` at harmonic k in X.
    #[inline]
    fn index(&self, s: usize, p: usize, k: usize, cs: usize) -> usize {
        self.position[s] * self.block + p * 2 * self.nk() + 2 * k + cs
    }

    /// Whether X index `i` is a force (Λ) rather than a displacement.
    pub fn is_force(&self, i: usize) -> bool {
        (i % self.block) >= 2 * self.nk() * self.bodies
    }

    /// The sector an end lies in, and its rotation per harmonic (the seam's delay).
    fn end_of(&self, s: usize, e: End) -> (usize, &[Block]) {
        let wraps = e.next && s + 1 == self.sectors;
        let sector = if e.next { (s + 1) % self.sectors } else { s };
        (sector, if wraps { &self.seam } else { &self.identity })
    }

    /// The band half-widths of the Jacobian.
    fn bandwidth(&self) -> usize {
        let reach = if self.sectors <= 2 {
            self.sectors - 1
        } else {
            2
        };
        ((reach + 1) * self.block).min(self.unknowns()) - 1
    }

    /// The relative displacement U = R_a·Y_a − R_b·Y_b of a gap of sector s, per harmonic.
    fn gap_displacement(&self, x: &[f64], s: usize, g: &Gap) -> Vec<f64> {
        let nk = self.nk();
        let (sa, ra) = self.end_of(s, g.a);
        let (sb, rb) = self.end_of(s, g.b);
        let mut u = vec![0.0; 2 * nk];
        for k in 0..nk {
            let ya = [
                x[self.index(sa, g.a.body, k, 0)],
                x[self.index(sa, g.a.body, k, 1)],
            ];
            let yb = [
                x[self.index(sb, g.b.body, k, 0)],
                x[self.index(sb, g.b.body, k, 1)],
            ];
            let (pa, pb) = (apply(&ra[k], ya), apply(&rb[k], yb));
            u[2 * k] = pa[0] - pb[0];
            u[2 * k + 1] = pa[1] - pb[1];
        }
        u
    }

    /// Residual and Jacobian at X, Ω.
    pub fn evaluate(&self, x: &[f64], omega: f64) -> RingEvaluation {
        self.evaluate_with(x, omega, None)
    }

    /// [`RingBalance::evaluate`], or with every gap's friction replaced by a linear spring
    /// `spring` [N/m] (force unknowns then equal to the spring's force).
    fn evaluate_with(&self, x: &[f64], omega: f64, spring: Option<f64>) -> RingEvaluation {
        let m = self.unknowns();
        let nk = self.nk();
        let w = self.bandwidth();
        let mut r = DVector::zeros(m);
        let mut jac = BandMatrix::zeros(m, w, w);
        let mut d_omega = DVector::zeros(m);
        let h = self.aft.harmonics().to_vec();
        // Linear part: each body to ground, the blades' forcing.
        for s in 0..self.sectors {
            for p in 0..self.bodies {
                let g = s * self.bodies + p;
                let (mk, kk, dk) = (self.mass[g], self.stiffness[g], self.damping[g]);
                for k in 0..nk {
                    let (ia, ib) = (self.index(s, p, k, 0), self.index(s, p, k, 1));
                    let (a, b) = (x[ia], x[ib]);
                    let dyn_ = kk - h[k] * h[k] * omega * omega * mk;
                    let hd = h[k] * omega * dk;
                    r[ia] += dyn_ * a + hd * b;
                    r[ib] += dyn_ * b - hd * a;
                    jac.add(ia, ia, dyn_);
                    jac.add(ia, ib, hd);
                    jac.add(ib, ib, dyn_);
                    jac.add(ib, ia, -hd);
                    d_omega[ia] += -2.0 * h[k] * h[k] * omega * mk * a + h[k] * dk * b;
                    d_omega[ib] += -2.0 * h[k] * h[k] * omega * mk * b - h[k] * dk * a;
                    if k == 0 && p == 0 {
                        r[ia] -= self.force[s][0];
                        r[ib] -= self.force[s][1];
                    }
                }
            }
        }
        // The disk springs kc: a linear gap force kc·U between blade s and blade s + 1.
        if self.coupling_n_m > 0.0 {
            let spring = Gap::blade_to_blade(0.0);
            let kc = self.coupling_n_m;
            let dg = DMatrix::from_diagonal_element(2 * nk, 2 * nk, kc);
            for s in 0..self.sectors {
                let u = self.gap_displacement(x, s, &spring);
                let gh: Vec<f64> = u.iter().map(|v| kc * v).collect();
                self.scatter(&mut r, &mut jac, s, &spring, &gh, &dg);
            }
        }
        // Friction, gap by gap.
        let mut forces = Vec::new();
        for s in 0..self.sectors {
            for g in &self.gaps {
                let u = self.gap_displacement(x, s, g);
                if let Some(k) = spring {
                    self.spring_gap(s, g, k, &u, x, &mut r, &mut jac);
                    continue;
                }
                let f = match (self.kind, g.lambda) {
                    (Kind::Smooth, _) => {
                        let c = self.smooth(&u, omega, g.ft);
                        self.scatter(&mut r, &mut jac, s, g, &c.gh, &c.dg);
                        self.scatter_omega(&mut d_omega, s, g, &c.dg_domega);
                        c.g
                    }
                    (Kind::Jenkins(kt), _) => {
                        let c = self.jenkins(&u, g.ft, kt);
                        self.scatter(&mut r, &mut jac, s, g, &c.gh, &c.dg);
                        c.g
                    }
                    (Kind::Stick, Some(slot)) => {
                        self.lagrangian(x, omega, s, g, slot, &u, &mut r, &mut jac, &mut d_omega)
                    }
                    (Kind::Stick, None) => unreachable!("stick gaps carry force unknowns"),
                };
                forces.push(f);
            }
        }
        RingEvaluation {
            residual: r,
            jacobian: jac,
            d_omega,
            force_n: forces,
        }
    }

    /// Adds a gap force G(U) (harmonics `gh`, derivative `dg` by U) into the residual and the
    /// Jacobian: R_aᴴ·G on end a, −R_bᴴ·G on end b, with dU = R_a·dY_a − R_b·dY_b.
    fn scatter(
        &self,
        r: &mut DVector<f64>,
        jac: &mut BandMatrix,
        s: usize,
        g: &Gap,
        gh: &[f64],
        dg: &DMatrix<f64>,
    ) {
        let nk = self.nk();
        let ends = [(g.a, 1.0), (g.b, -1.0)];
        let rows: Vec<(usize, &[Block], f64, usize)> = ends
            .iter()
            .map(|&(e, sign)| {
                let (sec, rot) = self.end_of(s, e);
                (sec, rot, sign, e.body)
            })
            .collect();
        for (sec, rot, sign, body) in &rows {
            for k in 0..nk {
                let rt = transpose(&rot[k]);
                let v = apply(&rt, [gh[2 * k], gh[2 * k + 1]]);
                r[self.index(*sec, *body, k, 0)] += sign * v[0];
                r[self.index(*sec, *body, k, 1)] += sign * v[1];
            }
        }
        for (sr, rot_r, sign_r, body_r) in &rows {
            for (sc, rot_c, sign_c, body_c) in &rows {
                for k in 0..nk {
                    let rt = transpose(&rot_r[k]);
                    for l in 0..nk {
                        let d = [
                            [dg[(2 * k, 2 * l)], dg[(2 * k, 2 * l + 1)]],
                            [dg[(2 * k + 1, 2 * l)], dg[(2 * k + 1, 2 * l + 1)]],
                        ];
                        let b = mul(&mul(&rt, &d), &rot_c[l]);
                        let f = sign_r * sign_c;
                        for i in 0..2 {
                            for j in 0..2 {
                                if b[i][j] != 0.0 {
                                    jac.add(
                                        self.index(*sr, *body_r, k, i),
                                        self.index(*sc, *body_c, l, j),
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

    /// A gap as a linear spring k (see [`RingBalance::evaluate_with`]).
    #[allow(clippy::too_many_arguments)]
    fn spring_gap(
        &self,
        s: usize,
        g: &Gap,
        k: f64,
        u: &[f64],
        x: &[f64],
        r: &mut DVector<f64>,
        jac: &mut BandMatrix,
    ) {
        let nk = self.nk();
        let Some(slot) = g.lambda else {
            let gh: Vec<f64> = u.iter().map(|v| k * v).collect();
            let dg = DMatrix::from_diagonal_element(2 * nk, 2 * nk, k);
            self.scatter(r, jac, s, g, &gh, &dg);
            return;
        };
        // Force rows Λ − k·U; the force Λ on the ends.
        for (e, sign) in [(g.a, 1.0), (g.b, -1.0)] {
            let (sec, rot) = self.end_of(s, e);
            for kk in 0..nk {
                let rt = transpose(&rot[kk]);
                let lam = [x[self.index(s, slot, kk, 0)], x[self.index(s, slot, kk, 1)]];
                let v = apply(&rt, lam);
                for i in 0..2 {
                    let ri = self.index(sec, e.body, kk, i);
                    r[ri] += sign * v[i];
                    for j in 0..2 {
                        jac.add(ri, self.index(s, slot, kk, j), sign * rt[i][j]);
                        jac.add(
                            self.index(s, slot, kk, i),
                            self.index(sec, e.body, kk, j),
                            -sign * k * rot[kk][i][j],
                        );
                    }
                }
            }
        }
        for kk in 0..nk {
            for cs in 0..2 {
                let i = self.index(s, slot, kk, cs);
                r[i] += x[i] - k * u[2 * kk + cs];
                jac.add(i, i, 1.0);
            }
        }
    }

    /// Adds a gap force's derivative by Ω into the Ω column (as [`RingBalance::scatter`]).
    fn scatter_omega(&self, d_omega: &mut DVector<f64>, s: usize, g: &Gap, dgw: &[f64]) {
        for (e, sign) in [(g.a, 1.0), (g.b, -1.0)] {
            let (sec, rot) = self.end_of(s, e);
            for k in 0..self.nk() {
                let v = apply(&transpose(&rot[k]), [dgw[2 * k], dgw[2 * k + 1]]);
                d_omega[self.index(sec, e.body, k, 0)] += sign * v[0];
                d_omega[self.index(sec, e.body, k, 1)] += sign * v[1];
            }
        }
    }

    /// dG/dU (2nk × 2nk) of a force g(u̇) on the samples whose slope along u̇ is the weight
    /// with spectrum (cw, sw), at Ω.
    fn velocity_derivative(&self, cw: &[f64], sw: &[f64], omega: f64) -> DMatrix<f64> {
        let nk = self.nk();
        let scale = 2.0 / self.aft.samples() as f64;
        let mut dg = DMatrix::zeros(2 * nk, 2 * nk);
        for k in 0..nk {
            for l in 0..nk {
                let hl = self.aft.harmonics()[l];
                let [cc, cs, sc, ss] = self.aft.products(cw, sw, k, l);
                let f = scale * omega * hl;
                dg[(2 * k, 2 * l)] = -f * cs;
                dg[(2 * k, 2 * l + 1)] = f * cc;
                dg[(2 * k + 1, 2 * l)] = -f * ss;
                dg[(2 * k + 1, 2 * l + 1)] = f * sc;
            }
        }
        dg
    }

    fn smooth(&self, u: &[f64], omega: f64, ft: f64) -> GapForce {
        let ns = self.aft.samples();
        let v = self.aft.velocity(u, omega);
        let mut g = vec![0.0; ns];
        let mut slope = vec![0.0; ns];
        for j in 0..ns {
            g[j] = ft * self.friction.s(v[j]);
            slope[j] = ft * self.friction.ds_dv(v[j]);
        }
        let (cw, sw) = self.aft.spectrum(&slope);
        let sv: Vec<f64> = slope.iter().zip(&v).map(|(a, b)| a * b / omega).collect();
        GapForce {
            gh: self.aft.harmonics_of(&g),
            dg: self.velocity_derivative(&cw, &sw, omega),
            dg_domega: self.aft.harmonics_of(&sv),
            g,
        }
    }

    fn jenkins(&self, u: &[f64], ft: f64, kt: f64) -> GapForce {
        let (g, gh, dg) = jenkins::force(&self.aft, u, ft, kt);
        GapForce {
            gh,
            dg,
            dg_domega: vec![0.0; 2 * self.nk()],
            g,
        }
    }

    /// The mixed dynamic Lagrangian of a stick-law gap: the force rows Λ − AFT[P(λ + ε·u̇)]
    /// and the force Λ on the gap's ends.
    #[allow(clippy::too_many_arguments)]
    fn lagrangian(
        &self,
        x: &[f64],
        omega: f64,
        s: usize,
        g: &Gap,
        slot: usize,
        u: &[f64],
        r: &mut DVector<f64>,
        jac: &mut BandMatrix,
        d_omega: &mut DVector<f64>,
    ) -> Vec<f64> {
        let nk = self.nk();
        let ns = self.aft.samples();
        let hs = ns / 2;
        let row = |k: usize, cs: usize| self.index(s, slot, k, cs);
        let lambda: Vec<f64> = (0..2 * nk).map(|i| x[row(i / 2, i % 2)]).collect();
        let lt = self.aft.synthesise(&lambda);
        let v = self.aft.velocity(u, omega);
        let eps = self.epsilon;
        let mut gs = vec![0.0; ns];
        let mut stuck = vec![0.0; ns];
        let mut slope = vec![0.0; ns];
        for j in 0..hs {
            let w = lt[j] + eps * v[j];
            let limit = g.ft * self.friction.coulomb_slip(v[j].abs());
            if w.abs() <= limit {
                gs[j] = w;
                stuck[j] = 1.0;
            } else {
                let sg = w.signum();
                gs[j] = sg * limit;
                slope[j] = g.ft * self.friction.ds_dv(v[j]) * v[j].signum() * sg;
            }
        }
        for j in 0..hs {
            gs[hs + j] = -gs[j];
            stuck[hs + j] = stuck[j];
            slope[hs + j] = slope[j];
        }
        let gh = self.aft.harmonics_of(&gs);
        // dG by Λ: the stuck samples pass λ through.
        let (cm, sm) = self.aft.indicator_spectrum(&stuck);
        // dG by U̇: ε where stuck, the slip force's slope where slipping.
        let (cs_, ss_) = self.aft.spectrum(&slope);
        let cw: Vec<f64> = cm.iter().zip(&cs_).map(|(a, b)| eps * a + b).collect();
        let sw: Vec<f64> = sm.iter().zip(&ss_).map(|(a, b)| eps * a + b).collect();
        let dgu = self.velocity_derivative(&cw, &sw, omega);
        let weighted: Vec<f64> = (0..ns)
            .map(|j| (eps * stuck[j] + slope[j]) * v[j] / omega)
            .collect();
        let dgw = self.aft.harmonics_of(&weighted);
        let scale = 2.0 / ns as f64;
        // Force rows: Q = Λ − G.
        for k in 0..nk {
            for cs in 0..2 {
                let i = row(k, cs);
                r[i] += lambda[2 * k + cs] - gh[2 * k + cs];
                jac.add(i, i, 1.0);
                d_omega[i] -= dgw[2 * k + cs];
            }
            for l in 0..nk {
                let [cc, cs, sc, ss] = self.aft.products(&cm, &sm, k, l);
                let b = [[cc, cs], [sc, ss]];
                for i in 0..2 {
                    for j in 0..2 {
                        if b[i][j] != 0.0 {
                            jac.add(row(k, i), row(l, j), -scale * b[i][j]);
                        }
                    }
                }
            }
        }
        // −dG/dU·dU/dY into the force rows.
        for (e, sign) in [(g.a, 1.0), (g.b, -1.0)] {
            let (sec, rot) = self.end_of(s, e);
            for k in 0..nk {
                for l in 0..nk {
                    let d = [
                        [dgu[(2 * k, 2 * l)], dgu[(2 * k, 2 * l + 1)]],
                        [dgu[(2 * k + 1, 2 * l)], dgu[(2 * k + 1, 2 * l + 1)]],
                    ];
                    let b = mul(&d, &rot[l]);
                    for i in 0..2 {
                        for j in 0..2 {
                            if b[i][j] != 0.0 {
                                jac.add(row(k, i), self.index(sec, e.body, l, j), -sign * b[i][j]);
                            }
                        }
                    }
                }
            }
            // The force Λ on the ends: R_eᴴ·Λ with the end's sign.
            for k in 0..nk {
                let rt = transpose(&rot[k]);
                let v = apply(&rt, [lambda[2 * k], lambda[2 * k + 1]]);
                for i in 0..2 {
                    let ri = self.index(sec, e.body, k, i);
                    r[ri] += sign * v[i];
                    for j in 0..2 {
                        if rt[i][j] != 0.0 {
                            jac.add(ri, row(k, j), sign * rt[i][j]);
                        }
                    }
                }
            }
        }
        gs
    }

    /// Linear first-harmonic starts at Ω: every gap free of friction, and every gap stuck
    /// (Jenkins: its spring kt; true stick: a spring 10³ times the blade's k, with the force
    /// unknowns set to the spring's force).
    pub fn linear_guesses(&self, omega: f64) -> Vec<Vec<f64>> {
        let k_stuck = match self.kind {
            Kind::Jenkins(kt) => kt,
            Kind::Stick => 1e3 * self.stiffness[0],
            Kind::Smooth => 0.0,
        };
        let mut out = vec![self.linear_guess(omega, 0.0)];
        if k_stuck > 0.0 && !self.gaps.is_empty() {
            out.push(self.linear_guess(omega, k_stuck));
        }
        out
    }

    /// The linear response at Ω with every gap a spring `k_gap` (0: free), by one solve of
    /// the balance with the gaps so replaced.
    fn linear_guess(&self, omega: f64, k_gap: f64) -> Vec<f64> {
        let m = self.unknowns();
        let zero = vec![0.0; m];
        let ev = self.evaluate_with(&zero, omega, Some(k_gap));
        let mut dx: Vec<f64> = ev.residual.iter().map(|v| -v).collect();
        match ev.jacobian.lu() {
            Some(lu) => {
                lu.solve(&mut dx);
                dx
            }
            None => zero,
        }
    }
}

/// A gap force's harmonics, derivatives and samples.
struct GapForce {
    gh: Vec<f64>,
    dg: DMatrix<f64>,
    dg_domega: Vec<f64>,
    g: Vec<f64>,
}

#[cfg(test)]
mod tests;
