//! Stability of a harmonic-balance solution of a smooth friction law by Hill's method: the
//! Floquet exponents λ of the linearised periodic system M ÿ + (D + C(t)) ẏ + K y = 0, where
//! C(t) = Σ_contacts Ft·s'(v_rel(t))·(e_a − e_b)(e_a − e_b)ᵀ is the friction slope along the
//! solution, from a perturbation y = e^{λt}·p(t) with p periodic.
//!
//! p is expanded in the odd harmonics −K … K, C(t) is projected onto them by quadrature on the
//! balance's samples, and the quadratic eigenvalue problem λ²A₂ + λA₁ + A₀ = 0 is solved in
//! companion form. The odd harmonics suffice, exactly: the slope of an odd-harmonic motion
//! repeats every half period (s′ is even), so it couples harmonic k only to k ± 2j, and the
//! even harmonics' problem is the odd one's shifted by iω (of the wave number p + eo on a
//! wheel, below) — the same exponents, at half the size (an eighth of the cost). Of the
//! eigenvalues (each physical exponent appears shifted by 2i·kω), the 2n with the smallest
//! |Im λ| are the physical ones; the multipliers are e^{λT}. It needs no time integration and
//! holds only where the friction force is a smooth function of the velocity (no stick).
//!
//! **A tuned wheel splits by wave number.** Its travelling wave is invariant under "one sector
//! on, σ = eo/N of a period later", so the perturbations split into Bloch waves: sector s moves
//! as δy_s(t) = e^{λt}·e^{2πi·p·s/N}·q(t − sσ) with one sector's periodic q, p = 0 … N − 1. Its
//! harmonic k is then a wave of wave number eo·k − p: the neighbour's perturbation is the
//! sector's turned by e^{2πi(p − k·eo)/N}, as in the cyclic balance. Each p is one sector's
//! problem of n_s(K + 1) unknowns, and together they are the whole wheel's exactly (N
//! problems of one sector instead of one of N sectors: N² times cheaper). The wave numbers
//! p and N − p are complex conjugates (the same real motion), so p = 0 … N/2 are solved. A
//! block's motion holds the wave numbers eo − p and eo + p (in the forcing's sense of travel,
//! beside the forcing's eo): p = 0 is the travelling wave's own pattern, and a wheel that
//! loses stability at p ≠ 0 does so towards other nodal diameters (localisation).

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix};
use rayon::prelude::*;

use super::aft::Aft;
use super::stability::Leading;
use crate::model::system::{Seam, SectorEnd, SectorZero, System};

/// The least stable Floquet multiplier found by Hill's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeastStable {
    /// Its modulus |μ| = e^{Re λ·T}.
    pub multiplier: f64,
    /// Its angle |arg μ| = |Im λ·T| folded into [0, π] [rad].
    pub angle_rad: f64,
    /// The wave-number offset p from the engine order of the perturbation (0 … N/2; 0 on a
    /// system solved whole).
    pub wave_offset: usize,
}

/// Where one end of a contact or coupling is: a body of the cell and whether it sits in the
/// next sector (across the seam, turned by the Bloch phase).
type End = SectorEnd;

/// The bodies Hill's method solves together: one sector of a tuned wheel (its contacts and
/// couplings reaching into the next sector), or the whole system.
#[derive(Debug, Clone)]
struct Cell {
    /// System index of each of the cell's bodies.
    bodies: Vec<usize>,
    /// Each contact's system index and ends.
    contacts: Vec<(usize, End, End)>,
    /// Each coupling's system index and ends.
    couplings: Vec<(usize, End, End)>,
    /// Sectors N (1 for the whole system) and engine order (0 for the whole system).
    count: usize,
    engine_order: u64,
}

impl Cell {
    /// The whole system as one cell.
    fn whole(system: &System) -> Self {
        let end = |b: usize| End {
            local: b,
            next: false,
        };
        Cell {
            bodies: (0..system.dof()).collect(),
            contacts: (system.contacts.iter().enumerate())
                .map(|(i, c)| (i, end(c.a), end(c.b)))
                .collect(),
            couplings: (system.couplings.iter().enumerate())
                .map(|(i, c)| (i, end(c.a), end(c.b)))
                .collect(),
            count: 1,
            engine_order: 0,
        }
    }

    /// Sector 0 of a tuned wheel (`None` if `system` is not one, or a contact of sector 0
    /// reaches further than the next sector).
    fn sector(system: &System) -> Option<Self> {
        let sec = &system.sectors;
        let Seam::Cyclic { engine_order } = sec.seam else {
            return None;
        };
        if !system.is_cyclic_symmetric() || sec.count < 2 {
            return None;
        }
        let zero = SectorZero::of(system)?;
        Some(Cell {
            bodies: zero.bodies,
            contacts: zero.contacts,
            couplings: zero.couplings,
            count: sec.count,
            engine_order,
        })
    }

