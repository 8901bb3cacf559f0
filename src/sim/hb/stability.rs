//! Stability of a harmonic-balance solution by its Floquet multipliers: the monodromy matrix
//! (how a small change of the state at τ = 0 has grown one period later) by finite differences
//! of the event-driven RK4 integrator, started on the solution. It integrates the real,
//! non-smooth dynamics, stick included, so it holds for every law (a stuck contact's
//! directions come out with multiplier 0); it also sees instabilities that break the
//! half-wave symmetry the odd-harmonic balance assumes.

use std::f64::consts::TAU;

use nalgebra::DMatrix;

use super::balance::Balance;
use crate::build_by_size;
use crate::model::excitation::Chirp;
use crate::model::system::System;
use crate::sim::dynamics::{Layout, State};
use crate::sim::integrator::Integrator;
use crate::sim::shape::BySize;

/// The largest number of bodies of a compiled layout.
const MAX_BODIES: usize = 3;

/// A multiplier modulus above 1 + this is called unstable. The tightest physical margin here is
/// the lightly damped blade's e^{−πb/(mω)} ≈ 0.9978 (tests/hb.rs checks the linear couple's to
/// 1e-5).
pub const MULTIPLIER_TOLERANCE: f64 = 1e-4;

/// The largest Floquet multiplier modulus of the solution `x` at Ω, integrating with steps of
/// about `dt_s` [s]; `None` for a system the integrator is not compiled for.
pub fn largest_multiplier(
    system: &System,
    balance: &Balance,
    x: &[f64],
    omega: f64,
    dt_s: f64,
) -> Option<f64> {
    let (y0, v0) = balance.state_at_zero(x, omega);
    let period = TAU / omega;
    let steps = (period / dt_s).ceil().max(16.0) as u64;
    let h = period / steps as f64;
    let monodromy =
        match build_by_size!(system, monodromy(system, &y0, &v0, omega, h, steps)).ok()? {
            BySize::B2C1(m) | BySize::B3C2(m) => m,
        };
    let mu = monodromy
        .complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    mu.is_finite().then_some(mu)
}

fn monodromy<const N: usize, const C: usize, L: Layout<C>>(
    system: &System,
    y0: &[f64],
    v0: &[f64],
    omega: f64,
    h: f64,
    steps: u64,
) -> DMatrix<f64> {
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
    // Which contacts are stuck at τ = 0 is decided once, on the solution itself, so that every
    // perturbed run starts in the same contact states (a perturbation of the relative velocity
    // of a stuck contact is then projected away, as the stuck contact does).
    let may_stick = L::at_rest(v0);
    let run = |dy: Option<(usize, f64)>| -> [f64; 2 * MAX_BODIES] {
        let mut s = State::<N>::default();
        s.y.copy_from_slice(&y0[..N]);
        s.v.copy_from_slice(&v0[..N]);
        if let Some((k, d)) = dy {
            if k < N {
                s.y[k] += d;
            } else {
                s.v[k - N] += d * omega;
            }
        }
        let mut it =
            Integrator::<N, C, L>::from_state(system, h, chirp, s, may_stick).without_audit();
        for _ in 0..steps {
            it.step();
        }
        let mut out = [0.0; 2 * MAX_BODIES];
        for i in 0..N {
            out[i] = it.state().y[i];
            out[N + i] = it.state().v[i] / omega;
        }
        out
    };
    // Central differences of 1e-3 of the motion: small enough for the smooth stretches (error
    // ~1e-6), large enough that the flow's tiny discontinuities where a perturbation changes
    // a stick/slip decision (event tolerances of 1e-10 of a step) do not dominate; 1e-6 of the
    // motion gave spurious multipliers of 17 to 360 on the element at ls/lr = 1 and 0.5.
    let d = 1e-3 * scale;
    let mut m = DMatrix::zeros(2 * N, 2 * N);
    for k in 0..2 * N {
        let plus = run(Some((k, d)));
        let minus = run(Some((k, -d)));
        for r in 0..2 * N {
            m[(r, k)] = (plus[r] - minus[r]) / (2.0 * d);
        }
    }
    m
}
