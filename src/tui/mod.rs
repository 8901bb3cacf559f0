//! The terminal explorer: live sweeps on a worker thread, charts, keys for every parameter.
//!
//! [`app`] holds pure state and how actions change it, [`keys`] the one key table,
//! [`display`] the start-up display options, [`curves`] the response curves and their labels,
//! [`stepping`] the parameter rows, [`export`] the curves' CSV, [`view`] how the charts are
//! looked at (cursors, zoom, amplitude scale, responses shown), [`axis`] round ticks and dB.
//! [`draw`] renders the state (a pure function) by laying out the panels, each a widget in
//! `panels/` styled by `theme`.
//! [`worker`] owns the engine on its own thread and talks to the UI only through the messages
//! of [`protocol`]; [`driver`] plays an app synchronously (tests, frames); [`scope`] triggers
//! the time-history window on the excitation phase; [`ring`] what a bladed wheel's view shows
//! (nodal diameter, the max-blade summary, per-blade state); [`mistuning`] the ring's
//! Monte-Carlo mistuning view (its state and the worker's study). This module owns the
//! terminal: set-up, the event loop, signals.

pub mod app;
pub mod axis;
pub mod curves;
pub mod damper;
pub mod display;
pub mod draw;
pub mod driver;
pub mod export;
pub mod keys;
pub mod mistuning;
mod panels;
pub mod protocol;
pub mod ring;
pub mod sampler;
pub mod scope;
pub mod screen;
pub mod stepping;
mod theme;
pub mod view;
pub mod worker;

use std::io;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError};
use std::time::{Duration, Instant};

use anyhow::Context;
use ratatui::DefaultTerminal;
use ratatui::crossterm::event::{self, Event, KeyEventKind, MouseButton, MouseEventKind};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{BeginSynchronizedUpdate, EndSynchronizedUpdate};

use crate::export::output;
use crate::preset::Preset;

use app::{App, RunState};
use display::{DisplayOptions, MarkerChoice};
use protocol::Tagged;
use worker::WorkerHandle;

/// Largest redraw rate.
pub const MAX_FPS: u32 = 30;
/// How long demo mode shows a finished figure before the next.
const DEMO_HOLD: Duration = Duration::from_secs(4);
/// How long a footer message stays (the next key clears it sooner).
const MESSAGE_HOLD: Duration = Duration::from_secs(4);
/// Longest the loop takes the worker's reports before it looks for a hang-up and input again.
const DRAIN_BUDGET: Duration = Duration::from_millis(25);
/// Most reports the loop takes before it looks for a hang-up and input again.
const DRAIN_REPORTS: usize = 256;

/// What to show.
#[derive(Debug, Clone)]
pub enum Start {
    /// Play this preset's family.
    Preset(Box<Preset>),
    /// Play every embedded preset in turn, unattended.
    Demo,
}

/// Options of the terminal UI.
#[derive(Debug, Clone)]
pub struct Options {
    /// What to play first.
    pub start: Start,
    /// Redraw rate cap [frames/s], 1 to [`MAX_FPS`].
    pub fps: u32,
    /// Chart marker.
    pub marker: MarkerChoice,
    /// Whether to capture the mouse (a click or drag on the response chart places the cursor;
    /// the terminal's own text selection then needs Shift).
    pub mouse: bool,
}

/// Runs the TUI until the user quits or SIGTERM/SIGHUP arrives; the terminal is restored on
/// every way out (including panics, by ratatui's hook).
pub fn run(opts: Options) -> anyhow::Result<()> {
    let display = DisplayOptions::from_env(opts.marker);
    let presets = Preset::all_embedded().context("embedded presets")?;
    let mut app = match opts.start {
        Start::Preset(p) => App::new(display, *p, presets),
        Start::Demo => App::new_demo(display, presets),
    };
    // SIGTERM / SIGHUP (a dropped SSH link) only set a flag; the loop looks at it at least
    // every 100 ms and leaves through the normal restore path.
    let hangup = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGHUP] {
        signal_hook::flag::register(sig, Arc::clone(&hangup)).context("register signal")?;
    }
    let worker = worker::spawn();
    let mut terminal = ratatui::try_init().context("terminal set-up")?;
    if opts.mouse {
        ratatui::crossterm::execute!(std::io::stdout(), event::EnableMouseCapture)
            .context("mouse capture")?;
    }
    let result = event_loop(&mut terminal, &mut app, &worker, &hangup, opts.fps);
    if opts.mouse {
        let _ = ratatui::crossterm::execute!(std::io::stdout(), event::DisableMouseCapture);
    }
    ratatui::restore();
    // After a hang-up nobody waits for the worker to finish its current step (it only
    // computes; it owns no file): the process ends at once.
    if hangup.load(Ordering::Relaxed) || terminal_hung_up() {
        worker.abandon();
    } else {
        worker.stop();
    }
    result
}

