//! What keys and actions do to the [`App`]: the key → action mapping per mode, and each
//! action's effect on the state (parameter changes, which restart the run, included).

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use crate::model::params::{Kind, ParamError, Params, Spec};
use crate::model::topology;
use crate::sim::run::{self, StudyKind};
use crate::tui::keys::{Action, KEY_TABLE};
use crate::tui::protocol::Command;
use crate::tui::stepping::stepped;

use super::{App, DEFAULT_SPEED_INDEX, InputMode, REAL_TIME_INDEX, RunState, SPEED_STEPS};
use crate::tui::screen::Reply;
use crate::tui::view::{ResponseSet, describe, next_set, responses};

impl App {
    /// Map a key to an action given the mode.
    pub fn action_for_key(&self, ev: &KeyEvent) -> Option<Action> {
        if ev.code == KeyCode::Char('c') && ev.modifiers.contains(KeyModifiers::CONTROL) {
            return Some(Action::ForceQuit);
        }
        if self.confirm_quit {
            // Asking whether to quit: q or y quits, any other key stays.
            return Some(match ev.code {
                KeyCode::Char('q') => Action::Quit,
                KeyCode::Char('y') | KeyCode::Char('Y') => Action::ConfirmQuit,
                _ => Action::Dismiss,
            });
        }
        match &self.mode {
            InputMode::Input { .. } => match ev.code {
                KeyCode::Enter => Some(Action::Accept),
                KeyCode::Esc => Some(Action::Cancel),
                KeyCode::Backspace => Some(Action::InputBackspace),
                // Ctrl-U clears the line, as in a shell; other control chords are not text.
                KeyCode::Char('u') if ev.modifiers.contains(KeyModifiers::CONTROL) => {
                    Some(Action::InputClear)
                }
                KeyCode::Char(_)
                    if ev
                        .modifiers
                        .intersects(KeyModifiers::CONTROL | KeyModifiers::ALT) =>
                {
                    None
                }
                KeyCode::Char(c) => Some(Action::InputChar(c)),
                KeyCode::Left | KeyCode::Right | KeyCode::Home | KeyCode::End => {
                    Some(Action::InputKeep)
                }
                _ => None,
            },
            InputMode::Presets { .. } => match ev.code {
                KeyCode::Enter => Some(Action::Accept),
                KeyCode::Esc | KeyCode::Char('q') | KeyCode::Char('p') => Some(Action::Cancel),
                KeyCode::Down | KeyCode::Char('j') => Some(Action::SelectNext),
                KeyCode::Up | KeyCode::Char('k') => Some(Action::SelectPrev),
                _ => None,
            },
            InputMode::Normal if self.show_help => match ev.code {
                KeyCode::Esc | KeyCode::Char('q') | KeyCode::Char('?') => Some(Action::ToggleHelp),
                _ => None,
            },
            InputMode::Normal => KEY_TABLE
                .iter()
                .find(|b| b.keys.iter().any(|k| k.matches(ev)))
                .map(|b| b.action),
        }
    }

