//! Stability of a harmonic-balance solution by its Floquet multipliers: the monodromy matrix
//! (how a small change of the state at τ = 0 has grown one period later) by finite differences
//! of the event-driven RK4 integrator, started on the solution. It integrates the real,
//! non-smooth dynamics, stick included, so it holds for every law (a stuck contact's
//! directions come out with multiplier 0); it also sees instabilities that break the
//! half-wave symmetry the odd-harmonic balance assumes.

use std::f64::consts::{PI, TAU};

use nalgebra::{Complex, DMatrix};

use crate::model::excitation::Chirp;
use crate::model::system::System;
use crate::sim::dynamics::{Layout, State};
use crate::sim::integrator::Integrator;

/// A multiplier modulus above 1 + this is called unstable. The tightest physical margin here is
/// the lightly damped blade's e^{−πb/(mω)} ≈ 0.9978 (tests/hb.rs checks the linear couple's to
/// 1e-5).
pub const MULTIPLIER_TOLERANCE: f64 = 1e-4;

/// The largest Floquet multiplier modulus of a periodic solution of any system, from its
/// state at τ = 0 (`y0` [m], `v0` [m/s] of every body, `jenkins_force_n` [N] of every
/// contact) at Ω, integrating with steps of about `dt_s` [s]: on a wheel the whole wheel's
/// stability, localised losses of the travelling wave included. `None` where the two
/// difference sizes disagree (a perturbed run lands in other contact modes).
///
/// The state is (y, ẏ) and, for every Jenkins contact stuck at τ = 0, its slider position w
/// (the spring's memory); a contact slipping at τ = 0 has w = u ∓ Ft/kt and keeps slipping in
/// every perturbed run, as rigid contacts keep the modes decided on the solution, so each
/// perturbed run starts in the solution's contact modes and the map is differentiable there.
pub fn largest_multiplier(
    system: &System,
    y0: &[f64],
    v0: &[f64],
    jenkins_force_n: &[f64],
    omega: f64,
    dt_s: f64,
) -> Option<f64> {
    leading_multiplier(system, y0, v0, jenkins_force_n, omega, dt_s).map(|l| l.modulus)
}

/// [`largest_multiplier`] with the multiplier's angle (see [`Leading`]).
pub fn leading_multiplier(
    system: &System,
    y0: &[f64],
    v0: &[f64],
    jenkins_force_n: &[f64],
    omega: f64,
    dt_s: f64,
) -> Option<Leading> {
    let on = crate::build_by_shape!(
        system,
        multiplier_on(system, y0, v0, jenkins_force_n, omega, dt_s)
    );
    crate::by_shape!(on, mu => mu)
}

