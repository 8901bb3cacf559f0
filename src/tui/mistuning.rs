//! The mistuning view of a ring: a Monte-Carlo study of the engine's
//! [`report::mistuning`](crate::report::mistuning), the tuned peak first and then sample after
//! sample, each finished one sent to the UI.
//!
//! [`MistuningState`] is what the UI holds (pure data: the samples delivered, their summary,
//! the worst wheel, the histogram's bins); [`StudyRun`] is the worker's side, the mistuning
//! [`MistuningStudy`] pulled one unit of work (the tuned peak or one sample) at a time, so the
//! worker looks at its commands between samples.

use std::time::Instant;

use crate::model::params::Params;
use crate::report::mistuning::study::{MistuningPoint, MistuningStudy};
use crate::report::mistuning::{MistuningSpec, Sample, Summary, WheelPeak, whitehead_bound};
use crate::report::queue::Queue;
use crate::sim::study::Study;

use super::protocol::{Report, Tagged};

/// The numbers of samples K the keys step through.
pub const SAMPLE_STEPS: &[usize] = &[
    10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10_000, 20_000, 50_000,
];
/// K when the view first opens.
pub const DEFAULT_SAMPLES: usize = 100;
/// The preset the explorer opens in the mistuning view.
pub const MISTUNING_PRESET: &str = "ring-mistuning";

/// What the UI knows of the mistuning study.
#[derive(Debug, Clone, PartialEq)]
pub struct MistuningState {
    /// Whether the view is shown (instead of the wheel and the response chart).
    pub open: bool,
    /// The number of samples K asked for.
    pub samples: usize,
    /// Tag of the latest study started; reports of older ones are dropped.
    pub id: u64,
    /// The wheel the results below belong to (`None`: no study yet).
    pub params: Option<Params>,
    /// The tuned wheel's peak, or why it could not be found.
    pub tuned: Option<Result<WheelPeak, String>>,
    /// The samples delivered, in order (sample s at index s).
    pub results: Vec<Sample>,
    /// The summary of the solved ones.
    pub summary: Option<Summary>,
    /// Index in `results` of the sample of the largest AF.
    pub worst: Option<usize>,
    /// The study was refused (not a ring, explicit deltas, …).
    pub error: Option<String>,
}

impl Default for MistuningState {
    fn default() -> Self {
        MistuningState {
            open: false,
            samples: DEFAULT_SAMPLES,
            id: 0,
            params: None,
            tuned: None,
            results: Vec::new(),
            summary: None,
            worst: None,
            error: None,
        }
    }
}

/// The AF histogram: `counts[b]` samples in [lo + b·w, lo + (b + 1)·w), w = (hi − lo)/bins
/// (the last bin also holds AF = hi).
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// Left end of the axis.
    pub lo: f64,
    /// Right end.
    pub hi: f64,
    /// Samples per bin.
    pub counts: Vec<usize>,
    /// Whitehead's bound ½(1 + √N), when it lies on the axis.
    pub whitehead: Option<f64>,
}

impl MistuningState {
    /// Forgets the results and tags a new study of `params`.
    pub fn reset(&mut self, params: &Params) {
        self.params = Some(params.clone());
        self.tuned = None;
        self.results.clear();
        self.summary = None;
        self.worst = None;
        self.error = None;
    }

    /// Samples delivered (solved or failed).
    pub fn delivered(&self) -> usize {
        self.results.len()
    }

    /// Samples that could not be solved.
    pub fn failed(&self) -> usize {
        self.results.iter().filter(|s| s.outcome.is_err()).count()
    }

    /// Whether every sample asked for is in (or the study cannot go on).
    pub fn is_complete(&self) -> bool {
        self.error.is_some()
            || matches!(self.tuned, Some(Err(_)))
            || self.results.len() >= self.samples
    }

    /// The tuned peak [m], when known.
    pub fn tuned_m(&self) -> Option<f64> {
        self.tuned.as_ref()?.as_ref().ok().map(|p| p.peak_m)
    }

    /// The worst sample so far.
    pub fn worst_sample(&self) -> Option<&Sample> {
        self.results.get(self.worst?)
    }

    /// The (AF, IPR) of every solved sample, in order.
    pub fn values(&self) -> Vec<(f64, f64, Option<bool>)> {
        self.results
            .iter()
            .filter_map(|s| {
                s.outcome
                    .as_ref()
                    .ok()
                    .map(|r| (r.af, r.ipr, r.peak.verdict.stable))
            })
            .collect()
    }