    /// A key event: the action it maps to, if any, applied. Any key ends the demo and clears
    /// the footer message.
    pub fn handle_key(&mut self, ev: &KeyEvent) {
        self.message = None;
        if self.demo {
            self.demo = false;
            self.say("demo stopped: the keys are yours");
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
        if self.confirm_quit {
            self.confirm_quit = false;
            if matches!(action, Action::Quit | Action::ConfirmQuit) {
                self.should_quit = true;
            } else {
                self.say("still running: nothing was lost");
            }
            return;
        }
        match self.mode.clone() {
            InputMode::Input { text, selected } => self.update_input(action, text, selected),
            InputMode::Presets { selected } => self.update_presets(action, selected),
            InputMode::Normal => self.update_normal(action),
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
        // The view's own keys first (the time history's cursor and signals, the study's r).
        match self.screen.act(action) {
            Some(Reply::Say(msg)) => return self.say(msg),
            Some(Reply::Quiet) => return,
            Some(Reply::RestartStudy) => return self.restart_mistuning(),
            None => {}
        }
        if self.screen.is_damper() {
            let by = match action {
                CursorLeft => Some(-1),
                CursorRight => Some(1),
                CursorLeftCoarse => Some(-5),
                CursorRightCoarse => Some(5),
                _ => None,
            };
            if let Some(by) = by {
                return self.damper.move_cursor(by);
            }
        }
        let n = self.visible().len();
        match action {
            SelectNext => self.selected = (self.selected + 1) % n,
            SelectPrev => self.selected = (self.selected + n - 1) % n,
            IncreaseFine => self.nudge(1, false),
            DecreaseFine => self.nudge(-1, false),
            IncreaseCoarse => self.nudge(1, true),
            DecreaseCoarse => self.nudge(-1, true),
            StartInput => {
                let spec = self.selected_spec();
                let value = self.params.get(spec.key).unwrap_or_default();
                let text = match spec.kind {
                    crate::model::params::Kind::Real { .. } => value
                        .parse::<f64>()
                        .map_or(value.clone(), crate::tui::stepping::format_number),
                    _ => value,
                };
                self.mode = InputMode::Input {
                    text,
                    selected: true,
                }
            }
            SwitchModel => {
                self.change("model", topology::other_couple(&self.params));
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
            RealTime => {
                self.speed_index = if self.speed_index == REAL_TIME_INDEX {
                    DEFAULT_SPEED_INDEX
                } else {
                    REAL_TIME_INDEX
                };
                self.commands.push(Command::SetSpeed(self.speed()));
            }
            CursorLeft => self.view.move_cursor(self.full_band(), -0.01),
            CursorRight => self.view.move_cursor(self.full_band(), 0.01),
            CursorLeftCoarse => self.view.move_cursor(self.full_band(), -0.1),
            CursorRightCoarse => self.view.move_cursor(self.full_band(), 0.1),
            CursorFocus => {
                self.view.move_cursor(self.full_band(), 0.0);
                self.say("cursor keys , . < > move the response cursor");
            }
            ZoomIn => {
                self.view.zoom_in(self.full_band());
                if let Some((lo, hi)) = self.view.zoom_hz {
                    self.say(format!("zoom {lo:.3} - {hi:.3} Hz (Z: whole band)"));
                }
            }
            ZoomOut => self.view.zoom_out(),
            ToggleLogAxis => {
                self.view.log_amplitude = !self.view.log_amplitude;
                self.say(if self.view.log_amplitude {
                    "amplitude axis in dB re 1 mm"
                } else {
                    "amplitude axis linear"
                });
            }
            CycleResponses => {
                self.view.responses = next_set(self.view.responses, &self.params);
                self.say(format!(
                    "showing {}",
                    describe(self.view.responses, &self.params)
                ));
            }
            Dismiss => self.message = None,
            ConfirmQuit => {}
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
                    self.say("nothing to keep yet");
                } else {
                    self.keep(self.current.clone());
                    self.unsaved_kept = true;
                    self.say(format!("kept curve {}", self.kept.len()));
                }
            }
            ClearKept => {
                self.kept.clear();
                self.unsaved_kept = false;
                self.ghost = None;
                self.ghost_is_member = false;
                self.say("cleared kept curves");
            }
            OpenPresets => {
                let selected = self
                    .family
                    .as_ref()
                    .and_then(|f| self.presets.iter().position(|p| p.name == f.name))
                    .unwrap_or(0);
                self.mode = InputMode::Presets { selected }
            }
            ExportCsv => self.exports_requested += 1,
            ToggleSteady => {
                self.show_steady = !self.show_steady;
                self.say(if self.show_steady {
                    "steady (HB) curve shown"
                } else {
                    "steady (HB) curve hidden"
                });
            }
            CycleSignals => {}
            ToggleHelp => self.show_help = true,
            ToggleMistuning => self.toggle_mistuning(),
            ToggleZzenf => self.toggle_zzenf(),
            ToggleDamper => self.toggle_damper(),
            MoreSamples => self.step_mistuning_samples(true),
            FewerSamples => self.step_mistuning_samples(false),
            Quit if self.unsaved_kept && !self.kept.is_empty() => self.confirm_quit = true,
            Quit | ForceQuit => self.should_quit = true,
            InputChar(_) | InputBackspace | InputClear | InputKeep | Accept | Cancel => {}
        }
    }

    fn update_input(&mut self, action: Action, mut text: String, selected: bool) {
        match action {
            Action::InputChar(c) => {
                if selected {
                    text.clear();
                }
                text.push(c);
                self.mode = InputMode::Input {
                    text,
                    selected: false,
                };
            }
            Action::InputClear => {
                self.mode = InputMode::Input {
                    text: String::new(),
                    selected: false,
                };
            }
            Action::InputBackspace => {
                if selected {
                    text.clear();
                }
                text.pop();
                self.mode = InputMode::Input {
                    text,
                    selected: false,
                };
            }
            Action::InputKeep => {
                self.mode = InputMode::Input {
                    text,
                    selected: false,
                }
            }
            Action::Cancel => {
                self.mode = InputMode::Normal;
                self.param_error = None;
            }
            Action::Accept => {
                let key = self.selected_spec().key;
                if self.change(key, text.trim()) {
                    self.mode = InputMode::Normal;
                }
            }
            _ => {}
        }
    }

    fn update_presets(&mut self, action: Action, selected: usize) {
        let n = self.presets.len().max(1);
        match action {
            Action::SelectNext => {
                self.mode = InputMode::Presets {
                    selected: (selected + 1) % n,
                }
            }
            Action::SelectPrev => {
                self.mode = InputMode::Presets {
                    selected: (selected + n - 1) % n,
                }
            }
            Action::Cancel => self.mode = InputMode::Normal,
            Action::Accept => {
                self.mode = InputMode::Normal;
                if let Some(p) = self.presets.get(selected).cloned() {
                    self.play(p);
                }
            }
            _ => {}
        }
    }

    fn nudge(&mut self, steps: i32, coarse: bool) {
        let spec = self.selected_spec();
        if matches!(spec.kind, Kind::Choice(_)) {
            self.step_choice(spec, steps.signum());
        } else if let Some(v) = stepped(&self.params, spec, steps, coarse) {
            self.change(spec.key, &v);
        }
    }

    /// `f`: the law row's next choice, as → on it.
    fn cycle_law(&mut self) {
        let law = crate::model::params::spec("law").expect("law is a key");
        self.step_choice(law, 1);
    }

    /// Steps the choice `spec` by one (`step` = ±1), past the words the other values refuse
    /// (atan and tanh at vr = 0), saying which and why; it stays where every other word is
    /// refused.
    fn step_choice(&mut self, spec: &'static Spec, step: i32) {
        let Kind::Choice(options) = spec.kind else {
            return;
        };
        let mut p = self.params.clone();
        let mut skipped: Vec<(String, String)> = Vec::new();
        for _ in 1..options.len() {
            let Some(v) = stepped(&p, spec, step, false) else {
                return;
            };
            match self.try_change(spec.key, &v) {
                Ok(changed) => {
                    self.accept(changed);
                    if let Some((_, why)) = skipped.first() {
                        let words: Vec<&str> = skipped.iter().map(|(w, _)| w.as_str()).collect();
                        self.say(format!("skipped {}: {why}", words.join(", ")));
                    }
                    return;
                }
                Err(e) => {
                    let why = match e {
                        ParamError::BadValue { allowed, .. } => allowed,
                        other => other.to_string(),
                    };
                    skipped.push((v.clone(), why));
                    p.set(spec.key, &v).ok();
                }
            }
        }
        if let Some((_, why)) = skipped.first() {
            self.say(format!("no other {} here: {why}", spec.key));
        }
    }

    /// Sets `key` to `value` if the engine accepts it (the value's range, the cross-field
    /// checks and RK4 stability); the sweep then restarts and the old curve stays as a ghost.
    /// A refusal changes nothing and is shown in place. Returns whether it was accepted.
    pub fn change(&mut self, key: &str, value: &str) -> bool {
        match self.try_change(key, value) {
            Ok(changed) => {
                self.accept(changed);
                true
            }
            Err(e) => {
                self.param_error = Some(e.to_string());
                false
            }
        }
    }

    /// Takes checked parameters from [`App::try_change`] (restarting where they differ) and
    /// says what was lowered with them.
    fn accept(&mut self, (p, lowered): (Params, Option<String>)) {
        if p != self.params {
            self.params = p;
            self.param_error = None;
            self.parameters_changed();
        }
        if let Some(note) = lowered {
            self.say(note);
        }
    }

    /// The parameters with `key` = `value`, checked. A change of another key that makes the
    /// step `dt` too large for RK4 (a stiffer contact, more of a blade's modes) lowers `dt` to
    /// a round step below the limit and says so (the second value), instead of refusing: a
    /// step the user set themselves too large is refused.
    fn try_change(&self, key: &str, value: &str) -> Result<(Params, Option<String>), ParamError> {
        let p = self.changed(key, value)?;
        match run::check(&p, StudyKind::Sweep) {
            Ok(()) => Ok((p, None)),
            Err(ParamError::BadValue { key: dt, .. }) if dt == "dt" && key != "dt" => {
                let limit = crate::model::stability::max_step(&topology::build(&p));
                let step = round_step_below(limit);
                let mut lowered = p.clone();
                lowered.set("dt", &format!("{step:e}"))?;
                run::check(&lowered, StudyKind::Sweep)?;
                let note = format!(
                    "dt lowered to {} s (RK4 needs <= {limit:.3e} s here)",
                    lowered.dt_s
                );
                Ok((lowered, Some(note)))
            }
            Err(e) => Err(e),
        }
    }

    /// The parameters with `key` = `value` (the direction's band turned with it), unchecked.
    fn changed(&self, key: &str, value: &str) -> Result<Params, ParamError> {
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
        Ok(p)
    }

    /// A parameter changed: the current curve becomes the ghost and the sweep restarts. A
    /// preset family stops there; its member playing becomes the ghost, and the next change
    /// keeps it beside the other members instead of dropping it.
    fn parameters_changed(&mut self) {
        if !self.current.is_empty() {
            let before = self.ghost.replace(self.current.clone());
            if self.ghost_is_member
                && let Some(member) = before
            {
                self.keep(member);
            }
            self.ghost_is_member = self.family.is_some();
        }
        // A family's kept curves become the user's comparison once its parameters change.
        self.unsaved_kept |= self.family.is_some() && !self.kept.is_empty();
        if let Some(f) = self.family.take() {
            self.say(format!(
                "{} stopped: its curves stay (p replays it)",
                f.name
            ));
        }
        // The selection follows the key across models (rows differ).
        let n = self.visible().len();
        self.selected = self.selected.min(n - 1);
        if responses(self.view.responses, &self.params).is_empty() {
            self.view.responses = ResponseSet::Blades;
        }
        // A zoom outside the new band goes.
        let (lo, hi) = self.full_band();
        if self.view.zoom_hz.is_some_and(|(a, b)| b < lo || a > hi) {
            self.view.zoom_out();
        }
        let was_open = self.screen.is_mistuning();
        self.restart();
        self.mistuning_params_changed(was_open);
    }
}

/// The largest step 1, 2 or 5 × 10ᵏ s at most 0.95 of `limit` [s].
fn round_step_below(limit: f64) -> f64 {
    let k = (0.95 * limit).log10().floor() as i32;
    // (Read from its decimal text, so that 5e-5 is the double nearest 5·10⁻⁵.)
    let step = |m: u32, k: i32| format!("{m}e{k}").parse::<f64>().unwrap_or(f64::NAN);
    [5, 2, 1]
        .into_iter()
        .map(|m| step(m, k))
        .find(|&h| h <= 0.95 * limit)
        .unwrap_or_else(|| step(5, k - 1))
}

#[cfg(test)]
mod tests {
    use super::super::tests::{app, fake_point, key, press, select, started_params};
    use super::*;
    use crate::model::{Direction, Law};
    use crate::preset::Preset;
    use crate::tui::display::DisplayOptions;
    use crate::tui::screen::Signal;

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
        // Coarse steps go to multiples of 0.1, fine ones to two significant digits or 1-2-5.
        press(&mut a, KeyCode::Char('H'));
        assert_eq!(a.params.blade_ratio(), 1.0);
        a.handle_key(&key(KeyCode::Left, KeyModifiers::SHIFT));
        assert_eq!(a.params.blade_ratio(), 0.9);
        select(&mut a, "m1");
        press(&mut a, KeyCode::Char('l'));
        assert_eq!(a.params.mass_kg[0], 0.21);
        press(&mut a, KeyCode::Char('h'));
        press(&mut a, KeyCode::Char('h'));
        assert_eq!(a.params.mass_kg[0], 0.19, "not 0.19802");
        press(&mut a, KeyCode::Char('L'));
        assert_eq!(a.params.mass_kg[0], 0.2);
        press(&mut a, KeyCode::Char('L'));
        assert_eq!(a.params.mass_kg[0], 0.5);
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

