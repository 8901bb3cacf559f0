//! A resonance peak as a solution of its own: the balance R(X, Ω) = 0 together with
//! g(X, Ω) = dA_j/dΩ = 0, the slope of one blade's amplitude along the curve at fixed
//! parameters, as the central difference of the synthesised amplitude between the solutions
//! at Ω ± δ (each Newton from the tangent's prediction X ± δ·dX/dΩ); an extremum is then found at
//! fixed parameters by the secant method on g in Ω (Newton in X at every trial frequency),
//! and the damper curve continues such extrema in a parameter (see
//! `report::damper::track`).
//!
//! The envelope's global maximum (the largest blade amplitude over the band) is always one
//! blade's own maximum, max_Ω max_j A_j = max_j max_Ω A_j, so the peaks of a wheel are found
//! by following each blade's extrema: the envelope's kinks where two blades cross are never
//! its highest point.

use std::f64::consts::TAU;

use super::{Hb, HbPoint};

/// The difference step of the slope, as a share of the continuation's frequency scale (the
/// half-power bandwidth b/m): small against the resonance's curvature (the extremum then moves
/// by about δ²·A‴/(3A″) from the true one, parts per million of a bandwidth), large against
/// the ripple of a sampled stick law's response (a period of about a hundredth of a bandwidth
/// on the Jenkins shroud ring at 1024 samples).
pub const SLOPE_STEP: f64 = 0.02;

/// Relative tolerance on an extremum's frequency.
pub const EXTREMUM_TOL: f64 = 1e-10;

/// How [`Hb::extremum_near`] walks: its first step, how far it may go, and the slope's
/// difference step δ, all in Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walk {
    /// The uphill walk's first step [Hz] (a quarter of the reach if less).
    pub first_step_hz: f64,
    /// The farthest the walk may go from its start [Hz].
    pub reach_hz: f64,
    /// The slope's difference step δ [Hz].
    pub slope_step_hz: f64,
}

impl Walk {
    /// The usual walk of `hb` within `reach_hz`: a first step of a tenth of a bandwidth and
    /// δ = [`SLOPE_STEP`] bandwidths.
    pub fn within(hb: &Hb, reach_hz: f64) -> Walk {
        let bw = hb.bandwidth_hz();
        Walk {
            first_step_hz: 0.1 * bw,
            reach_hz,
            slope_step_hz: SLOPE_STEP * bw,
        }
    }
}

/// An extremum found by [`Hb::extremum_near`].
#[derive(Debug, Clone)]
pub struct Extremum {
    /// The solution there (with stability where the balance computes it).
    pub point: HbPoint,
    /// dA_j/dΩ left at the solution [m·s/rad] (zero to the tolerance).
    pub slope: f64,
    /// d²A_j/dΩ² from the last secant step [m·s²/rad²]: negative at a maximum.
    pub curvature: f64,
}

impl Hb {
    /// The solution at `f_hz` from `guess` (Newton at fixed frequency) and the slope
    /// dA_j/dΩ of body `body`'s amplitude along the curve there [m·s/rad]: the central
    /// difference of the amplitude between the solutions at Ω ± δ (δ = 2π·`delta_hz`, usually
    /// [`SLOPE_STEP`] bandwidths; Newton from the tangent's prediction), which averages away the ripple of a
    /// sampled stick law (the tangent itself jumps wherever a sample changes between stick
    /// and slip). `None` where Newton fails or ∂R/∂X is singular.
    pub fn slope_at(
        &self,
        guess: &[f64],
        f_hz: f64,
        body: usize,
        delta_hz: f64,
    ) -> Option<(Vec<f64>, f64)> {
        if guess.len() != self.balance.unknowns() {
            return None;
        }
        let omega = TAU * f_hz;
        let s = self.solve_at(guess, omega)?;
        let m = self.balance.unknowns();
        let x = s.y.as_slice()[..m].to_vec();
        let phi = s.jacobian.solve_x(&(-&s.jacobian.omega))?;
        let h = TAU * delta_hz;
        let amp = |sign: f64| -> Option<f64> {
            let start: Vec<f64> = x
                .iter()
                .zip(phi.iter())
                .map(|(a, d)| a + sign * h * d)
                .collect();
            let side = self.solve_at(&start, omega + sign * h)?;
            Some(self.balance.body_amplitude(&side.y.as_slice()[..m], body))
        };
        let slope = (amp(1.0)? - amp(-1.0)?) / (2.0 * h);
        slope.is_finite().then_some((x, slope))
    }

