//! Runs an [`App`]'s commands on the calling thread, for deterministic tests and frames: the
//! worker's own [`Run`], with no clock and no thread. A run's steady-state curve is computed
//! whole as the run starts (the worker spreads it over its first passes). The mistuning
//! view's study is stepped only by [`SyncDriver::run_study`] (the worker holds the sweep
//! meanwhile; here [`SyncDriver::run_for`] steps the sweep whenever asked).

use super::app::App;
use super::damper::DamperRun;
use super::mistuning::StudyRun;
use super::protocol::{Command, Report, Tagged};
use super::worker::Run;

/// Plays what an [`App`] asks for, synchronously.
#[derive(Default)]
pub struct SyncDriver {
    run: Option<Run>,
    study: Option<StudyRun>,
    damper: Option<DamperRun>,
}

impl SyncDriver {
    /// A driver with no run.
    pub fn new() -> Self {
        Self::default()
    }

    fn take_commands(&mut self, app: &mut App) {
        for cmd in app.take_commands() {
            match cmd {
                Command::Start { run_id, params } => {
                    self.run = match Run::start(run_id, &params) {
                        Ok(r) => Some(r),
                        Err(msg) => {
                            app.apply_report(Tagged {
                                run_id,
                                report: Report::Failed(msg),
                            });
                            None
                        }
                    };
                }
                Command::StartMistuning {
                    study_id,
                    params,
                    samples,
                    next,
                    tuned_m,
                } => self.study = Some(StudyRun::start(study_id, &params, samples, next, tuned_m)),
                Command::StopMistuning => self.study = None,
                Command::StartDamper {
                    study_id,
                    params,
                    axis,
                } => self.damper = Some(DamperRun::start(study_id, &params, axis)),
                Command::StopDamper => self.damper = None,
                _ => {}
            }
        }
    }

    /// Takes up to `steps` steps of the mistuning study (the tuned peak is one, each sample
    /// one), feeding every report to `app`; returns the steps taken.
    pub fn run_study(&mut self, app: &mut App, steps: usize) -> usize {
        let mut taken = 0;
        while taken < steps {
            self.take_commands(app);
            let Some(t) = self.study.as_mut().and_then(StudyRun::step) else {
                break;
            };
            app.apply_report(t);
            taken += 1;
        }
        self.take_commands(app);
        taken
    }

    /// Takes up to `steps` values of the damper view's curve, feeding every report to `app`;
    /// returns the steps taken.
    pub fn run_damper(&mut self, app: &mut App, steps: usize) -> usize {
        let mut taken = 0;
        while taken < steps {
            self.take_commands(app);
            let Some(t) = self.damper.as_mut().and_then(DamperRun::step) else {
                break;
            };
            app.apply_report(t);
            taken += 1;
        }
        self.take_commands(app);
        taken
    }

    /// Simulates up to `sim_s` seconds (over as many runs as the app starts on its own, as a
    /// preset family does), feeding every report to `app`. Returns the seconds simulated.
    pub fn run_for(&mut self, app: &mut App, sim_s: f64) -> f64 {
        let mut left = sim_s;
        loop {
            self.take_commands(app);
            if let Some(r) = self.run.as_mut().filter(|r| r.steady_pending()) {
                for t in r.drive_steady(u64::MAX, None) {
                    app.apply_report(t);
                }
            }
            let Some(r) = self.run.as_mut().filter(|r| !r.is_done()) else {
                return sim_s - left;
            };
            let n = ((left / r.dt_s()).round() as u64).min(20_000);
            if n == 0 {
                return sim_s - left;
            }
            let chunk = r.drive(n);
            left -= n as f64 * r.dt_s();
            let reports = r.reports(chunk, None);
            // A ring's wheel after every chunk (the worker sends it at most once per frame).
            let frame = r.ring_frame();
            for t in reports.into_iter().chain(frame) {
                app.apply_report(t);
            }
        }
    }

    /// Runs until the app starts no further run.
    pub fn run_to_end(&mut self, app: &mut App) {
        self.run_for(app, f64::INFINITY.min(1e7));
    }
}
