//! The mistuning view's side of the [`App`]: opening and closing it, the number of samples,
//! and (re)starting the worker's study when the wheel or K changes.

use crate::tui::mistuning::{refusal, step_samples};
use crate::tui::protocol::Command;

use super::App;

impl App {
    /// `D`: the damper view (the resonance peak against Ft) on or off. Opening it holds the
    /// sweep and starts the curve of the current parameters; closing it drops the curve and
    /// the model's own view comes back.
    pub fn toggle_damper(&mut self) {
        if self.screen.is_damper() {
            self.commands.push(Command::StopDamper);
            self.screen = crate::tui::screen::Screen::of(&self.params);
            self.restart();
            self.say("damper view closed");
            return;
        }
        if self.screen.is_mistuning() {
            self.close_mistuning();
        }
        self.screen = crate::tui::screen::Screen::Damper;
        self.start_damper();
        self.say("damper view: the peak against Ft (, . < > read a value, D: back)");
    }

    /// (Re)starts the damper curve of the current parameters.
    pub(crate) fn start_damper(&mut self) {
        let axis = crate::tui::damper::ft_axis(&self.params);
        self.damper.reset(axis.values.clone());
        self.commands.push(Command::StartDamper {
            study_id: self.damper.id,
            params: Box::new(self.params.clone()),
            axis,
        });
    }

    /// Opens the mistuning view (a ring only; otherwise says why) and starts or continues
    /// its study.
    pub fn open_mistuning(&mut self) {
        if let Some(why) = refusal(&self.params) {
            self.say(why);
            return;
        }
        if self.screen.open_study() {
            self.sync_mistuning();
        }
    }

    /// Closes the mistuning view: the worker drops the study and the sweep goes on. The
    /// results stay, so opening it again on the same wheel continues.
    pub fn close_mistuning(&mut self) {
        if self.screen.close_study() {
            self.commands.push(Command::StopMistuning);
        }
    }

    /// `M`: the wheel view ↔ the mistuning view.
    pub fn toggle_mistuning(&mut self) {
        // The panel's order changes with the view; the selected parameter stays selected.
        let key = self.selected_spec().key;
        self.toggle_view();
        self.select_key(key);
    }

    /// [`App::toggle_mistuning`] without the selection.
    fn toggle_view(&mut self) {
        if self.screen.is_mistuning() {
            self.close_mistuning();
            self.say("wheel view (M: mistuning study)");
        } else {
            self.open_mistuning();
            if self.screen.is_mistuning() {
                self.say(format!(
                    "mistuning study of {} wheels (n/N: fewer/more, M: wheel view)",
                    self.mistuning.samples
                ));
            }
        }
    }

    /// The study again from its first sample (`r` in the view).
    pub fn restart_mistuning(&mut self) {
        self.mistuning.params = None;
        self.sync_mistuning();
    }

    /// `N` / `n`: more or fewer samples K. Fewer keeps the first K already solved; more
    /// goes on from there.
    pub fn step_mistuning_samples(&mut self, up: bool) {
        let k = step_samples(self.mistuning.samples, up);
        if k == self.mistuning.samples {
            self.say(format!("samples K = {k}: the end of the steps"));
            return;
        }
        self.mistuning.samples = k;
        if self.screen.is_mistuning() {
            self.sync_mistuning();
            self.say(format!("samples K = {k}"));
        } else {
            self.say(format!("samples K = {k} (M opens the mistuning study)"));
        }
    }

    /// The parameters changed while the view was open (`was_open`; the new run may have
    /// closed it already, for a model without a wheel): its study restarts on the new wheel,
    /// or the view closes and says why.
    pub(super) fn mistuning_params_changed(&mut self, was_open: bool) {
        if !was_open {
            return;
        }
        if let Some(why) = refusal(&self.params) {
            self.close_mistuning();
            self.say(why);
        } else {
            self.sync_mistuning();
        }
    }

    /// Starts the worker's study of the current wheel and K under a new tag: from the first
    /// sample for a new wheel, from the first one missing for the same wheel (none when all
    /// are in: the worker then only holds the sweep).
    fn sync_mistuning(&mut self) {
        let st = &mut self.mistuning;
        let failed = st.error.is_some() || matches!(st.tuned, Some(Err(_)));
        if st.params.as_ref() != Some(&self.params) || failed {
            st.reset(&self.params);
        }
        st.truncate(st.samples);
        st.id += 1;
        self.commands.push(Command::StartMistuning {
            study_id: st.id,
            params: Box::new(self.params.clone()),
            samples: st.samples,
            next: st.delivered(),
            tuned_m: st.tuned_m(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{app, press};
    use crate::preset::Preset;
    use crate::tui::app::App;
    use crate::tui::display::DisplayOptions;
    use crate::tui::protocol::{Command, Report, Tagged};
    use ratatui::crossterm::event::KeyCode;

    fn study_starts(a: &App) -> Vec<(u64, usize, usize)> {
        a.commands
            .iter()
            .filter_map(|c| match c {
                Command::StartMistuning {
                    study_id,
                    samples,
                    next,
                    ..
                } => Some((*study_id, *samples, *next)),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn the_mistuning_preset_opens_in_the_view_and_m_toggles_it() {
        let p = Preset::load("ring-mistuning", &[]).unwrap();
        let mut a = App::new(DisplayOptions::default(), p, vec![]);
        assert!(a.screen.is_mistuning());
        assert_eq!(study_starts(&a), [(1, 100, 0)]);
        a.commands.clear();
        press(&mut a, KeyCode::Char('M'));
        assert!(!a.screen.is_mistuning());
        assert_eq!(a.commands, [Command::StopMistuning]);
        // Back on the same wheel: it goes on from the samples it has.
        press(&mut a, KeyCode::Char('M'));
        assert!(a.screen.is_mistuning());
        assert_eq!(study_starts(&a), [(2, 100, 0)]);
        // More samples continue under a new tag; a parameter change starts afresh.
        a.commands.clear();
        press(&mut a, KeyCode::Char('N'));
        assert_eq!(study_starts(&a), [(3, 200, 0)]);
        a.commands.clear();
        a.change("kc", "600");
        assert_eq!(study_starts(&a), [(4, 200, 0)]);
        assert_eq!(a.mistuning.params.as_ref().unwrap().kc_n_m, 600.0);
        // Reports of an older tag are dropped.
        assert!(!a.apply_report(Tagged {
            run_id: 3,
            report: Report::MistuningFailed("old".into()),
        }));
        // Switching to a couple closes the view.
        a.commands.clear();
        press(&mut a, KeyCode::Char('m'));
        assert!(!a.screen.is_mistuning());
        assert!(a.commands.contains(&Command::StopMistuning));
    }

    #[test]
    fn a_couple_has_no_mistuning_view() {
        let mut a = app();
        press(&mut a, KeyCode::Char('M'));
        assert!(!a.screen.is_mistuning());
        assert!(a.message.as_deref().unwrap().contains("model = ring"));
        assert!(study_starts(&a).is_empty());
        press(&mut a, KeyCode::Char('n'));
        assert_eq!(a.mistuning.samples, 50);
    }
}