/// [`largest_multiplier`] on the integrator of layout `L`.
fn multiplier_on<L: Layout>(
    system: &System,
    y0: &[f64],
    v0: &[f64],
    jenkins_force_n: &[f64],
    omega: f64,
    dt_s: f64,
) -> Option<Leading> {
    let layout = L::of(system)?;
    let n = y0.len();
    let period = TAU / omega;
    let steps = (period / dt_s).ceil().max(16.0) as u64;
    let h = period / steps as f64;
    let chirp = Chirp {
        theta0_rad: 0.0,
        omega0_rad_s: omega,
        alpha_rad_s2: 0.0,
        t0_s: 0.0,
    };
    let scale = y0
        .iter()
        .map(|v| v.abs())
        .chain(v0.iter().map(|v| v.abs() / omega))
        .fold(0.0, f64::max)
        .max(1e-9);
    let vmax = v0.iter().fold(0.0, |a: f64, x| a.max(x.abs())).max(1e-12);
    let may_stick: Vec<bool> = system
        .contacts
        .iter()
        .map(|c| (v0[c.a] - v0[c.b]).abs() <= 1e-6 * vmax)
        .collect();
    // The sliders' laws: Jenkins (kt), or the 2-D contact (kt and its normal side, whose
    // `jenkins_force_n` is the tangential force T).
    let kt = system
        .friction
        .tangential_stiffness()
        .or(system.friction.contact2d().map(|(kt, _)| kt));
    let normal = system.friction.contact2d().map(|(_, n)| n);
    let along = normal.map_or(1.0, |n| n.cos_alpha);
    // Jenkins and 2-D contacts stuck at τ = 0: their slider positions are state too.
    let stuck: Vec<usize> = match kt {
        Some(_) => (0..system.contacts.len())
            .filter(|&c| {
                let g = jenkins_force_n.get(c).copied().unwrap_or(0.0);
                let ct = &system.contacts[c];
                let limit = match normal {
                    Some(n) => {
                        let u = y0[ct.a] - y0[ct.b];
                        if n.load(ct.ft_n, u) <= 0.0 {
                            return false;
                        }
                        n.limit(ct.ft_n, u)
                    }
                    None => ct.ft_n,
                };
                g.abs() < limit * (1.0 - 1e-9)
            })
            .collect(),
        None => Vec::new(),
    };
    let dim = 2 * n + stuck.len();
    // Each contact's slider among the state's last entries, if stuck.
    let mut slot = vec![None; system.contacts.len()];
    for (q, &c) in stuck.iter().enumerate() {
        slot[c] = Some(q);
    }
    let run = |k: usize, d: f64| -> Vec<f64> {
        let mut s = State::from_slices(&layout, y0, v0);
        if k < n {
            s.y[k] += d;
        } else if k < 2 * n {
            s.v[k - n] += d * omega;
        }
        // Stuck: the solution's anchor (moved by d for the slider perturbed), so a perturbed
        // relative displacement stretches the spring; slipping: the force stays ±Ft (a 2-D
        // contact: beyond any limit in its sense, so that it slips on at its own).
        let forces: Vec<f64> = match kt {
            Some(kt) => system
                .contacts
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    let g = jenkins_force_n[i];
                    match slot[i] {
                        Some(q) => {
                            let du = (s.y[c.a] - y0[c.a]) - (s.y[c.b] - y0[c.b]);
                            let dw = if k == 2 * n + q { d } else { 0.0 };
                            g + kt * (along * du - dw)
                        }
                        None if normal.is_some() => f64::INFINITY.copysign(g),
                        None => c.ft_n * g.signum(),
                    }
                })
                .collect(),
            None => jenkins_force_n.to_vec(),
        };
        let mut it =
            Integrator::<L>::from_state(system, h, chirp, s, &may_stick, &forces).without_audit();
        if kt.is_none() {
            it = it.with_precise_events();
        }
        for _ in 0..steps {
            it.step();
        }
        let st = it.state();
        let mut out: Vec<f64> =
            st.y.as_ref()
                .iter()
                .copied()
                .chain(st.v.as_ref().iter().map(|v| v / omega))
                .collect();
        if let Some(kt) = kt {
            let g = it.eval_now().g;
            for &c in &stuck {
                let (a, b) = (system.contacts[c].a, system.contacts[c].b);
                let t = if normal.is_some() {
                    it.contact2d_now(c).0
                } else {
                    g[c]
                };
                out.push(along * (st.y[a] - st.y[b]) - t / kt);
            }
        }
        out
    };
    // Central differences at two sizes, 1e-5 and 1e-6 of the motion: where the map is
    // differentiable at the solution they agree (smooth laws, and Jenkins shrouds, to 1e-6);
    // where a perturbed run lands in other contact modes (rigid stick, some Jenkins elements)
    // the difference quotient grows like 1/d and no verdict is given.
    let monodromy = |d: f64| -> Option<Leading> {
        let mut m = DMatrix::zeros(dim, dim);
        for k in 0..dim {
            let (plus, minus) = (run(k, d), run(k, -d));
            for r in 0..dim {
                m[(r, k)] = (plus[r] - minus[r]) / (2.0 * d);
            }
        }
        leading(m)
    };
    let coarse = monodromy(1e-5 * scale)?;
    let fine = monodromy(1e-6 * scale)?;
    let larger = if coarse.modulus >= fine.modulus {
        coarse
    } else {
        fine
    };
    ((coarse.modulus - fine.modulus).abs() <= 0.1 * MULTIPLIER_TOLERANCE).then_some(larger)
}

/// The least stable eigenvalue of the monodromy `phi` beside the directions that it keeps by
/// structure: each row ℓ of `conserved` is a quantity the linearised motion conserves
/// (ℓ·Φ = ℓ, so Φ has the multiplier 1 for it), and its kernel is invariant. Φ·P, with P the
/// projection onto the common kernel, has the spectrum of Φ there and 0 elsewhere, so its
/// leading eigenvalue is that of the motion the conserved quantities leave.
pub fn leading_beside(phi: DMatrix<f64>, conserved: &DMatrix<f64>) -> Option<Leading> {
    if conserved.nrows() == 0 {
        return leading(phi);
    }
    let inverse = symmetric_pseudo_inverse(conserved * conserved.transpose())?;
    let n = phi.ncols();
    let projection = DMatrix::<f64>::identity(n, n) - conserved.transpose() * inverse * conserved;
    leading(phi * projection)
}