    /// The Bloch phase factor of harmonic k at wave number p: e^{2πi(p − k·eo)/N}.
    fn phase(&self, p: usize, k: i64) -> Complex<f64> {
        let n = self.count as i64;
        let turns = (p as i64 - k * (self.engine_order % self.count as u64) as i64).rem_euclid(n);
        let (s, c) = (TAU * turns as f64 / n as f64).sin_cos();
        Complex::new(c, s)
    }
}

/// Hill's method on a cell of at most this many bodies (its companion matrix has
/// 2n(K + 1) rows).
pub const MAX_CELL_BODIES: usize = 3;

/// The number of bodies of the cell Hill's method solves (one sector of a tuned wheel where
/// `per_sector`, else the whole system); `None` for a law that sticks.
pub fn cell_bodies(system: &System, per_sector: bool) -> Option<usize> {
    cell_of(system, per_sector).map(|c| c.bodies.len())
}

/// The least stable Floquet multiplier by Hill's method with the odd perturbation harmonics
/// −`k_max` … `k_max` of the periodic solution whose bodies have the odd-harmonic
/// `coefficients` ((a_h, b_h) per harmonic of `aft`, every body in system order) at Ω: per wave
/// number on one sector where `per_sector` and the system is a tuned wheel, else of the whole
/// system. `None` if the law sticks (use the monodromy there), the cell has more than
/// [`MAX_CELL_BODIES`] bodies, or an eigenvalue problem fails.
pub fn least_stable(
    system: &System,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    omega: f64,
    k_max: usize,
    per_sector: bool,
) -> Option<LeastStable> {
    if cell_of(system, per_sector)?.bodies.len() > MAX_CELL_BODIES {
        return None;
    }
    let blocks = exponents(system, aft, coefficients, omega, k_max, per_sector)?;
    let period = TAU / omega;
    let (wave_offset, lead) = blocks
        .iter()
        .filter_map(|(p, ls)| {
            let top = ls.iter().copied().max_by(|a, b| a.re.total_cmp(&b.re))?;
            Some((*p, top))
        })
        .fold(None, |a: Option<(usize, Complex<f64>)>, b| match a {
            Some(a) if a.1.re >= b.1.re => Some(a),
            _ => Some(b),
        })
        .unwrap_or((0, Complex::new(f64::NEG_INFINITY, 0.0)));
    let mu = Leading::of_exponent(lead, period);
    mu.modulus.is_finite().then_some(LeastStable {
        multiplier: mu.modulus,
        angle_rad: mu.angle_rad,
        wave_offset,
    })
}

/// The largest Floquet multiplier modulus of [`least_stable`] on the whole system.
pub fn largest_multiplier(
    system: &System,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    omega: f64,
    k_max: usize,
) -> Option<f64> {
    least_stable(system, aft, coefficients, omega, k_max, false).map(|l| l.multiplier)
}

/// The cell Hill's method solves: one sector of a tuned wheel where `per_sector`, else the
/// whole system; `None` for a law that sticks.
fn cell_of(system: &System, per_sector: bool) -> Option<Cell> {
    if system.friction.jumps_at_zero() || system.friction.tangential_stiffness().is_some() {
        return None;
    }
    Some(match per_sector {
        true => Cell::sector(system).unwrap_or_else(|| Cell::whole(system)),
        false => Cell::whole(system),
    })
}

/// The physical Floquet exponents λ [1/s] per wave number p (0 … N/2; only p = 0 for the
/// whole system), 2n_s of them each, smallest |Im λ| first; `None` if the law sticks or an
/// eigenvalue problem fails. (The whole wheel's exponents are these and, for 0 < p < N/2,
/// their complex conjugates, the wave numbers N − p.)
pub fn exponents(
    system: &System,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    omega: f64,
    k_max: usize,
    per_sector: bool,
) -> Option<Vec<(usize, Vec<Complex<f64>>)>> {
    let odd: Vec<i64> = (-(k_max as i64)..=k_max as i64)
        .filter(|k| k % 2 != 0)
        .collect();
    exponents_over(system, aft, coefficients, omega, &odd, per_sector)
}

