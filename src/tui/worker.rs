//! The simulation worker: owns the engine's studies (a [`Sweep`] by default) on its own thread.
//!
//! The UI sends [`Command`]s over one channel and drains [`Tagged`] reports from another with
//! `try_recv`; the worker polls its commands with `try_recv` between engine chunks. Neither side
//! ever blocks on the other. [`drive`] is the one place that steps the engine and [`Run`] the one
//! place that turns its chunks into reports; tests run both synchronously through
//! [`SyncDriver`](super::driver::SyncDriver), so frames are deterministic. The messages are in
//! [`protocol`](super::protocol); this module knows nothing of the UI's state.

use std::sync::mpsc::{self, Receiver, Sender, TryRecvError};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use crate::model::channel::Read;
use crate::model::friction::Law;
use crate::model::params::Params;
use crate::model::topology;
use crate::report::modes;
use crate::sim::hb::peak::curve_peak;
use crate::sim::hb::{Hb, HbPoint, HbSettings};
use crate::sim::{PeriodPoint, Study, Sweep};

use super::mistuning::StudyRun;
use super::protocol::{Command, Report, SteadyPoint, Tagged};
use super::ring::{self, RingTracker};
use super::sampler::{Chunk, Sampler, drive};

/// Wall time the worker aims to spend in one engine chunk at full speed.
const CHUNK_WALL: Duration = Duration::from_millis(15);
/// Window over which the achieved speed is measured.
const SPEED_WINDOW: Duration = Duration::from_millis(500);
/// Settings of a wheel's steady-state curve under the sweep: fewer samples than the CLI's
/// default (amplitudes within ~0.2 %, a whole curve in tens of milliseconds), with stability.
/// A couple's curve takes the run's own `harmonics` and `samples`, as `run --mode hb` does:
/// Hill's verdict on a steep law needs them (the falling-friction couple of
/// tests/bifurcation.rs flickers between stable and unstable at 256 samples, and with it its
/// located bifurcations).
pub const STEADY_SETTINGS: HbSettings = HbSettings {
    harmonics: 7,
    samples: 256,
    stability: true,
};
/// Wall time the worker spends on the steady-state curve per pass of its loop, so that the
/// sweep's pacing hardly notices it.
const STEADY_WALL: Duration = Duration::from_millis(20);
/// Longest [`WorkerHandle::stop`] waits for the worker to finish its step.
pub const STOP_WAIT: Duration = Duration::from_millis(500);
/// Least wall time between two frames of a ring's wheel (each has vectors of N entries; the
/// UI redraws at most 30 times a second).
const RING_FRAME_INTERVAL: Duration = Duration::from_millis(33);

/// A study the explorer draws as a response curve: any study whose points are response points
/// (a sweep, a stepped-sine steady state mapped to its points, …).
pub type ResponseStudy = Box<dyn Study<Point = PeriodPoint> + Send>;

/// Handle owned by the UI thread.
pub struct WorkerHandle {
    /// Commands to the worker.
    pub commands: Sender<Command>,
    /// Reports from it.
    pub reports: Receiver<Tagged>,
    join: Option<JoinHandle<()>>,
}

impl WorkerHandle {
    /// Asks the worker to stop and waits for it, at most [`STOP_WAIT`].
    pub fn stop(mut self) {
        let _ = self.commands.send(Command::Stop);
        if let Some(j) = self.join.take() {
            // The worker looks at its commands between steps; a step (a ring's stability, say)
            // may take seconds, and it owns no file, so the wait is bounded.
            let asked = Instant::now();
            while !j.is_finished() && asked.elapsed() < STOP_WAIT {
                thread::sleep(Duration::from_millis(2));
            }
            if j.is_finished() {
                let _ = j.join();
            }
        }
    }

    /// Asks the worker to stop without waiting for it (the process is about to end).
    pub fn abandon(mut self) {
        let _ = self.commands.send(Command::Stop);
        drop(self.join.take());
    }
}

/// Spawns the worker thread.
pub fn spawn() -> WorkerHandle {
    let (cmd_tx, cmd_rx) = mpsc::channel();
    let (rep_tx, rep_rx) = mpsc::channel();
    let join = thread::Builder::new()
        .name("sim-worker".into())
        .spawn(move || worker_loop(cmd_rx, rep_tx))
        .expect("spawn worker thread");
    WorkerHandle {
        commands: cmd_tx,
        reports: rep_rx,
        join: Some(join),
    }
}

