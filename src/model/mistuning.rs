//! Deterministic draws for mistuning: a seeded generator (SplitMix64) and standard normal
//! deviates from it (Box–Muller), so the same seed gives the same ring on every machine.

use std::f64::consts::TAU;

/// A stream of standard normal deviates from a seed.
#[derive(Debug, Clone)]
pub struct Normal {
    state: u64,
    spare: Option<f64>,
}

impl Normal {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Normal {
            state: seed,
            spare: None,
        }
    }

    /// The next 64 random bits (SplitMix64).
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform deviate in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// The next standard normal deviate (mean 0, variance 1).
    pub fn draw(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let r = (-2.0 * self.uniform().ln()).sqrt();
        let (s, c) = (TAU * self.uniform()).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_have_unit_variance_and_zero_mean() {
        let mut n = Normal::new(7);
        let xs: Vec<f64> = (0..200_000).map(|_| n.draw()).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        // Standard errors: 1/sqrt(n) = 0.0022 for the mean, sqrt(2/n) = 0.0032 for the variance.
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.015, "{var}");
    }

    #[test]
    fn the_same_seed_gives_the_same_stream() {
        let a: Vec<f64> = (0..10)
            .scan(Normal::new(3), |n, _| Some(n.draw()))
            .collect();
        let b: Vec<f64> = (0..10)
            .scan(Normal::new(3), |n, _| Some(n.draw()))
            .collect();
        let c: Vec<f64> = (0..10)
            .scan(Normal::new(4), |n, _| Some(n.draw()))
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
