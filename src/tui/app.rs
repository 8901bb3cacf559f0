//! Pure UI state: the engine's parameters, curves, time history, modes, and the one key table
//! that drives both the key handling and the help overlay. No terminal, no clock, no threads:
//! side effects leave through `commands` (to the worker) and `export_requested`.

use std::collections::VecDeque;

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use crate::model::params::{Kind, Model, ParamError, Params, SPECS, Spec};
use crate::preset::Preset;
use crate::sim::{PeriodPoint, Sweep};

use super::protocol::{Command, Report, Sample, Tagged};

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

/// Which time-history signals the upper chart shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    /// Displacements y1, y2 (y3) [mm].
    Displacement,
    /// Relative velocities of the contacts [mm/s].
    RelativeVelocity,
    /// Friction forces of the contacts [N].
    FrictionForce,
}

/// Chart marker (`--marker`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MarkerChoice {
    /// 2×4 dots per cell (needs a font with braille).
    Braille,
    /// Upper/lower half blocks.
    Halfblock,
    /// One dot per cell.
    Dot,
    /// One full block per cell.
    Block,
}

/// Display options fixed at start-up (environment, command line), so that drawing stays a
/// pure function of [`App`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DisplayOptions {
    /// False when NO_COLOR is set: no colours at all.
    pub color: bool,
    /// False when the locale is not UTF-8: ASCII borders and markers.
    pub unicode: bool,
    /// Chart marker.
    pub marker: MarkerChoice,
}

impl Default for DisplayOptions {
    fn default() -> Self {
        Self {
            color: true,
            unicode: true,
            marker: MarkerChoice::Braille,
        }
    }
}

impl DisplayOptions {
    /// Reads NO_COLOR and LC_ALL / LC_CTYPE / LANG (first non-empty wins).
    pub fn from_env(marker: MarkerChoice) -> Self {
        let var = |k: &str| std::env::var(k).ok().filter(|v| !v.is_empty());
        let locale = var("LC_ALL")
            .or_else(|| var("LC_CTYPE"))
            .or_else(|| var("LANG"))
            .unwrap_or_default()
            .to_ascii_lowercase();
        Self {
            color: var("NO_COLOR").is_none(),
            unicode: locale.contains("utf-8") || locale.contains("utf8"),
            marker,
        }
    }
}

/// Keys never shown: run modes other than the sweep, and the blade counts / disk speed (the
/// panel sets the delay through `ratio`).
const HIDDEN_KEYS: &[&str] = &[
    "f_step",
    "duration",
    "tol",
    "max_periods",
    "decimate",
    "ls",
    "lr",
    "rpm",
];

/// The parameter keys the panel lists for `model`, in [`SPECS`] order. Direct contact has one
/// friction force `ft`; the element has one per contact and its own mass and spring.
pub fn visible_specs(model: Model) -> Vec<&'static Spec> {
    SPECS
        .iter()
        .filter(|s| !HIDDEN_KEYS.contains(&s.key))
        .filter(|s| match model {
            Model::Direct => !matches!(s.key, "m3" | "k3" | "ft1" | "ft2"),
            Model::Element => s.key != "ft",
        })
        .collect()
}

/// How a number steps: fixed amounts, or a relative factor.
#[derive(Debug, Clone, Copy, PartialEq)]
enum StepRule {
    Linear(f64, f64),
    Relative(f64, f64),
}

fn step_rule(key: &str) -> StepRule {
    match key {
        "ratio" => StepRule::Linear(0.01, 0.1),
        "f_start" | "f_end" => StepRule::Linear(0.05, 0.5),
        "ft" | "ft1" | "ft2" | "b1" | "b2" | "rise" => StepRule::Linear(0.01, 0.1),
        "vr" | "f0" => StepRule::Linear(0.1, 1.0),
        _ => StepRule::Relative(0.01, 0.1),
    }
}

/// Rounds to 9 significant digits so repeated steps do not print float residue.
fn round_sig(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = 8 - x.abs().log10().floor() as i32;
    let s = 10f64.powi(e);
    (x * s).round() / s
}

/// The value of `key` moved `steps` fine or coarse steps, as text for [`Params::set`];
/// `None` when it cannot move that way (at a bound).
fn stepped(params: &Params, spec: &Spec, steps: i32, coarse: bool) -> Option<String> {
    let now = params.get(spec.key)?;
    match spec.kind {
        Kind::Choice(options) => {
            let i = options.iter().position(|o| *o == now).unwrap_or(0) as i32;
            let n = options.len() as i32;
            Some(options[(i + steps).rem_euclid(n) as usize].to_string())
        }
        Kind::Int { min, max } => {
            let v: i64 = now.parse().ok()?;
            let d = if coarse { 10 } else { 1 };
            Some(
                (v + i64::from(steps) * d)
                    .clamp(min as i64, max as i64)
                    .to_string(),
            )
        }
        Kind::Real { min, max, min_open } => {
            let v: f64 = now.parse().ok()?;
            let new = match step_rule(spec.key) {
                StepRule::Linear(f, c) => v + f64::from(steps) * if coarse { c } else { f },
                StepRule::Relative(f, c) => v * (1.0 + if coarse { c } else { f }).powi(steps),
            };
            let new = round_sig(new).min(max);
            let new = if new < min || (min_open && new <= min) {
                if min_open { return None } else { min }
            } else {
                new
            };
            (new != v).then(|| format!("{new}"))
        }
    }
}

