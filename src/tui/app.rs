//! Pure UI state: the engine's parameters, curves, time history, modes. No terminal, no clock,
//! no threads: side effects leave through `commands` (to the worker) and `exports_requested`.
//! What keys do to it is in `app/update.rs`; the key table itself in [`keys`](super::keys).

mod study;
mod update;

use crate::model::params::{Params, Spec};
use crate::preset::Preset;

use super::curves::{Curve, Family};
use super::display::DisplayOptions;
use super::mistuning::{MISTUNING_PRESET, MistuningState};
use super::protocol::{Command, Report, Tagged};
use super::screen::Screen;
use super::stepping::visible_specs;
use super::view::ChartView;

// src/cli.rs (not the explorer's) imports the marker by this path; it can move to
// `tui::display::MarkerChoice` and this re-export go.
pub use super::display::MarkerChoice;

/// Simulation run state as last reported by the worker.
#[derive(Debug, Clone, PartialEq)]
pub enum RunState {
    /// Stepping.
    Running,
    /// Held by the user.
    Paused,
    /// Reached the end frequency.
    Finished,
    /// Refused or diverged, with the engine's message.
    Error(String),
}

/// Input mode of the explorer: what keys do right now.
#[derive(Debug, Clone, PartialEq)]
pub enum InputMode {
    /// Keys from the key table.
    Normal,
    /// Typing an exact value for the selected parameter.
    Input {
        /// What was typed (at first the current value).
        text: String,
        /// Whether `text` is selected: the next character replaces it, Backspace clears it.
        selected: bool,
    },
    /// The preset list with the highlighted entry.
    Presets {
        /// Highlighted row.
        selected: usize,
    },
}

/// Speed steps in simulated seconds per wall second; `None` = as fast as possible.
pub const SPEED_STEPS: &[Option<f64>] = &[
    Some(0.01),
    Some(0.02),
    Some(0.05),
    Some(0.1),
    Some(0.2),
    Some(0.5),
    Some(1.0),
    Some(2.0),
    Some(5.0),
    Some(10.0),
    Some(20.0),
    Some(50.0),
    Some(100.0),
    Some(200.0),
    Some(500.0),
    None,
];
/// The default: 10× real time, so the demo's three sweeps (37.7 s simulated each) are drawn
/// in about 11 s; `1` switches to real time.
pub const DEFAULT_SPEED_INDEX: usize = 9;
/// Index of 1× real time in [`SPEED_STEPS`].
pub const REAL_TIME_INDEX: usize = 6;
/// Demo mode plays at this speed so a whole figure takes tens of seconds.
const DEMO_SPEED_INDEX: usize = 10;
/// Kept curves beyond this drop the oldest.
pub const MAX_KEPT: usize = 16;

/// The mistuning view's parameters, first in its panel in this order: the scatter and the
/// seed the wheels are drawn from, then the wheel and the couplings that localise it.
pub const STUDY_KEYS: &[&str] = &["mistuning", "seed", "kc", "blades", "eo", "ft", "kt"];

/// The whole UI state.
#[derive(Debug, Clone)]
pub struct App {
    /// Parameters of the current run (the engine's own type).
    pub params: Params,
    /// Index of the selected row in [`visible_specs`].
    pub selected: usize,
    /// Run state.
    pub run_state: RunState,
    /// Index into [`SPEED_STEPS`].
    pub speed_index: usize,
    /// Speed the worker measured (simulated s per wall s).
    pub achieved_speed: Option<f64>,
    /// The curve growing now.
    pub current: Curve,
    /// Curves kept for comparison (also a finished preset's runs).
    pub kept: Vec<Curve>,
    /// The curve before the latest parameter change.
    pub ghost: Option<Curve>,
    /// Whether the ghost is a preset family's member (interrupted by the change), which the
    /// next change keeps rather than drops.
    pub ghost_is_member: bool,
    /// What the charts show (the couple's time history, the wheel, the mistuning study),
    /// with the state that view alone has.
    pub screen: Screen,
    /// Input mode.
    pub mode: InputMode,
    /// Help overlay open.
    pub show_help: bool,
    /// Presets offered by `p`.
    pub presets: Vec<Preset>,
    /// The preset family playing, if any.
    pub family: Option<Family>,
    /// Unattended showcase of all presets; any key ends it.
    pub demo: bool,
    /// Rejection of the last change, shown in place under the selected parameter.
    pub param_error: Option<String>,
    /// One-line message in the footer (export file name, …); cleared by the next key, and by
    /// the run loop a few seconds after it appeared.
    pub message: Option<String>,
    /// Counts the messages set, so the run loop can tell a new one from an old one.
    pub message_seq: u64,
    /// Quitting would lose kept curves: asking once (q or y quits, any other key stays).
    pub confirm_quit: bool,
    /// Kept curves the user made (with `c`, or a finished family's after a change) that were
    /// not exported since: quitting asks first. A preset's own curves come back with it.
    pub unsaved_kept: bool,
    /// Cursors, zoom, amplitude scale and responses of the charts.
    pub view: ChartView,
    /// Excitation frequency [Hz] (from the worker).
    pub frequency_hz: f64,
    /// Simulated time [s].
    pub sim_time_s: f64,
    /// Fraction of the sweep done.
    pub progress: f64,
    /// Display options.
    pub display: DisplayOptions,
    /// Whether the steady-state (HB) curves are drawn.
    pub show_steady: bool,
    /// A note on the current run's steady-state curve (not computed, stopped, `sign` solved
    /// as `coulomb`).
    pub steady_note: Option<String>,
    /// Id of the latest run; reports of older ones are dropped.
    pub run_id: u64,
    /// Set by quit keys.
    pub should_quit: bool,
    /// Exports asked for by the export key; the run loop writes one file each.
    pub exports_requested: u32,
    /// Outbox for the worker, drained by the run loop.
    pub commands: Vec<Command>,
    /// A ring's mistuning study (`M` opens its view); kept while the view is closed.
    pub mistuning: MistuningState,
    /// The wheel view's interference diagram (`i`): the tuned wheel's natural frequencies per
    /// nodal diameter, free and stuck, or why there are none; `None` while the wheel panel is
    /// shown instead.
    pub zzenf: Option<Result<Vec<crate::report::interference::Mode>, String>>,
    /// The damper view's curve (`D` opens the view); its own tags.
    pub damper: crate::tui::damper::DamperState,
}