fn event_loop(
    terminal: &mut DefaultTerminal,
    app: &mut App,
    worker: &WorkerHandle,
    hangup: &AtomicBool,
    fps: u32,
) -> anyhow::Result<()> {
    let frame_interval = Duration::from_secs_f64(1.0 / f64::from(fps.clamp(1, MAX_FPS)));
    let mut dirty = true;
    let mut draw_now = true;
    let mut last_draw = Instant::now();
    let mut finished_at: Option<Instant> = None;
    // The message on screen and when it appeared.
    let mut message_since: (u64, Instant) = (app.message_seq, Instant::now());
    loop {
        if hangup.load(Ordering::Relaxed) || terminal_hung_up() {
            return Ok(());
        }
        for cmd in app.take_commands() {
            let _ = worker.commands.send(cmd);
        }
        dirty |= take_reports(app, &worker.reports, DRAIN_BUDGET);
        if app.demo && app.all_finished() {
            let t = *finished_at.get_or_insert_with(Instant::now);
            if t.elapsed() >= DEMO_HOLD {
                finished_at = None;
                app.demo_next();
                dirty = true;
                continue;
            }
        } else {
            finished_at = None;
        }
        // Every export asked for writes its own file (two key presses, two files).
        while app.exports_requested > 0 {
            app.exports_requested -= 1;
            let msg = export_csv(app, std::path::Path::new("."));
            app.say(msg);
            dirty = true;
        }
        // Footer messages fade after a few seconds, so the key hints come back.
        if app.message_seq != message_since.0 {
            message_since = (app.message_seq, Instant::now());
        } else if app.message.is_some() && message_since.1.elapsed() >= MESSAGE_HOLD {
            app.message = None;
            dirty = true;
        }
        if app.should_quit {
            return Ok(());
        }
        if dirty && (draw_now || last_draw.elapsed() >= frame_interval) {
            draw_synchronized(terminal, app)?;
            last_draw = Instant::now();
            dirty = false;
            draw_now = false;
        }
        let timeout = if dirty {
            frame_interval.saturating_sub(last_draw.elapsed())
        } else {
            frame_interval
        };
        if input_ready(timeout.min(Duration::from_millis(100)))? {
            // Drain everything pending before the next draw.
            loop {
                match event::read()? {
                    Event::Key(key) if key.kind != KeyEventKind::Release => {
                        app.handle_key(&key);
                        dirty = true;
                        draw_now = true;
                    }
                    Event::Resize(..) => {
                        dirty = true;
                        draw_now = true;
                    }
                    Event::Mouse(m)
                        if matches!(
                            m.kind,
                            MouseEventKind::Down(MouseButton::Left)
                                | MouseEventKind::Drag(MouseButton::Left)
                        ) =>
                    {
                        let size = terminal.size()?;
                        let screen = ratatui::layout::Rect::new(0, 0, size.width, size.height);
                        if let Some(f) = draw::frequency_at(app, screen, m.column, m.row) {
                            let full = app.full_band();
                            app.view.place_cursor(full, f);
                            app.screen.focus_response();
                            dirty = true;
                            draw_now = true;
                        }
                    }
                    _ => {}
                }
                if !event::poll(Duration::ZERO)? {
                    break;
                }
            }
        }
    }
}

/// Applies the worker's pending reports to `app`, for at most `budget` and at most
/// [`DRAIN_REPORTS`] of them: a worker that produces faster than a starved UI thread consumes
/// must not keep the loop from its hang-up check and its input. Returns whether `app` changed.
fn take_reports(app: &mut App, reports: &Receiver<Tagged>, budget: Duration) -> bool {
    let started = Instant::now();
    let mut dirty = false;
    for _ in 0..DRAIN_REPORTS {
        match reports.try_recv() {
            Ok(tagged) => dirty |= app.apply_report(tagged),
            Err(TryRecvError::Empty) => break,
            Err(TryRecvError::Disconnected) => {
                if !matches!(app.run_state, RunState::Error(_)) {
                    app.run_state = RunState::Error("simulation worker stopped".into());
                    dirty = true;
                }
                break;
            }
        }
        if started.elapsed() >= budget {
            break;
        }
    }
    dirty
}

/// Waits up to `timeout` for terminal input. Checks for a hang-up first: on a terminal that
/// went away crossterm's own poll reads end-of-file in a loop and never returns.
fn input_ready(timeout: Duration) -> io::Result<bool> {
    if terminal_hung_up() {
        return Ok(false);
    }
    if event::poll(Duration::ZERO)? {
        return Ok(true);
    }
    wait_readable(timeout)?;
    if terminal_hung_up() {
        return Ok(false);
    }
    event::poll(Duration::ZERO)
}