    /// Keeping more of a beam's modes raises its highest frequency past the step's RK4 limit:
    /// the explorer lowers `dt` to a round step below the limit, says so, and restarts;
    /// a too-large `dt` typed by the user is still refused.
    #[test]
    fn more_modes_lower_the_step_and_say_so() {
        let mut a = app();
        assert!(a.change("blade", "beam"));
        let before = a.params.dt_s;
        let id = a.run_id;
        assert!(a.change("beam_modes", "8"));
        let limit = crate::model::stability::max_step(&topology::build(&a.params));
        assert!(a.params.dt_s < before && a.params.dt_s <= 0.95 * limit);
        assert!(
            a.params.dt_s > 0.4 * limit,
            "{} against {limit}",
            a.params.dt_s
        );
        assert_eq!(a.params.beam_modes, 8);
        assert_eq!(a.run_id, id + 1);
        let said = a.message.clone().unwrap_or_default();
        assert!(said.contains("dt lowered"), "{said}");
        assert!(!a.change("dt", &format!("{}", 2.0 * limit)));
        assert!(a.param_error.as_deref().unwrap_or("").contains("unstable"));
        assert_eq!(round_step_below(6.875e-5), 5e-5);
        assert_eq!(round_step_below(2.0e-5), 1e-5);
        assert_eq!(round_step_below(2.2e-5), 2e-5);
    }