/// The studies being played for one set of parameters: the first is drawn as the running
/// curve and sampled for the scope; the others (a steady-state curve under the sweep, say) are
/// advanced by the same budgets. The worker thread and
/// [`SyncDriver`](super::driver::SyncDriver) step it the same way.
pub struct Run {
    id: u64,
    studies: Vec<ResponseStudy>,
    sampler: Sampler,
    dt_s: f64,
    done: bool,
    /// The steady-state (harmonic-balance) curve of the same parameters, while unfinished.
    steady: Option<Hb>,
    /// What solves the curve's peaks again once it is finished (a couple's or a chain's; a
    /// ring's points are sent as summaries and keep the points' peaks).
    steady_peaks: Option<PeakSolve>,
    /// Notes on it not yet reported.
    steady_notes: Vec<String>,
    /// The parameters whose nonlinear mode's backbone is drawn once the steady curve is
    /// finished (a couple's, a tuned wheel's), and the largest first-blade amplitude of the
    /// curve so far [m], which the backbone reaches.
    backbone: Option<(Params, f64)>,
    /// A ring's per-blade amplitudes (its points are sent as their summaries).
    ring: Option<RingTracker>,
}

/// The steady curve's points with their coefficients, the balance without stability that
/// solves its peaks again between them, and the point reads whose peaks are solved.
struct PeakSolve {
    solver: Hb,
    curve: Vec<HbPoint>,
    reads: Vec<Read>,
    blades: usize,
}

impl PeakSolve {
    /// Each read's peak: (read, f [Hz], value [m]).
    fn peaks(&self) -> Vec<(Read, f64, f64)> {
        self.reads
            .iter()
            .filter_map(|&r| {
                curve_peak(&self.solver, &self.curve, |q| {
                    q.point.read(r, self.blades).unwrap_or(0.0)
                })
                .map(|(f, a)| (r, f, a))
            })
            .collect()
    }
}

impl Run {
    /// A sweep of `params` tagged `run_id`; the engine's refusal as text.
    pub fn start(run_id: u64, params: &Params) -> Result<Self, String> {
        let sweep = Sweep::new(params).map_err(|e| e.to_string())?;
        Ok(Self::of_studies(run_id, params, vec![Box::new(sweep)]).with_steady(params))
    }

    /// The same run with the steady-state curve of `params` beside it (advanced by
    /// [`Run::drive_steady`]); when harmonic balance refuses `params`, a note instead.
    pub fn with_steady(mut self, params: &Params) -> Self {
        // A couple's stability costs little, and so does a ring's where it costs about what
        // its points cost (a tuned smooth-law wheel per wave number, the exact monodromy of
        // a Jenkins or rigid-stick wheel's cell of at most 24 bodies). Elsewhere (the
        // integrated monodromy, 4N and more integrations of a period per point; a larger
        // cell's exact one) it would hold up the sweep beside it, so the explorer leaves it
        // to `run --mode hb`.
        let ring = params.model.is_row();
        let settings = if ring {
            STEADY_SETTINGS
        } else {
            HbSettings::of(params)
        };
        match Hb::new(params, settings) {
            Ok(hb) => {
                let judged = !ring || hb.judges_cheaply();
                let hb = if judged { hb } else { hb.without_stability() };
                if !judged {
                    self.steady_notes.push(format!(
                        "steady (HB) of the {} without stability (run --mode hb judges it)",
                        params.model.name()
                    ));
                }
                if params.law == Law::Sign {
                    self.steady_notes
                        .push("steady (HB) solves law sign as coulomb".into());
                }
                if !ring {
                    let channels = topology::channels(params);
                    let reads: Vec<Read> = channels
                        .kept
                        .iter()
                        .map(|c| c.read)
                        .filter(|r| r.is_point())
                        .collect();
                    self.steady_peaks = Some(PeakSolve {
                        solver: hb.clone().without_stability(),
                        curve: Vec::new(),
                        reads,
                        blades: channels.blades,
                    });
                }
                self.steady = Some(hb);
                let tuned = params.mistuning == 0.0 && params.deltas.is_none();
                if !ring || tuned {
                    self.backbone = Some((params.clone(), 0.0));
                }
            }
            Err(e) => self.steady_notes.push(format!("no steady (HB): {e}")),
        }
        self
    }

    /// Whether the steady-state curve has work or notes left.
    pub fn steady_pending(&self) -> bool {
        self.steady.is_some() || !self.steady_notes.is_empty()
    }