/// Blocks until standard input is readable (or hung up) or `timeout` passes.
#[cfg(unix)]
fn wait_readable(timeout: Duration) -> io::Result<()> {
    let mut fd = libc::pollfd {
        fd: libc::STDIN_FILENO,
        events: libc::POLLIN,
        revents: 0,
    };
    let ms = i32::try_from(timeout.as_millis()).unwrap_or(i32::MAX);
    // SAFETY: one valid pollfd.
    let n = unsafe { libc::poll(&mut fd, 1, ms) };
    if n < 0 {
        let e = io::Error::last_os_error();
        if e.kind() != io::ErrorKind::Interrupted {
            return Err(e);
        }
    }
    Ok(())
}

#[cfg(not(unix))]
fn wait_readable(timeout: Duration) -> io::Result<()> {
    event::poll(timeout).map(|_| ())
}

/// Whether the terminal on standard input has hung up (a dropped SSH link or a killed tmux
/// may close it without a SIGHUP reaching us; crossterm then reads end-of-file forever).
#[cfg(unix)]
fn terminal_hung_up() -> bool {
    let mut fd = libc::pollfd {
        fd: libc::STDIN_FILENO,
        events: 0,
        revents: 0,
    };
    // SAFETY: one valid pollfd, zero timeout.
    let n = unsafe { libc::poll(&mut fd, 1, 0) };
    n > 0 && fd.revents & (libc::POLLHUP | libc::POLLERR | libc::POLLNVAL) != 0
}

#[cfg(not(unix))]
fn terminal_hung_up() -> bool {
    false
}

/// Draws one frame inside a synchronized update, so terminals that support it show it at once
/// (the others ignore the sequences).
fn draw_synchronized(terminal: &mut DefaultTerminal, app: &App) -> io::Result<()> {
    execute!(terminal.backend_mut(), BeginSynchronizedUpdate)?;
    terminal.draw(|frame| draw::draw(frame, app))?;
    execute!(terminal.backend_mut(), EndSynchronizedUpdate)?;
    Ok(())
}

/// Writes what the screen shows to `dir`: the curves to `blade-couple-curves-<unix s>.csv`,
/// or in the mistuning view the study to `blade-couple-mistuning-<unix s>.csv` and its
/// `.summary.csv` (with `-2`, `-3`, … when a name is taken, so two exports in one second keep
/// both); returns the message for the footer.
fn export_csv(app: &mut App, dir: &std::path::Path) -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    if app.screen.is_mistuning() {
        let Some((samples, summary)) = export::mistuning_csv(&app.mistuning) else {
            return "nothing to export yet: the tuned wheel's peak is still being solved".into();
        };
        let path = export::free_path(dir, "mistuning", secs);
        let beside = path.with_extension("summary.csv");
        let n = app.mistuning.results.len();
        return match output::write(&path, &samples).and_then(|()| output::write(&beside, &summary))
        {
            Ok(()) => format!(
                "exported {n} sample(s) to {} and {}",
                shown(&path),
                shown(&beside)
            ),
            Err(e) => format!("export to {} failed: {e}", shown(&path)),
        };
    }
    let path = export::free_path(dir, "curves", secs);
    let curves = app.curves();
    let bytes = export::curves_csv(&curves);
    let curves = curves.iter().filter(|c| !c.is_empty()).count();
    match output::write(&path, &bytes) {
        Ok(()) => {
            app.unsaved_kept = false;
            format!("exported {curves} curve(s) to {}", shown(&path))
        }
        Err(e) => format!("export to {} failed: {e}", shown(&path)),
    }
}

/// A path in the working directory without its "./".
fn shown(p: &std::path::Path) -> String {
    p.strip_prefix(".").unwrap_or(p).display().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::protocol::Report;

    fn demo_app() -> App {
        App::new_demo(DisplayOptions::default(), Preset::all_embedded().unwrap())
    }

    #[test]
    fn a_flood_of_reports_is_taken_a_share_at_a_time() {
        let mut app = demo_app();
        let (tx, rx) = std::sync::mpsc::channel();
        for _ in 0..3 * DRAIN_REPORTS {
            tx.send(Tagged {
                run_id: u64::MAX,
                report: Report::SteadyNote("from an old run".into()),
            })
            .unwrap();
        }
        take_reports(&mut app, &rx, Duration::from_secs(3600));
        assert_eq!(rx.try_iter().count(), 2 * DRAIN_REPORTS, "one share taken");
        // Past its time budget the loop stops after the report it is on.
        for _ in 0..10 {
            tx.send(Tagged {
                run_id: u64::MAX,
                report: Report::Finished,
            })
            .unwrap();
        }
        take_reports(&mut app, &rx, Duration::ZERO);
        assert_eq!(rx.try_iter().count(), 9);
    }

    #[test]
    fn a_stopped_worker_is_said_once_the_reports_are_taken() {
        let mut app = demo_app();
        let (tx, rx) = std::sync::mpsc::channel::<Tagged>();
        drop(tx);
        assert!(take_reports(&mut app, &rx, DRAIN_BUDGET));
        assert!(matches!(app.run_state, RunState::Error(ref e) if e.contains("worker stopped")));
    }
}