    #[test]
    fn model_law_and_direction_switch() {
        let mut a = app();
        press(&mut a, KeyCode::Char('m'));
        assert_eq!(a.params.model.name(), "element");
        assert!(a.visible().iter().any(|s| s.key == "m3"));
        press(&mut a, KeyCode::Char('m'));
        assert_eq!(a.params.model.name(), "direct");
        assert_eq!(a.params.vr_m_s, 0.0);
        press(&mut a, KeyCode::Char('f'));
        assert_eq!(a.params.law, Law::Sign);
        press(&mut a, KeyCode::Char('f'));
        assert_eq!(a.params.law, Law::Modified);
        press(&mut a, KeyCode::Char('f'));
        assert_eq!(a.params.law, Law::Jenkins, "atan, tanh skipped at vr = 0");
        assert!(a.message.as_deref().unwrap().contains("atan, tanh"));
        assert!(
            a.visible().iter().any(|s| s.key == "kt"),
            "Jenkins shows kt"
        );
        press(&mut a, KeyCode::Char('f'));
        assert_eq!(a.params.law, Law::Contact2d);
        assert!(
            ["kt", "kn", "n0", "mu", "alpha"]
                .iter()
                .all(|k| a.visible().iter().any(|s| s.key == *k)),
            "the 2-D contact shows its keys"
        );
        assert!(!a.visible().iter().any(|s| s.key == "ft"), "and not ft");
        press(&mut a, KeyCode::Char('f'));
        assert_eq!(a.params.law, Law::Coulomb, "and round again");
        press(&mut a, KeyCode::Char('d'));
        assert_eq!(a.params.direction, Direction::Down);
        assert_eq!((a.params.f_start_hz, a.params.f_end_hz), (113.25, 111.75));
        assert_eq!(a.frequency_hz, 113.25);
    }