/// Compact number: up to 6 significant digits, exponent when huge or tiny.
pub fn format_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e6).contains(&a) {
        let s = format!("{v:.3e}");
        // 1.000e5 -> 1e5, 2.500e-4 -> 2.5e-4
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    } else {
        let decimals = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// One response curve: the parameters it ran with and its period points.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Parameters of the run.
    pub params: Params,
    /// Amplitude points as they came from the engine (exported as is).
    pub points: Vec<PeriodPoint>,
    /// a1, a2, a3 against f: (f [Hz], a [mm]), for the chart.
    pub series_mm: [Vec<(f64, f64)>; 3],
}

impl Curve {
    /// An empty curve of a run with `params`.
    pub fn new(params: Params) -> Self {
        Self {
            params,
            points: Vec::new(),
            series_mm: Default::default(),
        }
    }
    /// Whether it has no points yet.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    fn push(&mut self, p: PeriodPoint) {
        for i in 0..3 {
            self.series_mm[i].push((p.f_hz, p.amp_m[i] * 1e3));
        }
        self.points.push(p);
    }
}

/// Labels naming what differs between curves: for each curve, `key = value` of every shown
/// key whose value is not the same in all of them ("" when they are all alike).
pub fn curve_labels(params: &[&Params]) -> Vec<String> {
    let mut keys: Vec<&str> = Vec::new();
    for s in SPECS.iter().filter(|s| !HIDDEN_KEYS.contains(&s.key)) {
        // ft is ft1 for direct contact; show it once.
        if s.key == "ft1" && params.iter().all(|p| p.model == Model::Direct) {
            continue;
        }
        if s.key == "ft" && params.iter().any(|p| p.model == Model::Element) {
            continue;
        }
        if matches!(s.key, "ft2" | "m3" | "k3") && params.iter().all(|p| p.model == Model::Direct) {
            continue;
        }
        let first = params.first().and_then(|p| p.get(s.key));
        if params.iter().any(|p| p.get(s.key) != first) {
            keys.push(s.key);
        }
    }
    // A swept direction also swaps f_start and f_end: name the direction only.
    if keys.contains(&"direction") {
        keys.retain(|k| !matches!(*k, "f_start" | "f_end"));
    }
    params
        .iter()
        .map(|p| {
            keys.iter()
                .map(|k| format!("{k} = {}", p.get(k).unwrap_or_default()))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect()
}

/// The preset being played: its runs one after another.
#[derive(Debug, Clone, PartialEq)]
pub struct Family {
    /// Preset name.
    pub name: String,
    /// Its title.
    pub title: String,
    /// Index of the run now playing.
    pub index: usize,
    /// Runs in the family.
    pub count: usize,
    queue: VecDeque<Params>,
}

/// Input mode.
#[derive(Debug, Clone, PartialEq)]
pub enum Mode {
    /// Keys from the key table.
    Normal,
    /// Typing an exact value for the selected parameter.
    Input {
        /// What was typed.
        text: String,
    },
    /// The preset list with the highlighted entry.
    Presets {
        /// Highlighted row.
        selected: usize,
    },
}

/// Everything a key can do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Select the next parameter.
    SelectNext,
    /// Select the previous parameter.
    SelectPrev,
    /// Increase the selected value a little.
    IncreaseFine,
    /// Decrease it a little.
    DecreaseFine,
    /// Increase it a lot.
    IncreaseCoarse,
    /// Decrease it a lot.
    DecreaseCoarse,
    /// Type an exact value.
    StartInput,
    /// Direct contact ↔ friction element.
    SwitchModel,
    /// Next friction law.
    CycleLaw,
    /// Pause or resume.
    TogglePause,
    /// Restart the sweep.
    Restart,
    /// Sweep up ↔ down.
    FlipDirection,
    /// Halve the speed (roughly).
    Slower,
    /// Double it (roughly).
    Faster,
    /// Keep the current curve for comparison.
    KeepCurve,
    /// Drop kept curves and the ghost.
    ClearKept,
    /// Open the preset list.
    OpenPresets,
    /// Write the curves to CSV.
    ExportCsv,
    /// Next time-history signal set.
    CycleSignals,
    /// Open or close the help overlay.
    ToggleHelp,
    /// Quit (q, Esc).
    Quit,
    /// Ctrl-C: quits from any mode.
    ForceQuit,
    /// A typed character (input mode).
    InputChar(char),
    /// Backspace (input mode).
    InputBackspace,
    /// Enter in input mode or the preset list.
    Accept,
    /// Esc in input mode or the preset list.
    Cancel,
}

/// A key: code plus modifiers (SHIFT is ignored for characters; their case says it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyPattern(pub KeyCode, pub KeyModifiers);

impl KeyPattern {
    const fn key(code: KeyCode) -> Self {
        Self(code, KeyModifiers::NONE)
    }
    const fn ch(c: char) -> Self {
        Self(KeyCode::Char(c), KeyModifiers::NONE)
    }
    const fn shift(code: KeyCode) -> Self {
        Self(code, KeyModifiers::SHIFT)
    }

    /// Whether the event is this key.
    pub fn matches(&self, ev: &KeyEvent) -> bool {
        let strip = |m: KeyModifiers, code: KeyCode| match code {
            KeyCode::Char(_) => m - KeyModifiers::SHIFT,
            _ => m,
        };
        self.0 == ev.code && strip(self.1, self.0) == strip(ev.modifiers, ev.code)
    }
}

/// One row of the key table.
#[derive(Debug, Clone, Copy)]
pub struct KeyBinding {
    /// The keys.
    pub keys: &'static [KeyPattern],
    /// How they are written in the help and footer.
    pub label: &'static str,
    /// What they do.
    pub action: Action,
    /// Help text.
    pub help: &'static str,
    /// Short footer text (`None`: help overlay only).
    pub footer: Option<&'static str>,
}

const fn kb(
    keys: &'static [KeyPattern],
    label: &'static str,
    action: Action,
    help: &'static str,
    footer: Option<&'static str>,
) -> KeyBinding {
    KeyBinding {
        keys,
        label,
        action,
        help,
        footer,
    }
}

use KeyPattern as K;

/// The one key table: drives normal-mode key handling, the help overlay and the footer.
#[rustfmt::skip]
pub static KEY_TABLE: &[KeyBinding] = &[
    kb(&[K::ch('?')], "?", Action::ToggleHelp, "this help", Some("help")),
    kb(&[K::key(KeyCode::Down), K::ch('j')], "Down/j", Action::SelectNext, "next parameter", None),
    kb(&[K::key(KeyCode::Up), K::ch('k')], "Up/k", Action::SelectPrev, "previous parameter", None),
    kb(&[K::key(KeyCode::Right), K::ch('l'), K::ch('+')], "Right/l/+", Action::IncreaseFine, "increase (fine)", None),
    kb(&[K::key(KeyCode::Left), K::ch('h'), K::ch('-')], "Left/h/-", Action::DecreaseFine, "decrease (fine)", None),
    kb(&[K::shift(KeyCode::Right), K::ch('L')], "S-Right/L", Action::IncreaseCoarse, "increase (coarse)", None),
    kb(&[K::shift(KeyCode::Left), K::ch('H')], "S-Left/H", Action::DecreaseCoarse, "decrease (coarse)", None),
    kb(&[K::key(KeyCode::Enter)], "Enter", Action::StartInput, "type an exact value", Some("type")),
    kb(&[K::ch('m')], "m", Action::SwitchModel, "model: direct / element", Some("model")),
    kb(&[K::ch('f')], "f", Action::CycleLaw, "cycle friction law", Some("law")),
    kb(&[K::ch(' ')], "Space", Action::TogglePause, "pause / resume", Some("pause")),
    kb(&[K::ch('r')], "r", Action::Restart, "restart the sweep", None),
    kb(&[K::ch('d')], "d", Action::FlipDirection, "flip sweep direction", None),
    kb(&[K::ch('[')], "[", Action::Slower, "slower (down to 0.01x)", Some("slower")),
    kb(&[K::ch(']')], "]", Action::Faster, "faster (up to max)", Some("faster")),
    kb(&[K::ch('c')], "c", Action::KeepCurve, "keep current curve", Some("keep")),
    kb(&[K::ch('x')], "x", Action::ClearKept, "clear kept curves", None),
    kb(&[K::ch('p')], "p", Action::OpenPresets, "presets (paper figures)", Some("presets")),
    kb(&[K::ch('e')], "e", Action::ExportCsv, "export curves to CSV", Some("export")),
    kb(&[K::ch('t')], "t", Action::CycleSignals, "time history: y, v, g", Some("signals")),
    kb(&[K::ch('q'), K::key(KeyCode::Esc)], "q/Esc", Action::Quit, "quit", Some("quit")),
    kb(&[K(KeyCode::Char('c'), KeyModifiers::CONTROL)], "Ctrl-C", Action::ForceQuit, "quit (always)", None),
];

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
const DEFAULT_SPEED_INDEX: usize = 6;
/// Demo mode plays at this speed so a whole figure takes tens of seconds.
const DEMO_SPEED_INDEX: usize = 10;
/// Kept curves beyond this drop the oldest.
pub const MAX_KEPT: usize = 16;
/// Time-history samples held (several scope windows).
const HISTORY_CAPACITY: usize = 2048;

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
    /// Recent time samples (bounded).
    pub history: VecDeque<Sample>,
    /// Which signals the time history shows.
    pub signal: Signal,
    /// Input mode.
    pub mode: Mode,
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
    /// One-line message in the footer (export file name, …).
    pub message: Option<String>,
    /// Excitation frequency [Hz] (from the worker).
    pub frequency_hz: f64,
    /// Simulated time [s].
    pub sim_time_s: f64,
    /// Fraction of the sweep done.
    pub progress: f64,
    /// Display options.
    pub display: DisplayOptions,
    /// Id of the latest run; reports of older ones are dropped.
    pub run_id: u64,
    /// Set by quit keys.
    pub should_quit: bool,
    /// Set by the export key; the run loop writes the file.
    pub export_requested: bool,
    /// Outbox for the worker, drained by the run loop.
    pub commands: Vec<Command>,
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
            history: VecDeque::with_capacity(HISTORY_CAPACITY),
            signal: Signal::Displacement,
            mode: Mode::Normal,
            show_help: false,
            presets,
            family: None,
            demo: false,
            param_error: None,
            message: None,
            frequency_hz: 0.0,
            sim_time_s: 0.0,
            progress: 0.0,
            display,
            run_id: 0,
            should_quit: false,
            export_requested: false,
            commands: Vec::new(),
        };
        app.commands.push(Command::SetSpeed(app.speed()));
        app.play(preset);
        app
    }

    /// The demo: every preset in turn at a higher speed, unattended.
    pub fn new_demo(display: DisplayOptions, presets: Vec<Preset>) -> Self {
        let first = presets.first().cloned().expect("at least one preset");
        let mut app = Self::new(display, first, presets);
        app.demo = true;
        app.speed_index = DEMO_SPEED_INDEX;
        app.commands.push(Command::SetSpeed(app.speed()));
        app
    }

    /// Requested speed; `None` = max.
    pub fn speed(&self) -> Option<f64> {
        SPEED_STEPS[self.speed_index]
    }

    /// The rows of the parameter panel.
    pub fn visible(&self) -> Vec<&'static Spec> {
        visible_specs(self.params.model)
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
        let ex = crate::model::Excitation::new(self.params.f0_n, self.params.blade_ratio());
        ex.time_delay_s(std::f64::consts::TAU * self.frequency_hz.max(1e-9))
    }

    /// Map a key to an action given the mode.
    pub fn action_for_key(&self, ev: &KeyEvent) -> Option<Action> {
        if ev.code == KeyCode::Char('c') && ev.modifiers.contains(KeyModifiers::CONTROL) {
            return Some(Action::ForceQuit);
        }
        match &self.mode {
            Mode::Input { .. } => match ev.code {
                KeyCode::Enter => Some(Action::Accept),
                KeyCode::Esc => Some(Action::Cancel),
                KeyCode::Backspace => Some(Action::InputBackspace),
                KeyCode::Char(c) => Some(Action::InputChar(c)),
                _ => None,
            },
            Mode::Presets { .. } => match ev.code {
                KeyCode::Enter => Some(Action::Accept),
                KeyCode::Esc | KeyCode::Char('q') | KeyCode::Char('p') => Some(Action::Cancel),
                KeyCode::Down | KeyCode::Char('j') => Some(Action::SelectNext),
                KeyCode::Up | KeyCode::Char('k') => Some(Action::SelectPrev),
                _ => None,
            },
            Mode::Normal if self.show_help => match ev.code {
                KeyCode::Esc | KeyCode::Char('q') | KeyCode::Char('?') => Some(Action::ToggleHelp),
                _ => None,
            },
            Mode::Normal => KEY_TABLE
                .iter()
                .find(|b| b.keys.iter().any(|k| k.matches(ev)))
                .map(|b| b.action),
        }
    }

    /// A key event: the action it maps to, if any, applied. Any key ends the demo.
    pub fn handle_key(&mut self, ev: &KeyEvent) {
        if self.demo {
            self.demo = false;
            self.message = Some("demo stopped: the keys are yours".into());
        }
        if let Some(a) = self.action_for_key(ev) {
            self.update(a);
        }
    }

    /// Applies one action.
    pub fn update(&mut self, action: Action) {
        if action == Action::ForceQuit {
            self.should_quit = true;
            return;
        }
        match self.mode.clone() {
            Mode::Input { text } => self.update_input(action, text),
            Mode::Presets { selected } => self.update_presets(action, selected),
            Mode::Normal => self.update_normal(action),
        }
    }

    fn update_normal(&mut self, action: Action) {
        use Action::*;
        if self.show_help {
            if action == ToggleHelp {
                self.show_help = false;
            }
            return;
        }
        self.param_error = None;
        let n = self.visible().len();
        match action {
            SelectNext => self.selected = (self.selected + 1) % n,
            SelectPrev => self.selected = (self.selected + n - 1) % n,
            IncreaseFine => self.nudge(1, false),
            DecreaseFine => self.nudge(-1, false),
            IncreaseCoarse => self.nudge(1, true),
            DecreaseCoarse => self.nudge(-1, true),
            StartInput => {
                self.mode = Mode::Input {
                    text: String::new(),
                }
            }
            SwitchModel => {
                let other = match self.params.model {
                    Model::Direct => "element",
                    Model::Element => "direct",
                };
                self.change("model", other);
            }
            CycleLaw => self.cycle_law(),
            TogglePause => match self.run_state {
                RunState::Running => {
                    self.run_state = RunState::Paused;
                    self.commands.push(Command::Pause);
                }
                RunState::Paused => {
                    self.run_state = RunState::Running;
                    self.commands.push(Command::Resume);
                }
                RunState::Finished | RunState::Error(_) => self.restart(),
            },
            Restart => self.restart(),
            FlipDirection => {
                let other = match self.params.direction {
                    crate::model::Direction::Up => "down",
                    crate::model::Direction::Down => "up",
                };
                self.change("direction", other);
            }
            Slower => {
                self.speed_index = self.speed_index.saturating_sub(1);
                self.commands.push(Command::SetSpeed(self.speed()));
            }
            Faster => {
                self.speed_index = (self.speed_index + 1).min(SPEED_STEPS.len() - 1);
                self.commands.push(Command::SetSpeed(self.speed()));
            }
            KeepCurve => {
                if self.current.is_empty() {
                    self.message = Some("nothing to keep yet".into());
                } else {
                    self.keep(self.current.clone());
                    self.message = Some(format!("kept curve {}", self.kept.len()));
                }
            }
            ClearKept => {
                self.kept.clear();
                self.ghost = None;
                self.message = Some("cleared kept curves".into());
            }
            OpenPresets => {
                let selected = self
                    .family
                    .as_ref()
                    .and_then(|f| self.presets.iter().position(|p| p.name == f.name))
                    .unwrap_or(0);
                self.mode = Mode::Presets { selected }
            }
            ExportCsv => self.export_requested = true,
            CycleSignals => {
                self.signal = match self.signal {
                    Signal::Displacement => Signal::RelativeVelocity,
                    Signal::RelativeVelocity => Signal::FrictionForce,
                    Signal::FrictionForce => Signal::Displacement,
                }
            }
            ToggleHelp => self.show_help = true,
            Quit | ForceQuit => self.should_quit = true,
            InputChar(_) | InputBackspace | Accept | Cancel => {}
        }
    }

    fn update_input(&mut self, action: Action, mut text: String) {
        match action {
            Action::InputChar(c) => {
                text.push(c);
                self.mode = Mode::Input { text };
            }
            Action::InputBackspace => {
                text.pop();
                self.mode = Mode::Input { text };
            }
            Action::Cancel => {
                self.mode = Mode::Normal;
                self.param_error = None;
            }
            Action::Accept => {
                let key = self.selected_spec().key;
                if self.change(key, text.trim()) {
                    self.mode = Mode::Normal;
                }
            }
            _ => {}
        }
    }

    fn update_presets(&mut self, action: Action, selected: usize) {
        let n = self.presets.len().max(1);
        match action {
            Action::SelectNext => {
                self.mode = Mode::Presets {
                    selected: (selected + 1) % n,
                }
            }
            Action::SelectPrev => {
                self.mode = Mode::Presets {
                    selected: (selected + n - 1) % n,
                }
            }
            Action::Cancel => self.mode = Mode::Normal,
            Action::Accept => {
                self.mode = Mode::Normal;
                if let Some(p) = self.presets.get(selected).cloned() {
                    self.play(p);
                }
            }
            _ => {}
        }
    }

    fn nudge(&mut self, steps: i32, coarse: bool) {
        let spec = self.selected_spec();
        if let Some(v) = stepped(&self.params, spec, steps, coarse) {
            self.change(spec.key, &v);
        }
    }

    fn cycle_law(&mut self) {
        // Skip laws the current vr cannot serve (atan and tanh need vr > 0), saying so.
        let mut law = self.params.law;
        let mut skipped = Vec::new();
        for _ in 0..crate::model::Law::NAMES.len() {
            law = law.next();
            let mut p = self.params.clone();
            p.law = law;
            if p.validate().is_ok() {
                break;
            }
            skipped.push(law.name());
        }
        self.change("law", law.name());
        if !skipped.is_empty() {
            self.message = Some(format!("skipped {} (they need vr > 0)", skipped.join(", ")));
        }
    }

    /// Sets `key` to `value` if the engine accepts it (the value's range, the cross-field
    /// checks and RK4 stability); the sweep then restarts and the old curve stays as a ghost.
    /// A refusal changes nothing and is shown in place. Returns whether it was accepted.
    pub fn change(&mut self, key: &str, value: &str) -> bool {
        match self.try_change(key, value) {
            Ok(p) => {
                if p != self.params {
                    self.params = p;
                    self.param_error = None;
                    self.parameters_changed();
                }
                true
            }
            Err(e) => {
                self.param_error = Some(e.to_string());
                false
            }
        }
    }

    fn try_change(&self, key: &str, value: &str) -> Result<Params, ParamError> {
        let mut p = self.params.clone();
        p.set(key, value)?;
        if key == "direction" {
            // The sweep runs from f_start to f_end: flipping the direction swaps them.
            let (a, b) = (p.f_start_hz, p.f_end_hz);
            let wrong = match p.direction {
                crate::model::Direction::Up => b < a,
                crate::model::Direction::Down => b > a,
            };
            if wrong {
                (p.f_start_hz, p.f_end_hz) = (b, a);
            }
        }
        Sweep::new(&p)?;
        Ok(p)
    }

    /// A parameter changed: the current curve becomes the ghost and the sweep restarts.
    fn parameters_changed(&mut self) {
        if !self.current.is_empty() {
            self.ghost = Some(self.current.clone());
        }
        self.family = None;
        // The selection follows the key across models (rows differ).
        let n = self.visible().len();
        self.selected = self.selected.min(n - 1);
        self.restart();
    }

    fn keep(&mut self, c: Curve) {
        if self.kept.len() == MAX_KEPT {
            self.kept.remove(0);
        }
        self.kept.push(c);
    }

    /// Plays a preset: its runs one after another, each finished one kept and overlaid.
    pub fn play(&mut self, preset: Preset) {
        let mut queue: VecDeque<Params> = preset.members.iter().map(|m| m.params.clone()).collect();
        let first = queue.pop_front().unwrap_or_else(|| preset.base.clone());
        self.kept.clear();
        self.ghost = None;
        self.params = first;
        self.selected = self.selected.min(self.visible().len() - 1);
        self.family = Some(Family {
            name: preset.name.clone(),
            title: preset.title.clone(),
            index: 0,
            count: preset.members.len().max(1),
            queue,
        });
        self.restart();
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
        self.run_state == RunState::Finished
            && self.family.as_ref().is_none_or(|f| f.queue.is_empty())
    }

    /// Restarts the sweep with the current parameters.
    fn restart(&mut self) {
        self.current = Curve::new(self.params.clone());
        self.history.clear();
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

    /// Applies one report from the worker; reports of an older run are ignored.
    /// Returns whether the state changed.
    pub fn apply_report(&mut self, tagged: Tagged) -> bool {
        if tagged.run_id != self.run_id {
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
                if samples.len() >= HISTORY_CAPACITY {
                    self.history.clear();
                }
                for s in samples.into_iter().rev().take(HISTORY_CAPACITY).rev() {
                    if self.history.len() == HISTORY_CAPACITY {
                        self.history.pop_front();
                    }
                    self.history.push_back(s);
                }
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
            Report::Finished => {
                self.run_state = RunState::Finished;
                self.progress = 1.0;
                let next = self.family.as_mut().and_then(|f| {
                    let p = f.queue.pop_front()?;
                    f.index += 1;
                    Some(p)
                });
                if let Some(p) = next {
                    let done = std::mem::replace(&mut self.current, Curve::new(p.clone()));
                    self.keep(done);
                    self.params = p;
                    self.selected = self.selected.min(self.visible().len() - 1);
                    self.restart();
                }
            }
            Report::Failed(msg) => self.run_state = RunState::Error(msg),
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

/// CSV of the kept curves, the ghost and the current one, units in the column names.
pub fn curves_csv(app: &App) -> Vec<u8> {
    let curves = app.curves();
    let labels = curve_labels(&curves.iter().map(|c| &c.params).collect::<Vec<_>>());
    let mut w = csv::Writer::from_writer(Vec::new());
    // The engine's element columns for every curve (a3 and contact 2 are zero for direct contact).
    let mut header = vec!["curve", "label", "model"];
    header.extend(crate::export::csv::amplitude_header(true, false));
    w.write_record(&header).expect("memory");
    for (i, (c, label)) in curves.iter().zip(&labels).enumerate() {
        for p in &c.points {
            let mut row = vec![
                (i + 1).to_string(),
                label.clone(),
                c.params.model.name().to_string(),
            ];
            row.extend(crate::export::csv::amplitude_row(p, true));
            w.write_record(&row).expect("memory");
        }
    }
    w.into_inner().expect("memory")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Direction, Law};
    use ratatui::crossterm::event::{KeyEventKind, KeyEventState};

    fn app() -> App {
        let demo = Preset::load("demo", &[]).unwrap();
        let mut a = App::new(
            DisplayOptions::default(),
            demo,
            Preset::all_embedded().unwrap(),
        );
        a.commands.clear();
        a
    }

    fn key(code: KeyCode, modifiers: KeyModifiers) -> KeyEvent {
        KeyEvent {
            code,
            modifiers,
            kind: KeyEventKind::Press,
            state: KeyEventState::NONE,
        }
    }

    fn press(a: &mut App, code: KeyCode) {
        a.handle_key(&key(code, KeyModifiers::NONE));
    }

    fn select(a: &mut App, k: &str) {
        a.selected = a.visible().iter().position(|s| s.key == k).unwrap();
    }

    fn fake_point(a: &mut App) {
        a.current.push(PeriodPoint {
            f_hz: 112.0,
            t_s: 1.0,
            amp_m: [1e-3, 1e-3, 0.0],
            arel_m: [0.0; 2],
            phase_deg: [0.0; 3],
        });
    }

    fn started_params(a: &App) -> Option<&Params> {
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
        assert!(matches!(a.commands[0], Command::SetSpeed(Some(1.0))));
    }

    #[test]
    fn every_table_key_maps_to_its_action() {
        let a = app();
        for b in KEY_TABLE {
            for k in b.keys {
                assert_eq!(
                    a.action_for_key(&key(k.0, k.1)),
                    Some(b.action),
                    "{}",
                    b.label
                );
            }
        }
    }

    #[test]
    fn panel_shows_element_keys_only_for_the_element() {
        let keys = |m| visible_specs(m).iter().map(|s| s.key).collect::<Vec<_>>();
        let d = keys(Model::Direct);
        let e = keys(Model::Element);
        for k in ["m3", "k3", "ft1", "ft2"] {
            assert!(!d.contains(&k) && e.contains(&k), "{k}");
        }
        assert!(d.contains(&"ft") && !e.contains(&"ft"));
        for k in HIDDEN_KEYS {
            assert!(!d.contains(k) && !e.contains(k));
        }
    }

    #[test]
    fn fine_and_coarse_steps_restart_and_leave_a_ghost() {
        let mut a = app();
        fake_point(&mut a);
        select(&mut a, "ratio");
        let id = a.run_id;
        press(&mut a, KeyCode::Right);
        assert_eq!(a.params.blade_ratio(), 1.01);
        assert!(a.ghost.is_some() && a.current.is_empty());
        assert!(a.family.is_none(), "a user change ends the preset family");
        assert_eq!(a.run_id, id + 1);
        assert_eq!(started_params(&a).unwrap().blade_ratio(), 1.01);
        press(&mut a, KeyCode::Char('H'));
        assert_eq!(a.params.blade_ratio(), 0.91);
        a.handle_key(&key(KeyCode::Left, KeyModifiers::SHIFT));
        assert_eq!(a.params.blade_ratio(), 0.81);
        select(&mut a, "m1");
        press(&mut a, KeyCode::Char('l'));
        assert_eq!(a.params.mass_kg[0], 0.202);
    }

    #[test]
    fn a_step_past_a_bound_or_into_instability_changes_nothing() {
        let mut a = app();
        select(&mut a, "ft");
        a.change("ft", "0");
        let id = a.run_id;
        press(&mut a, KeyCode::Left);
        assert_eq!(a.params.ft_n[0], 0.0);
        assert_eq!(a.run_id, id, "no restart at the bound");
        select(&mut a, "dt");
        for _ in 0..40 {
            press(&mut a, KeyCode::Char('L'));
        }
        let err = a.param_error.clone().expect("unstable dt refused in place");
        assert!(err.contains("`dt`") && err.contains("unstable"), "{err}");
        assert!(a.params.validate().is_ok());
    }

    #[test]
    fn model_law_and_direction_switch() {
        let mut a = app();
        press(&mut a, KeyCode::Char('m'));
        assert_eq!(a.params.model, Model::Element);
        assert!(a.visible().iter().any(|s| s.key == "m3"));
        press(&mut a, KeyCode::Char('m'));
        assert_eq!(a.params.model, Model::Direct);
        assert_eq!(a.params.vr_m_s, 0.0);
        press(&mut a, KeyCode::Char('f'));
        assert_eq!(a.params.law, Law::Sign);
        press(&mut a, KeyCode::Char('f'));
        assert_eq!(a.params.law, Law::Modified);
        press(&mut a, KeyCode::Char('f'));
        assert_eq!(a.params.law, Law::Coulomb, "atan, tanh skipped at vr = 0");
        assert!(a.message.as_deref().unwrap().contains("atan, tanh"));
        press(&mut a, KeyCode::Char('d'));
        assert_eq!(a.params.direction, Direction::Down);
        assert_eq!((a.params.f_start_hz, a.params.f_end_hz), (113.25, 111.75));
        assert_eq!(a.frequency_hz, 113.25);
    }

    #[test]
    fn pause_resume_and_speed_limits() {
        let mut a = app();
        press(&mut a, KeyCode::Char(' '));
        assert_eq!(a.run_state, RunState::Paused);
        assert_eq!(a.commands.last(), Some(&Command::Pause));
        press(&mut a, KeyCode::Char(' '));
        assert_eq!(a.run_state, RunState::Running);
        for _ in 0..30 {
            press(&mut a, KeyCode::Char(']'));
        }
        assert_eq!(a.speed(), None);
        assert_eq!(a.commands.last(), Some(&Command::SetSpeed(None)));
        for _ in 0..30 {
            press(&mut a, KeyCode::Char('['));
        }
        assert_eq!(a.speed(), Some(0.01));
    }

    #[test]
    fn typed_value_rejected_in_place_then_accepted() {
        let mut a = app();
        select(&mut a, "ft");
        press(&mut a, KeyCode::Enter);
        for c in "-1".chars() {
            press(&mut a, KeyCode::Char(c));
        }
        let id = a.run_id;
        press(&mut a, KeyCode::Enter);
        assert_eq!(a.mode, Mode::Input { text: "-1".into() });
        let err = a.param_error.clone().unwrap();
        assert!(
            err.contains("`ft`") && err.contains("`-1`") && err.contains(">= 0"),
            "{err}"
        );
        assert_eq!((a.params.ft_n[0], a.run_id), (0.3, id), "nothing changed");
        // q while typing is text, not quit.
        press(&mut a, KeyCode::Char('q'));
        assert!(!a.should_quit);
        for _ in 0..3 {
            press(&mut a, KeyCode::Backspace);
        }
        for c in "0.5".chars() {
            press(&mut a, KeyCode::Char(c));
        }
        press(&mut a, KeyCode::Enter);
        assert_eq!(a.mode, Mode::Normal);
        assert_eq!(a.params.ft_n, [0.5, 0.5]);
        assert!(a.param_error.is_none());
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

    #[test]
    fn keep_clear_and_preset_picker() {
        let mut a = app();
        fake_point(&mut a);
        press(&mut a, KeyCode::Char('c'));
        assert_eq!(a.kept.len(), 1);
        press(&mut a, KeyCode::Char('x'));
        assert!(a.kept.is_empty());
        press(&mut a, KeyCode::Char('p'));
        assert_eq!(a.mode, Mode::Presets { selected: 0 });
        press(&mut a, KeyCode::Down);
        press(&mut a, KeyCode::Down);
        press(&mut a, KeyCode::Enter);
        assert_eq!(a.mode, Mode::Normal);
        let f = a.family.as_ref().unwrap();
        assert_eq!((f.name.as_str(), f.count), ("fig06", 6));
        assert_eq!(a.params.ft_n[0], 0.2);
    }

    #[test]
    fn help_quit_and_ctrl_c() {
        let mut a = app();
        press(&mut a, KeyCode::Char('?'));
        assert!(a.show_help);
        press(&mut a, KeyCode::Char('m'));
        assert_eq!(a.params.model, Model::Direct, "help swallows other keys");
        press(&mut a, KeyCode::Esc);
        assert!(!a.show_help && !a.should_quit);
        press(&mut a, KeyCode::Esc);
        assert!(a.should_quit);
        let mut b = app();
        b.mode = Mode::Input {
            text: String::new(),
        };
        b.handle_key(&key(KeyCode::Char('c'), KeyModifiers::CONTROL));
        assert!(b.should_quit);
    }

    #[test]
    fn any_key_ends_the_demo() {
        let mut a = App::new_demo(DisplayOptions::default(), Preset::all_embedded().unwrap());
        assert!(a.demo);
        assert_eq!(a.speed(), Some(20.0));
        a.demo_next();
        assert_eq!(a.family.as_ref().unwrap().name, "fig05");
        press(&mut a, KeyCode::Char('t'));
        assert!(!a.demo);
        assert_eq!(a.signal, Signal::RelativeVelocity);
    }

    #[test]
    fn labels_name_only_what_differs() {
        let a = Params::default();
        let mut b = a.clone();
        b.set("ratio", "0.5").unwrap();
        let mut c = b.clone();
        c.set("ft", "0.4").unwrap();
        assert_eq!(curve_labels(&[&a, &b]), ["ratio = 0.7", "ratio = 0.5"]);
        assert_eq!(
            curve_labels(&[&a, &c]),
            ["ratio = 0.7, ft = 0.3", "ratio = 0.5, ft = 0.4"]
        );
        assert_eq!(curve_labels(&[&a, &a]), ["", ""]);
        let fig05 = Preset::load("fig05", &[]).unwrap();
        let ps: Vec<&Params> = fig05.members.iter().map(|m| &m.params).collect();
        assert_eq!(curve_labels(&ps), ["direction = up", "direction = down"]);
    }

    #[test]
    fn csv_has_units_and_one_row_per_point() {
        let mut a = app();
        fake_point(&mut a);
        press(&mut a, KeyCode::Char('c'));
        let text = String::from_utf8(curves_csv(&a)).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "curve,label,model,f_hz,a1_m,a2_m,a3_m,arel1_m,arel2_m,phase1_deg,phase2_deg,phase3_deg"
        );
        assert_eq!(
            lines.next().unwrap(),
            "1,,direct,112.000000,1e-3,1e-3,0e0,0e0,0e0,0.000,0.000,0.000"
        );
        assert_eq!(lines.count(), 1);
    }

    #[test]
    fn number_format() {
        assert_eq!(format_number(111.75), "111.75");
        assert_eq!(format_number(100000.0), "100000");
        assert_eq!(format_number(1e-4), "1e-4");
        assert_eq!(format_number(2.5e-4), "2.5e-4");
        assert_eq!(format_number(0.7), "0.7");
        assert_eq!(round_sig(0.1 + 0.2), 0.3);
    }
}