    /// Advances the steady-state curve by up to `steps` continuation steps, stopping early once
    /// `until` has passed; its reports (none when there is nothing to say). A curve that
    /// cannot go on ends with a note; the sweep is not affected.
    pub fn drive_steady(&mut self, steps: u64, until: Option<Instant>) -> Vec<Tagged> {
        let tag = |report| Tagged {
            run_id: self.id,
            report,
        };
        let mut out: Vec<Tagged> = self
            .steady_notes
            .drain(..)
            .map(|n| tag(Report::SteadyNote(n)))
            .collect();
        let Some(hb) = self.steady.as_mut() else {
            return out;
        };
        let mut points = Vec::new();
        let mut error = None;
        for _ in 0..steps {
            let blades = self.ring.as_ref().map(RingTracker::blades);
            let kept = &mut self.steady_peaks;
            let top = &mut self.backbone;
            let r = hb.advance(1, &mut |p| {
                if let Some((_, a)) = top.as_mut() {
                    *a = a.max(p.point.amp_m[0]);
                }
                if let Some(k) = kept.as_mut() {
                    k.curve.push(p.clone());
                }
                points.push(SteadyPoint {
                    stable: p.stable,
                    bifurcation: p.bifurcation,
                    point: match blades {
                        Some(n) => ring::summary(&p.point, n),
                        None => p.point,
                    },
                })
            });
            if let Err(e) = r {
                error = Some(e.to_string());
                break;
            }
            if hb.is_finished() || until.is_some_and(|t| Instant::now() >= t) {
                break;
            }
        }
        let finished = hb.is_finished();
        if finished {
            self.steady = None;
        }
        if !points.is_empty() || finished {
            out.push(tag(Report::Steady { points, finished }));
        }
        if finished && let Some(k) = self.steady_peaks.take() {
            out.push(tag(Report::SteadyPeaks(k.peaks())));
        }
        // The nonlinear mode the forcing excites, up to the curve's highest amplitude (a few
        // milliseconds: 60 amplitudes of one mode).
        if finished
            && let Some((p, top)) = self.backbone.take()
            && top > 0.0
            && let Ok(points) = modes::backbone_points(&p, top)
        {
            let blades = self.ring.as_ref().map(RingTracker::blades);
            let points = (points.into_iter())
                .map(|q| match blades {
                    Some(n) => ring::summary(&q, n),
                    None => q,
                })
                .collect();
            out.push(tag(Report::Backbone(points)));
        }
        if let Some(e) = error {
            out.push(tag(Report::SteadyNote(format!("steady (HB) {e}"))));
        }
        out
    }

    /// A run of `studies` (at least one) of `params`, tagged `run_id`.
    pub fn of_studies(run_id: u64, params: &Params, studies: Vec<ResponseStudy>) -> Self {
        assert!(!studies.is_empty(), "a run needs a study");
        Run {
            id: run_id,
            studies,
            sampler: Sampler::for_params(params),
            dt_s: params.dt_s,
            done: false,
            steady: None,
            steady_peaks: None,
            steady_notes: Vec::new(),
            backbone: None,
            ring: (params.model.is_row())
                .then(|| RingTracker::new(params.ring_blades() as usize, topology::gaps(params))),
        }
    }

    /// A ring's wheel now (per-blade amplitudes, displacements of the first study), tagged;
    /// `None` for a couple.
    pub fn ring_frame(&self) -> Option<Tagged> {
        let tracker = self.ring.as_ref()?;
        let s = self.studies[0].snapshot().unwrap_or_default();
        Some(Tagged {
            run_id: self.id,
            report: Report::Ring(tracker.frame(s.t_s, &s.y_m)),
        })
    }

    /// RK4 step [s].
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Whether the run finished or failed (it steps no further).
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// Advances every study by up to `n` units of work; the first one's samples and points,
    /// then each other study's points in [`Chunk`]s of their own.
    pub fn drive_all(&mut self, n: u64) -> Vec<Chunk> {
        let (first, rest) = self.studies.split_first_mut().expect("a run has a study");
        let mut chunks = vec![drive(first.as_mut(), n, &mut self.sampler)];
        for s in rest {
            let mut points = Vec::new();
            let r = s.advance(n, &mut |p| points.push(p));
            chunks.push(Chunk {
                samples: Vec::new(),
                points,
                error: r.err().map(|e| e.to_string()),
            });
        }
        chunks
    }

