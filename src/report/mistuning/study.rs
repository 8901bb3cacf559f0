//! The mistuning study behind the [`Study`] interface: the tuned wheel's peak (unless it is
//! given), then the samples, pulled in budgets of samples. The command line pulls it in
//! batches solved in parallel and passes each sample to its sinks (the journal, the shard or
//! the table); the explorer's worker pulls one sample at a time between its commands.

use super::{MistuningSpec, Sample, WheelPeak, solve_sample, tuned_peak};
use crate::report::queue::Queue;
use crate::sim::period::SimError;
use crate::sim::study::Study;

/// What the study yields.
#[derive(Debug, Clone, PartialEq)]
pub enum MistuningPoint {
    /// The tuned wheel's peak, the reference of every AF, or why there is none (the study
    /// ends there).
    Tuned(Result<WheelPeak, String>),
    /// One mistuned wheel.
    Sample(Sample),
}

/// The samples `todo` of a mistuning study, in order.
#[derive(Debug, Clone)]
pub struct MistuningStudy {
    spec: MistuningSpec,
    tuned_m: Option<f64>,
    todo: Queue,
    failed: bool,
}

impl MistuningStudy {
    /// The study of the samples `todo` of `spec`, against the tuned peak `tuned_m` when it is
    /// known (else its first unit of work finds it).
    pub fn new(spec: MistuningSpec, todo: Queue, tuned_m: Option<f64>) -> Self {
        Self {
            spec,
            tuned_m,
            todo,
            failed: false,
        }
    }

    /// Its wheel and sample count.
    pub fn spec(&self) -> &MistuningSpec {
        &self.spec
    }

    /// The samples the next `advance(n, …)` solves, once the tuned peak is known, in order.
    pub fn upcoming(&self, n: usize) -> Vec<usize> {
        self.todo.upcoming(n)
    }
}

impl Study for MistuningStudy {
    type Point = MistuningPoint;

    /// Up to `budget` units of work: the tuned peak (one unit) when it is not known, then
    /// samples, a batch of more than one solved in parallel ([`Queue::take_each`]: each
    /// emitted as it is finished).
    fn advance(
        &mut self,
        budget: u64,
        emit: &mut dyn FnMut(MistuningPoint),
    ) -> Result<(), SimError> {
        let mut budget = budget;
        if self.is_finished() || budget == 0 {
            return Ok(());
        }
        let tuned_m = match self.tuned_m {
            Some(t) => t,
            None => {
                budget -= 1;
                let tuned = match tuned_peak(&self.spec) {
                    Ok(p) if p.peak_m > 0.0 => Ok(p),
                    Ok(_) => Err("the tuned wheel does not move".to_string()),
                    Err(e) => Err(e.to_string()),
                };
                match &tuned {
                    Ok(p) => self.tuned_m = Some(p.peak_m),
                    Err(_) => self.failed = true,
                }
                emit(MistuningPoint::Tuned(tuned));
                match self.tuned_m {
                    Some(t) => t,
                    None => return Ok(()),
                }
            }
        };
        let spec = &self.spec;
        self.todo
            .take_each(budget, |s| solve_sample(spec, tuned_m, s), &mut |s| {
                emit(MistuningPoint::Sample(s))
            });
        Ok(())
    }

    fn progress(&self) -> f64 {
        self.todo.progress()
    }

    fn is_finished(&self) -> bool {
        self.failed || (self.tuned_m.is_some() && self.todo.left() == 0)
    }

    fn work_left(&self) -> Option<u64> {
        Some(self.todo.left() as u64 + u64::from(self.tuned_m.is_none()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::Params;

    fn linear_wheel() -> MistuningSpec {
        let mut p = Params::default();
        for (k, v) in [
            ("model", "ring"),
            ("blades", "6"),
            ("ft", "0"),
            ("kc", "300"),
            ("mistuning", "0.05"),
        ] {
            p.set(k, v).unwrap();
        }
        MistuningSpec::new(p, "test".into(), 8).unwrap()
    }

    #[test]
    fn the_tuned_peak_comes_first_then_the_samples_in_order_whatever_the_budget() {
        let spec = linear_wheel();
        let mut one = MistuningStudy::new(spec.clone(), Queue::new((0..8).collect()), None);
        assert_eq!(one.work_left(), Some(9));
        let mut points = Vec::new();
        one.advance(1, &mut |p| points.push(p)).unwrap();
        assert!(matches!(&points[..], [MistuningPoint::Tuned(Ok(_))]));
        assert!(!one.is_finished());
        while !one.is_finished() {
            one.advance(3, &mut |p| points.push(p)).unwrap();
        }
        let MistuningPoint::Tuned(Ok(tuned)) = &points[0] else {
            unreachable!()
        };
        // The same samples solved at once, in parallel, against the given tuned peak: the
        // same results, each sample once (in the order they finished).
        let mut all = MistuningStudy::new(spec, Queue::new((0..8).collect()), Some(tuned.peak_m))
            .run_to_end()
            .unwrap();
        let number = |p: &MistuningPoint| match p {
            MistuningPoint::Sample(s) => s.sample,
            MistuningPoint::Tuned(_) => usize::MAX,
        };
        all.sort_by_key(number);
        points[1..].sort_by_key(number);
        assert_eq!(points[1..], all[..]);
        assert_eq!(
            all.iter().map(number).collect::<Vec<_>>(),
            (0..8).collect::<Vec<_>>()
        );
    }
}
