//! A tuned wheel's linearisation split into Bloch waves of a cell of sectors, for the exact
//! switching monodromies ([`super::switching`], [`super::rigid`]).
//!
//! On a travelling wave of engine order eo, sector s + c moves as sector s delayed by
//! c·eo/N of a period. With g = gcd(eo, N) and c = N/g that delay is eo/g whole periods: the
//! motion repeats every c sectors *at equal times*, and so does everything the linearisation
//! about it is made of — the matrices, which contacts are stuck, the instants they switch (all
//! g copies of a contact at once). The whole wheel's monodromy then commutes with the turn by
//! c sectors and splits into g problems of one cell of c sectors each (Bloch waves
//! q = 0 … g − 1): the cell's perturbation δy repeats round the wheel turned by
//! z = e^{2πiq/g} a cell, so a contact or coupling that reaches into the next cell sees its
//! far end's δy times z. The cell is a wheel of its own for the motion (its last sector
//! joined to its first: the q = 0 wave), complex for the other waves. A wave and its
//! conjugate g − q have conjugate multipliers, so q = 0 … g/2 are solved, each in real
//! coordinates: a complex δy = x + i·y as (x, y), twice the cell's bodies, except where
//! z = ±1.
//!
//! Each copy of a contact switches with its own small delay in the perturbed motion, and the
//! saltations of the g copies add up (a Bloch wave of them) as long as no copy's stuck cluster
//! reaches the next copy: every contact of the whole wheel stuck at once. The callers refuse
//! that case. With g = 1 (eo and N coprime) the cell is the whole wheel, one wave.
//!
//! Within the cell the wave turns onto itself: sector s + a moves as sector s delayed by T/c
//! (a·eo′ ≡ 1 mod c, eo′ = eo/g), so each wave is followed over T/c only and turned back
//! ([`Split::steps`], [`Split::unturn`]): |μ| = ρ(Π⁻¹·Φ(T/c))^c. A system that is no tuned
//! wheel, or whose motion does not repeat (a mistuned wheel, a localised solution of a tuned
//! one), is its own single wave over the whole period.

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix};
use rayon::prelude::*;

use super::stability::Leading;

use crate::model::system::{Contact, Coupling, Forcing, Seam, Sectors, System};

/// Coefficients of sectors c apart that differ by more than this share of the largest are
/// not one motion repeating (a whole-wheel solution that broke the wave's symmetry).
const REPEATS: f64 = 1e-9;

/// The system a monodromy is computed on and its Bloch waves.
#[derive(Debug, Clone)]
pub struct Split {
    /// The cell (the first c sectors as a wheel of c sectors), or the whole system.
    pub cell: System,
    /// The cell's bodies' coefficients (the system's bodies of the cell, in cell order).
    pub coefficients: Vec<Vec<f64>>,
    /// The system's index of each of the cell's contacts.
    contacts: Vec<usize>,
    /// Per contact and coupling of the cell, whether its ends a and b lie in the next cell.
    contact_crosses: Vec<[bool; 2]>,
    coupling_crosses: Vec<[bool; 2]>,
    /// g: the waves (1 for a system solved whole).
    count: usize,
    /// The system's number of contacts.
    system_contacts: usize,
    /// The cell's turn onto itself a fraction of a period later, where its motion has one.
    turn: Option<Turn>,
}

/// Within the cell, sector s + a moves as sector s delayed by T/c (a·eo′ ≡ 1 mod c, eo′ the
/// cell's engine order): the linearisation at t + T/c is that at t turned by a sectors, so the
/// monodromy is Π^c·Gᶜ with G = Π⁻¹·Φ(T/c), Π the turn, whose c-th power is a scalar of modulus 1
/// in every wave. |μ| = ρ(G)^c: one c-th of the period to follow.
#[derive(Debug, Clone)]
struct Turn {
    /// c: the steps of T/c in a period.
    steps: usize,
    /// Per cell body, the cell body a sectors on, and whether that lies in the next cell.
    bodies: Vec<(usize, bool)>,
    /// The same per cell contact.
    contacts: Vec<(usize, bool)>,
}

