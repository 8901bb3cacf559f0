//! The matrix exponential of the switching monodromies' intervals by Taylor's series with
//! scaling and squaring, evaluated by matrix products alone (Paterson–Stockmeyer).
//!
//! The intervals between two switches of a wheel's contacts are a small part of the period,
//! ‖A·Δt‖₁ of order 0.1, where about nine terms reach the rounding error; nalgebra's Padé
//! approximant spends most of its time in a generic LU solve with as many right-hand sides as
//! rows. Here the series is truncated where its remainder bound ‖X‖ᵐ⁺¹/(m + 1)! falls below
//! 2⁻⁵⁴ (a fraction of the rounding error of e^X), after X is halved s times until ‖X‖₁ ≤ ½,
//! and squared back.

use nalgebra::DMatrix;

/// The largest norm ‖X‖₁ the series is summed at (larger X is halved first).
const THETA: f64 = 0.5;

/// The remainder bound at which the series stops.
const REMAINDER: f64 = 1.0 / (1u64 << 54) as f64;

/// e^X of a square matrix whose coordinates are of unlike scales, as D·e^{D⁻¹XD}·D⁻¹ with
/// D = diag(`scale`): a linearised mechanical motion's (δy, δẏ) with velocities scaled by Ω
/// (D = (1 … 1, Ω … Ω, 1 …)) has ‖D⁻¹XD‖ of order ω₀Δt where ‖X‖ is of order ω₀²Δt, so the
/// series needs no halving and fewer terms.
pub fn exp_scaled(x: &DMatrix<f64>, scale: &[f64]) -> DMatrix<f64> {
    let n = x.nrows();
    assert_eq!(scale.len(), n, "one scale per coordinate");
    let balanced = DMatrix::from_fn(n, n, |i, j| x[(i, j)] * scale[j] / scale[i]);
    let e = exp(&balanced);
    DMatrix::from_fn(n, n, |i, j| e[(i, j)] * scale[i] / scale[j])
}

/// e^X of a linearised mechanical motion's generator X over the state (δy, δẏ, …) of
/// `bodies` bodies: [`exp_scaled`] with the velocities δẏ (coordinates `bodies` … 2·`bodies`)
/// scaled by `omega` [rad/s] and the rest (displacements, sliders) by 1.
pub fn exp_mechanical(x: &DMatrix<f64>, bodies: usize, omega: f64) -> DMatrix<f64> {
    let scale: Vec<f64> = (0..x.nrows())
        .map(|i| {
            if (bodies..2 * bodies).contains(&i) {
                omega
            } else {
                1.0
            }
        })
        .collect();
    exp_scaled(x, &scale)
}

/// e^X of a square matrix.
pub fn exp(x: &DMatrix<f64>) -> DMatrix<f64> {
    let n = x.nrows();
    let norm = x
        .column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    if !norm.is_finite() {
        return DMatrix::from_element(n, n, f64::NAN);
    }
    let halvings = if norm > THETA {
        (norm / THETA).log2().ceil() as i32
    } else {
        0
    };
    let x = x * 0.5f64.powi(halvings);
    let norm = norm * 0.5f64.powi(halvings);
    // The degree m: the first whose remainder bound ‖X‖^{m+1}/(m+1)! is below REMAINDER.
    let mut degree = 0;
    let mut term = 1.0;
    while degree < 30 {
        term *= norm / (degree + 1) as f64;
        if term <= REMAINDER {
            break;
        }
        degree += 1;
    }
    let mut e = taylor(&x, degree);
    for _ in 0..halvings {
        e = &e * &e;
    }
    e
}

/// Σ_{k ≤ m} Xᵏ/k! by Paterson–Stockmeyer: the powers X … X^b (b ≈ √m), then Horner's rule in
/// X^b over blocks of b coefficients.
fn taylor(x: &DMatrix<f64>, degree: usize) -> DMatrix<f64> {
    let n = x.nrows();
    let identity = DMatrix::<f64>::identity(n, n);
    if degree == 0 {
        return identity;
    }
    let b = ((degree as f64).sqrt().ceil() as usize).max(1);
    // powers[j] = X^j, j = 0 … b.
    let mut powers = vec![identity, x.clone()];
    for j in 2..=b {
        let next = &powers[j - 1] * x;
        powers.push(next);
    }
    // 1/k! for k = 0 … m.
    let mut coefficients = vec![1.0; degree + 1];
    for k in 1..=degree {
        coefficients[k] = coefficients[k - 1] / k as f64;
    }
    // Block i holds the coefficients of X^{i·b} … X^{i·b + b − 1}.
    let blocks = degree / b + 1;
    let block = |i: usize| -> DMatrix<f64> {
        let mut m = DMatrix::zeros(n, n);
        for (j, power) in powers.iter().enumerate().take(b) {
            if let Some(&c) = coefficients.get(i * b + j) {
                m.zip_apply(power, |a, p| *a += c * p);
            }
        }
        m
    };
    let mut sum = block(blocks - 1);
    for i in (0..blocks - 1).rev() {
        sum = &powers[b] * sum + block(i);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic matrix with entries in (−1, 1), scaled to ‖·‖₁ = `norm`.
    fn matrix(n: usize, seed: u64, norm: f64) -> DMatrix<f64> {
        let mut state = seed;
        let m = DMatrix::from_fn(n, n, |_, _| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        });
        let n1 = m
            .column_iter()
            .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        m * (norm / n1)
    }

    #[test]
    fn the_series_meets_the_pade_exponential_at_every_norm() {
        for (n, norm) in [
            (1, 0.3),
            (6, 0.01),
            (24, 0.07),
            (48, 0.4),
            (72, 3.0),
            (10, 40.0),
        ] {
            for seed in 1..4 {
                let x = matrix(n, seed, norm);
                let want = x.clone().exp();
                let got = exp(&x);
                let err = (&got - &want).amax() / want.amax();
                assert!(err < 1e-13, "n {n} norm {norm} seed {seed}: {err:e}");
            }
        }
    }

    #[test]
    fn the_scaled_exponential_is_the_exponential() {
        // An oscillator ÿ = −ω²y − 2ζωẏ over a step: e^{AΔt} with and without the scaling.
        let (w, zeta, dt) = (700.0, 0.01, 1e-4);
        let a = DMatrix::from_row_slice(2, 2, &[0.0, dt, -w * w * dt, -2.0 * zeta * w * dt]);
        let want = a.clone().exp();
        let got = exp_scaled(&a, &[1.0, w]);
        assert!(((&got - &want).amax() / want.amax()) < 1e-13);
    }

    #[test]
    fn the_exponential_of_a_rotation_generator_is_the_rotation() {
        // e^{θJ}, J = [[0, −1], [1, 0]]: [[cos θ, −sin θ], [sin θ, cos θ]], closed form.
        for theta in [1e-3, 0.2, 1.0, 7.5] {
            let x = DMatrix::from_row_slice(2, 2, &[0.0, -theta, theta, 0.0]);
            let e = exp(&x);
            let (s, c) = f64::sin_cos(theta);
            let want = DMatrix::from_row_slice(2, 2, &[c, -s, s, c]);
            assert!((e - want).amax() < 1e-14, "θ {theta}");
        }
    }
}