    /// The maximum of body `body`'s amplitude nearest `f_hz` uphill (from the coefficients
    /// `guess`): steps up the slope g = dA/dΩ (as `walk` says: the first its first step, or a
    /// quarter of its reach if less; doubling to two bandwidths, or the secant's zero where g falls towards it;
    /// halved where a step ends lower than it began) until g changes sign, then regula falsi
    /// (Illinois) on the bracket to a relative tolerance [`EXTREMUM_TOL`] in frequency.
    /// `None` where a solve fails or the search wanders farther than the walk's reach.
    pub fn extremum_near(
        &self,
        guess: &[f64],
        f_hz: f64,
        body: usize,
        walk: Walk,
    ) -> Option<Extremum> {
        let bw = self.bandwidth_hz().max(1e-9 * f_hz);
        let (reach_hz, delta) = (walk.reach_hz, walk.slope_step_hz);
        let (x, g) = self.slope_at(guess, f_hz, body, delta)?;
        if g == 0.0 {
            return self.extremum_at(&x, f_hz, 0.0, f64::NAN);
        }
        // Uphill until the slope changes sign: (f, g, x) either side. A step that ends lower
        // than it began has passed a maximum and a minimum (the slope rising again towards
        // another maximum): it is halved, so the walk stays with the nearest maximum.
        let up = g.signum();
        let amplitude = |x: &[f64]| self.balance.body_amplitude(x, body);
        let mut a_near = amplitude(&x);
        let mut near = (f_hz, g, x);
        let first = walk.first_step_hz.min(0.25 * reach_hz);
        let mut step = first;
        let far = loop {
            let (f0, g0, _) = near;
            let next = f0 + up * step;
            if (next - f_hz).abs() > reach_hz {
                return None;
            }
            let (x1, g1) = self.slope_at(&near.2, next, body, delta)?;
            if g1 * up <= 0.0 {
                break (next, g1, x1);
            }
            let a1 = amplitude(&x1);
            if a1 < a_near {
                step *= 0.5;
                if step < 1e-6 * bw {
                    return None;
                }
                continue;
            }
            // Still rising: the secant's zero where the slope falls towards it, else a longer step.
            let falling = (g1 - g0) * up < 0.0;
            step = if falling {
                ((g1 * (next - f0) / (g0 - g1)).abs() * 1.2).clamp(first, 2.0 * bw)
            } else {
                (2.0 * step).min(2.0 * bw)
            };
            near = (next, g1, x1);
            a_near = a1;
        };
        // Regula falsi (Illinois) on the bracket.
        let (mut a, mut b) = (near, far);
        let mut side = 0i8;
        for _ in 0..80 {
            let (fa, ga, _) = a;
            let (fb, gb, _) = b;
            let f = (fa * gb - fb * ga) / (gb - ga);
            let curvature = (gb - ga) / (TAU * (fb - fa));
            if (fb - fa).abs() <= EXTREMUM_TOL * fb.abs() || !f.is_finite() {
                let (f, x) = if ga.abs() < gb.abs() {
                    (fa, &a.2)
                } else {
                    (fb, &b.2)
                };
                return self.extremum_at(x, f, ga.abs().min(gb.abs()), curvature);
            }
            let start = if (f - fa).abs() < (f - fb).abs() {
                &a.2
            } else {
                &b.2
            };
            let (x, g) = self.slope_at(start, f, body, delta)?;
            if g == 0.0 || (f - fa).abs().min((f - fb).abs()) <= 0.5 * EXTREMUM_TOL * f.abs() {
                return self.extremum_at(&x, f, g, curvature);
            }
            if g * ga > 0.0 {
                a = (f, g, x);
                if side == -1 {
                    b.1 *= 0.5;
                }
                side = -1;
            } else {
                b = (f, g, x);
                if side == 1 {
                    a.1 *= 0.5;
                }
                side = 1;
            }
        }
        None
    }

    /// The extremum's record at the solution `x`, `f_hz`.
    fn extremum_at(&self, x: &[f64], f_hz: f64, slope: f64, curvature: f64) -> Option<Extremum> {
        Some(Extremum {
            point: self.solve_point(x, f_hz)?,
            slope,
            curvature,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;
    use crate::model::samples::{linear_peak_hz, linear_peak_m};
    use crate::sim::hb::HbSettings;

    #[test]
    fn a_linear_blade_s_extremum_is_its_closed_form_peak() {
        // Ft = 0: the anti-phase couple is two bare blades, peak F0/(b·√(k/m − b²/4m²)) at
        // √(k/m − b²/2m²), found from a start a bandwidth and a half off.
        let mut p = Params::default();
        p.set("ft", "0").unwrap();
        p.validate().unwrap();
        let hb = Hb::new(&p, HbSettings::of(&p)).unwrap();
        let (m, k, b) = (p.mass_kg[0], p.stiffness_n_m[0], p.damping_ns_m[0]);
        let f_peak = linear_peak_hz(m, k, b);
        for off in [-1.5, -0.4, 0.7, 2.0] {
            let f = f_peak + off * hb.bandwidth_hz();
            let start = hb
                .solve_point(&vec![0.0; hb.balance().unknowns()], f)
                .unwrap();
            let e = hb
                .extremum_near(
                    &start.coefficients,
                    f,
                    0,
                    Walk::within(&hb, 10.0 * hb.bandwidth_hz()),
                )
                .unwrap();
            assert!((e.point.point.f_hz - f_peak).abs() < 1e-8 * f_peak, "{off}");
            let want = linear_peak_m(m, k, b, p.f0_n);
            assert!((e.point.point.amp_m[0] / want - 1.0).abs() < 1e-9, "{off}");
            assert!(e.curvature < 0.0);
        }
    }
}