impl Split {
    /// The cell of `system` moving with the odd-harmonic body `coefficients` (every body in
    /// system order), or the whole system as its only wave.
    pub fn new(system: &System, coefficients: &[Vec<f64>]) -> Self {
        Self::waves_of(system, coefficients).unwrap_or_else(|| Split {
            cell: system.clone(),
            coefficients: coefficients.to_vec(),
            contacts: (0..system.contacts.len()).collect(),
            contact_crosses: vec![[false; 2]; system.contacts.len()],
            coupling_crosses: vec![[false; 2]; system.couplings.len()],
            count: 1,
            system_contacts: system.contacts.len(),
            turn: None,
        })
    }

    /// The cell of a tuned wheel whose motion repeats every c sectors (with g = 1 the whole
    /// wheel, which still turns onto itself within the period).
    fn waves_of(system: &System, coefficients: &[Vec<f64>]) -> Option<Self> {
        let sec = &system.sectors;
        let Seam::Cyclic { engine_order } = sec.seam else {
            return None;
        };
        let n = sec.count;
        if n < 2 || !system.is_cyclic_symmetric() || coefficients.len() != system.dof() {
            return None;
        }
        let g = gcd(engine_order % n as u64, n as u64) as usize;
        let c = n / g;
        // The cell's engine order eo′ = eo/g, coprime with c.
        let eo_cell = engine_order % n as u64 / g as u64;
        let bodies_of = sec.members(&sec.of_body);
        let bodies: Vec<usize> = bodies_of[..c].concat();
        // Each wheel body the cell reaches: its cell index, and whether it is in the next
        // cell (sector c, standing for sector 0 turned by z).
        let local = |b: usize| -> Option<(usize, bool)> {
            let s = sec.of_body[b];
            let at = bodies_of[s].iter().position(|&m| m == b)?;
            let first = |s: usize| bodies_of[..s].iter().map(Vec::len).sum::<usize>();
            match s {
                s if s < c => Some((first(s) + at, false)),
                s if s == c => Some((at, true)),
                _ => None,
            }
        };
        // The motion repeats: every body as its counterpart in the cell.
        let largest = coefficients
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for (b, x) in coefficients.iter().enumerate() {
            let s = sec.of_body[b];
            let at = bodies_of[s].iter().position(|&m| m == b)?;
            let twin = &coefficients[bodies_of[s % c][at]];
            if x.iter()
                .zip(twin)
                .any(|(p, q)| (p - q).abs() > REPEATS * largest)
            {
                return None;
            }
        }
        let contacts: Vec<usize> = sec.members(&sec.of_contact)[..c].concat();
        let couplings: Vec<usize> = sec.members(&sec.of_coupling)[..c].concat();
        // A link's ends in the cell, and whether each lies in the next cell.
        let link = |a: usize, b: usize| {
            let ((a, ca), (b, cb)) = (local(a)?, local(b)?);
            Some(((a, b), [ca, cb]))
        };
        let (cell_contacts, contact_crosses): (Vec<Contact>, Vec<[bool; 2]>) = (contacts.iter())
            .map(|&i| {
                let ct = system.contacts[i];
                let ((a, b), crosses) = link(ct.a, ct.b)?;
                Some((Contact { a, b, ..ct }, crosses))
            })
            .collect::<Option<Vec<_>>>()?
            .into_iter()
            .unzip();
        let (cell_couplings, coupling_crosses): (Vec<Coupling>, Vec<[bool; 2]>) = (couplings
            .iter())
        .map(|&i| {
            let k = system.couplings[i];
            let ((a, b), crosses) = link(k.a, k.b)?;
            Some((Coupling { a, b, ..k }, crosses))
        })
        .collect::<Option<Vec<_>>>()?
        .into_iter()
        .unzip();
        let forcing = (system.forcing.iter())
            .filter_map(|f| {
                let (body, crosses) = local(f.body)?;
                (!crosses).then_some(Forcing { body, ..*f })
            })
            .collect();
        let cell = System {
            bodies: bodies.iter().map(|&b| system.bodies[b]).collect(),
            couplings: cell_couplings,
            contacts: cell_contacts,
            forcing,
            friction: system.friction,
            sectors: Sectors {
                count: c,
                of_body: bodies.iter().map(|&b| sec.of_body[b]).collect(),
                of_contact: contacts.iter().map(|&i| sec.of_contact[i]).collect(),
                of_coupling: couplings.iter().map(|&i| sec.of_coupling[i]).collect(),
                seam: Seam::Cyclic {
                    engine_order: eo_cell,
                },
            },
        };
        // The turn by a sectors, a·eo′ ≡ 1 (mod c).
        let turn = (1..c).find(|&a| a * eo_cell as usize % c == 1).map(|a| {
            let image = |of: &[usize], s: usize, at: usize| {
                let (t, wraps) = ((s + a) % c, s + a >= c);
                let first = (0..t)
                    .map(|u| of.iter().filter(|&&x| x == u).count())
                    .sum::<usize>();
                (first + at, wraps)
            };
            let positions = |of: &[usize]| -> Vec<(usize, bool)> {
                (0..of.len())
                    .map(|i| {
                        let at = of[..i].iter().filter(|&&x| x == of[i]).count();
                        image(of, of[i], at)
                    })
                    .collect()
            };
            Turn {
                steps: c,
                bodies: positions(&cell.sectors.of_body),
                contacts: positions(&cell.sectors.of_contact),
            }
        });
        Some(Split {
            cell,
            coefficients: bodies.iter().map(|&b| coefficients[b].clone()).collect(),
            contacts,
            contact_crosses,
            coupling_crosses,
            count: g,
            system_contacts: system.contacts.len(),
            turn,
        })
    }