    /// Advances the first study by up to `n` units of work (the others by as much).
    pub fn drive(&mut self, n: u64) -> Chunk {
        self.drive_all(n).swap_remove(0)
    }

    /// The reports of a chunk of the first study just driven: the chunk itself, then
    /// [`Report::Failed`] or [`Report::Finished`] if the run ended with it.
    pub fn reports(&mut self, chunk: Chunk, achieved_speed: Option<f64>) -> Vec<Tagged> {
        let tag = |report| Tagged {
            run_id: self.id,
            report,
        };
        let points = match self.ring.as_mut() {
            Some(tracker) => chunk
                .points
                .iter()
                .map(|p| {
                    tracker.observe(p);
                    ring::summary(p, tracker.blades())
                })
                .collect(),
            None => chunk.points,
        };
        let first = &self.studies[0];
        let mut out = vec![tag(Report::Chunk {
            samples: chunk.samples,
            points,
            t_s: first.snapshot().map_or(0.0, |s| s.t_s),
            f_hz: first.frequency_hz().unwrap_or(0.0),
            progress: first.progress(),
            achieved_speed,
        })];
        if let Some(msg) = chunk.error {
            self.done = true;
            out.push(tag(Report::Failed(msg)));
        } else if first.is_finished() {
            self.done = true;
            out.push(tag(Report::Finished));
        }
        out
    }
}

