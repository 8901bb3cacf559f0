//! The projection of the mixed dynamic Lagrangian (rigid stick: coulomb, and modified with
//! vr = 0) over one period, with its stick–slip switches located between the samples.
//!
//! A contact's predicted force w(τ) = λ(τ) + ε·u̇(τ) (λ its force unknowns, u̇ its relative
//! velocity, both odd-harmonic series) is projected onto the slip limit L(τ) = Ft·s(|u̇|):
//! g = w where |w| ≤ L (stuck), ±L where it is beyond (slipping). The switches are where
//! |w| = L, anywhere between the samples. g is continuous but kinks there, and at a reversal
//! it crosses from +L to −L in a small fraction of a period: a sample sum puts each switch on a
//! sample and errs like 1/N where the crossing is shorter than a sample interval. Here each
//! switch is found by false position on the series, and the harmonics are the integrals
//! between the switches, in closed form: on a stuck stretch g = w is itself a series (its
//! products by the harmonics through the stretch's spectrum), on a slipping one ±Ft plus, for a
//! slip force that changes with the speed, ±Ft·rise·|u̇|, split where u̇ changes sign (|u̇| is
//! then another series) or where the force falls to zero. g is continuous in w, so the
//! derivatives of the harmonics are the integrals of g's derivatives over the same stretches
//! (the moving switches add nothing): the residual is smooth in the unknowns.

use std::f64::consts::PI;

use super::aft::Aft;
use super::switching::locate_root;
use crate::model::friction::Friction;

/// The projected force of one contact over the period.
pub struct Projected {
    /// g on every sample [N].
    pub force: Vec<f64>,
    /// Its harmonics (cos, sin per harmonic, as 2k + cs), integrated between the switches.
    pub harmonics: Vec<f64>,
    /// The spectrum (q = 0 … 2H, layout of [`Aft::spectrum`]) of dg/dw: the stuck stretches'
    /// indicator.
    pub stuck: (Vec<f64>, Vec<f64>),
    /// The spectrum of dg/du̇ at fixed w: the slip force's slope on the slipping stretches
    /// (zero where it does not change with the speed).
    pub slope: (Vec<f64>, Vec<f64>),
}

/// The contact's state on a stretch: stuck (0) or slipping with the force's sign (±1).
fn state(w: f64, limit: f64) -> f64 {
    if w.abs() <= limit { 0.0 } else { w.signum() }
}

/// The stretches of [0, π) between the switches of `states` (one per sample of the first half
/// period, spaced `step`; the state at π is that of 0 mirrored), as (start, end, state): a
/// switch between samples j and j + 1 is the root of `edge(τ, side)` there, side the sign of
/// the slipping one (a reversal from +L to −L within one interval passes a stuck stretch
/// between its two roots).
fn stretches(states: &[f64], step: f64, edge: impl Fn(f64, f64) -> f64) -> Vec<(f64, f64, f64)> {
    let hs = states.len();
    let mut out = Vec::new();
    let (mut start, mut current) = (0.0, states.first().copied().unwrap_or(0.0));
    for j in 0..hs {
        let (s0, s1) = (
            states[j],
            if j + 1 < hs {
                states[j + 1]
            } else {
                -states[0]
            },
        );
        if s0 == s1 {
            continue;
        }
        let (a, b) = (j as f64 * step, (j + 1) as f64 * step);
        if s0 != 0.0 && s1 != 0.0 {
            let t1 = locate_root(a, b, |t| edge(t, s0));
            let t2 = locate_root(a, b, |t| edge(t, s1)).max(t1);
            out.push((start, t1, s0));
            out.push((t1, t2, 0.0));
            start = t2;
        } else {
            let t = locate_root(a, b, |t| edge(t, s0 + s1));
            out.push((start, t, s0));
            start = t;
        }
        current = s1;
    }
    out.push((start, PI, current));
    out
}