    /// The number g of waves (1: the system is solved whole).
    pub fn count(&self) -> usize {
        self.count
    }

    /// The steps c of T/c a period is followed in, for a motion whose switches `events` (each
    /// an instant τ ∈ [0, 2π), a contact of the cell and what the switch is) are those of the
    /// contacts a sectors back, T/c earlier, to 1e-9 of a period: the monodromy of one step,
    /// turned back ([`Split::unturn`]), has the multipliers' c-th roots. 1 where the cell has
    /// no turn or the switches do not repeat so (a switch the march found on one sector and
    /// not, or elsewhere, on its image), and the whole period is followed.
    pub fn steps<K: PartialEq>(&self, events: &[(f64, usize, K)]) -> usize {
        let Some(turn) = &self.turn else {
            return 1;
        };
        let step = TAU / turn.steps as f64;
        let near = |a: f64, b: f64| {
            let d = (a - b).rem_euclid(TAU);
            d.min(TAU - d) < 1e-9 * TAU
        };
        let repeats = events.iter().all(|(tau, k, kind)| {
            let image = turn.contacts[*k].0;
            events
                .iter()
                .any(|(t, j, what)| *j == image && what == kind && near(*t, tau + step))
        });
        if repeats { turn.steps } else { 1 }
    }

    /// G = Π⁻¹·Φ of the one-step monodromy `phi` of wave q over the state (δy, δẏ, and
    /// `sliders` rows per contact of the cell after them, in cell order, each contact's
    /// `wave.rows` wide): each coordinate of a sector takes the row of the same coordinate a
    /// sectors on, turned by z where that is in the next cell. `phi` itself where the cell has
    /// no turn or `steps` is 1.
    pub fn unturn(
        &self,
        q: usize,
        wave: &Wave,
        phi: DMatrix<f64>,
        sliders: &[usize],
        steps: usize,
    ) -> DMatrix<f64> {
        let Some(turn) = self.turn.as_ref().filter(|_| steps > 1) else {
            return phi;
        };
        let cell_n = self.cell.dof();
        let (c, s) = z_of(q, self.count);
        let complex = wave.dof > cell_n;
        let mut out = DMatrix::zeros(phi.nrows(), phi.ncols());
        // Row `to` (the real part's, and for a complex wave the imaginary part's `width` on)
        // from row `from`, turned by z if `wraps`.
        let mut take = |to: usize, from: usize, width: usize, wraps: bool| {
            if !complex {
                let sign = if wraps { c } else { 1.0 };
                out.row_mut(to).copy_from(&(phi.row(from) * sign));
                return;
            }
            let (zc, zs) = if wraps { (c, s) } else { (1.0, 0.0) };
            let (re, im) = (phi.row(from), phi.row(from + width));
            out.row_mut(to).copy_from(&(re * zc - im * zs));
            out.row_mut(to + width).copy_from(&(re * zs + im * zc));
        };
        for block in [0, wave.dof] {
            for (i, &(j, wraps)) in turn.bodies.iter().enumerate() {
                take(block + i, block + j, cell_n, wraps);
            }
        }
        let mut at = 2 * wave.dof;
        let mut starts = Vec::with_capacity(sliders.len());
        for &k in sliders {
            starts.push(at);
            at += wave.rows[k].nrows();
        }
        for (slot, &k) in sliders.iter().enumerate() {
            let (j, wraps) = turn.contacts[k];
            let Some(from) = sliders.iter().position(|&x| x == j) else {
                continue;
            };
            take(starts[slot], starts[from], 1, wraps);
        }
        out
    }

