//! The mistuning study: Monte-Carlo amplification factors of a wheel whose blade stiffnesses
//! scatter, k_j = k1·(1 + δ_j) with δ_j drawn normal of standard deviation `mistuning`.
//!
//! Sample s is the wheel drawn from the seed [`sample_seed`]`(seed, s)`, so any sample can be
//! solved alone (`run --set seed=…` opens the same wheel). Its amplification factor is its
//! largest blade peak over the band divided by the tuned wheel's, solved the same way
//! ([`peak`]): a mistuning of 0 gives AF = 1 exactly. Samples are solved in parallel; a shard
//! `i/n` is every n-th sample from i, and shards merge into exactly the unsharded CSV.
//!
//! - [`peak`]: one wheel's peak (linear by its modes, frictional by harmonic balance).
//! - [`stats`]: the summary of a set of samples.
//! - [`files`]: the CSV of samples, shards, their merge and the resumable journal.
//! - [`strength`]: AF statistics against the mistuning strength, for several couplings.

pub mod files;
pub mod peak;
pub mod stats;
pub mod strength;
pub mod study;

use crate::model::params::Params;
use crate::model::topology;
use crate::sim::run::RunError;

pub use peak::{Verdict, WheelPeak, wheel_peak};
pub use stats::Summary;

/// A bad mistuning request; the message names the flag or key, the value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct MistuningError(pub String);

/// At most this many samples in one study.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Whitehead's bound ½(1 + √N) on the amplification factor of a linear wheel of N blades with
/// one mode family (Whitehead 1966).
pub fn whitehead_bound(blades: usize) -> f64 {
    0.5 * (1.0 + (blades as f64).sqrt())
}

/// The seed of sample `s` of a study seeded `seed`: SplitMix64's finaliser of the pair, kept
/// below `u64::MAX` (the largest seed the `seed` key takes).
pub fn sample_seed(seed: u64, s: usize) -> u64 {
    let mut z = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(
        (s as u64)
            .wrapping_add(1)
            .wrapping_mul(0xD1B5_4A32_D192_ED03),
    );
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    z % u64::MAX
}

/// A mistuning study: the wheel (with `mistuning` and `seed`) and the number of samples.
#[derive(Debug, Clone)]
pub struct MistuningSpec {
    /// The wheel's parameters; `mistuning` and `seed` set the draws.
    pub base: Params,
    /// How the base was given (the preset and `--set` pairs), for shard files.
    pub origin: String,
    /// Number of samples K.
    pub samples: usize,
}

impl MistuningSpec {
    /// Checks the request: a ring, 1 ≤ K ≤ [`MAX_SAMPLES`], no explicit `deltas` (the samples
    /// draw their own), and parameters that run.
    pub fn new(base: Params, origin: String, samples: usize) -> Result<Self, MistuningError> {
        if !topology::applies(&base, "mistuning") {
            return Err(MistuningError(format!(
                "model `{}`: the mistuning study needs a wheel (model = ring)",
                base.model.name()
            )));
        }
        if !(1..=MAX_SAMPLES).contains(&samples) {
            return Err(MistuningError(format!(
                "--samples {samples} is not allowed: 1 to {MAX_SAMPLES}"
            )));
        }
        if base.deltas.is_some() {
            return Err(MistuningError(
                "deltas: explicit blade deviations leave nothing to draw; the study draws \
                 each sample's from mistuning and seed (drop --set deltas)"
                    .into(),
            ));
        }
        base.validate().map_err(|e| MistuningError(e.to_string()))?;
        peak::check(&base).map_err(|e| MistuningError(e.to_string()))?;
        Ok(MistuningSpec {
            base,
            origin,
            samples,
        })
    }

    /// The number of blades N.
    pub fn blades(&self) -> usize {
        self.base.blades as usize
    }

    /// The parameters of sample `s`: the base with the seed of [`sample_seed`].
    pub fn sample_params(&self, s: usize) -> Params {
        let mut p = self.base.clone();
        p.seed = sample_seed(self.base.seed, s);
        p
    }