/// Splits the slipping stretch [a, b] where the slip force's shape changes: u̇ changing sign
/// (its magnitude |u̇| then another line in u̇) and, under a falling slip force, Ft·(1 + rise·|u̇|)
/// reaching zero (beyond it no force). Returns (start, end, sign of u̇, whether the force is
/// zero there), the changes looked for on the samples within and located by false position.
fn shapes(
    a: f64,
    b: f64,
    step: f64,
    rise: f64,
    velocity: impl Fn(f64) -> f64,
) -> Vec<(f64, f64, f64, bool)> {
    let shape = |t: f64| {
        let v = velocity(t);
        (v.signum(), 1.0 + rise * v.abs() <= 0.0)
    };
    let mut points = vec![a];
    let first = (a / step).floor() as usize + 1;
    points.extend((first..).map(|j| j as f64 * step).take_while(|&t| t < b));
    points.push(b);
    let mut out = Vec::new();
    let mut start = a;
    // The shape of the stretch's inside next to a (the end itself may be a zero of u̇).
    let mut current = shape(0.5 * (points[0] + points[1]));
    for pair in points.windows(2).skip(1) {
        let next = shape(pair[1]);
        if next == current {
            continue;
        }
        let (lo, hi) = (pair[0], pair[1]);
        let t = if next.0 != current.0 {
            locate_root(lo, hi, &velocity)
        } else {
            locate_root(lo, hi, |t| 1.0 + rise * velocity(t).abs())
        };
        out.push((start, t, current.0, current.1));
        (start, current) = (t, next);
    }
    out.push((start, b, current.0, current.1));
    out
}

