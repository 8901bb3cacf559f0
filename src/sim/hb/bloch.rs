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
//! that case. With g = 1 (eo and N coprime) the cell is the whole wheel and nothing is gained;
//! a system that is no tuned wheel, or whose motion does not repeat (a mistuned wheel, a
//! localised solution of a tuned one), is its own single wave.

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix};
use rayon::prelude::*;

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
        })
    }

    /// The cell of a tuned wheel with g > 1 whose motion repeats every c sectors.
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
        if g < 2 {
            return None;
        }
        let c = n / g;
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
        let mut contact_crosses = Vec::with_capacity(contacts.len());
        let mut cell_contacts = Vec::with_capacity(contacts.len());
        for &i in &contacts {
            let ct = &system.contacts[i];
            let ((a, ca), (b, cb)) = (local(ct.a)?, local(ct.b)?);
            contact_crosses.push([ca, cb]);
            cell_contacts.push(Contact { a, b, ..*ct });
        }
        let mut coupling_crosses = Vec::with_capacity(couplings.len());
        let mut cell_couplings = Vec::with_capacity(couplings.len());
        for &i in &couplings {
            let k = &system.couplings[i];
            let ((a, ca), (b, cb)) = (local(k.a)?, local(k.b)?);
            coupling_crosses.push([ca, cb]);
            cell_couplings.push(Coupling { a, b, ..*k });
        }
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
                    engine_order: engine_order % n as u64 / g as u64,
                },
            },
        };
        Some(Split {
            cell,
            coefficients: bodies.iter().map(|&b| coefficients[b].clone()).collect(),
            contacts,
            contact_crosses,
            coupling_crosses,
            count: g,
            system_contacts: system.contacts.len(),
        })
    }

    /// The number g of waves (1: the system is solved whole).
    pub fn count(&self) -> usize {
        self.count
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
        // z = ±1 exactly where it is real.
        let z = match (2 * q) % self.count {
            0 if q == 0 => Complex::new(1.0, 0.0),
            0 => Complex::new(-1.0, 0.0),
            _ => Complex::from_polar(1.0, TAU * q as f64 / self.count as f64),
        };
        let real = z.im == 0.0;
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

    /// The largest of `judge` over the waves q = 0 … g/2 (in parallel on a split wheel) and
    /// the sum of its counts; `None` if any wave is `None`.
    pub fn largest(
        &self,
        judge: impl Fn(&Wave) -> Option<(f64, usize)> + Sync,
    ) -> Option<(f64, usize)> {
        let one = |q: usize| judge(&self.wave(q)?);
        let all: Option<Vec<(f64, usize)>> = if self.count == 1 {
            vec![one(0)].into_iter().collect()
        } else {
            (0..=self.count / 2).into_par_iter().map(one).collect()
        };
        all?.into_iter().try_fold((0.0f64, 0), |(m, n), (mu, k)| {
            mu.is_finite().then_some((m.max(mu), n + k))
        })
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
