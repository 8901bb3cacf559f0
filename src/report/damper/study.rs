//! The damper curve as a [`Study`]: value after value of the axis, each unit of work one value
//! (its branches continued there and the scout's guard; where the peaks are not continued, its
//! peak searched afresh), every value whose peak is new or changed passed on. The explorer's
//! damper view pulls it, so the curve grows on the screen as it is continued. (A branch seeded
//! at a later value and continued back changes the earlier values it reaches: those are passed
//! on again.) The optimum is not refined here: the view marks the lowest value so far.

use super::track::Tracker;
use super::{DamperError, DamperSpec};
use crate::report::mistuning::WheelPeak;
use crate::sim::period::SimError;
use crate::sim::study::Study;

/// A value's tuned peak (its index on the axis), or why it has none.
pub type DamperUpdate = (usize, Result<WheelPeak, String>);

/// The damper curve of a [`DamperSpec`] in progress.
pub struct DamperStudy {
    spec: DamperSpec,
    /// The tracker, where the peaks are continued in the parameter.
    tracker: Option<Tracker>,
    /// The next value where they are not.
    next: usize,
}

impl DamperStudy {
    /// The study of `spec` (checked first: the request and every value's wheel).
    pub fn new(spec: DamperSpec) -> Result<Self, DamperError> {
        spec.check()?;
        let text = |e: crate::sim::run::RunError| DamperError(e.to_string());
        let tracker = if spec.tracks().map_err(text)? {
            Some(Tracker::new(spec.clone()).map_err(text)?)
        } else {
            None
        };
        Ok(DamperStudy {
            spec,
            tracker,
            next: 0,
        })
    }

    /// The axis's values.
    pub fn values(&self) -> &[f64] {
        &self.spec.axis.values
    }

    /// Whether the peaks are continued in the parameter.
    pub fn is_tracked(&self) -> bool {
        self.tracker.is_some()
    }

    /// Values taken so far.
    fn taken(&self) -> usize {
        self.tracker.as_ref().map_or(self.next, Tracker::taken)
    }
}

impl Study for DamperStudy {
    type Point = DamperUpdate;

    fn advance(&mut self, budget: u64, emit: &mut dyn FnMut(DamperUpdate)) -> Result<(), SimError> {
        for _ in 0..budget {
            if self.is_finished() {
                break;
            }
            let values = self.spec.axis.values.clone();
            match self.tracker.as_mut() {
                Some(t) => {
                    for j in t.step_next() {
                        let found = t.found().at[j].clone();
                        let peak = self.spec.tracked_peak(t, values[j], &found);
                        emit((j, peak.map_err(|e| e.to_string())));
                    }
                }
                None => {
                    let j = self.next;
                    self.next += 1;
                    emit((j, self.spec.peak(values[j]).map_err(|e| e.to_string())));
                }
            }
        }
        Ok(())
    }

    fn progress(&self) -> f64 {
        self.taken() as f64 / self.spec.axis.values.len().max(1) as f64
    }

    fn is_finished(&self) -> bool {
        self.taken() >= self.spec.axis.values.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::map::parse_axis;

    #[test]
    fn the_study_gives_the_command_s_peaks_value_by_value() {
        // The ring-damper wheel over Ft = 0.5 … 2 N: pulled one value a unit, every value's
        // last update is the damper curve's peak there.
        let p = crate::preset::Preset::load("ring-damper", &[])
            .unwrap()
            .base;
        let spec = DamperSpec {
            base: p,
            axis: parse_axis("--vary", "ft=0.5:2:0.5").unwrap(),
            samples: 0,
        };
        let curve = spec.run(&|| {}).unwrap();
        let mut study = DamperStudy::new(spec).unwrap();
        assert!(study.is_tracked());
        let mut last: Vec<Option<WheelPeak>> = vec![None; 4];
        let mut units = 0;
        while !study.is_finished() {
            study
                .advance(1, &mut |(j, peak)| last[j] = Some(peak.unwrap()))
                .unwrap();
            units += 1;
            assert_eq!(study.progress(), units as f64 / 4.0);
        }
        assert_eq!(units, 4);
        for (pt, got) in curve.points.iter().zip(&last) {
            assert_eq!(Some(&pt.peak), got.as_ref(), "ft {}", pt.value);
        }
    }
}
