//! Which steps of the engine become the explorer's time samples: about
//! [`SAMPLES_PER_PERIOD`] per excitation period, only in the tail of each chunk the scope
//! shows.

use crate::model::params::Params;
use crate::sim::{PeriodPoint, Snapshot, Study};

use super::protocol::{SCOPE_PERIODS, Sample};

/// Decimated time-history samples per excitation period (about what a wide chart resolves).
const SAMPLES_PER_PERIOD: f64 = 48.0;

/// The explorer's sample of a snapshot (the engine's one sample builder), with the
/// displacements, relative velocities and contact forces of up to three bodies and two contacts.
fn sample_of(s: &Snapshot) -> Sample {
    let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
    Sample {
        t_s: s.t_s,
        theta_rad: s.theta_rad,
        y_m: std::array::from_fn(|i| at(&s.y_m, i)),
        vrel_m_s: std::array::from_fn(|i| at(&s.vrel_m_s, i)),
        g_n: std::array::from_fn(|i| at(&s.g_n, i)),
    }
}

/// Which steps of the engine become time samples.
#[derive(Debug, Clone)]
pub struct Sampler {
    /// RK4 steps between samples.
    pub decimation: u64,
    /// Only the last `tail_steps` steps of a chunk are sampled (the scope shows only the newest
    /// periods, so the rest would be thrown away anyway).
    pub tail_steps: u64,
    counter: u64,
}

impl Sampler {
    /// About [`SAMPLES_PER_PERIOD`] samples per excitation period at the middle frequency;
    /// none for a ring (the explorer draws its wheel from the worker's ring frames instead of a
    /// time history).
    pub fn for_params(p: &Params) -> Self {
        if p.model.is_row() {
            return Sampler {
                decimation: 1,
                tail_steps: 0,
                counter: 0,
            };
        }
        let (fa, fb) = p.frequency_range_hz();
        let f = (0.5 * (fa + fb)).max(1e-3);
        let steps_per_period = 1.0 / (f * p.dt_s);
        Sampler {
            decimation: (steps_per_period / SAMPLES_PER_PERIOD).round().max(1.0) as u64,
            tail_steps: ((SCOPE_PERIODS as f64 + 2.0) * steps_per_period).ceil() as u64,
            counter: 0,
        }
    }
}

/// What [`drive`] returns.
#[derive(Debug, Clone, Default)]
pub struct Chunk {
    /// Time samples.
    pub samples: Vec<Sample>,
    /// Completed points.
    pub points: Vec<PeriodPoint>,
    /// The engine's error, if the run diverged.
    pub error: Option<String>,
}

/// Advances `study` by up to `n` units of work (RK4 steps), sampling the chunk's tail.
pub fn drive(study: &mut dyn Study<Point = PeriodPoint>, n: u64, sampler: &mut Sampler) -> Chunk {
    let mut chunk = Chunk::default();
    // Stop where the study ends, so that the tail sampled is its last periods.
    let n = study.work_left().map_or(n, |left| n.min(left));
    let mut points = Vec::new();
    let mut advance = |study: &mut dyn Study<Point = PeriodPoint>, k: u64| {
        study.advance(k, &mut |p| points.push(p))
    };
    // Only the last `tail_steps` steps are sampled, every `decimation`-th step.
    let head = n.saturating_sub(sampler.tail_steps);
    let mut result = advance(study, head);
    sampler.counter += head;
    let mut done = head;
    while result.is_ok() && done < n && !study.is_finished() {
        let to_sample = sampler.decimation - sampler.counter % sampler.decimation;
        let k = to_sample.min(n - done);
        result = advance(study, k);
        sampler.counter += k;
        done += k;
        if sampler.counter.is_multiple_of(sampler.decimation)
            && let Some(s) = study.snapshot()
        {
            chunk.samples.push(sample_of(&s));
        }
    }
    chunk.points = points;
    chunk.error = result.err().map(|e| e.to_string());
    chunk
}