/// The pseudo-inverse of a symmetric positive semi-definite matrix (a Gram matrix): the
/// inverse on its range, eigenvalues below 1e-10 of the largest taken as 0. A closed ring of
/// stuck contacts, or of conserved offsets, is one more constraint than it has independent
/// ones; `None` for a matrix that is not finite.
pub fn symmetric_pseudo_inverse(g: DMatrix<f64>) -> Option<DMatrix<f64>> {
    if g.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let eigen = g.symmetric_eigen();
    let cut = 1e-10 * eigen.eigenvalues.amax();
    let inverted = eigen
        .eigenvalues
        .map(|l| if l > cut && l > 0.0 { 1.0 / l } else { 0.0 });
    let v = &eigen.eigenvectors;
    Some(v * DMatrix::from_diagonal(&inverted) * v.transpose())
}

/// The spectral radius of `m`. Gelfand's formula ρ = lim ‖Mᵏ‖^{1/k}, with k = 2²⁴ reached by
/// 24 normalised squarings, converges for any spectrum (a ring's monodromy has many equal
/// multipliers, each nodal diameter's pair, where the Schur iteration need not), but only to
/// ln C/k (C the scale of Mᵏ's transient: 1e-7, and 3.5e-6 on a monodromy with dozens of
/// multipliers within 1e-11 of each other). So ρ is taken from M's Schur form (up to 64
/// rows, checked against the bound ‖M⁸‖_F^{1/8}; or where the next fails), else from M on
/// the range of Mᵏ, the invariant subspace of
/// the largest multipliers to (|μ₂|/|μ₁|)ᵏ: the eigenvalues of Qᵀ·M·Q, Q its orthonormal
/// basis from a pivoted QR, up to 8 wide, checked invariant ([`dominant`]); either
/// gives ρ to rounding. Gelfand's value is an upper bound of ρ to ln n/k (its max-norm); where
/// the refined one is not just below it (1e-6 above to 1e-4 below), or a Schur form fails,
/// Gelfand's value stands.
pub fn spectral_radius(m: DMatrix<f64>) -> Option<f64> {
    leading(m).map(|l| l.modulus)
}

/// The eigenvalue of largest modulus of `m` as [`spectral_radius`] finds it: its modulus, and
/// its angle where a Schur form gave it (not from Gelfand's value alone).
pub fn leading(m: DMatrix<f64>) -> Option<Leading> {
    // Up to 64 rows the Schur form alone, where it converges and keeps below the bound
    // ‖M⁸‖_F^{1/8} ≥ ρ (three squarings; Gelfand's 24 cost as much as the Schur form).
    if m.nrows() <= SCHUR_ROWS
        && let Some(top) = schur_leading(m.clone())
    {
        let m2 = &m * &m;
        let m4 = &m2 * &m2;
        let bound = (&m4 * &m4).norm().powf(0.125);
        if top.modulus <= bound * (1.0 + 1e-9) {
            return Some(top);
        }
    }
    let (gelfand, power) = gelfand(&m)?;
    if gelfand == 0.0 {
        return Some(Leading::real(0.0));
    }
    let refined = dominant(&m, power)
        .filter(|r| r.modulus <= gelfand * (1.0 + 1e-6) && r.modulus >= gelfand * (1.0 - 1e-4));
    Some(refined.unwrap_or(Leading {
        modulus: gelfand,
        angle_rad: f64::NAN,
    }))
}

/// A Floquet multiplier μ as the verdicts use it: |μ| and arg μ folded into [0, π] (a
/// conjugate pair e^{±iθ} has the one angle θ; 0 is real positive, π real negative).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leading {
    /// |μ|.
    pub modulus: f64,
    /// |arg μ| in [0, π] [rad]; `NaN` where only the modulus is known.
    pub angle_rad: f64,
}

impl Leading {
    /// A real positive multiplier.
    pub fn real(modulus: f64) -> Self {
        Leading {
            modulus,
            angle_rad: 0.0,
        }
    }

