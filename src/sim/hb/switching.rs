//! Stability of a harmonic-balance solution with Jenkins contacts from the exact monodromy of
//! its linearisation, without time integration.
//!
//! A Jenkins contact (a spring kt in series with a slider Ft) is stuck or slipping; between
//! switches the linearised motion about the periodic solution is linear with constant
//! coefficients, state z = (δy, δẏ, δw) with each contact's slider position w:
//! - stuck: δg = kt·(δu − δw) acts on its bodies and δẇ = 0;
//! - slipping: g = ±Ft exactly, so δg = 0, and the slider follows, δẇ = δu̇.
//!
//! The switches come from the solution: slip → stick where u̇ reverses (u̇ = 0 there, so a
//! shift of the instant moves w only at second order: z is continuous), stick → slip where
//! |g| reaches Ft (the force stays continuous and the shift of the instant resets the slider,
//! δw := δu, the saltation of this switch). Each switch instant is located between the samples
//! of the period on the solution's harmonics ([`locate_root`]). The monodromy is the product of
//! the intervals' matrix exponentials and the resets, Φ = Π R_i·exp(A_i·Δt_i), and its
//! spectral radius the largest Floquet multiplier. A contact that never slips keeps its
//! slider anywhere (a neutral direction, multiplier 1), as the full dynamics does.

use std::f64::consts::TAU;

use nalgebra::DMatrix;

use super::aft::Aft;
use super::bloch::{Split, Wave};
use super::expm;
use super::jenkins;
use super::stability::{Leading, leading_beside};

/// How closely a switch between two samples is located (a fraction of their interval).
const ROOT_TOLERANCE: f64 = 1.0 / (1u64 << 40) as f64;

/// At most this many evaluations locate one switch (the Illinois rule needs about a dozen).
const MAX_ROOT_STEPS: usize = 100;

/// A contact stuck all period whose force comes within this fraction of Ft grazes its limit.
const GRAZE: f64 = 1e-6;

/// One contact's switch: its instant in the period τ ∈ [0, 2π), the contact, and whether the
/// contact starts to slip (else it sticks).
#[derive(Debug, Clone, Copy)]
struct Switch {
    tau: f64,
    contact: usize,
    slips: bool,
}

/// The largest Floquet multiplier modulus of the periodic solution with the odd-harmonic body
/// coefficients of `split` ((a_h, b_h) per harmonic of `aft`) at Ω, for a system whose
/// contacts follow the Jenkins law; `None` for any other law or a singular mass. `split` is
/// the system split into the Bloch waves of a cell where it is a tuned wheel
/// ([`Split::new`]), moving with the solution. A contact that never slips keeps its slider
/// anywhere: the multiplier 1, by structure.
pub fn largest_multiplier(split: &Split, aft: &Aft, omega: f64) -> Option<f64> {
    multiplier(split, aft, omega, false).map(|(mu, _)| mu.modulus)
}

/// The largest multiplier modulus of the motion beside the sliders of the contacts that
/// never slip (each a multiplier 1 by structure: a neutral direction, not a sign of
/// stability or its loss), and how many such contacts there are (counted once per wave
/// solved on a split wheel).
pub fn motion_multiplier(split: &Split, aft: &Aft, omega: f64) -> Option<(Leading, usize)> {
    multiplier(split, aft, omega, true)
}

/// [`largest_multiplier`], or where `beside` [`motion_multiplier`]: each wave's monodromy
/// over one step of the cell's turn, turned back, its spectral radius (beside the sliders of
/// the contacts that never slip) to the power of the steps.
fn multiplier(split: &Split, aft: &Aft, omega: f64, beside: bool) -> Option<(Leading, usize)> {
    let switches = switches(split, aft)?;
    let steps = split.steps(&switches.events());
    let contacts = if beside {
        switches.never_slip().count()
    } else {
        0
    };
    split.largest(|q, wave| {
        let (phi, mut never_slip) = monodromy(wave, &switches, omega, TAU / steps as f64)?;
        let g = split.unturn(q, wave, phi, &switches.contacts, steps);
        if !beside {
            never_slip.clear();
        }
        let mut conserved = DMatrix::zeros(never_slip.len(), g.ncols());
        for (r, &slot) in never_slip.iter().enumerate() {
            conserved[(r, slot)] = 1.0;
        }
        let mu = split.over_period(q, leading_beside(g, &conserved)?, steps);
        Some((mu, contacts))
    })
}