    /// A per-contact series of the system (every contact in system order) restricted to the
    /// cell's contacts, in cell order; `None` for a series of another length.
    pub fn of_contacts<T: Clone>(&self, per_contact: &[T]) -> Option<Vec<T>> {
        (per_contact.len() == self.system_contacts).then(|| {
            self.contacts
                .iter()
                .map(|&i| per_contact[i].clone())
                .collect()
        })
    }

    /// The bodies of the cell a tuned wheel of `system` splits into where its motion repeats
    /// (the travelling wave of the cyclic reduction), else all of them.
    pub fn cell_bodies(system: &System) -> usize {
        let sec = &system.sectors;
        match sec.seam {
            Seam::Cyclic { engine_order } if sec.count > 1 && system.is_cyclic_symmetric() => {
                let g = gcd(engine_order % sec.count as u64, sec.count as u64) as usize;
                system.dof() / g.max(1)
            }
            _ => system.dof(),
        }
    }

    /// Wave q's linearisation data in real coordinates; `None` for a singular mass.
    pub fn wave(&self, q: usize) -> Option<Wave> {
        let system = &self.cell;
        let n = system.dof();
        let (zc, zs) = z_of(q, self.count);
        let z = Complex::new(zc, zs);
        let real = zs == 0.0;
        // The row r with δu = r·δy of a link between ends a and b (each turned by z across).
        let row = |a: usize, b: usize, crosses: [bool; 2]| {
            let mut r = DMatrix::from_element(1, n, Complex::new(0.0, 0.0));
            let turn = |c: bool| if c { z } else { Complex::new(1.0, 0.0) };
            r[(0, a)] += turn(crosses[0]);
            r[(0, b)] -= turn(crosses[1]);
            r
        };
        let zero = Complex::new(0.0, 0.0);
        let (mut m, mut d, mut k) = (
            DMatrix::from_element(n, n, zero),
            DMatrix::from_element(n, n, zero),
            DMatrix::from_element(n, n, zero),
        );
        for (i, b) in system.bodies.iter().enumerate() {
            m[(i, i)] = Complex::new(b.mass_kg, 0.0);
            d[(i, i)] = Complex::new(b.damping_ns_m, 0.0);
            k[(i, i)] = Complex::new(b.stiffness_n_m, 0.0);
        }
        // A link's force on the cell is −(its force)·r^H: r^H·r times its coefficient.
        for (cp, &crosses) in system.couplings.iter().zip(&self.coupling_crosses) {
            let r = row(cp.a, cp.b, crosses);
            let rr = r.adjoint() * &r;
            k += &rr * Complex::new(cp.stiffness_n_m, 0.0);
            d += &rr * Complex::new(cp.damping_ns_m, 0.0);
        }
        let rows = (system.contacts.iter().zip(&self.contact_crosses))
            .map(|(ct, &crosses)| realify(&row(ct.a, ct.b, crosses), real))
            .collect();
        let mass = realify(&m, real);
        Some(Wave {
            dof: if real { n } else { 2 * n },
            inv_mass: mass.try_inverse()?,
            damping: realify(&d, real),
            stiffness: realify(&k, real),
            rows,
        })
    }