    /// The multiplier e^{λ·t} of an exponent λ over the time t.
    pub fn of_exponent(lambda: Complex<f64>, t: f64) -> Self {
        Leading {
            modulus: (lambda.re * t).exp(),
            angle_rad: fold_angle(lambda.im * t),
        }
    }

    /// μᵏ: the multiplier of k periods of the map μ is one of.
    pub fn powi(self, k: i32) -> Self {
        Leading {
            modulus: self.modulus.powi(k),
            angle_rad: fold_angle(self.angle_rad * f64::from(k)),
        }
    }

    /// The same modulus with the angle unknown.
    pub fn without_angle(self) -> Self {
        Leading {
            angle_rad: f64::NAN,
            ..self
        }
    }
}

/// An angle folded into [0, π]: |θ| taken modulo 2π, reflected about π (NaN stays NaN).
fn fold_angle(theta: f64) -> f64 {
    let t = theta.rem_euclid(TAU);
    if t > PI { TAU - t } else { t }
}

/// The spectral radius from the Schur form up to this many rows.
const SCHUR_ROWS: usize = 64;

/// The eigenvalue of largest modulus of `h` from its Schur form; `None` where it does not
/// converge. (Of several with the same modulus, to 1e-12, the one nearest the real axis:
/// a real multiplier beside a pair of equal modulus is reported as real.)
fn schur_leading(h: DMatrix<f64>) -> Option<Leading> {
    let schur = nalgebra::Schur::try_new(h, f64::EPSILON, 10_000)?;
    let eigen = schur.complex_eigenvalues();
    let rho = eigen.iter().fold(0.0f64, |a, l| a.max(l.norm()));
    if !rho.is_finite() {
        return None;
    }
    let angle = (eigen.iter())
        .filter(|l| l.norm() >= rho * (1.0 - 1e-12))
        .map(|l| fold_angle(l.im.atan2(l.re)))
        .fold(f64::INFINITY, f64::min);
    Some(Leading {
        modulus: rho,
        angle_rad: if angle.is_finite() { angle } else { 0.0 },
    })
}

/// Gelfand's estimate of ρ(`m`) and the normalised M^(2²⁴) it ends with.
fn gelfand(m: &DMatrix<f64>) -> Option<(f64, DMatrix<f64>)> {
    const SQUARINGS: i32 = 24;
    let c = m.amax();
    if c == 0.0 {
        return Some((0.0, m.clone()));
    }
    let mut power = m / c;
    let mut log_scale = c.ln();
    for _ in 0..SQUARINGS {
        power = &power * &power;
        let c = power.amax();
        if c == 0.0 || !c.is_finite() {
            return (c == 0.0).then(|| (0.0, power.clone()));
        }
        power /= c;
        log_scale = 2.0 * log_scale + c.ln();
    }
    let mu = (log_scale / 2f64.powi(SQUARINGS)).exp();
    mu.is_finite().then_some((mu, power))
}