    /// Recomputes the summary and the worst sample from `results`.
    fn refresh(&mut self) {
        self.summary = Summary::of(&self.values());
        self.worst = self
            .results
            .iter()
            .enumerate()
            .filter_map(|(i, s)| s.outcome.as_ref().ok().map(|r| (i, r.af)))
            .fold(None, |best: Option<(usize, f64)>, (i, af)| match best {
                Some((_, b)) if b >= af => best,
                _ => Some((i, af)),
            })
            .map(|(i, _)| i);
    }

    /// Keeps the first `k` samples only (a study of K samples is the first K of a larger one).
    pub fn truncate(&mut self, k: usize) {
        if self.results.len() > k {
            self.results.truncate(k);
            self.refresh();
        }
    }

    /// Applies a report of the worker's study; returns whether it was one.
    pub fn apply(&mut self, report: Report) -> Result<(), Report> {
        match report {
            Report::MistuningTuned(t) => self.tuned = Some(t),
            Report::MistuningSamples(batch) => {
                for s in batch {
                    // In order only: a sample of a restarted study that is already in is
                    // dropped.
                    if s.sample != self.results.len() || self.results.len() >= self.samples {
                        continue;
                    }
                    let af = s.outcome.as_ref().ok().map(|r| r.af);
                    self.results.push(s);
                    let worst_af = self
                        .worst_sample()
                        .and_then(|w| w.outcome.as_ref().ok())
                        .map(|r| r.af);
                    if af.is_some_and(|a| worst_af.is_none_or(|w| a > w)) {
                        self.worst = Some(self.results.len() - 1);
                    }
                }
                // Once a batch: the summary sorts every AF.
                self.summary = Summary::of(&self.values());
            }
            Report::MistuningFailed(e) => self.error = Some(e),
            other => return Err(other),
        }
        Ok(())
    }

    /// The histogram of the AFs so far in `bins` bins, on an axis from below 1 to above the
    /// largest AF that takes in Whitehead's bound of `blades` blades when it is at most twice
    /// as far out as the data.
    pub fn histogram(&self, bins: usize, blades: usize) -> Histogram {
        let af: Vec<f64> = self.values().iter().map(|v| v.0).collect();
        histogram(&af, bins, blades)
    }
}

/// The histogram of `af` (see [`MistuningState::histogram`]).
pub fn histogram(af: &[f64], bins: usize, blades: usize) -> Histogram {
    let bins = bins.max(1);
    let (min, max) = af
        .iter()
        .fold((1.0f64, 1.0f64), |(l, h), &a| (l.min(a), h.max(a)));
    // At least 0.1 wide (all AF = 1 when there is no mistuning), and a little margin.
    let (min, max) = if max - min < 0.1 {
        let mid = 0.5 * (min + max);
        (mid - 0.05, mid + 0.05)
    } else {
        (min, max)
    };
    let pad = 0.05 * (max - min);
    let (mut lo, mut hi) = (min - pad, max + pad);
    let wb = whitehead_bound(blades);
    let whitehead = (wb <= hi + (hi - lo)).then(|| {
        hi = hi.max(wb + 0.03 * (wb - lo));
        wb
    });
    lo = lo.max(0.0);
    let w = (hi - lo) / bins as f64;
    let mut counts = vec![0; bins];
    for &a in af {
        // A value on an edge (to rounding) goes to the bin above it: with 22 bins the largest
        // sits on one by construction, (1 + pad)/(1 + 2·pad)·22 = 21.
        let b = (((a - lo) / w + 1e-9).floor().max(0.0) as usize).min(bins - 1);
        counts[b] += 1;
    }
    Histogram {
        lo,
        hi,
        counts,
        whitehead,
    }
}

/// The next number of samples up (`up`) or down from `k` in [`SAMPLE_STEPS`].
pub fn step_samples(k: usize, up: bool) -> usize {
    let next = if up {
        SAMPLE_STEPS.iter().copied().find(|&s| s > k)
    } else {
        SAMPLE_STEPS.iter().rev().copied().find(|&s| s < k)
    };
    next.unwrap_or(k)
}

