//! The system: *what* is simulated, in one general description that every solver reads.
//!
//! Bodies (mass, stiffness to ground, viscous damping to ground), linear couplings between two
//! bodies (spring and damper), friction contacts between two bodies, and harmonic forcing per
//! body. A contact `c` joins bodies `a` and `b`: its relative velocity is v_c = ẏ_a − ẏ_b and its
//! friction force g_c acts as −g_c on body a and +g_c on body b, so friction power Σ g_c·v_c is
//! never negative. The shapes (direct contact, friction element, …) are built from parameters in
//! [`super::topology`]; nothing else knows them.

use nalgebra::DMatrix;

use super::excitation::cos_sin_turns;
use super::friction::Friction;

/// One body: a 1-DOF oscillator to ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Stiffness to ground [N/m].
    pub stiffness_n_m: f64,
    /// Viscous damping to ground [N s/m].
    pub damping_ns_m: f64,
}

/// A linear spring and damper between bodies `a` and `b` (a disk coupling, for instance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    /// First body.
    pub a: usize,
    /// Second body.
    pub b: usize,
    /// Spring stiffness [N/m], acting on y_a − y_b.
    pub stiffness_n_m: f64,
    /// Damper coefficient [N s/m], acting on ẏ_a − ẏ_b.
    pub damping_ns_m: f64,
}

/// A dry-friction contact between bodies `a` and `b` (see the module docs for signs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The body on which −g acts.
    pub a: usize,
    /// The body on which +g acts.
    pub b: usize,
    /// Coulomb friction force f·FN [N].
    pub ft_n: f64,
}

/// Harmonic forcing of one body: F = amplitude·cos(θ − 2π·delay_turns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forcing {
    /// The body forced.
    pub body: usize,
    /// Amplitude [N].
    pub amplitude_n: f64,
    /// Phase delay in turns (the paper's ls/lr for the second blade); the delay is 2π·this.
    pub delay_turns: f64,
}

impl Forcing {
    /// (cos φ, sin φ) of the delay φ = 2π·delay_turns, exact at quarter turns.
    pub fn cos_sin_delay(&self) -> (f64, f64) {
        cos_sin_turns(self.delay_turns)
    }
}

/// Whether the last sector joins the first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Seam {
    /// An open structure: a couple, a chain; no contact or coupling reaches past the last
    /// sector.
    Open,
    /// A wheel of N sectors: sector N − 1's contacts and couplings reach sector 0, and where the
    /// sectors are alike (a tuned wheel) sector s + 1 is forced as sector s delayed by eo/N of
    /// a turn, so that one sector with a twisted seam stands for the whole wheel.
    Cyclic {
        /// The engine order eo of the forcing.
        engine_order: u64,
    },
}

/// How the bodies group into sectors: the harmonic balance orders its unknowns sector by
/// sector (sectors touch only their neighbours, so its Jacobian is banded) and reduces a
/// tuned wheel to one sector. Every contact and coupling belongs to one sector s and joins
/// bodies of sector s or of the next one, s + 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Sectors {
    /// Number of sectors N.
    pub count: usize,
    /// The sector of each body.
    pub of_body: Vec<usize>,
    /// The sector of each contact.
    pub of_contact: Vec<usize>,
    /// The sector of each coupling.
    pub of_coupling: Vec<usize>,
    /// Whether sector N − 1 reaches sector 0.
    pub seam: Seam,
}

impl Sectors {
    /// Each sector's members in order, from the sector of each (`of_body`, `of_contact` or
    /// `of_coupling`).
    pub fn members(&self, of: &[usize]) -> Vec<Vec<usize>> {
        let mut members = vec![Vec::new(); self.count.max(1)];
        for (i, &s) in of.iter().enumerate() {
            members[s].push(i);
        }
        members
    }

    /// One sector holding every body, contact and coupling of `system` (a couple).
    pub fn single(system: &System) -> Self {
        Sectors {
            count: 1,
            of_body: vec![0; system.bodies.len()],
            of_contact: vec![0; system.contacts.len()],
            of_coupling: vec![0; system.couplings.len()],
            seam: Seam::Open,
        }
    }
}