/// The switches of one period, found on the split's cell.
struct Switches {
    /// The contacts' tangential stiffness kt [N/m].
    kt: f64,
    /// The cell's contacts with friction.
    contacts: Vec<usize>,
    /// The switches in order.
    list: Vec<Switch>,
    /// Per contact of `contacts`, whether it is stuck at τ = 0.
    stuck_at_zero: Vec<bool>,
}

impl Switches {
    /// Each switch's instant, contact of the cell and whether it slips, for [`Split::steps`].
    fn events(&self) -> Vec<(f64, usize, bool)> {
        (self.list.iter())
            .map(|s| (s.tau, self.contacts[s.contact], s.slips))
            .collect()
    }

    /// The contacts (indices into `contacts`) stuck at τ = 0 that never switch.
    fn never_slip(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.contacts.len())
            .filter(|&q| self.stuck_at_zero[q] && !self.list.iter().any(|s| s.contact == q))
    }
}

/// The Jenkins contacts' switches along the solution of `split`'s cell.
fn switches(split: &Split, aft: &Aft) -> Option<Switches> {
    let system = &split.cell;
    let coefficients = &split.coefficients;
    let kt = system.friction.tangential_stiffness()?;
    let contacts: Vec<usize> = (0..system.contacts.len())
        .filter(|&c| system.contacts[c].ft_n > 0.0)
        .collect();
    let nc = contacts.len();
    let harmonics = aft.harmonics();
    // The relative displacement of contact c at phase τ, and its derivative by τ.
    let relative = |c: usize, tau: f64| -> (f64, f64) {
        let ct = &system.contacts[c];
        let (xa, xb) = (&coefficients[ct.a], &coefficients[ct.b]);
        let (mut u, mut du) = (0.0, 0.0);
        for (k, &h) in harmonics.iter().enumerate() {
            let (s, co) = (h * tau).sin_cos();
            let (a, b) = (xa[2 * k] - xb[2 * k], xa[2 * k + 1] - xb[2 * k + 1]);
            u += a * co + b * s;
            du += h * (-a * s + b * co);
        }
        (u, du)
    };
    let ns = aft.samples();
    let step = TAU / ns as f64;
    let mut switches = Vec::new();
    let mut stuck_at_zero = vec![false; nc];
    for (q, &c) in contacts.iter().enumerate() {
        let ct = &system.contacts[c];
        let ft = ct.ft_n;
        // On the samples from the tables; `relative` evaluates between them.
        let du: Vec<f64> = coefficients[ct.a]
            .iter()
            .zip(&coefficients[ct.b])
            .map(|(a, b)| a - b)
            .collect();
        let u = aft.synthesise(&du);
        let march = jenkins::hysteresis(&u, ft, kt);
        let stuck = |j: usize| march.anchor[j].is_some();
        stuck_at_zero[q] = stuck(0);
        for j in 0..ns {
            let next = (j + 1) % ns;
            if stuck(j) == stuck(next) {
                continue;
            }
            let (lo, hi) = (j as f64 * step, (j + 1) as f64 * step);
            let tau = if stuck(j) {
                // Stick → slip: |g| reaches Ft; g = kt·(u − u_r) ± Ft from the last reversal,
                // whose force is the sample's own.
                let g_j = march.g[j];
                let u_j = u[j];
                let sign = march.g[next].signum();
                locate_root(lo, hi, |t| {
                    sign * (g_j + kt * (relative(c, t).0 - u_j)) - ft
                })
            } else {
                // Slip → stick: u̇ reverses, after the last slipping sample or just before it.
                let speed = |t: f64| relative(c, t).1;
                let (a, b) = if speed(lo).signum() != speed(hi).signum() || j == 0 {
                    (lo, hi)
                } else {
                    (lo - step, lo)
                };
                locate_root(a, b, speed)
            };
            switches.push(Switch {
                tau,
                contact: q,
                slips: stuck(j),
            });
        }
        // A contact that only grazes its limit (stuck throughout, its force reaching ±Ft at
        // the turning points of u) is the limit of a vanishing slip: a reset δw := δu at each
        // turning point, as a perturbation that pushes it over slips.
        let (umax, umin) = u
            .iter()
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(a, b), &v| {
                (a.max(v), b.min(v))
            });
        let grazes = kt * (umax - umin) >= 2.0 * ft * (1.0 - GRAZE);
        if grazes && (0..ns).all(stuck) {
            for extreme in [umax, umin] {
                let j = u.iter().position(|&v| v == extreme).unwrap_or(0);
                let speed = |t: f64| relative(c, t).1;
                let (lo, hi) = ((j as f64 - 1.0) * step, (j as f64 + 1.0) * step);
                let tau = locate_root(lo, hi, speed).rem_euclid(TAU);
                for slips in [true, false] {
                    switches.push(Switch {
                        tau,
                        contact: q,
                        slips,
                    });
                }
            }
        }
    }
    switches.sort_by(|a, b| a.tau.total_cmp(&b.tau));
    Some(Switches {
        kt,
        contacts,
        list: switches,
        stuck_at_zero,
    })
}