/// Why `params` have no mistuning view, if they have none.
pub fn refusal(params: &Params) -> Option<String> {
    (!params.model.is_row()).then(|| {
        format!(
            "the mistuning view needs a wheel (model = ring; p: {MISTUNING_PRESET}), not `{}`",
            params.model.name()
        )
    })
}

/// The worker's side of a study: the [`MistuningStudy`] of samples `next..samples`, pulled
/// one unit (the tuned peak, a sample) at a time.
pub struct StudyRun {
    id: u64,
    study: Result<MistuningStudy, String>,
    done: bool,
}

impl StudyRun {
    /// A study of `samples` wheels of `params` tagged `id`, from sample `next` against the
    /// tuned peak `tuned_m` when it is known (a study resumed); a refusal is reported by the
    /// first step.
    pub fn start(
        id: u64,
        params: &Params,
        samples: usize,
        next: usize,
        tuned_m: Option<f64>,
    ) -> Self {
        let study = MistuningSpec::new(params.clone(), "explorer".into(), samples)
            .map(|spec| MistuningStudy::new(spec, Queue::new((next..samples).collect()), tuned_m))
            .map_err(|e| e.to_string());
        StudyRun {
            id,
            study,
            done: false,
        }
    }

    /// Whether it has nothing left to do.
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// One unit of work: the refusal, the tuned peak or the next sample, as a report; `None`
    /// once done.
    pub fn step(&mut self) -> Option<Tagged> {
        self.step_batch(1, None)
    }