/// Where one end of a contact or coupling of sector 0 sits: a body of sector 0 (its index
/// among the sector's bodies) or of sector 1 (`next`: across the seam on a wheel, turned by a
/// Bloch phase where a sector's problem is solved alone).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SectorEnd {
    /// Index among sector 0's bodies.
    pub local: usize,
    /// Whether the body is sector 1's.
    pub next: bool,
}

/// Sector 0 of a system as one sector's problem sees it: its bodies, and its contacts and
/// couplings (system index, both ends).
#[derive(Debug, Clone, PartialEq)]
pub struct SectorZero {
    /// System index of each of sector 0's bodies.
    pub bodies: Vec<usize>,
    /// Each contact of sector 0: its system index and ends.
    pub contacts: Vec<(usize, SectorEnd, SectorEnd)>,
    /// Each coupling of sector 0: its system index and ends.
    pub couplings: Vec<(usize, SectorEnd, SectorEnd)>,
}

impl SectorZero {
    /// Sector 0 of `system`; `None` where a contact or coupling of sector 0 reaches further
    /// than the next sector.
    pub fn of(system: &System) -> Option<Self> {
        let sec = &system.sectors;
        let members = sec.members(&sec.of_body);
        let end = |b: usize| -> Option<SectorEnd> {
            let s = sec.of_body[b];
            let local = members[s].iter().position(|&m| m == b)?;
            (s <= 1).then_some(SectorEnd {
                local,
                next: s == 1,
            })
        };
        let ends = |i: usize, a: usize, b: usize| Some((i, end(a)?, end(b)?));
        let contacts = (sec.members(&sec.of_contact)[0].iter())
            .map(|&i| ends(i, system.contacts[i].a, system.contacts[i].b))
            .collect::<Option<Vec<_>>>()?;
        let couplings = (sec.members(&sec.of_coupling)[0].iter())
            .map(|&i| ends(i, system.couplings[i].a, system.couplings[i].b))
            .collect::<Option<Vec<_>>>()?;
        Some(SectorZero {
            bodies: members[0].clone(),
            contacts,
            couplings,
        })
    }
}

/// The whole description: bodies, couplings, contacts, forcing and the friction law.
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    /// The bodies; a body's index is its number minus one (y1 is body 0).
    pub bodies: Vec<Body>,
    /// Linear couplings between bodies.
    pub couplings: Vec<Coupling>,
    /// Friction contacts.
    pub contacts: Vec<Contact>,
    /// Forcing, at most one entry per body.
    pub forcing: Vec<Forcing>,
    /// The friction law of every contact.
    pub friction: Friction,
    /// The bodies' sectors.
    pub sectors: Sectors,
}