    #[test]
    fn the_law_row_steps_past_the_laws_vr_refuses_and_says_why() {
        let mut a = app();
        a.change("law", "modified");
        select(&mut a, "law");
        press(&mut a, KeyCode::Right);
        assert_eq!(a.params.law, Law::Jenkins, "atan and tanh need vr > 0");
        let said = a.message.clone().unwrap();
        assert!(said.starts_with("skipped atan, tanh: "), "{said}");
        assert!(said.contains("vr"), "{said}");
        press(&mut a, KeyCode::Left);
        assert_eq!(a.params.law, Law::Modified, "and back past them");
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
        assert_eq!(
            a.mode,
            InputMode::Input {
                text: "0.3".into(),
                selected: true
            },
            "opens with the current value, selected"
        );
        for c in "-1".chars() {
            press(&mut a, KeyCode::Char(c));
        }
        let id = a.run_id;
        press(&mut a, KeyCode::Enter);
        assert_eq!(
            a.mode,
            InputMode::Input {
                text: "-1".into(),
                selected: false
            }
        );
        let err = a.param_error.clone().unwrap();
        assert!(
            err.contains("`ft`") && err.contains("`-1`") && err.contains(">= 0"),
            "{err}"
        );
        assert_eq!((a.params.ft_n[0], a.run_id), (0.3, id), "nothing changed");
        // q while typing is text, not quit; Ctrl-U clears the line, other chords type nothing.
        press(&mut a, KeyCode::Char('q'));
        assert!(!a.should_quit);
        let chord = |a: &mut App, c: char, m: KeyModifiers| {
            a.handle_key(&KeyEvent::new(KeyCode::Char(c), m));
        };
        chord(&mut a, 'w', KeyModifiers::ALT);
        assert_eq!(
            a.mode,
            InputMode::Input {
                text: "-1q".into(),
                selected: false
            }
        );
        chord(&mut a, 'u', KeyModifiers::CONTROL);
        assert_eq!(
            a.mode,
            InputMode::Input {
                text: String::new(),
                selected: false
            }
        );
        for c in "-1q".chars() {
            press(&mut a, KeyCode::Char(c));
        }
        for _ in 0..3 {
            press(&mut a, KeyCode::Backspace);
        }
        for c in "0.5".chars() {
            press(&mut a, KeyCode::Char(c));
        }
        press(&mut a, KeyCode::Enter);
        assert_eq!(a.mode, InputMode::Normal);
        assert_eq!(a.params.ft_n, [0.5, 0.5]);
        assert!(a.param_error.is_none());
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
        assert_eq!(a.mode, InputMode::Presets { selected: 0 });
        press(&mut a, KeyCode::Down);
        press(&mut a, KeyCode::Down);
        press(&mut a, KeyCode::Enter);
        assert_eq!(a.mode, InputMode::Normal);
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
        assert_eq!(a.params.model.name(), "direct", "help swallows other keys");
        press(&mut a, KeyCode::Esc);
        assert!(!a.show_help && !a.should_quit);
        press(&mut a, KeyCode::Esc);
        assert!(!a.should_quit, "Esc never quits");
        press(&mut a, KeyCode::Char('q'));
        assert!(a.should_quit, "no kept curves: q quits at once");
        let mut b = app();
        b.mode = InputMode::Input {
            text: String::new(),
            selected: false,
        };
        b.handle_key(&key(KeyCode::Char('c'), KeyModifiers::CONTROL));
        assert!(b.should_quit);
    }

