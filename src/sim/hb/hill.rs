//! Stability of a harmonic-balance solution of a smooth friction law by Hill's method: the
//! Floquet exponents λ of the linearised periodic system M ÿ + (D + C(t)) ẏ + K y = 0, where
//! C(t) = Σ_contacts Ft·s'(v_rel(t))·(e_a − e_b)(e_a − e_b)ᵀ is the friction slope along the
//! solution, from a perturbation y = e^{λt}·p(t) with p periodic.
//!
//! p is expanded in all harmonics 0 … K (the perturbation need not share the solution's
//! half-wave symmetry), C(t) is projected onto them by quadrature on the balance's samples, and
//! the quadratic eigenvalue problem λ²A₂ + λA₁ + A₀ = 0 is solved in companion form. Of the
//! eigenvalues (each physical exponent appears shifted by i·kω), the 2n with the smallest
//! |Im λ| are the physical ones; the multipliers are e^{λT}. It needs no time integration and
//! holds only where the friction force is a smooth function of the velocity (no stick).

use std::f64::consts::TAU;

use nalgebra::DMatrix;

use super::aft::Aft;
use crate::model::system::System;

/// The largest Floquet multiplier modulus by Hill's method with perturbation harmonics
/// 0 … `k_max` of the periodic solution whose bodies have the odd-harmonic `coefficients`
/// ((a_h, b_h) per harmonic of `aft`, every body in system order) at Ω; `None` if the law
/// sticks (use the monodromy there).
pub fn largest_multiplier(
    system: &System,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    omega: f64,
    k_max: usize,
) -> Option<f64> {
    if system.friction.jumps_at_zero() || system.friction.tangential_stiffness().is_some() {
        return None;
    }
    let exponents = exponents(system, aft, coefficients, omega, k_max);
    let period = TAU / omega;
    let re = exponents
        .iter()
        .map(|l| l.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let mu = (re * period).exp();
    mu.is_finite().then_some(mu)
}

/// The 2n physical Floquet exponents (Re λ, Im λ) [1/s], smallest |Im λ| first.
pub fn exponents(
    system: &System,
    aft: &Aft,
    coefficients: &[Vec<f64>],
    omega: f64,
    k_max: usize,
) -> Vec<(f64, f64)> {
    let n = system.dof();
    let nb = 2 * k_max + 1;
    let size = n * nb;
    let (mass, damping, stiffness) = system.linear_matrices();
    // Friction slope matrix C on each sample, from the relative velocities of the solution.
    let ns = aft.samples();
    let nk = aft.count();
    let velocity = |i: usize, tau: f64| -> f64 {
        let x = &coefficients[i];
        (0..nk)
            .map(|k| {
                let h = (2 * k + 1) as f64;
                let (s, c) = (h * tau).sin_cos();
                h * omega * (-x[2 * k] * s + x[2 * k + 1] * c)
            })
            .sum()
    };
    // Basis φ_0 = 1, φ_{2k−1} = cos kτ, φ_{2k} = sin kτ on the samples.
    let taus: Vec<f64> = (0..ns).map(|j| TAU * j as f64 / ns as f64).collect();
    let basis = |b: usize, tau: f64| -> f64 {
        if b == 0 {
            1.0
        } else {
            let k = b.div_ceil(2) as f64;
            if b % 2 == 1 {
                (k * tau).cos()
            } else {
                (k * tau).sin()
            }
        }
    };
    let phi: Vec<Vec<f64>> = (0..nb)
        .map(|b| taus.iter().map(|&t| basis(b, t)).collect())
        .collect();
    // Γ: the Galerkin projection of multiplication by C(t).
    let mut gamma = DMatrix::<f64>::zeros(size, size);
    for c in system.contacts.iter().filter(|c| c.ft_n > 0.0) {
        let slope: Vec<f64> = taus
            .iter()
            .map(|&t| c.ft_n * system.friction.ds_dv(velocity(c.a, t) - velocity(c.b, t)))
            .collect();
        for p in 0..nb {
            let w = if p == 0 { 1.0 } else { 2.0 } / ns as f64;
            for q in 0..nb {
                let g: f64 = (0..ns)
                    .map(|s| phi[p][s] * slope[s] * phi[q][s])
                    .sum::<f64>()
                    * w;
                if g == 0.0 {
                    continue;
                }
                for (i, si) in [(c.a, 1.0), (c.b, -1.0)] {
                    for (j, sj) in [(c.a, 1.0), (c.b, -1.0)] {
                        gamma[(p * n + i, q * n + j)] += si * sj * g;
                    }
                }
            }
        }
    }
    // ∇ = d/dt on the coefficients of one body, and the Kronecker products with n×n matrices.
    let mut nabla = DMatrix::<f64>::zeros(nb, nb);
    for k in 1..=k_max {
        let w = k as f64 * omega;
        nabla[(2 * k - 1, 2 * k)] = w;
        nabla[(2 * k, 2 * k - 1)] = -w;
    }
    let kron = |a: &DMatrix<f64>, m: &DMatrix<f64>| -> DMatrix<f64> { a.kronecker(m) };
    let eye_b = DMatrix::<f64>::identity(nb, nb);
    let eye_n = DMatrix::<f64>::identity(n, n);
    let nabla2 = &nabla * &nabla;
    let a1 = kron(&nabla, &mass) * 2.0 + kron(&eye_b, &damping) + &gamma;
    let a0 = kron(&nabla2, &mass)
        + kron(&nabla, &damping)
        + kron(&eye_b, &stiffness)
        + &gamma * kron(&nabla, &eye_n);
    let inv_mass = mass
        .clone()
        .try_inverse()
        .expect("the bodies' mass matrix is invertible");
    let a2_inv = kron(&eye_b, &inv_mass);
    let mut companion = DMatrix::<f64>::zeros(2 * size, 2 * size);
    companion
        .view_mut((0, size), (size, size))
        .copy_from(&DMatrix::identity(size, size));
    companion
        .view_mut((size, 0), (size, size))
        .copy_from(&(-&a2_inv * a0));
    companion
        .view_mut((size, size), (size, size))
        .copy_from(&(-&a2_inv * a1));
    let mut all: Vec<(f64, f64)> = companion
        .complex_eigenvalues()
        .iter()
        .map(|l| (l.re, l.im))
        .collect();
    all.sort_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    all.truncate(2 * n);
    all
}