impl System {
    /// Number of bodies (degrees of freedom).
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Mass, damping and stiffness matrices (M, D, K) of the linear part: bodies and couplings,
    /// friction left out.
    pub fn linear_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let m = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            self.dof(),
            self.bodies.iter().map(|b| b.mass_kg),
        ));
        (
            m,
            self.dense(&self.damping_rows(false)),
            self.dense(&self.stiffness_rows(false)),
        )
    }

    /// The damping matrix with each contact's friction replaced by its stiffest linear slope
    /// Ft·s′(0) (smooth laws only; `None` for the stick and sign laws, whose slope is unbounded).
    pub fn damping_with_friction_slope(&self) -> Option<DMatrix<f64>> {
        self.friction.slope_at_zero()?;
        Some(self.dense(&self.damping_rows(true)))
    }

    /// The stiffness matrix with each contact's tangential spring kt added between its bodies
    /// (the Jenkins law, whose stuck contacts are springs; the other laws add nothing).
    pub fn stiffness_with_contact_springs(&self) -> DMatrix<f64> {
        self.dense(&self.stiffness_rows(true))
    }

    /// The dense matrix of sparse `rows`.
    fn dense(&self, rows: &[Vec<(usize, f64)>]) -> DMatrix<f64> {
        let mut a = DMatrix::zeros(self.dof(), self.dof());
        for (i, row) in rows.iter().enumerate() {
            for &(j, x) in row {
                a[(i, j)] = x;
            }
        }
        a
    }

    /// The rows of K (with each contact's tangential spring kt where `contact_springs`, as
    /// [`System::stiffness_with_contact_springs`]) as sparse (column, entry) lists, a pair's
    /// terms summed: what bounds over rows read without the dense n × n matrix.
    pub fn stiffness_rows(&self, contact_springs: bool) -> Vec<Vec<(usize, f64)>> {
        let kt = (self.friction.tangential_stiffness())
            .filter(|_| contact_springs)
            .map(|kt| {
                (self.contacts.iter())
                    .filter(|c| c.ft_n > 0.0)
                    .map(|c| (c.a, c.b, kt))
                    .collect::<Vec<_>>()
            })
            .unwrap_or_default();
        let own = self.bodies.iter().map(|b| b.stiffness_n_m);
        let links = self.couplings.iter().map(|c| (c.a, c.b, c.stiffness_n_m));
        sparse_rows(own, links.chain(kt))
    }

    /// The rows of D (with the smooth laws' friction slope, as
    /// [`System::damping_with_friction_slope`], where `friction_slope` and the law has one) as
    /// sparse (column, entry) lists.
    pub fn damping_rows(&self, friction_slope: bool) -> Vec<Vec<(usize, f64)>> {
        let slope = (self.friction.slope_at_zero())
            .filter(|_| friction_slope)
            .map(|slope| {
                (self.contacts.iter())
                    .map(|c| (c.a, c.b, c.ft_n * slope))
                    .collect::<Vec<_>>()
            })
            .unwrap_or_default();
        let own = self.bodies.iter().map(|b| b.damping_ns_m);
        let links = self.couplings.iter().map(|c| (c.a, c.b, c.damping_ns_m));
        sparse_rows(own, links.chain(slope))
    }

    /// Kinetic plus potential energy [J] of displacements `y` [m] and velocities `v` [m/s].
    pub fn stored_energy(&self, y: &[f64], v: &[f64]) -> f64 {
        let bodies: f64 = self
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| 0.5 * (b.mass_kg * v[i] * v[i] + b.stiffness_n_m * y[i] * y[i]))
            .sum();
        let springs: f64 = self
            .couplings
            .iter()
            .map(|c| 0.5 * c.stiffness_n_m * (y[c.a] - y[c.b]).powi(2))
            .sum();
        bodies + springs
    }

    /// Whether this is a wheel whose sectors are alike (bodies, contacts, couplings, forcing
    /// amplitudes) and forced as a travelling wave (sector s delayed by s·eo/N of a turn
    /// behind sector 0): then one sector with a twisted seam stands for every sector.
    pub fn is_cyclic_symmetric(&self) -> bool {
        let sec = &self.sectors;
        let Seam::Cyclic { engine_order } = sec.seam else {
            return false;
        };
        let n = sec.count.max(1);
        let forcing = |b: usize| self.forcing.iter().find(|f| f.body == b);
        let (bodies, contacts, couplings) = (
            sec.members(&sec.of_body),
            sec.members(&sec.of_contact),
            sec.members(&sec.of_coupling),
        );
        let (b0, c0, k0) = (&bodies[0], &contacts[0], &couplings[0]);
        (1..n).all(|s| {
            let (bs, cs, ks) = (&bodies[s], &contacts[s], &couplings[s]);
            let delay = (engine_order % n as u64 * s as u64 % n as u64) as f64 / n as f64;
            bs.len() == b0.len()
                && cs.len() == c0.len()
                && ks.len() == k0.len()
                && bs.iter().zip(b0).all(|(&i, &j)| {
                    self.bodies[i] == self.bodies[j]
                        && match (forcing(i), forcing(j)) {
                            (None, None) => true,
                            (Some(fi), Some(fj)) => {
                                let d = (fi.delay_turns - fj.delay_turns - delay).rem_euclid(1.0);
                                fi.amplitude_n == fj.amplitude_n && d.min(1.0 - d) < 1e-12
                            }
                            _ => false,
                        }
                })
                && cs
                    .iter()
                    .zip(c0)
                    .all(|(&i, &j)| self.contacts[i].ft_n == self.contacts[j].ft_n)
                && ks.iter().zip(k0).all(|(&i, &j)| {
                    let (a, b) = (&self.couplings[i], &self.couplings[j]);
                    a.stiffness_n_m == b.stiffness_n_m && a.damping_ns_m == b.damping_ns_m
                })
        })
    }

    /// The largest friction force of any contact [N].
    pub fn max_ft_n(&self) -> f64 {
        self.contacts.iter().map(|c| c.ft_n).fold(0.0, f64::max)
    }
}