/// The eigenvalue of largest modulus of `m`: from its Schur form up to 64 rows; beyond, of `m`
/// on the range of `power` (a high power of it: its dominant invariant subspace), where that
/// range is at most 8 wide and invariant to 1e-10 of ‖m‖ (else a vector there that is only
/// partly converged gives Ritz values off the spectrum), or from `m`'s Schur form.
fn dominant(m: &DMatrix<f64>, power: DMatrix<f64>) -> Option<Leading> {
    const WIDEST: usize = 8;
    let schur = schur_leading;
    if m.nrows() <= SCHUR_ROWS {
        return schur(m.clone());
    }
    let qr = power.col_piv_qr();
    let r = qr.r();
    let top = r[(0, 0)].abs();
    let rank = (0..r.nrows().min(r.ncols()))
        .take_while(|&i| r[(i, i)].abs() > 1e-9 * top)
        .count();
    if rank == 0 {
        return None;
    }
    if rank <= WIDEST {
        let q = qr.q().columns(0, rank).into_owned();
        let mq = m * &q;
        let h = q.transpose() * &mq;
        if (mq - &q * &h).norm() <= 1e-10 * m.norm() {
            return schur(h);
        }
    }
    schur(m.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spectral_radius_matches_the_eigenvalues_also_for_repeated_ones() {
        // A rotation by 0.3 rad scaled by 0.998 (a complex pair), a Jordan block at 0.97 and a
        // repeated real 0.5.
        let (c, s) = (0.998 * 0.3f64.cos(), 0.998 * 0.3f64.sin());
        let m = DMatrix::from_row_slice(
            5,
            5,
            &[
                c, -s, 0.0, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 0.0, 0.97, 1.0, 0.0, 0.0, 0.0, 0.0,
                0.97, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5,
            ],
        );
        // A similarity transform hides the structure.
        let t = DMatrix::from_fn(5, 5, |i, j| {
            if i == j {
                2.0
            } else {
                0.1 * (i + 2 * j) as f64
            }
        });
        let a = &t * m * t.clone().try_inverse().unwrap();
        let rho = spectral_radius(a).unwrap();
        assert!((rho - 0.998).abs() < 1e-13, "{rho}");
        // Two equal complex pairs on top (a ring's nodal diameter), hidden as above.
        let mut pairs = DMatrix::zeros(5, 5);
        for b in [0, 2] {
            pairs[(b, b)] = c;
            pairs[(b, b + 1)] = -s;
            pairs[(b + 1, b)] = s;
            pairs[(b + 1, b + 1)] = c;
        }
        pairs[(4, 4)] = 0.9;
        let a = &t * &pairs * t.clone().try_inverse().unwrap();
        let rho = spectral_radius(a.clone()).unwrap();
        assert!((rho - 0.998).abs() < 1e-13, "{rho}");
        // The pairs' angle, also through a matrix too wide for the Schur form alone (the
        // dominant subspace's), and of a real negative leader.
        assert!((leading(a).unwrap().angle_rad - 0.3).abs() < 1e-12);
        let mut wide = DMatrix::from_diagonal_element(80, 80, 0.5);
        wide.view_mut((10, 10), (2, 2))
            .copy_from(&pairs.view((0, 0), (2, 2)));
        let t = DMatrix::from_fn(80, 80, |i, j| {
            f64::from(u8::from(i == j)) * 2.0 + 0.001 * (i + 2 * j) as f64 / 80.0
        });
        let top = leading(&t * wide * t.clone().try_inverse().unwrap()).unwrap();
        assert!(
            (top.modulus - 0.998).abs() < 1e-10 && (top.angle_rad - 0.3).abs() < 1e-9,
            "{top:?}"
        );
        let flip = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-1.001, 0.5, 0.2]));
        assert!((leading(flip).unwrap().angle_rad - PI).abs() < 1e-15);
        let grow = DMatrix::from_diagonal_element(3, 3, 1.002);
        assert!((spectral_radius(grow).unwrap() - 1.002).abs() < 1e-12);
    }
}

#[cfg(test)]
mod wide_tests {
    use super::*;
    use crate::model::params::Params;
    use crate::model::topology;

    /// The largest multiplier of a 4-blade ring (`sets` on model = ring, eo = 1) at 112 Hz from
    /// a standing state of displacement amplitude `y` [m].
    fn four_blade_multiplier(sets: &[(&str, &str)], y: f64) -> f64 {
        let mut p = Params::default();
        for (k, v) in [("model", "ring"), ("blades", "4"), ("eo", "1")]
            .iter()
            .chain(sets)
        {
            p.set(k, v).unwrap();
        }
        let sys = topology::build(&p);
        let omega = TAU * 112.0;
        let y0 = vec![y, 0.0, -y, 0.0];
        let v0 = vec![0.0, y * omega, 0.0, -y * omega];
        largest_multiplier(&sys, &y0, &v0, &[0.0; 4], omega, 1e-5).unwrap()
    }

    #[test]
    fn the_wide_monodromy_of_a_linear_ring_is_its_damping() {
        let mu = four_blade_multiplier(&[("kc", "500"), ("ft", "0")], 1e-3);
        let want = (-0.5 * 0.1 / 0.2 * TAU / (TAU * 112.0)).exp();
        assert!((mu - want).abs() < 1e-6, "{mu} vs {want}");
    }

    #[test]
    fn the_wide_monodromy_of_a_stuck_jenkins_ring_is_neutral_in_its_sliders() {
        let sets = [("law", "jenkins"), ("kt", "2000"), ("ft", "0.3")];
        let mu = four_blade_multiplier(&sets, 1e-5);
        // The sliders' positions are state: a contact that never slips keeps any of them, a
        // neutral direction (multiplier 1); the blades' motion decays as the linear ring's.
        assert!((mu - 1.0).abs() < 1e-6, "{mu}");
    }
}