impl App {
    /// An app that starts playing `preset` (with the embedded presets in the list).
    pub fn new(display: DisplayOptions, preset: Preset, presets: Vec<Preset>) -> Self {
        let mut app = Self {
            params: preset.base.clone(),
            selected: 0,
            run_state: RunState::Running,
            speed_index: DEFAULT_SPEED_INDEX,
            achieved_speed: None,
            current: Curve::new(preset.base.clone()),
            kept: Vec::new(),
            ghost: None,
            ghost_is_member: false,
            screen: Screen::of(&preset.base),
            mode: InputMode::Normal,
            show_help: false,
            presets,
            family: None,
            demo: false,
            param_error: None,
            message: None,
            message_seq: 0,
            confirm_quit: false,
            unsaved_kept: false,
            view: ChartView::default(),
            frequency_hz: 0.0,
            sim_time_s: 0.0,
            progress: 0.0,
            display,
            show_steady: true,
            zzenf: None,
            damper: Default::default(),
            steady_note: None,
            run_id: 0,
            should_quit: false,
            exports_requested: 0,
            commands: Vec::new(),
            mistuning: MistuningState::default(),
        };
        app.commands.push(Command::SetSpeed(app.speed()));
        app.play(preset);
        app
    }

    /// The demo: every preset in turn at a higher speed, unattended.
    pub fn new_demo(display: DisplayOptions, presets: Vec<Preset>) -> Self {
        let first = presets.first().cloned().expect("at least one preset");
        let mut app = Self::new(display, first, presets);
        app.close_mistuning();
        app.demo = true;
        app.speed_index = DEMO_SPEED_INDEX;
        app.commands.push(Command::SetSpeed(app.speed()));
        app
    }

    /// Requested speed; `None` = max.
    pub fn speed(&self) -> Option<f64> {
        SPEED_STEPS[self.speed_index]
    }