/// Adds `x` between bodies a and b: +x on the diagonal entries, −x off the diagonal.
/// Sparse rows of the matrix with `diagonal` to ground and each link (a, b, x) between a and b
/// (x on both diagonals, −x between), a pair's terms summed, columns ascending.
fn sparse_rows(
    diagonal: impl Iterator<Item = f64>,
    links: impl Iterator<Item = (usize, usize, f64)>,
) -> Vec<Vec<(usize, f64)>> {
    let mut rows: Vec<std::collections::BTreeMap<usize, f64>> = diagonal
        .enumerate()
        .map(|(i, x)| std::collections::BTreeMap::from([(i, x)]))
        .collect();
    for (a, b, x) in links {
        *rows[a].entry(a).or_default() += x;
        *rows[b].entry(b).or_default() += x;
        *rows[a].entry(b).or_default() -= x;
        *rows[b].entry(a).or_default() -= x;
    }
    rows.into_iter().map(|r| r.into_iter().collect()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::friction::Law;

    fn two_bodies() -> System {
        let body = Body {
            mass_kg: 0.2,
            stiffness_n_m: 1e5,
            damping_ns_m: 0.1,
        };
        System {
            bodies: vec![body, body],
            couplings: vec![Coupling {
                a: 0,
                b: 1,
                stiffness_n_m: 50.0,
                damping_ns_m: 0.0,
            }],
            contacts: vec![Contact {
                a: 0,
                b: 1,
                ft_n: 0.3,
            }],
            forcing: vec![],
            friction: Friction::new(Law::Tanh, 0.5, 0.0),
            sectors: Sectors {
                count: 1,
                of_body: vec![0, 0],
                of_contact: vec![0],
                of_coupling: vec![0],
                seam: Seam::Open,
            },
        }
    }

    /// The sparse rows, by hand: a body's own term and a link's on the diagonal, −(the pair's
    /// terms summed) between, columns ascending; the friction slope's damper where asked.
    #[test]
    fn sparse_rows_sum_a_pair_s_terms() {
        let mut s = two_bodies();
        s.couplings.push(s.couplings[0]);
        assert_eq!(
            s.stiffness_rows(false),
            vec![
                vec![(0, 1e5 + 100.0), (1, -100.0)],
                vec![(0, -100.0), (1, 1e5 + 100.0)]
            ]
        );
        assert_eq!(
            s.damping_rows(false),
            vec![vec![(0, 0.1), (1, 0.0)], vec![(0, 0.0), (1, 0.1)]]
        );
        let slope = 0.3 / 0.5;
        assert_eq!(s.damping_rows(true)[0], vec![(0, 0.1 + slope), (1, -slope)]);
        // (Tanh has no tangential spring: the contact adds none.)
        assert_eq!(s.stiffness_rows(true), s.stiffness_rows(false));
    }

    #[test]
    fn couplings_enter_stiffness_as_a_symmetric_pair() {
        let (m, d, k) = two_bodies().linear_matrices();
        assert_eq!(m[(0, 0)], 0.2);
        assert_eq!(d[(1, 1)], 0.1);
        assert_eq!(k[(0, 0)], 1e5 + 50.0);
        assert_eq!(k[(0, 1)], -50.0);
        assert_eq!(k, k.transpose());
    }

    #[test]
    fn friction_slope_is_a_damper_between_the_contact_bodies() {
        let d = two_bodies().damping_with_friction_slope().unwrap();
        assert!((d[(0, 1)] + 0.3 / 0.5).abs() < 1e-15);
        assert!((d[(0, 0)] - (0.1 + 0.3 / 0.5)).abs() < 1e-15);
    }

    #[test]
    fn stored_energy_counts_the_coupling_spring() {
        let s = two_bodies();
        let e = s.stored_energy(&[1e-3, -1e-3], &[0.0, 0.0]);
        let expect = 2.0 * 0.5 * 1e5 * 1e-6 + 0.5 * 50.0 * 4e-6;
        assert!((e - expect).abs() < 1e-15);
    }
}