/// The monodromy Φ of `wave` over the state (δy, δẏ, δw) (each contact's slider with as many
/// coordinates as its rows) along `switches` from τ = 0 to `horizon` (the period, or the step
/// of the cell's turn [`Split::steps`]), and the slider slots of the contacts that never slip.
fn monodromy(
    wave: &Wave,
    switches: &Switches,
    omega: f64,
    horizon: f64,
) -> Option<(DMatrix<f64>, Vec<usize>)> {
    let (n, kt) = (wave.dof, switches.kt);
    let rows: Vec<&DMatrix<f64>> = switches.contacts.iter().map(|&c| &wave.rows[c]).collect();
    // Contact q's slider slots.
    let mut slots = Vec::with_capacity(rows.len());
    let mut dim = 2 * n;
    for r in &rows {
        slots.push(dim..dim + r.nrows());
        dim += r.nrows();
    }
    let never_slip: Vec<usize> = switches
        .never_slip()
        .flat_map(|q| slots[q].clone())
        .collect();
    // Each row's nonzero entries (two for a real wave's contact, at most four else).
    let sparse: Vec<Vec<Vec<(usize, f64)>>> = (rows.iter())
        .map(|r| {
            (0..r.nrows())
                .map(|i| {
                    (0..n)
                        .filter(|&j| r[(i, j)] != 0.0)
                        .map(|j| (j, r[(i, j)]))
                        .collect()
                })
                .collect()
        })
        .collect();
    // The state of an interval: the bodies' (δy, δẏ) and the stuck contacts' sliders, which
    // stay where they are. A slipping contact's slider is no state of its own: its force stays
    // ±Ft and it follows, δw = δu. Its rows of Φ are set to δu's as it sticks (where it is
    // frozen) and at the end of the period; between, they are stale. (The reset δw := δu at
    // stick → slip is this.) A contact slipping at τ = 0 starts so: Φ(0) = I with its rows
    // δu's, which leaves the directions δw ≠ δu of slipping sliders out (multipliers 0).
    let generator = |active: &[usize]| -> DMatrix<f64> {
        let width: usize = active.iter().map(|&q| rows[q].nrows()).sum();
        let d = 2 * n + width;
        let mut k = wave.stiffness.clone();
        let mut pull = DMatrix::zeros(n, width);
        let mut at = 0;
        for &q in active {
            // kt·RᵀR on the stiffness, kt·Rᵀ pulling from the sliders.
            for row in &sparse[q] {
                for &(i, a) in row {
                    for &(j, b) in row {
                        k[(i, j)] += kt * a * b;
                    }
                    pull[(i, at)] = kt * a;
                }
                at += 1;
            }
        }
        let mut a = DMatrix::zeros(d, d);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n))
            .copy_from(&(-&wave.inv_mass * &k));
        a.view_mut((n, n), (n, n))
            .copy_from(&(-&wave.inv_mass * &wave.damping));
        a.view_mut((n, 2 * n), (n, width))
            .copy_from(&(&wave.inv_mass * &pull));
        a
    };
    let follow = |phi: &mut DMatrix<f64>, q: usize| {
        for (l, row) in sparse[q].iter().enumerate() {
            let slot = slots[q].start + l;
            phi.row_mut(slot).fill(0.0);
            for &(i, a) in row {
                let moved = phi.row(i) * a;
                let mut target = phi.row_mut(slot);
                target += moved;
            }
        }
    };
    let nc = rows.len();
    let mut stuck = switches.stuck_at_zero.clone();
    let mut phi = DMatrix::<f64>::identity(dim, dim);
    for q in (0..nc).filter(|&q| !stuck[q]) {
        follow(&mut phi, q);
    }
    let mut tau = 0.0;
    let before = switches.list.iter().take_while(|s| s.tau < horizon);
    for s in before.chain(std::iter::once(&Switch {
        tau: horizon,
        contact: usize::MAX,
        slips: false,
    })) {
        let dt = (s.tau - tau) / omega;
        if dt > 0.0 {
            let active: Vec<usize> = (0..nc).filter(|&q| stuck[q]).collect();
            let kept: Vec<usize> = (0..2 * n)
                .chain(active.iter().flat_map(|&q| slots[q].clone()))
                .collect();
            let e = expm::exp_mechanical(&(generator(&active) * dt), n, omega);
            // The sliders' rows of e are the identity's: only (δy, δẏ) move.
            let moved = e.rows(0, 2 * n) * phi.select_rows(&kept);
            phi.rows_mut(0, 2 * n).copy_from(&moved);
        }
        tau = s.tau;
        if s.contact == usize::MAX {
            break;
        }
        stuck[s.contact] = !s.slips;
        if !s.slips {
            follow(&mut phi, s.contact);
        }
    }
    for q in (0..nc).filter(|&q| !stuck[q]) {
        follow(&mut phi, q);
    }
    Some((phi, never_slip))
}