fn worker_loop(commands: Receiver<Command>, reports: Sender<Tagged>) {
    let mut run: Option<Run> = None;
    // The mistuning view's study: while there, it alone is stepped (a sample a pass) and the
    // sweep waits.
    let mut study: Option<StudyRun> = None;
    // The damper view's curve: likewise, a value a pass.
    let mut damper: Option<crate::tui::damper::DamperRun> = None;
    let mut paused = false;
    let mut speed: Option<f64> = Some(1.0);
    let mut max_chunk: u64 = 1000;
    let mut budget_s = 0.0;
    let mut last = Instant::now();
    let (mut window_start, mut window_sim_s) = (Instant::now(), 0.0);
    let mut last_ring_frame = Instant::now();
    loop {
        loop {
            match commands.try_recv() {
                Ok(Command::Start { run_id, params }) => {
                    paused = false;
                    budget_s = 0.0;
                    run = match Run::start(run_id, &params) {
                        Ok(r) => Some(r),
                        Err(msg) => {
                            let _ = reports.send(Tagged {
                                run_id,
                                report: Report::Failed(msg),
                            });
                            None
                        }
                    };
                }
                Ok(Command::StartMistuning {
                    study_id,
                    params,
                    samples,
                    next,
                    tuned_m,
                }) => study = Some(StudyRun::start(study_id, &params, samples, next, tuned_m)),
                Ok(Command::StartDamper {
                    study_id,
                    params,
                    axis,
                }) => {
                    damper = Some(crate::tui::damper::DamperRun::start(
                        study_id, &params, axis,
                    ))
                }
                Ok(Command::StopDamper) => {
                    damper = None;
                    budget_s = 0.0;
                    last = Instant::now();
                    (window_start, window_sim_s) = (Instant::now(), 0.0);
                }
                Ok(Command::StopMistuning) => {
                    // The sweep goes on from now: no budget or speed window over the wait.
                    study = None;
                    budget_s = 0.0;
                    last = Instant::now();
                    (window_start, window_sim_s) = (Instant::now(), 0.0);
                }
                Ok(Command::Pause) => paused = true,
                Ok(Command::Resume) => paused = false,
                Ok(Command::SetSpeed(s)) => {
                    speed = s;
                    budget_s = 0.0;
                    (window_start, window_sim_s) = (Instant::now(), 0.0);
                }
                Ok(Command::Stop) | Err(TryRecvError::Disconnected) => return,
                Err(TryRecvError::Empty) => break,
            }
        }
        // A view's study (the damper curve's value, or mistuning samples for about a frame:
        // one with friction, a hundred or so without) holds the sweep.
        let held = match (damper.as_mut(), study.as_mut()) {
            (Some(d), _) => Some((!paused).then(|| d.step()).flatten()),
            (None, Some(s)) => {
                let until = Instant::now() + RING_FRAME_INTERVAL;
                Some(
                    (!paused)
                        .then(|| s.step_batch(usize::MAX, Some(until)))
                        .flatten(),
                )
            }
            (None, None) => None,
        };
        if let Some(report) = held {
            match report {
                Some(t) => {
                    if reports.send(t).is_err() {
                        return; // The UI is gone.
                    }
                }
                None => thread::sleep(Duration::from_millis(5)),
            }
            last = Instant::now();
            continue;
        }
        if let Some(r) = run.as_mut().filter(|r| r.steady_pending()) {
            let until = Instant::now() + STEADY_WALL;
            let mut ok = true;
            for t in r.drive_steady(u64::MAX, Some(until)) {
                ok &= reports.send(t).is_ok();
            }
            if !ok {
                return; // The UI is gone.
            }
        }
        let now = Instant::now();
        let wall_dt_s = (now - last).as_secs_f64();
        last = now;
        let Some(r) = run.as_mut().filter(|r| !r.done && !paused) else {
            (window_start, window_sim_s) = (Instant::now(), 0.0);
            thread::sleep(Duration::from_millis(5));
            continue;
        };
        let n = match speed {
            Some(s) => {
                budget_s += wall_dt_s * s;
                let n = ((budget_s / r.dt_s).floor().max(0.0) as u64).min(max_chunk);
                // Cannot keep up: drop the excess instead of lagging ever further behind.
                budget_s = (budget_s - n as f64 * r.dt_s).min(2.0 * r.dt_s * max_chunk as f64);
                n
            }
            None => max_chunk,
        };
        if n > 0 {
            let started = Instant::now();
            let chunk = r.drive(n);
            let took = started.elapsed();
            if n == max_chunk {
                if took < CHUNK_WALL / 2 {
                    max_chunk = (max_chunk * 2).min(50_000_000);
                } else if took > CHUNK_WALL * 2 {
                    max_chunk = (max_chunk / 2).max(100);
                }
            }
            window_sim_s += n as f64 * r.dt_s;
            let elapsed = window_start.elapsed();
            let achieved_speed = (elapsed >= SPEED_WINDOW).then(|| {
                let a = window_sim_s / elapsed.as_secs_f64();
                (window_start, window_sim_s) = (Instant::now(), 0.0);
                a
            });
            let mut ok = true;
            for t in r.reports(chunk, achieved_speed) {
                ok &= reports.send(t).is_ok();
            }
            // A ring's wheel at most about once per frame, and once more at the end.
            if (r.done || last_ring_frame.elapsed() >= RING_FRAME_INTERVAL)
                && let Some(t) = r.ring_frame()
            {
                ok &= reports.send(t).is_ok();
                last_ring_frame = Instant::now();
            }
            if !ok {
                return; // The UI is gone.
            }
        }
        if speed.is_some() {
            thread::sleep(Duration::from_millis(5));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampler_takes_only_the_tail_of_a_long_chunk() {
        let p = Params::default();
        let mut sweep = Sweep::new(&p).unwrap();
        let mut s = Sampler::for_params(&p);
        assert_eq!(s.decimation, 2, "89 steps per period / 48");
        let chunk = drive(&mut sweep, 100_000, &mut s);
        let expected = s.tail_steps / s.decimation;
        assert!(
            (chunk.samples.len() as i64 - expected as i64).abs() <= 1,
            "{} samples, expected {expected}",
            chunk.samples.len()
        );
        // One point per excitation period: 10 s at about 111.8 Hz.
        assert!(
            (1110..=1125).contains(&chunk.points.len()),
            "{}",
            chunk.points.len()
        );
        let last = chunk.samples.last().unwrap();
        assert!((last.t_s - 10.0).abs() < 1e-3);
        // A chunk longer than what is left ends with the sweep and still samples its tail.
        let left = sweep.total_steps() - 100_000;
        let chunk = drive(&mut sweep, 10 * left, &mut s);
        assert!(sweep.is_finished());
        assert!(chunk.samples.len() as u64 >= s.tail_steps / s.decimation - 1);
    }

    #[test]
    fn a_run_drives_a_sweep_and_a_steady_state_at_once() {
        let mut p = Params::default();
        p.set("f_step", "0.25").unwrap();
        p.set("max_periods", "300").unwrap();
        let sweep = Sweep::new(&p).unwrap();
        let steady = crate::sim::Steady::new(&p)
            .unwrap()
            .map_points(PeriodPoint::from);
        let mut run = Run::of_studies(1, &p, vec![Box::new(sweep), Box::new(steady)]);
        let (mut swept, mut held) = (0, Vec::new());
        while !run.is_done() {
            let mut chunks = run.drive_all(200_000);
            held.extend(chunks.pop().unwrap().points);
            let first = chunks.pop().unwrap();
            swept += first.points.len();
            run.reports(first, None);
        }
        // One point per period: 1.5 Hz at 0.25 rad/s² takes 37.7 s, about 4240 periods.
        assert!((4200..4290).contains(&swept), "{swept}");
        // The steady state gets the same budgets: its 7 frequencies of at most 300 periods each
        // (187 k steps) are done before the sweep's 377 k steps, each point at its grid frequency.
        assert_eq!(held.len(), 7);
        for (k, pt) in held.iter().enumerate() {
            assert!((pt.f_hz - (p.f_start_hz + 0.25 * k as f64)).abs() < 1e-9);
            assert!(pt.amp_m[0] > 0.0);
        }
    }

    #[test]
    fn a_finished_steady_curve_reports_its_peaks_solved_between_its_points() {
        // The friction element at Ft = 0.8 N: a low peak in a wide band, whose highest point
        // sits well below it. The reported peak is a solution at its frequency, above every
        // point.
        let mut p = Params::default();
        for (k, v) in [
            ("model", "element"),
            ("ft", "0.8"),
            ("law", "tanh"),
            ("vr", "0.05"),
        ] {
            p.set(k, v).unwrap();
        }
        let mut run = Run::start(1, &p).unwrap();
        let (mut curve, mut peaks) = (Vec::new(), None);
        for _ in 0..10_000 {
            for t in run.drive_steady(50, None) {
                match t.report {
                    Report::Steady { points, .. } => curve.extend(points),
                    Report::SteadyPeaks(v) => peaks = Some(v),
                    _ => {}
                }
            }
            if peaks.is_some() {
                break;
            }
        }
        let peaks = peaks.expect("the finished curve's peaks");
        let &(_, f_hz, a_m) = peaks
            .iter()
            .find(|(r, _, _)| *r == Read::Amplitude(0))
            .expect("a1's peak");
        let highest = curve
            .iter()
            .map(|q: &SteadyPoint| q.point.amp_m[0])
            .fold(0.0, f64::max);
        assert!(
            a_m > highest * 1.001,
            "{a_m} against the highest point {highest}"
        );
        let quiet = HbSettings {
            stability: false,
            ..STEADY_SETTINGS
        };
        let at = curve
            .iter()
            .min_by(|a, b| {
                (a.point.f_hz - f_hz)
                    .abs()
                    .total_cmp(&(b.point.f_hz - f_hz).abs())
            })
            .unwrap();
        assert!(
            (at.point.f_hz - f_hz).abs() > 1e-3,
            "the peak is not on a point"
        );
        let mut q = p.clone();
        q.set("f_start", &f_hz.to_string()).unwrap();
        q.set("f_end", &f_hz.to_string()).unwrap();
        let solved = Hb::new(&q, quiet).unwrap().next().unwrap().unwrap();
        assert!(
            ((solved.point.amp_m[0] - a_m) / a_m).abs() < 1e-6,
            "{} at {f_hz} Hz against {a_m}",
            solved.point.amp_m[0]
        );
    }

    #[test]
    fn worker_runs_reports_and_stops_without_blocking() {
        let w = spawn();
        w.commands.send(Command::SetSpeed(None)).unwrap();
        w.commands
            .send(Command::Start {
                run_id: 7,
                params: Box::new(Params::default()),
            })
            .unwrap();
        let deadline = Instant::now() + Duration::from_secs(10);
        let mut points = 0;
        while Instant::now() < deadline && points < 100 {
            while let Ok(t) = w.reports.try_recv() {
                assert_eq!(t.run_id, 7);
                if let Report::Chunk { points: p, .. } = t.report {
                    points += p.len();
                }
            }
            thread::sleep(Duration::from_millis(5));
        }
        assert!(points >= 100, "{points}");
        w.stop();
    }

    #[test]
    fn worker_reports_the_steady_curve_beside_the_sweep() {
        let w = spawn();
        for (run_id, model) in [(1, "direct"), (2, "element")] {
            let mut p = Params::default();
            p.set("model", model).unwrap();
            let started = Instant::now();
            w.commands
                .send(Command::Start {
                    run_id,
                    params: Box::new(p),
                })
                .unwrap();
            let deadline = started + Duration::from_secs(10);
            let (mut steady, mut swept, mut done) = (0, 0, None);
            while Instant::now() < deadline && done.is_none() {
                while let Ok(t) = w.reports.try_recv() {
                    match t.report {
                        Report::Steady { points, finished } if t.run_id == run_id => {
                            steady += points.len();
                            if finished {
                                done = Some(started.elapsed());
                            }
                        }
                        Report::Chunk { points, .. } if t.run_id == run_id => swept += points.len(),
                        Report::SteadyNote(n) => panic!("{n}"),
                        _ => {}
                    }
                }
                thread::sleep(Duration::from_millis(1));
            }
            let took = done.expect("the steady curve finished");
            eprintln!(
                "{model}: {steady} steady points in {took:?}, {swept} swept points meanwhile"
            );
            assert!(steady > 20, "{steady}");
        }
        w.stop();
    }

    #[test]
    fn a_ring_sends_small_points_and_its_wheel_at_most_about_once_a_frame() {
        let w = spawn();
        w.commands.send(Command::SetSpeed(None)).unwrap();
        let mut p = Params::default();
        for (k, v) in [("model", "ring"), ("blades", "120"), ("eo", "7")] {
            p.set(k, v).unwrap();
        }
        w.commands
            .send(Command::Start {
                run_id: 1,
                params: Box::new(p),
            })
            .unwrap();
        let window = Duration::from_secs(2);
        let started = Instant::now();
        let (mut frames, mut points, mut samples) = (0, 0, 0);
        while started.elapsed() < window {
            while let Ok(t) = w.reports.try_recv() {
                match t.report {
                    Report::Ring(f) => {
                        assert_eq!((f.period_m.len(), f.y_m.len()), (120, 120));
                        frames += 1;
                    }
                    Report::Chunk {
                        points: ps,
                        samples: ss,
                        ..
                    } => {
                        assert!(ps.iter().all(|q| q.amp_m.len() == 1 && q.arel_m.len() == 1));
                        points += ps.len();
                        samples += ss.len();
                    }
                    _ => {}
                }
            }
            thread::sleep(Duration::from_millis(2));
        }
        w.stop();
        // At most one wheel per 33 ms (plus one at the end), however fast the sweep runs.
        let most = (window.as_secs_f64() / RING_FRAME_INTERVAL.as_secs_f64()).ceil() as usize + 2;
        eprintln!("{frames} wheel frames, {points} points in {window:?}");
        assert!(
            (5..=most).contains(&frames),
            "{frames} frames, at most {most}"
        );
        assert!(points > frames, "{points} points");
        assert_eq!(samples, 0, "no time history for a ring");
    }

    #[test]
    fn the_worker_sends_the_tuned_peak_then_each_sample_of_a_study() {
        let w = spawn();
        let p = crate::preset::Preset::load("ring-mistuning", &[("ft".into(), "0".into())])
            .unwrap()
            .base;
        w.commands
            .send(Command::StartMistuning {
                study_id: 4,
                params: Box::new(p),
                samples: 5,
                next: 0,
                tuned_m: None,
            })
            .unwrap();
        let t = w.reports.recv_timeout(Duration::from_secs(30)).unwrap();
        assert_eq!(t.run_id, 4);
        assert!(matches!(t.report, Report::MistuningTuned(Ok(_))));
        // The samples in order, in as many batches as the frames they took.
        let mut got = Vec::new();
        while got.len() < 5 {
            let t = w.reports.recv_timeout(Duration::from_secs(30)).unwrap();
            assert_eq!(t.run_id, 4);
            match t.report {
                Report::MistuningSamples(b) => got.extend(b.into_iter().map(|s| s.sample)),
                r => panic!("{r:?}"),
            }
        }
        assert_eq!(got, [0, 1, 2, 3, 4]);
        w.commands.send(Command::StopMistuning).unwrap();
        w.stop();
    }

    #[test]
    fn refused_parameters_are_reported_as_failure() {
        let w = spawn();
        let p = Params {
            dt_s: 0.01, // RK4-unstable at 112 Hz
            ..Params::default()
        };
        w.commands
            .send(Command::Start {
                run_id: 3,
                params: Box::new(p),
            })
            .unwrap();
        let t = w.reports.recv_timeout(Duration::from_secs(5)).unwrap();
        assert_eq!(t.run_id, 3);
        assert!(matches!(t.report, Report::Failed(m) if m.contains("`dt`")));
        w.stop();
    }
}