    /// The tuned wheel: the base without mistuning.
    pub fn tuned_params(&self) -> Params {
        let mut p = self.base.clone();
        p.mistuning = 0.0;
        p
    }

    /// The line that identifies the study in shard and journal files.
    pub fn identity(&self) -> String {
        format!(
            "samples={} blades={} mistuning={} seed={} {}",
            self.samples,
            self.blades(),
            self.base.mistuning,
            self.base.seed,
            self.origin
        )
    }
}

/// One solved sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Its index s.
    pub sample: usize,
    /// The seed its wheel was drawn from.
    pub seed: u64,
    /// The blades' relative stiffness deviations δ_j.
    pub deltas: Vec<f64>,
    /// Its peak, or why it could not be solved.
    pub outcome: Result<SampleResult, String>,
}

/// The result of a solved sample.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleResult {
    /// Amplification factor: the peak over the tuned wheel's.
    pub af: f64,
    /// The wheel's peak.
    pub peak: WheelPeak,
    /// Inverse participation ratio of the blade amplitudes at the peak (1/N to 1).
    pub ipr: f64,
}

/// Solves sample `s` against the tuned wheel's peak `tuned_m`.
pub fn solve_sample(spec: &MistuningSpec, tuned_m: f64, s: usize) -> Sample {
    let p = spec.sample_params(s);
    let outcome = wheel_peak(&p)
        .map(|peak| SampleResult {
            af: peak.peak_m / tuned_m,
            ipr: stats::inverse_participation_ratio(&peak.amplitudes_m),
            peak,
        })
        .map_err(|e| e.to_string());
    Sample {
        sample: s,
        seed: p.seed,
        deltas: p.blade_deltas(),
        outcome,
    }
}

/// The tuned wheel's peak, the reference of every sample's AF.
pub fn tuned_peak(spec: &MistuningSpec) -> Result<WheelPeak, RunError> {
    wheel_peak(&spec.tuned_params())
}

/// The summary of solved samples (failed ones left out).
pub fn summarise(samples: &[Sample]) -> Option<Summary> {
    let mut tally = Tally::default();
    samples.iter().for_each(|s| tally.add(s));
    tally.summary()
}

/// What a study's summary and figure need of its samples, gathered as they are solved: the
/// AF of each solved one (8 bytes a sample), the sum of their IPRs and the count of failed
/// ones. A study of millions of samples keeps this, not its rows.
#[derive(Debug, Clone, Default)]
pub struct Tally {
    /// The solved samples' AF (in the order added; sorted by [`Tally::summary`]).
    pub af: Vec<f64>,
    ipr_sum: f64,
    /// Samples that could not be solved.
    pub failed: usize,
    /// Solved samples whose peak is unstable, and whose peak could not be judged.
    unstable: usize,
    undecided: usize,
}

impl Tally {
    /// A tally with room for `samples` AF values, allocated once (a vector that doubles as it
    /// grows would hold up to twice the room at the end of a study of millions).
    pub fn with_capacity(samples: usize) -> Self {
        Self {
            af: Vec::with_capacity(samples),
            ..Self::default()
        }
    }

    /// Counts sample `s`.
    pub fn add(&mut self, s: &Sample) {
        match &s.outcome {
            Ok(r) => {
                self.af.push(r.af);
                self.ipr_sum += r.ipr;
                match r.peak.verdict.stable {
                    Some(false) => self.unstable += 1,
                    None => self.undecided += 1,
                    Some(true) => {}
                }
            }
            Err(_) => self.failed += 1,
        }
    }

    /// The summary of the solved samples (`None` without any); sorts [`Tally::af`].
    pub fn summary(&mut self) -> Option<Summary> {
        self.af.sort_by(f64::total_cmp);
        Summary::of_sorted(&self.af, self.ipr_sum)
            .map(|s| s.with_verdicts(self.unstable, self.undecided))
    }
}
