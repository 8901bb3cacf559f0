//! The damper view (`D`): the resonance peak of the couple or wheel against the slip force Ft,
//! continued value after value by the engine's [`DamperStudy`] and drawn as it grows, the
//! lowest value so far marked, a cursor read-out of any value.
//!
//! [`DamperState`] is what the UI holds (pure data: the axis and each value's peak as it came);
//! [`DamperRun`] is the worker's side, the study pulled one value at a time.

use crate::model::params::Params;
use crate::report::damper::DamperSpec;
use crate::report::damper::study::{DamperStudy, DamperUpdate};
use crate::report::map::{Axis, parse_axis};
use crate::report::mistuning::WheelPeak;
use crate::sim::study::Study;

use super::protocol::{Report, Tagged};

/// Values of Ft on the view's axis: 0 … [`FT_SPAN`] times the excitation amplitude.
pub const FT_VALUES: usize = 41;
/// The axis's end as a multiple of the excitation amplitude F0 (the slip forces that matter
/// are of its order: the presets' optima lie at 1 … 2 F0).
pub const FT_SPAN: f64 = 4.0;

/// The view's Ft axis of `params`: 0 … 4·F0 in 40 steps (the command line's axis of
/// `ft=0:TOP:STEP`).
pub fn ft_axis(params: &Params) -> Axis {
    let top = FT_SPAN * params.f0_n.abs().max(1e-6);
    let step = top / (FT_VALUES - 1) as f64;
    parse_axis("D", &format!("ft=0:{top}:{step}")).expect("a valid range of ft")
}

/// What the UI knows of the damper curve.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DamperState {
    /// Tag of the latest study started; reports of older ones are dropped.
    pub id: u64,
    /// The axis's values of Ft [N].
    pub values: Vec<f64>,
    /// Each value's tuned peak as it came (`None`: not yet; `Err`: why it has none).
    pub peaks: Vec<Option<Result<WheelPeak, String>>>,
    /// The study was refused.
    pub error: Option<String>,
    /// The value the cursor reads (an index into `values`).
    pub cursor: usize,
}

impl DamperState {
    /// Forgets the results and tags a new study over `values`.
    pub fn reset(&mut self, values: Vec<f64>) {
        self.id += 1;
        self.peaks = vec![None; values.len()];
        self.cursor = self.cursor.min(values.len().saturating_sub(1));
        self.values = values;
        self.error = None;
    }

    /// Values with a peak so far.
    pub fn done(&self) -> usize {
        self.peaks.iter().filter(|p| p.is_some()).count()
    }

    /// The lowest peak so far: (index, peak).
    pub fn lowest(&self) -> Option<(usize, &WheelPeak)> {
        self.peaks
            .iter()
            .enumerate()
            .filter_map(|(i, p)| p.as_ref()?.as_ref().ok().map(|p| (i, p)))
            .min_by(|a, b| a.1.peak_m.total_cmp(&b.1.peak_m))
    }

    /// Moves the cursor by `by` values (clamped to the axis).
    pub fn move_cursor(&mut self, by: isize) {
        let last = self.values.len().saturating_sub(1) as isize;
        self.cursor = (self.cursor as isize + by).clamp(0, last) as usize;
    }

    /// Applies a report of the worker's study; returns whether it was one.
    pub fn apply(&mut self, report: Report) -> Result<(), Report> {
        match report {
            Report::DamperPeaks(batch) => {
                for (j, peak) in batch {
                    if let Some(slot) = self.peaks.get_mut(j) {
                        *slot = Some(peak);
                    }
                }
            }
            Report::DamperFailed(e) => self.error = Some(e),
            other => return Err(other),
        }
        Ok(())
    }
}

/// The worker's side: the [`DamperStudy`] of a couple or wheel over [`ft_axis`], a value a
/// step.
pub struct DamperRun {
    id: u64,
    study: Result<DamperStudy, String>,
    done: bool,
}

impl DamperRun {
    /// The study of `params` over `axis`, tagged `id` (a refusal is reported by the first
    /// step). The parameters' mistuning is set aside: the view's curve is the tuned wheel's.
    pub fn start(id: u64, params: &Params, axis: Axis) -> Self {
        let mut base = params.clone();
        base.mistuning = 0.0;
        base.deltas = None;
        let spec = DamperSpec {
            base,
            axis,
            samples: 0,
        };
        DamperRun {
            id,
            study: DamperStudy::new(spec).map_err(|e| e.0),
            done: false,
        }
    }

    /// One value: its peak and those it changed, or the refusal, as a report; `None` once
    /// done.
    pub fn step(&mut self) -> Option<Tagged> {
        if self.done {
            return None;
        }
        let tag = |report| Tagged {
            run_id: self.id,
            report,
        };
        let study = match &mut self.study {
            Ok(s) => s,
            Err(e) => {
                self.done = true;
                return Some(tag(Report::DamperFailed(e.clone())));
            }
        };
        let mut batch: Vec<DamperUpdate> = Vec::new();
        if let Err(e) = study.advance(1, &mut |u| batch.push(u)) {
            self.done = true;
            return Some(tag(Report::DamperFailed(e.to_string())));
        }
        self.done = study.is_finished();
        Some(tag(Report::DamperPeaks(batch)))
    }
}