    #[test]
    fn quitting_with_kept_curves_asks_once() {
        let mut a = app();
        fake_point(&mut a);
        press(&mut a, KeyCode::Char('c'));
        press(&mut a, KeyCode::Esc);
        assert!(!a.should_quit && !a.confirm_quit);
        press(&mut a, KeyCode::Char('q'));
        assert!(a.confirm_quit && !a.should_quit);
        press(&mut a, KeyCode::Char('n'));
        assert!(!a.confirm_quit && !a.should_quit, "any other key stays");
        assert_eq!(a.kept.len(), 1);
        press(&mut a, KeyCode::Char('q'));
        press(&mut a, KeyCode::Char('y'));
        assert!(a.should_quit);
        let mut b = app();
        fake_point(&mut b);
        press(&mut b, KeyCode::Char('c'));
        press(&mut b, KeyCode::Char('q'));
        press(&mut b, KeyCode::Char('q'));
        assert!(b.should_quit, "q twice quits");
    }

    #[test]
    fn messages_go_on_the_next_key() {
        let mut a = app();
        press(&mut a, KeyCode::Char('s'));
        assert!(a.message.is_some());
        press(&mut a, KeyCode::Char('j'));
        assert!(a.message.is_none());
    }

    #[test]
    fn cursor_zoom_log_and_responses_do_not_restart_the_run() {
        let mut a = app();
        let id = a.run_id;
        press(&mut a, KeyCode::Char('.'));
        assert_eq!(a.view.cursor_hz, Some(112.5));
        press(&mut a, KeyCode::Char('>'));
        assert!((a.view.cursor_hz.unwrap() - 112.65).abs() < 1e-9);
        press(&mut a, KeyCode::Char('z'));
        assert!(a.view.zoom_hz.is_some());
        press(&mut a, KeyCode::Char('g'));
        assert!(a.view.log_amplitude);
        press(&mut a, KeyCode::Char('a'));
        assert_eq!(
            a.view.responses,
            ResponseSet::Relative,
            "no a3 for direct contact"
        );
        press(&mut a, KeyCode::Char('Z'));
        assert!(a.view.zoom_hz.is_none());
        press(&mut a, KeyCode::Tab);
        let h = a.screen.history().unwrap();
        assert!(h.focused);
        assert_eq!(h.cursor, Some(2.0));
        press(&mut a, KeyCode::Char('.'));
        assert!((a.screen.history().unwrap().cursor.unwrap() - 2.04).abs() < 1e-9);
        assert!(
            (a.view.cursor_hz.unwrap() - 112.65).abs() < 1e-9,
            "the response cursor stays"
        );
        press(&mut a, KeyCode::Tab);
        assert!(!a.screen.history().unwrap().focused);
        press(&mut a, KeyCode::Char('.'));
        assert!((a.view.cursor_hz.unwrap() - 112.665).abs() < 1e-9);
        assert_eq!(a.run_id, id);
        press(&mut a, KeyCode::Char('1'));
        assert_eq!(a.speed(), Some(1.0));
        press(&mut a, KeyCode::Char('1'));
        assert_eq!(a.speed(), Some(10.0));
    }

    #[test]
    fn on_a_ring_the_cursor_keys_stay_on_the_response_chart() {
        let mut a = app();
        press(&mut a, KeyCode::Tab);
        assert!(a.screen.history().unwrap().focused);
        a.change("model", "ring");
        assert!(a.screen.history().is_none(), "no time history on a ring");
        press(&mut a, KeyCode::Tab);
        assert!(a.message.as_deref().unwrap().contains("no time history"));
        press(&mut a, KeyCode::Char('.'));
        assert!(a.view.cursor_hz.is_some());
        press(&mut a, KeyCode::Char('t'));
        assert!(a.message.as_deref().unwrap().contains("wheel"));
        // Back on a couple: its own view again, from the displacements.
        a.change("model", "direct");
        let h = a.screen.history().unwrap();
        assert_eq!((h.signal, h.focused), (Signal::Displacement, false));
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
        assert_eq!(a.screen.history().unwrap().signal, Signal::RelativeVelocity);
    }
}