    /// The least stable of `judge` (of q and its wave: its leading multiplier and a count) over
    /// the waves q = 0 … g/2 (in parallel on a split wheel), and the sum of the counts; `None`
    /// if any wave is `None`.
    pub fn largest(
        &self,
        judge: impl Fn(usize, &Wave) -> Option<(Leading, usize)> + Sync,
    ) -> Option<(Leading, usize)> {
        let one = |q: usize| judge(q, &self.wave(q)?);
        let all: Option<Vec<(Leading, usize)>> = if self.count == 1 {
            vec![one(0)].into_iter().collect()
        } else {
            (0..=self.count / 2).into_par_iter().map(one).collect()
        };
        all?.into_iter()
            .try_fold((Leading::real(0.0), 0), |(m, n), (mu, k)| {
                mu.modulus
                    .is_finite()
                    .then_some((if mu.modulus > m.modulus { mu } else { m }, n + k))
            })
    }

    /// The multiplier μ = λ^`steps` of the whole period from the leading eigenvalue `lambda`
    /// of wave q's map [`Split::unturn`] made over one step of the turn: its modulus always,
    /// its angle where the turn is not used or the wave is q = 0 (elsewhere the turn by a whole
    /// cell adds the wave's phase z^a to the angle, which is not tracked).
    pub fn over_period(&self, q: usize, lambda: Leading, steps: usize) -> Leading {
        let mu = lambda.powi(steps as i32);
        if steps > 1 && q != 0 {
            mu.without_angle()
        } else {
            mu
        }
    }
}

/// One wave's linearisation in real coordinates: the cell's bodies, or for a complex wave the
/// real parts of their perturbations followed by the imaginary parts.
#[derive(Debug, Clone)]
pub struct Wave {
    /// Coordinates of δy (the cell's bodies, twice for a complex wave).
    pub dof: usize,
    /// M⁻¹, D and K of the linear part.
    pub inv_mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    /// Per contact of the cell, the rows R of its relative displacement δu = R·δy (one row, or
    /// the real and imaginary parts); its force g acts on the bodies as −Rᵀ·g.
    pub rows: Vec<DMatrix<f64>>,
}

impl Wave {
    /// The rows of the contacts `stuck`, stacked.
    pub fn stacked(&self, stuck: &[usize]) -> DMatrix<f64> {
        let total: usize = stuck.iter().map(|&c| self.rows[c].nrows()).sum();
        let mut c = DMatrix::zeros(total, self.dof);
        let mut at = 0;
        for &s in stuck {
            let r = &self.rows[s];
            c.rows_mut(at, r.nrows()).copy_from(r);
            at += r.nrows();
        }
        c
    }
}

/// A complex matrix in real coordinates, [[Re, −Im], [Im, Re]] (its real part alone for a
/// real wave); a row r becomes the rows of Re(r·δy) and Im(r·δy).
fn realify(m: &DMatrix<Complex<f64>>, real: bool) -> DMatrix<f64> {
    let (r, c) = m.shape();
    if real {
        return m.map(|v| v.re);
    }
    let mut out = DMatrix::zeros(2 * r, 2 * c);
    for i in 0..r {
        for j in 0..c {
            let v = m[(i, j)];
            out[(i, j)] = v.re;
            out[(i, c + j)] = -v.im;
            out[(r + i, j)] = v.im;
            out[(r + i, c + j)] = v.re;
        }
    }
    out
}