/// The projection of w = Λ + ε·U̇ (force harmonics `lambda`, relative-displacement harmonics
/// `u`, at Ω) onto the slip limit Ft·s(|u̇|) of `friction`.
pub fn project(
    aft: &Aft,
    friction: &Friction,
    ft: f64,
    epsilon: f64,
    lambda: &[f64],
    u: &[f64],
    omega: f64,
) -> Projected {
    let nk = aft.count();
    let ns = aft.samples();
    let hs = ns / 2;
    // U̇ at harmonic h is (hΩ·b, −hΩ·a); w's harmonics.
    let mut du = vec![0.0; 2 * nk];
    for (k, &h) in aft.harmonics().iter().enumerate() {
        du[2 * k] = h * omega * u[2 * k + 1];
        du[2 * k + 1] = -h * omega * u[2 * k];
    }
    let wh: Vec<f64> = (0..2 * nk).map(|i| lambda[i] + epsilon * du[i]).collect();
    let w = aft.synthesise(&wh);
    let v = aft.synthesise(&du);
    let rise = friction.rise_s_m();
    let limit = |speed: f64| ft * friction.coulomb_slip(speed);
    let velocity = |tau: f64| aft.value_at(&du, tau);
    // w − side·L: zero where the contact switches to or from slipping on that side.
    let edge = |tau: f64, side: f64| {
        let l = if rise != 0.0 {
            limit(velocity(tau).abs())
        } else {
            ft
        };
        aft.value_at(&wh, tau) - side * l
    };
    let states: Vec<f64> = (0..hs).map(|j| state(w[j], limit(v[j].abs()))).collect();
    let step = PI / hs as f64;

    let (mut stuck, mut slope) = (aft.zero_spectrum(), aft.zero_spectrum());
    let mut gh = vec![0.0; 2 * nk];
    if ft > 0.0 {
        for (a, b, side) in stretches(&states, step, edge) {
            if side == 0.0 {
                aft.add_interval(&mut stuck, a, b, 1.0);
                continue;
            }
            let pieces = if rise == 0.0 {
                vec![(a, b, 1.0, false)]
            } else {
                shapes(a, b, step, rise, velocity)
            };
            for (a, b, sign_v, zero) in pieces {
                if zero {
                    continue;
                }
                // ±Ft over the piece: (2/π)·∫ ±Ft·(cos hτ, sin hτ) dτ; the slope's part
                // ±Ft·rise·|u̇| through its spectrum.
                for (k, &h) in aft.harmonics().iter().enumerate() {
                    let ((sa, ca), (sb, cb)) = ((h * a).sin_cos(), (h * b).sin_cos());
                    gh[2 * k] += 2.0 / PI * side * ft * (sb - sa) / h;
                    gh[2 * k + 1] += 2.0 / PI * side * ft * (ca - cb) / h;
                }
                if rise != 0.0 {
                    aft.add_interval(&mut slope, a, b, side * ft * rise * sign_v);
                }
            }
        }
    }
    // g = w on the stuck stretches and ±Ft·rise·|u̇| on the slipping ones: products by the
    // spectra.
    for (x, y) in gh.iter_mut().zip(aft.weighted(&stuck.0, &stuck.1, &wh)) {
        *x += y;
    }
    if rise != 0.0 {
        for (x, y) in gh.iter_mut().zip(aft.weighted(&slope.0, &slope.1, &du)) {
            *x += y;
        }
    }

    // g on the samples.
    let mut force = vec![0.0; ns];
    if ft > 0.0 {
        for j in 0..hs {
            let l = limit(v[j].abs());
            force[j] = if states[j] == 0.0 {
                w[j]
            } else {
                states[j] * l
            };
        }
    }
    let (first, second) = force.split_at_mut(hs);
    for (b, a) in second.iter_mut().zip(first.iter()) {
        *b = -*a;
    }
    Projected {
        force,
        harmonics: gh,
        stuck,
        slope,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::friction::Law;

    /// The harmonics of the projection by a plain sample sum on N = 2²⁰ samples (each switch
    /// within 6e-6 rad of a sample), independent of the stretches.
    fn fine_harmonics(friction: &Friction, eps: f64, lambda: &[f64], u: &[f64]) -> Vec<f64> {
        let aft = Aft::new(lambda.len() - 1, 1 << 20).unwrap();
        let (l, v) = (aft.synthesise(lambda), aft.velocity(u, OMEGA));
        let g: Vec<f64> = l
            .iter()
            .zip(&v)
            .map(|(l, v)| {
                let (w, limit) = (l + eps * v, FT * friction.coulomb_slip(v.abs()));
                w.clamp(-limit, limit)
            })
            .collect();
        aft.harmonics_of(&g)
    }

    const FT: f64 = 0.3;
    const OMEGA: f64 = 700.0;

    #[test]
    fn harmonics_between_the_switches_are_the_limit_of_fine_sampling() {
        let lambda = [0.21, -0.13, 0.05, 0.02, -0.01, 0.007];
        let u = [1.1e-4, 0.4e-4, -0.2e-5, 0.1e-5, 0.3e-6, -0.1e-6];
        // A falling slip force, and one falling to zero at |u̇| = 0.05 m/s (below the speeds
        // reached).
        for (law, rise) in [
            (Law::Coulomb, 0.0),
            (Law::Modified, -0.8),
            (Law::Modified, -20.0),
        ] {
            let friction = Friction::new(law, 0.0, rise);
            // ε·u̇ ≫ Ft: reversals through the band within one sample interval; ε·u̇ ~ Ft:
            // stuck stretches over many samples, their ends off the grid.
            for (eps, scale_u) in [(140.0, 1.0), (140.0, 0.01)] {
                let u: Vec<f64> = u.iter().map(|x| x * scale_u).collect();
                let fine = fine_harmonics(&friction, eps, &lambda, &u);
                for n in [16, 64, 1000] {
                    let aft = Aft::new(5, n).unwrap();
                    let p = project(&aft, &friction, FT, eps, &lambda, &u, OMEGA);
                    for (a, b) in p.harmonics.iter().zip(&fine) {
                        assert!((a - b).abs() < 1e-9, "{law:?} N = {n}: {a} vs {b}");
                    }
                }
            }
        }
    }
}