/// The root of `f` in [lo, hi] where f changes sign (or the end nearer to it), to 2⁻⁴⁰ of
/// the interval: false position with the Illinois rule (the end kept twice in a row has its
/// value halved, so both ends close in), a dozen evaluations for a smooth f where bisection
/// takes forty.
pub(super) fn locate_root(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    let (mut fa, mut fb) = (f(a), f(b));
    if fa == 0.0 {
        return a;
    }
    if fa.signum() == fb.signum() {
        return if fa.abs() < fb.abs() { a } else { b };
    }
    let tolerance = (hi - lo).abs() * ROOT_TOLERANCE;
    // Which end the last step moved: −1 the low, +1 the high.
    let mut moved = 0;
    for _ in 0..MAX_ROOT_STEPS {
        if (b - a).abs() <= tolerance {
            break;
        }
        let mut x = (a * fb - b * fa) / (fb - fa);
        if !(x > a.min(b) && x < a.max(b)) {
            x = 0.5 * (a + b);
        }
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if fx.signum() == fa.signum() {
            (a, fa) = (x, fx);
            if moved == -1 {
                fb *= 0.5;
            }
            moved = -1;
        } else {
            (b, fb) = (x, fx);
            if moved == 1 {
                fa *= 0.5;
            }
            moved = 1;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::Params;
    use crate::model::topology;

    /// The direct Jenkins couple (kt 2000 N/m, Ft 0.3 N) moving as u = y1 − y2 = A·cos τ at
    /// 112 Hz: its motion's multiplier and how many contacts never slip.
    fn couple_at(amplitude_m: f64) -> (f64, usize) {
        let mut p = Params::default();
        for (k, v) in [("law", "jenkins"), ("kt", "2000"), ("ft", "0.3")] {
            p.set(k, v).unwrap();
        }
        let system = topology::build(&p);
        let aft = Aft::new(7, 256).unwrap();
        let mut x = vec![vec![0.0; 8]; 2];
        x[0][0] = 0.5 * amplitude_m;
        x[1][0] = -0.5 * amplitude_m;
        let (mu, never_slip) =
            motion_multiplier(&Split::new(&system, &x), &aft, TAU * 112.0).unwrap();
        (mu.modulus, never_slip)
    }

    #[test]
    fn a_grazing_contact_is_the_limit_of_a_vanishing_slip() {
        // kt·2A = 2Ft at A = Ft/kt = 0.15 mm. Below it the contact never slips (its slider a
        // neutral direction, set aside); just above it slips for a vanishing time. At the
        // limit itself it is judged from the slipping side: not neutral, and its multiplier
        // meets that of the smallest slips.
        let limit = 0.3 / 2000.0;
        let (_, never) = couple_at(0.9 * limit);
        assert_eq!(never, 1);
        let (graze, never) = couple_at((1.0 - 1e-8) * limit);
        assert_eq!(
            never, 0,
            "a grazing contact slips in the variational problem"
        );
        let (slip, never) = couple_at((1.0 + 1e-7) * limit);
        assert_eq!(never, 0);
        assert!((graze - slip).abs() < 1e-6, "graze {graze}, slip {slip}");
    }
}
