//! Evenly spaced values with both ends included, as the stepped-sine frequencies and the map
//! axes use them.

/// `from`, `from ± step`, … up to `to` (included when the range is a whole number of steps,
/// within 1e-9 of a step); the direction follows the sign of `to − from`. `step` > 0.
pub fn inclusive(from: f64, to: f64, step: f64) -> Vec<f64> {
    let sign = if to >= from { 1.0 } else { -1.0 };
    (0..count(from, to, step))
        .map(|i| from + sign * i as f64 * step)
        .collect()
}

/// How many values [`inclusive`] gives.
pub fn count(from: f64, to: f64, step: f64) -> usize {
    ((to - from).abs() / step + 1e-9).floor() as usize + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_ends_in_either_direction() {
        assert_eq!(inclusive(1.0, 2.0, 0.5), vec![1.0, 1.5, 2.0]);
        assert_eq!(inclusive(2.0, 1.0, 0.5), vec![2.0, 1.5, 1.0]);
        assert_eq!(inclusive(1.0, 1.0, 0.5), vec![1.0]);
        assert_eq!(
            inclusive(0.0, 0.3, 0.1).len(),
            4,
            "0.3/0.1 rounds just below 3"
        );
    }
}