/// [`exponents`] with the perturbation harmonics `ks`.
fn exponents_over(
    system: &System,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    omega: f64,
    ks: &[i64],
    per_sector: bool,
) -> Option<Vec<(usize, Vec<Complex<f64>>)>> {
    let cell = cell_of(system, per_sector)?;
    let m_max = ks.iter().map(|k| k.abs()).max().unwrap_or(0) * 2;
    let slopes = slope_spectra(system, &cell, aft, coefficients, omega, m_max);
    // The wave numbers are independent problems: in parallel on a wheel.
    (0..=cell.count / 2)
        .into_par_iter()
        .map(|p| Some((p, block_exponents(system, &cell, &slopes, omega, ks, p)?)))
        .collect()
}

/// Each contact's friction slope C(τ) = Ft·s′(v_rel) along the solution as its complex
/// Fourier coefficients c_m, m = −`m_max` … `m_max` (index m + m_max), by quadrature on the
/// samples.
fn slope_spectra(
    system: &System,
    cell: &Cell,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    omega: f64,
    m_max: i64,
) -> Vec<Vec<Complex<f64>>> {
    let ns = aft.samples();
    let harmonics = aft.harmonics();
    let velocity = |i: usize, tau: f64| -> f64 {
        let x = &coefficients[i];
        (harmonics.iter().enumerate())
            .map(|(k, &h)| {
                let (s, c) = (h * tau).sin_cos();
                h * omega * (-x[2 * k] * s + x[2 * k + 1] * c)
            })
            .sum()
    };
    cell.contacts
        .iter()
        .map(|&(i, _, _)| {
            let c = &system.contacts[i];
            let mut spectrum = vec![Complex::new(0.0, 0.0); 2 * m_max as usize + 1];
            if c.ft_n <= 0.0 {
                return spectrum;
            }
            for j in 0..ns {
                let tau = TAU * j as f64 / ns as f64;
                let slope = c.ft_n
                    * system
                        .friction
                        .ds_dv(velocity(c.a, tau) - velocity(c.b, tau));
                for m in -m_max..=m_max {
                    let (s, co) = (m as f64 * tau).sin_cos();
                    spectrum[(m + m_max) as usize] += Complex::new(co, -s) * (slope / ns as f64);
                }
            }
            spectrum
        })
        .collect()
}

