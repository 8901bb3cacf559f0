//! The simulation worker: owns the engine's [`Sweep`] on its own thread.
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

use crate::model::params::Params;
use crate::sim::{PeriodPoint, Sweep};

use super::protocol::{Command, Report, SCOPE_PERIODS, Sample, Tagged};

/// Decimated time-history samples per excitation period (about what a wide chart resolves).
const SAMPLES_PER_PERIOD: f64 = 48.0;
/// Wall time the worker aims to spend in one engine chunk at full speed.
const CHUNK_WALL: Duration = Duration::from_millis(15);
/// Window over which the achieved speed is measured.
const SPEED_WINDOW: Duration = Duration::from_millis(500);

/// The sample of the sweep's current state.
fn sample_of(sweep: &Sweep) -> Sample {
    let it = sweep.integrator();
    let s = it.state();
    let c = it.couple();
    let vrel = |k: usize| {
        if k < c.contacts {
            c.relative_velocity(s, k)
        } else {
            0.0
        }
    };
    Sample {
        t_s: it.time_s(),
        theta_rad: it.theta_rad(),
        y_m: s.y,
        vrel_m_s: [vrel(0), vrel(1)],
        g_n: it.eval_now().g,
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
    /// About [`SAMPLES_PER_PERIOD`] samples per excitation period at the middle frequency.
    pub fn for_params(p: &Params) -> Self {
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
    /// Completed periods.
    pub points: Vec<PeriodPoint>,
    /// The engine's error, if the run diverged.
    pub error: Option<String>,
}

/// Advances `sweep` by up to `n` RK4 steps.
pub fn drive(sweep: &mut Sweep, n: u64, sampler: &mut Sampler) -> Chunk {
    let mut chunk = Chunk::default();
    // Stop where the sweep ends, so that the tail sampled is the sweep's last periods.
    let total = sweep.total_steps();
    let done = (sweep.progress() * total as f64).round() as u64;
    let n = n.min(total.saturating_sub(done));
    for i in 0..n {
        if sweep.is_finished() {
            break;
        }
        match sweep.step() {
            Ok(Some(p)) => chunk.points.push(p),
            Ok(None) => {}
            Err(e) => {
                chunk.error = Some(e.to_string());
                break;
            }
        }
        sampler.counter += 1;
        if n - i <= sampler.tail_steps && sampler.counter.is_multiple_of(sampler.decimation) {
            chunk.samples.push(sample_of(sweep));
        }
    }
    chunk
}

/// Handle owned by the UI thread.
pub struct WorkerHandle {
    /// Commands to the worker.
    pub commands: Sender<Command>,
    /// Reports from it.
    pub reports: Receiver<Tagged>,
    join: Option<JoinHandle<()>>,
}

impl WorkerHandle {
    /// Asks the worker to stop and waits for it.
    pub fn stop(mut self) {
        let _ = self.commands.send(Command::Stop);
        if let Some(j) = self.join.take() {
            let _ = j.join();
        }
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

/// One sweep being played: the engine, its sampler and the run's tag. The worker thread and
/// [`SyncDriver`](super::driver::SyncDriver) step it the same way.
pub struct Run {
    id: u64,
    sweep: Sweep,
    sampler: Sampler,
    dt_s: f64,
    done: bool,
}

impl Run {
    /// A run of `params` tagged `run_id`; the engine's refusal as text.
    pub fn start(run_id: u64, params: &Params) -> Result<Self, String> {
        let sweep = Sweep::new(params).map_err(|e| e.to_string())?;
        Ok(Run {
            id: run_id,
            sweep,
            sampler: Sampler::for_params(params),
            dt_s: params.dt_s,
            done: false,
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

    /// Advances the sweep by up to `n` RK4 steps.
    pub fn drive(&mut self, n: u64) -> Chunk {
        drive(&mut self.sweep, n, &mut self.sampler)
    }

    /// The reports of a chunk just driven: the chunk itself, then [`Report::Failed`] or
    /// [`Report::Finished`] if the run ended with it.
    pub fn reports(&mut self, chunk: Chunk, achieved_speed: Option<f64>) -> Vec<Tagged> {
        let tag = |report| Tagged {
            run_id: self.id,
            report,
        };
        let mut out = vec![tag(Report::Chunk {
            samples: chunk.samples,
            points: chunk.points,
            t_s: self.sweep.integrator().time_s(),
            f_hz: self.sweep.frequency_hz(),
            progress: self.sweep.progress(),
            achieved_speed,
        })];
        if let Some(msg) = chunk.error {
            self.done = true;
            out.push(tag(Report::Failed(msg)));
        } else if self.sweep.is_finished() {
            self.done = true;
            out.push(tag(Report::Finished));
        }
        out
    }
}

fn worker_loop(commands: Receiver<Command>, reports: Sender<Tagged>) {
    let mut run: Option<Run> = None;
    let mut paused = false;
    let mut speed: Option<f64> = Some(1.0);
    let mut max_chunk: u64 = 1000;
    let mut budget_s = 0.0;
    let mut last = Instant::now();
    let (mut window_start, mut window_sim_s) = (Instant::now(), 0.0);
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