    /// As [`StudyRun::step`], but up to `most` samples in one report, and no more once
    /// `until` has passed (the worker sends what a frame's time solves: one sample with
    /// friction, many without, so the UI sums them up once).
    pub fn step_batch(&mut self, most: usize, until: Option<Instant>) -> Option<Tagged> {
        if self.done {
            return None;
        }
        let id = self.id;
        let tag = |report| Tagged { run_id: id, report };
        let study = match &mut self.study {
            Err(e) => {
                self.done = true;
                return Some(tag(Report::MistuningFailed(e.clone())));
            }
            Ok(s) if s.is_finished() => {
                self.done = true;
                return None;
            }
            Ok(s) => s,
        };
        let mut tuned = None;
        let mut batch = Vec::new();
        while !study.is_finished() && tuned.is_none() && batch.len() < most.max(1) {
            // A sample's solver does not fail the study: its failure is the sample's outcome.
            let _ = study.advance(1, &mut |p| match p {
                MistuningPoint::Tuned(t) => tuned = Some(t),
                MistuningPoint::Sample(s) => batch.push(s),
            });
            if until.is_some_and(|u| Instant::now() >= u) {
                break;
            }
        }
        self.done = study.is_finished();
        let report = match tuned {
            Some(t) => Report::MistuningTuned(t),
            None => Report::MistuningSamples(batch),
        };
        Some(tag(report))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::mistuning::SampleResult;

    fn sample(s: usize, af: f64) -> Sample {
        Sample {
            sample: s,
            seed: 100 + s as u64,
            deltas: vec![0.0; 4],
            outcome: Ok(SampleResult {
                af,
                peak: WheelPeak {
                    peak_m: af * 1e-3,
                    f_hz: 113.0,
                    blade: s % 4,
                    amplitudes_m: vec![af * 1e-3; 4],
                    verdict: crate::report::mistuning::Verdict::linear(1.0, 113.0),
                },
                ipr: 0.25,
            }),
        }
    }

    fn deliver(st: &mut MistuningState, s: Sample) {
        st.apply(Report::MistuningSamples(vec![s])).unwrap();
    }

    #[test]
    fn the_summary_histogram_and_worst_follow_the_samples_delivered() {
        let mut st = MistuningState {
            samples: 5,
            ..Default::default()
        };
        st.reset(&Params::default());
        assert!(st.summary.is_none() && st.histogram(10, 4).counts.iter().all(|&c| c == 0));
        for (s, af) in [(0, 1.1), (1, 0.95), (2, 1.3)] {
            deliver(&mut st, sample(s, af));
        }
        let sum = st.summary.clone().unwrap();
        assert_eq!((sum.samples, sum.max), (3, 1.3));
        assert!((sum.above_1 - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(st.worst_sample().unwrap().sample, 2);
        // Four blades: Whitehead's 1.5 on the axis, every sample in a bin.
        let h = st.histogram(10, 4);
        assert_eq!(h.whitehead, Some(1.5));
        assert!(h.lo < 0.95 && h.hi > 1.5);
        assert_eq!(h.counts.iter().sum::<usize>(), 3);
        let bin = |a: f64| ((a - h.lo) / ((h.hi - h.lo) / 10.0)) as usize;
        assert_eq!(h.counts[bin(1.3)], 1);
        // Out of order or a repeat: dropped. A failure counts as delivered, not in the stats.
        deliver(&mut st, sample(1, 9.0));
        deliver(&mut st, sample(7, 9.0));
        assert_eq!(st.delivered(), 3);
        let mut failed = sample(3, 0.0);
        failed.outcome = Err("diverged".into());
        deliver(&mut st, failed);
        assert_eq!((st.delivered(), st.failed()), (4, 1));
        assert_eq!(st.summary.as_ref().unwrap().samples, 3);
        deliver(&mut st, sample(4, 1.2));
        assert!(st.is_complete());
        deliver(&mut st, sample(5, 2.0));
        assert_eq!(st.delivered(), 5, "no more than K");
        // Fewer samples: the first ones stay, the worst among them.
        st.truncate(2);
        assert_eq!(st.worst_sample().unwrap().sample, 0);
        assert_eq!(st.summary.as_ref().unwrap().max, 1.1);
    }

    #[test]
    fn whitehead_leaves_the_axis_when_far_beyond_the_data() {
        let h = histogram(&[1.0, 1.02, 1.05], 20, 1000);
        assert_eq!(h.whitehead, None);
        assert!(h.hi < 1.2, "{h:?}");
        // No mistuning: every AF is 1, on an axis 0.1 wide.
        let h = histogram(&[1.0; 5], 20, 24);
        assert_eq!(h.whitehead, None);
        assert!((h.hi - h.lo - 0.11).abs() < 1e-12, "{h:?}");
        assert_eq!(h.counts[9] + h.counts[10], 5, "in the middle bins: {h:?}");
    }

    /// With 22 bins the smallest and largest values sit on bin edges by construction: they go
    /// to the bins above the edges whatever the last bits of the values (the 24-blade study's
    /// first two AFs, 0.9063798636 and 1.0382784939, as the old and the scouted peaks gave them).
    #[test]
    fn values_on_bin_edges_go_to_the_bin_above() {
        for af in [
            [0.906_379_863_600_818_6, 1.038_278_493_889_191],
            [0.906_379_864_157_086_8, 1.038_278_493_889_191_4],
        ] {
            let h = histogram(&af, 22, 24);
            assert_eq!((h.counts[1], h.counts[21]), (1, 1), "{af:?}: {h:?}");
        }
    }

    #[test]
    fn sample_counts_step_on_round_values() {
        assert_eq!(step_samples(100, true), 200);
        assert_eq!(step_samples(100, false), 50);
        assert_eq!(step_samples(10, false), 10);
        assert_eq!(step_samples(150, true), 200);
        assert_eq!(step_samples(50_000, true), 50_000);
    }

    #[test]
    fn a_study_run_sends_the_tuned_peak_then_its_samples() {
        let p = crate::preset::Preset::load(MISTUNING_PRESET, &[("ft".into(), "0".into())])
            .unwrap()
            .base;
        let mut run = StudyRun::start(3, &p, 3, 0, None);
        let mut st = MistuningState {
            samples: 3,
            ..Default::default()
        };
        st.reset(&p);
        while let Some(t) = run.step() {
            assert_eq!(t.run_id, 3);
            st.apply(t.report).unwrap();
        }
        assert!(st.tuned_m().is_some() && st.is_complete());
        assert_eq!(st.values().len(), 3);
        // Resumed from sample 1 against the known tuned peak: the same samples 1 and 2, in
        // one batch.
        let mut again = StudyRun::start(4, &p, 3, 1, st.tuned_m());
        let t = again.step_batch(10, None).unwrap();
        assert_eq!(t.report, Report::MistuningSamples(st.results[1..].to_vec()));
        assert!(again.is_done() && again.step().is_none());
        // A couple is refused on the first step.
        let mut bad = StudyRun::start(5, &Params::default(), 3, 0, None);
        assert!(matches!(
            bad.step().unwrap().report,
            Report::MistuningFailed(_)
        ));
    }
}