/// The 2n_s physical exponents of wave number p: the companion form of
/// λ²A₂ + λA₁ + A₀ on the unknowns Q_{k,i} (harmonic k of `ks`, cell body i).
fn block_exponents(
    system: &System,
    cell: &Cell,
    slopes: &[Vec<Complex<f64>>],
    omega: f64,
    ks: &[i64],
    p: usize,
) -> Option<Vec<Complex<f64>>> {
    let ns = cell.bodies.len();
    let size = ns * ks.len();
    let m_max = (slopes.first().map_or(1, |s| s.len()) as i64 - 1) / 2;
    let at = |ki: usize, i: usize| ki * ns + i;
    let zero = Complex::new(0.0, 0.0);
    let mut a1 = DMatrix::from_element(size, size, zero);
    let mut a0 = DMatrix::from_element(size, size, zero);
    // An end's factor in harmonic ks[ki]: 1 in the cell, the Bloch phase in the next sector
    // (each harmonic's phase found once).
    let phases: Vec<Complex<f64>> = ks.iter().map(|&k| cell.phase(p, k)).collect();
    let factor = |e: End, ki: usize| {
        if e.next {
            phases[ki]
        } else {
            Complex::new(1.0, 0.0)
        }
    };
    for (ki, &k) in ks.iter().enumerate() {
        let iw = Complex::new(0.0, k as f64 * omega);
        for (i, &b) in cell.bodies.iter().enumerate() {
            let body = &system.bodies[b];
            let r = at(ki, i);
            a1[(r, r)] += iw * (2.0 * body.mass_kg) + body.damping_ns_m;
            a0[(r, r)] += iw * iw * body.mass_kg + iw * body.damping_ns_m + body.stiffness_n_m;
        }
        // A coupling adds conj(r)·(k + iω·d)·rᵀ, r = e_a·f_a − e_b·f_b its relative motion.
        for &(c, ea, eb) in &cell.couplings {
            let cp = &system.couplings[c];
            let ends = [(ea, 1.0), (eb, -1.0)];
            for (e1, s1) in ends {
                for (e2, s2) in ends {
                    let f = (factor(e1, ki)).conj() * factor(e2, ki) * (s1 * s2);
                    let (r, q) = (at(ki, e1.local), at(ki, e2.local));
                    a1[(r, q)] += f * cp.damping_ns_m;
                    a0[(r, q)] += f * (iw * cp.damping_ns_m + cp.stiffness_n_m);
                }
            }
        }
    }
    // Friction: block (k, l) += c_{k−l}·conj(r_k)·r_lᵀ·(λ + ilω).
    for (spectrum, &(_, ea, eb)) in slopes.iter().zip(&cell.contacts) {
        let ends = [(ea, 1.0), (eb, -1.0)];
        for (ki, &k) in ks.iter().enumerate() {
            for (li, &l) in ks.iter().enumerate() {
                let c = spectrum[(k - l + m_max) as usize];
                if c == zero {
                    continue;
                }
                let il = Complex::new(0.0, l as f64 * omega);
                for (e1, s1) in ends {
                    for (e2, s2) in ends {
                        let g = c * factor(e1, ki).conj() * factor(e2, li) * (s1 * s2);
                        let (r, q) = (at(ki, e1.local), at(li, e2.local));
                        a1[(r, q)] += g;
                        a0[(r, q)] += g * il;
                    }
                }
            }
        }
    }
    // Companion [[0, I], [−A₂⁻¹A₀, −A₂⁻¹A₁]], A₂ the diagonal masses.
    let mut companion = DMatrix::from_element(2 * size, 2 * size, zero);
    for r in 0..size {
        companion[(r, size + r)] = Complex::new(1.0, 0.0);
        let mass = system.bodies[cell.bodies[r % ns]].mass_kg;
        if mass <= 0.0 {
            return None;
        }
        for q in 0..size {
            companion[(size + r, q)] = -a0[(r, q)] / mass;
            companion[(size + r, size + q)] = -a1[(r, q)] / mass;
        }
    }
    // The eigenvalues alone (no Schur vectors).
    let mut all: Vec<Complex<f64>> = companion.eigenvalues()?.iter().copied().collect();
    all.sort_by(|a, b| a.im.abs().total_cmp(&b.im.abs()));
    all.truncate(2 * ns);
    all.iter().all(|l| l.re.is_finite()).then_some(all)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::Params;
    use crate::model::topology;
    use crate::sim::hb::{Hb, HbSettings};

    /// Every block's exponents over the odd perturbation harmonics and over all of them, at
    /// the solution of `sets` at `f_hz`, the real parts sorted.
    fn both(sets: &[(&str, &str)], f_hz: f64, per_sector: bool) -> (Vec<f64>, Vec<f64>) {
        let mut p = Params::default();
        for (k, v) in sets {
            p.set(k, v).unwrap();
        }
        p.set("f_start", &f_hz.to_string()).unwrap();
        p.set("f_end", &f_hz.to_string()).unwrap();
        let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
        let balance = hb.balance().clone();
        let q = hb.map(|r| r.unwrap()).next().unwrap();
        let (system, w) = (topology::build(&p), TAU * q.point.f_hz);
        let x = balance.expand(&q.coefficients);
        let all: Vec<i64> = (-7..=7).collect();
        let odd: Vec<i64> = (-7..=7).filter(|k: &i64| k % 2 != 0).collect();
        let re = |ks: &[i64]| {
            let blocks = exponents_over(&system, balance.aft(), &x, w, ks, per_sector).unwrap();
            let mut r: Vec<f64> = blocks
                .iter()
                .flat_map(|b| b.1.iter().map(|l| l.re))
                .collect();
            r.sort_by(f64::total_cmp);
            r
        };
        (re(&odd), re(&all))
    }

    #[test]
    fn the_odd_perturbation_harmonics_hold_every_exponent() {
        // The slope Ft·s′(v) of an odd-harmonic motion repeats every half period (s′ is even),
        // so it couples harmonic k only to k ± 2j: the Hill problem splits exactly into the odd
        // and the even harmonics, and the even ones are the odd ones of the wave number p + eo
        // shifted by iω (the same exponents). The odd harmonics alone give what all give, on a
        // couple, a falling law and a wheel's wave numbers.
        for (sets, f, per_sector) in [
            (
                &[("law", "tanh"), ("vr", "0.02"), ("ratio", "0.7")][..],
                112.43,
                false,
            ),
            (
                &[
                    ("model", "element"),
                    ("law", "atan"),
                    ("vr", "0.05"),
                    ("rise", "-1"),
                ][..],
                112.61,
                false,
            ),
            (
                &[
                    ("model", "ring"),
                    ("blades", "6"),
                    ("eo", "2"),
                    ("law", "tanh"),
                    ("vr", "0.02"),
                ][..],
                113.3,
                true,
            ),
        ] {
            let (odd, all) = both(sets, f, per_sector);
            assert_eq!(odd.len(), all.len());
            for (a, b) in odd.iter().zip(&all) {
                assert!(
                    (a - b).abs() < 1e-6 * b.abs().max(1.0),
                    "{sets:?}: {a} vs {b}"
                );
            }
        }
    }
}
