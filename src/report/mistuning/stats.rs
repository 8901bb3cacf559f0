//! Summary statistics of amplification factors: mean, median, upper percentiles, maximum, the
//! share above the tuned level, and the mean localisation.

/// The statistics of a set of samples' amplification factors and localisations.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Samples summarised (those that were solved).
    pub samples: usize,
    /// Mean AF.
    pub mean: f64,
    /// Median AF.
    pub median: f64,
    /// 95th percentile of AF.
    pub p95: f64,
    /// 99th percentile of AF.
    pub p99: f64,
    /// Largest AF.
    pub max: f64,
    /// Share of samples with AF > 1.
    pub above_1: f64,
    /// Mean inverse participation ratio of the blade amplitudes at the peak.
    pub ipr_mean: f64,
    /// Samples whose periodic solution at the peak is unstable.
    pub unstable: usize,
    /// Samples whose peak's stability could not be judged.
    pub undecided: usize,
}

/// The `q`-quantile (0 ≤ q ≤ 1) of sorted values by linear interpolation between order
/// statistics (the definition of R's type 7 and NumPy's default): x[(n − 1)q].
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * q.clamp(0.0, 1.0);
            let i = (h.floor() as usize).min(n - 2);
            sorted[i] + (h - i as f64) * (sorted[i + 1] - sorted[i])
        }
    }
}

/// The inverse participation ratio Σa⁴/(Σa²)² of blade amplitudes: 1/N when every blade moves
/// alike (the tuned travelling wave), 1 when one blade alone moves.
pub fn inverse_participation_ratio(amplitudes: &[f64]) -> f64 {
    let s2: f64 = amplitudes.iter().map(|a| a * a).sum();
    let s4: f64 = amplitudes.iter().map(|a| a.powi(4)).sum();
    if s2 > 0.0 { s4 / (s2 * s2) } else { f64::NAN }
}

/// The CSV column names of a summary's statistics, in the order of [`Summary::columns`].
pub const COLUMNS: [&str; 7] = [
    "af_mean",
    "af_median",
    "af_p95",
    "af_p99",
    "af_max",
    "above_1",
    "ipr_mean",
];

/// The CSV fields of an optional summary's statistics (empty where none was solved).
pub fn fields(summary: Option<&Summary>) -> Vec<String> {
    match summary {
        Some(s) => s.columns().iter().map(|v| v.to_string()).collect(),
        None => vec![String::new(); COLUMNS.len()],
    }
}

impl Summary {
    /// The statistics named by [`COLUMNS`].
    pub fn columns(&self) -> [f64; 7] {
        [
            self.mean,
            self.median,
            self.p95,
            self.p99,
            self.max,
            self.above_1,
            self.ipr_mean,
        ]
    }

    /// The summary of `(af, ipr, stable)` triples (stable as judged at the peak, `None` where
    /// not); `None` for none.
    pub fn of(values: &[(f64, f64, Option<bool>)]) -> Option<Summary> {
        let mut af: Vec<f64> = values.iter().map(|v| v.0).collect();
        af.sort_by(f64::total_cmp);
        let count = |s: Option<bool>| values.iter().filter(|v| v.2 == s).count();
        Self::of_sorted(&af, values.iter().map(|v| v.1).sum())
            .map(|s| s.with_verdicts(count(Some(false)), count(None)))
    }

    /// This summary with `unstable` and `undecided` peaks counted.
    pub fn with_verdicts(self, unstable: usize, undecided: usize) -> Summary {
        Summary {
            unstable,
            undecided,
            ..self
        }
    }

    /// The summary of AF values `af`, sorted ascending, whose IPRs sum to `ipr_sum` (no peak
    /// counted unstable or undecided: see [`Summary::with_verdicts`]).
    pub fn of_sorted(af: &[f64], ipr_sum: f64) -> Option<Summary> {
        if af.is_empty() {
            return None;
        }
        let n = af.len() as f64;
        Some(Summary {
            samples: af.len(),
            mean: af.iter().sum::<f64>() / n,
            median: quantile(af, 0.5),
            p95: quantile(af, 0.95),
            p99: quantile(af, 0.99),
            max: af[af.len() - 1],
            above_1: af.iter().filter(|&&a| a > 1.0).count() as f64 / n,
            ipr_mean: ipr_sum / n,
            unstable: 0,
            undecided: 0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&x, 0.5), 3.0);
        assert_eq!(quantile(&x, 0.0), 1.0);
        assert_eq!(quantile(&x, 1.0), 5.0);
        // (n − 1)·0.95 = 3.8: 4 + 0.8·(5 − 4).
        assert!((quantile(&x, 0.95) - 4.8).abs() < 1e-12);
        assert_eq!(quantile(&[2.5], 0.99), 2.5);
    }

    #[test]
    fn the_participation_ratio_runs_from_one_over_n_to_one() {
        assert!((inverse_participation_ratio(&[1.0; 8]) - 0.125).abs() < 1e-15);
        assert_eq!(inverse_participation_ratio(&[0.0, 3.0, 0.0]), 1.0);
    }

    #[test]
    fn a_summary_counts_the_share_above_the_tuned_level() {
        let s = Summary::of(&[
            (0.9, 0.1, Some(true)),
            (1.0, 0.1, Some(false)),
            (1.2, 0.2, None),
            (1.5, 0.2, Some(true)),
        ])
        .unwrap();
        assert_eq!(s.samples, 4);
        assert!((s.mean - 1.15).abs() < 1e-12);
        assert_eq!(s.above_1, 0.5);
        assert_eq!(s.max, 1.5);
        assert!((s.median - 1.1).abs() < 1e-12);
        assert!((s.ipr_mean - 0.15).abs() < 1e-12);
    }
}
