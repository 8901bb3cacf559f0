//! The messages between the UI thread and the simulation worker, and what both sides agree on.
//!
//! The UI sends [`Command`]s; the worker answers with [`Report`]s, each [`Tagged`] with the run it
//! belongs to so the UI can drop those of older runs. Plain data: neither side's code is needed
//! to read or build them.

use crate::model::channel::Read;
use crate::model::params::Params;
use crate::report::mistuning::{Sample as WheelSample, WheelPeak};
use crate::sim::PeriodPoint;
use crate::sim::hb::Bifurcation;

/// Excitation periods shown in the triggered time-history window (the worker samples enough
/// of each chunk's tail to fill it).
pub const SCOPE_PERIODS: usize = 4;

/// One decimated time-history sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Time [s].
    pub t_s: f64,
    /// Excitation phase θ [rad] (grows by 2π per period); the scope triggers on it.
    pub theta_rad: f64,
    /// Displacements y1, y2, y3 [m] (y3 = 0 for direct contact).
    pub y_m: [f64; 3],
    /// Relative velocity of each contact [m/s]: v1 − v2 (direct), or v1 − v3 and v2 − v3.
    pub vrel_m_s: [f64; 2],
    /// Friction force of each contact [N].
    pub g_n: [f64; 2],
}

/// One point of the steady-state (harmonic-balance) curve drawn under the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyPoint {
    /// Frequency and amplitudes, as every study reports them.
    pub point: PeriodPoint,
    /// Whether the periodic solution is stable (`None` when not computed).
    pub stable: Option<bool>,
    /// Where the point is a located bifurcation of the curve.
    pub bifurcation: Option<Bifurcation>,
}

/// What a ring's wheel looks like now (sent at most about once per frame, since each vector
/// has one entry per blade).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RingFrame {
    /// Time of `y_m` [s].
    pub t_s: f64,
    /// Frequency of the latest finished period [Hz].
    pub period_f_hz: f64,
    /// Each blade's amplitude max |y_j| in the latest finished period [m].
    pub period_m: Vec<f64>,
    /// Each blade's largest period amplitude so far in the run [m] (never below `period_m`).
    pub peak_m: Vec<f64>,
    /// Each blade's displacement at `t_s` [m].
    pub y_m: Vec<f64>,
    /// Under the 2-D law, the share of the latest finished period that each gap's contact was
    /// open (the larger of a friction element's two; gap j between blades j and j + 1); empty
    /// under the other laws.
    pub open: Vec<f64>,
}

/// UI → worker.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// (Re)start a sweep; reports carry `run_id`, so the UI drops those of older runs.
    Start {
        /// Tag of the run.
        run_id: u64,
        /// Its parameters.
        params: Box<Params>,
    },
    /// Stop stepping until [`Command::Resume`].
    Pause,
    /// Continue stepping.
    Resume,
    /// Simulated seconds per wall second; `None` = as fast as the machine goes.
    SetSpeed(Option<f64>),
    /// (Re)start the mistuning study of a ring (the [mistuning view](super::mistuning)); the
    /// sweep is held while a study is there, finished or not.
    StartMistuning {
        /// Tag of the study (its own counter, not the sweep's).
        study_id: u64,
        /// The wheel: `mistuning` and `seed` set the draws.
        params: Box<Params>,
        /// Number of samples K.
        samples: usize,
        /// The first sample to solve (the ones before are in the UI already).
        next: usize,
        /// The tuned peak [m] when the UI has it (then it is not solved again).
        tuned_m: Option<f64>,
    },
    /// Drop the mistuning study; the sweep goes on.
    StopMistuning,
    /// (Re)start the damper curve of the [damper view](super::damper) (the sweep is held while
    /// it is there).
    StartDamper {
        /// Tag of the study (the damper view's own counter).
        study_id: u64,
        /// The couple or wheel.
        params: Box<Params>,
        /// The values of Ft.
        axis: crate::report::map::Axis,
    },
    /// Drop the damper curve; the sweep goes on.
    StopDamper,
    /// End the worker thread.
    Stop,
}

/// Worker → UI.
#[derive(Debug, Clone, PartialEq)]
pub enum Report {
    /// What one engine chunk produced.
    Chunk {
        /// Decimated time samples (only the chunk's tail at high speed).
        samples: Vec<Sample>,
        /// Completed excitation periods (of a ring, their [`summary`](super::ring::summary)).
        points: Vec<PeriodPoint>,
        /// Simulated time [s].
        t_s: f64,
        /// Excitation frequency [Hz].
        f_hz: f64,
        /// Fraction of the sweep done.
        progress: f64,
        /// Measured simulated seconds per wall second, when a window completed.
        achieved_speed: Option<f64>,
    },
    /// Points of the run's steady-state (harmonic-balance) curve, computed beside the sweep.
    Steady {
        /// New points in continuation order.
        points: Vec<SteadyPoint>,
        /// Whether the curve is complete.
        finished: bool,
    },
    /// The finished steady-state curve's peaks, solved again at fixed frequency between its
    /// points ([`crate::sim::hb::peak::curve_peak`]): (read, f [Hz], value [m]) per point read
    /// the curve keeps.
    SteadyPeaks(Vec<(Read, f64, f64)>),
    /// The backbone of the nonlinear mode the forcing excites (EPMC), up to the finished steady
    /// curve's highest amplitude: its points' frequencies and amplitudes (of a ring, their
    /// summaries).
    Backbone(Vec<PeriodPoint>),
    /// A note on the steady-state curve: it could not be computed or stopped early, or how a
    /// law was solved. The sweep is not affected.
    SteadyNote(String),
    /// A ring's wheel now: per-blade amplitudes and displacements.
    Ring(RingFrame),
    /// The sweep reached its end frequency.
    Finished,
    /// The parameters were refused or the run diverged.
    Failed(String),
    /// The mistuning study's tuned peak, or why it has none.
    MistuningTuned(Result<WheelPeak, String>),
    /// Finished samples of the mistuning study, in order (those done within about a frame:
    /// one with friction, many without).
    MistuningSamples(Vec<WheelSample>),
    /// The mistuning study was refused.
    MistuningFailed(String),
    /// Values of the damper curve: a value's tuned peak (or why it has none), the value just
    /// taken and any earlier one it changed.
    DamperPeaks(Vec<crate::report::damper::study::DamperUpdate>),
    /// The damper curve was refused.
    DamperFailed(String),
}

/// A report with the run it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct Tagged {
    /// The run.
    pub run_id: u64,
    /// What happened.
    pub report: Report,
}