    /// The rows of the parameter panel: in the mistuning view its study's own parameters
    /// first ([`STUDY_KEYS`]: what the study scatters, draws its wheels from and couples them
    /// by), the others after them in their usual order.
    pub fn visible(&self) -> Vec<&'static Spec> {
        let mut v = visible_specs(&self.params);
        if self.screen.is_mistuning() {
            let rank = |key: &str| STUDY_KEYS.iter().position(|k| *k == key);
            v.sort_by_key(|s| rank(s.key).unwrap_or(STUDY_KEYS.len()));
        }
        v
    }

    /// Selects the row of `key` where the panel shows it (else keeps the row's index).
    pub(crate) fn select_key(&mut self, key: &str) {
        if let Some(i) = self.visible().iter().position(|s| s.key == key) {
            self.selected = i;
        }
    }

    /// The selected row's spec.
    pub fn selected_spec(&self) -> &'static Spec {
        let v = self.visible();
        v[self.selected.min(v.len() - 1)]
    }

    /// Phase delay φ in degrees, 360·ls/lr.
    pub fn phase_deg(&self) -> f64 {
        self.params.phase_delay_rad().to_degrees()
    }

    /// Time delay Δt = φ/ω of the second force at the current frequency [s].
    pub fn delay_s(&self) -> f64 {
        crate::model::excitation::time_delay_s(
            self.params.blade_ratio(),
            std::f64::consts::TAU * self.frequency_hz.max(1e-9),
        )
    }

    /// Shows `msg` in the footer.
    pub fn say(&mut self, msg: impl Into<String>) {
        self.message = Some(msg.into());
        self.message_seq += 1;
    }

    /// The whole frequency band of the curves on the chart [Hz] (what zooming narrows).
    pub fn full_band(&self) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for c in self.curves() {
            let (a, b) = c.params.frequency_range_hz();
            lo = lo.min(a.min(b));
            hi = hi.max(a.max(b));
        }
        if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, lo + 0.5)
        }
    }

    fn keep(&mut self, c: Curve) {
        if self.kept.len() == MAX_KEPT {
            self.kept.remove(0);
        }
        self.kept.push(c);
    }

    /// Plays a preset: its runs one after another, each finished one kept and overlaid.
    pub fn play(&mut self, preset: Preset) {
        let (family, first) = Family::start(&preset);
        // The mistuning preset opens in its study (not in the demo, which moves on only when
        // a sweep ends).
        let study = preset.name == MISTUNING_PRESET && !self.demo;
        self.kept.clear();
        self.unsaved_kept = false;
        self.ghost = None;
        self.ghost_is_member = false;
        self.params = first;
        self.selected = self.selected.min(self.visible().len() - 1);
        self.family = Some(family);
        self.restart();
        if study {
            self.open_mistuning();
        } else {
            self.close_mistuning();
        }
    }

    /// Demo mode: after a family finished, the next preset (wrapping).
    pub fn demo_next(&mut self) {
        let i = self
            .family
            .as_ref()
            .and_then(|f| self.presets.iter().position(|p| p.name == f.name))
            .map_or(0, |i| (i + 1) % self.presets.len());
        if let Some(p) = self.presets.get(i).cloned() {
            self.play(p);
        }
    }

    /// Whether the whole run (and family) is over.
    pub fn all_finished(&self) -> bool {
        self.run_state == RunState::Finished && self.family.as_ref().is_none_or(Family::is_last)
    }

    /// Restarts the sweep with the current parameters.
    fn restart(&mut self) {
        self.current = Curve::new(self.params.clone());
        if self.zzenf.is_some() {
            self.zzenf = self.zzenf_of_params();
        }
        if self.screen.is_damper() {
            self.start_damper();
        }
        self.steady_note = None;
        if self.screen.restart(&self.params) {
            self.commands.push(Command::StopMistuning);
        }
        self.frequency_hz = self.params.f_start_hz;
        self.sim_time_s = 0.0;
        self.progress = 0.0;
        self.run_state = RunState::Running;
        self.run_id += 1;
        self.commands.push(Command::Start {
            run_id: self.run_id,
            params: Box::new(self.params.clone()),
        });
    }

    /// The interference diagram of the parameters' wheel, where it is a ring shown as a wheel
    /// (`None` elsewhere: a couple, a chain, the mistuning view).
    fn zzenf_of_params(&self) -> Option<Result<Vec<crate::report::interference::Mode>, String>> {
        let wheel = crate::model::topology::is_wheel(&self.params)
            && matches!(self.screen, crate::tui::screen::Screen::Wheel(_));
        wheel.then(|| crate::report::interference::modes(&self.params, 0.0, 0.0).map_err(|e| e.0))
    }

    /// `i`: the wheel view's interference diagram on or off.
    pub fn toggle_zzenf(&mut self) {
        if self.zzenf.is_some() {
            self.zzenf = None;
            self.say("wheel panel shown");
            return;
        }
        self.zzenf = self.zzenf_of_params();
        self.say(if self.zzenf.is_some() {
            "ZZENF: natural frequencies per nodal diameter (i: the wheel again)"
        } else {
            "ZZENF: a ring's wheel view only"
        });
    }

    /// Applies one report from the worker; reports of an older run are ignored.
    /// Returns whether the state changed.
    pub fn apply_report(&mut self, tagged: Tagged) -> bool {
        // The mistuning study has its own tags.
        let current = match tagged.report {
            Report::MistuningTuned(_)
            | Report::MistuningSamples(_)
            | Report::MistuningFailed(_) => self.mistuning.id,
            Report::DamperPeaks(_) | Report::DamperFailed(_) => self.damper.id,
            _ => self.run_id,
        };
        if tagged.run_id != current {
            return false;
        }
        match tagged.report {
            Report::Chunk {
                samples,
                points,
                t_s,
                f_hz,
                progress,
                achieved_speed,
            } => {
                self.screen.samples(samples);
                for p in points {
                    self.current.push(p);
                }
                self.sim_time_s = t_s;
                self.frequency_hz = f_hz;
                self.progress = progress;
                if achieved_speed.is_some() {
                    self.achieved_speed = achieved_speed;
                }
            }
            Report::Steady { points, finished } => {
                self.current.steady.extend(points);
                self.current.steady_finished = finished;
            }
            Report::SteadyPeaks(peaks) => self.current.steady_peaks = peaks,
            Report::Backbone(points) => self.current.backbone = points,
            Report::SteadyNote(note) => self.steady_note = Some(note),
            Report::Ring(frame) => self.screen.frame(frame),
            Report::Finished => {
                self.run_state = RunState::Finished;
                self.progress = 1.0;
                let next = self.family.as_mut().and_then(Family::next_run);
                if let Some(p) = next {
                    let done = std::mem::replace(&mut self.current, Curve::new(p.clone()));
                    self.keep(done);
                    self.params = p;
                    self.selected = self.selected.min(self.visible().len() - 1);
                    self.restart();
                }
            }
            Report::Failed(msg) => self.run_state = RunState::Error(msg),
            r @ (Report::MistuningTuned(_)
            | Report::MistuningSamples(_)
            | Report::MistuningFailed(_)) => {
                let _ = self.mistuning.apply(r);
            }
            r @ (Report::DamperPeaks(_) | Report::DamperFailed(_)) => {
                let _ = self.damper.apply(r);
            }
        }
        true
    }

    /// Drains pending worker commands (called by the run loop).
    pub fn take_commands(&mut self) -> Vec<Command> {
        std::mem::take(&mut self.commands)
    }

    /// All curves on the chart, oldest first, the current one last.
    pub fn curves(&self) -> Vec<&Curve> {
        self.kept
            .iter()
            .chain(self.ghost.iter())
            .chain(std::iter::once(&self.current))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    //! The helpers are shared with the tests of [`update`](super::update).

    use super::*;
    use crate::sim::PeriodPoint;
    use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyEventState, KeyModifiers};

    pub(super) fn app() -> App {
        let demo = Preset::load("demo", &[]).unwrap();
        let mut a = App::new(
            DisplayOptions::default(),
            demo,
            Preset::all_embedded().unwrap(),
        );
        a.commands.clear();
        a
    }

    pub(super) fn key(code: KeyCode, modifiers: KeyModifiers) -> KeyEvent {
        KeyEvent {
            code,
            modifiers,
            kind: KeyEventKind::Press,
            state: KeyEventState::NONE,
        }
    }

    pub(super) fn press(a: &mut App, code: KeyCode) {
        a.handle_key(&key(code, KeyModifiers::NONE));
    }

    pub(super) fn select(a: &mut App, k: &str) {
        a.selected = a.visible().iter().position(|s| s.key == k).unwrap();
    }

    pub(super) fn fake_point(a: &mut App) {
        a.current.push(PeriodPoint {
            f_hz: 112.0,
            t_s: 1.0,
            amp_m: vec![1e-3, 1e-3, 0.0],
            arel_m: vec![0.0; 2],
            phase_deg: vec![0.0; 3],
            contacts: Vec::new(),
        });
    }

    pub(super) fn started_params(a: &App) -> Option<&Params> {
        a.commands.iter().rev().find_map(|c| match c {
            Command::Start { params, .. } => Some(&**params),
            _ => None,
        })
    }

    #[test]
    fn starts_the_demo_family_with_its_first_member() {
        let demo = Preset::load("demo", &[]).unwrap();
        let a = App::new(DisplayOptions::default(), demo, vec![]);
        let f = a.family.as_ref().unwrap();
        assert_eq!((f.name.as_str(), f.index, f.count), ("demo", 0, 3));
        assert_eq!(started_params(&a).unwrap().blade_ratio(), 1.0);
        assert!(matches!(a.commands[0], Command::SetSpeed(Some(10.0))));
    }

    #[test]
    fn finished_member_is_kept_and_the_next_one_starts() {
        let mut a = app();
        fake_point(&mut a);
        let id = a.run_id;
        a.apply_report(Tagged {
            run_id: id,
            report: Report::Finished,
        });
        assert_eq!(a.kept.len(), 1);
        assert_eq!(a.kept[0].params.blade_ratio(), 1.0);
        assert_eq!(a.params.blade_ratio(), 0.75);
        assert_eq!(a.run_state, RunState::Running);
        assert_eq!(a.family.as_ref().unwrap().index, 1);
        // A stale report of the old run is dropped.
        assert!(!a.apply_report(Tagged {
            run_id: id,
            report: Report::Failed("old".into()),
        }));
        assert_eq!(a.run_state, RunState::Running);
    }
}