/// z = e^{2πiq/g} as (cos, sin), ±1 exactly where it is real.
fn z_of(q: usize, g: usize) -> (f64, f64) {
    match (2 * q) % g {
        0 if q.is_multiple_of(g) => (1.0, 0.0),
        0 => (-1.0, 0.0),
        _ => {
            let (s, c) = (TAU * q as f64 / g as f64).sin_cos();
            (c, s)
        }
    }
}

/// The greatest common divisor (gcd(0, n) = n).
fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::Params;
    use crate::model::topology;

    fn ring(blades: &str, eo: &str, coupling: &str) -> System {
        let mut p = Params::default();
        for (k, v) in [
            ("model", "ring"),
            ("blades", blades),
            ("eo", eo),
            ("coupling", coupling),
            ("kc", "200"),
        ] {
            p.set(k, v).unwrap();
        }
        topology::build(&p)
    }

    /// Coefficients of a travelling wave of engine order eo: body b of sector s at a phase
    /// s·eo/N of a turn behind sector 0's.
    fn wave_motion(system: &System, eo: u64) -> Vec<Vec<f64>> {
        let n = system.sectors.count as f64;
        (0..system.dof())
            .map(|b| {
                let s = system.sectors.of_body[b] as f64;
                let at = (system.sectors.members(&system.sectors.of_body)
                    [system.sectors.of_body[b]])
                    .iter()
                    .position(|&m| m == b)
                    .unwrap() as f64;
                let phase = TAU * s * eo as f64 / n;
                vec![(1.0 + at) * phase.cos(), (1.0 + at) * phase.sin()]
            })
            .collect()
    }

    #[test]
    fn the_waves_of_a_cell_are_the_whole_wheels_spectrum() {
        // The undamped linear ring's K (M = m·I) has the eigenvalues k + 4kc·sin²(πp/N) for
        // wave numbers p = 0 … N − 1; the cell's waves q hold those with p ≡ q (mod g), each
        // once (the realified complex waves twice, as p and its conjugate).
        for (blades, eo, coupling) in [("12", "4", "shroud"), ("8", "2", "element")] {
            let system = ring(blades, eo, coupling);
            let split = Split::new(&system, &wave_motion(&system, eo.parse().unwrap()));
            let g: usize = split.count();
            assert!(g > 1, "{blades} blades at eo {eo} split");
            let (_, _, k) = system.linear_matrices();
            let mut whole: Vec<f64> = k.symmetric_eigen().eigenvalues.iter().copied().collect();
            let mut waves = Vec::new();
            for q in 0..g {
                let w = split.wave(q).unwrap();
                let mut e: Vec<f64> = w
                    .stiffness
                    .symmetric_eigen()
                    .eigenvalues
                    .iter()
                    .copied()
                    .collect();
                e.sort_by(f64::total_cmp);
                // A complex wave's real form has each eigenvalue twice: keep one of each pair.
                if w.dof > split.cell.dof() {
                    e = e.chunks(2).map(|p| p[0]).collect();
                }
                waves.extend(e);
            }
            whole.sort_by(f64::total_cmp);
            waves.sort_by(f64::total_cmp);
            assert_eq!(whole.len(), waves.len());
            for (a, b) in whole.iter().zip(&waves) {
                assert!((a - b).abs() < 1e-9 * a.abs().max(1.0), "{a} vs {b}");
            }
        }
    }

    #[test]
    fn a_wheel_whose_motion_does_not_repeat_is_solved_whole() {
        let system = ring("12", "4", "shroud");
        let mut x = wave_motion(&system, 4);
        assert_eq!(Split::new(&system, &x).count(), 4);
        x[5][0] += 1e-6;
        assert_eq!(Split::new(&system, &x).count(), 1);
        // eo coprime with N: one wave.
        let system = ring("12", "5", "shroud");
        assert_eq!(Split::new(&system, &wave_motion(&system, 5)).count(), 1);
    }
}
