//! The explorer's views, one enum: a couple's time history, a row of blades' wheel, and the
//! wheel's mistuning study. Each variant holds the state only that view has, answers the keys
//! only it understands ([`Screen::act`]) and names its own key hints; [`draw`](super::draw)
//! draws by variant. The view follows the model: [`Screen::restart`] on every new run.

use std::collections::VecDeque;

use crate::model::params::Params;

use super::keys::Action;
use super::protocol::{RingFrame, SCOPE_PERIODS, Sample};
use super::view::round_to;

/// Time-history samples held (several scope windows).
pub const HISTORY_CAPACITY: usize = 2048;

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

/// A couple's view: the recent time samples of its bodies, the signals shown and the
/// time-history cursor.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeHistory {
    /// Recent time samples (at most [`HISTORY_CAPACITY`]).
    pub samples: VecDeque<Sample>,
    /// Which signals the chart shows.
    pub signal: Signal,
    /// The cursor [excitation periods since the trigger, 0 … SCOPE_PERIODS].
    pub cursor: Option<f64>,
    /// Whether the cursor keys move this cursor (else the response chart's).
    pub focused: bool,
}

impl Default for TimeHistory {
    fn default() -> Self {
        Self {
            samples: VecDeque::with_capacity(HISTORY_CAPACITY),
            signal: Signal::Displacement,
            cursor: None,
            focused: false,
        }
    }
}

impl TimeHistory {
    /// Appends a chunk of samples, dropping the oldest beyond the capacity.
    pub fn extend(&mut self, chunk: Vec<Sample>) {
        if chunk.len() >= HISTORY_CAPACITY {
            self.samples.clear();
        }
        let skip = chunk.len().saturating_sub(HISTORY_CAPACITY);
        for s in chunk.into_iter().skip(skip) {
            if self.samples.len() == HISTORY_CAPACITY {
                self.samples.pop_front();
            }
            self.samples.push_back(s);
        }
    }

    /// Moves the cursor by `fraction` of the window (placing it mid-window first).
    fn move_cursor(&mut self, fraction: f64) {
        let n = SCOPE_PERIODS as f64;
        let c = self.cursor.unwrap_or(n / 2.0);
        let moved = if self.cursor.is_some() {
            c + fraction * n
        } else {
            c
        };
        self.cursor = Some(round_to(moved.clamp(0.0, n), 1e-3));
    }
}

/// What the charts show, with the state that belongs to that view alone.
#[derive(Debug, Clone, PartialEq)]
pub enum Screen {
    /// A couple: the time history of its bodies beside the response curves.
    Couple(TimeHistory),
    /// A row of blades (a wheel or a chain): its wheel as the worker last sent it (`None`
    /// until the run's first frame) beside the response curves.
    Wheel(Option<RingFrame>),
    /// A wheel's mistuning study in place of both charts; the wheel's frame is kept for
    /// when the view closes.
    Mistuning(Option<RingFrame>),
    /// The damper curve (the resonance peak against Ft) in place of both charts.
    Damper,
}

/// What a screen did with a key it understands.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// Done; the footer says this.
    Say(&'static str),
    /// Done, nothing to say.
    Quiet,
    /// The study starts again from its first sample (the app sends it to the worker).
    RestartStudy,
}

impl Screen {
    /// The view of a model: a row of blades shows its wheel, anything else its time history.
    pub fn of(params: &Params) -> Self {
        if params.model.is_row() {
            Screen::Wheel(None)
        } else {
            Screen::Couple(TimeHistory::default())
        }
    }

    /// A new run of `params`: the run's data go, the view's choices (signals, cursor) stay
    /// while the model keeps its view; a model of the other kind gets its own view. Returns
    /// whether a mistuning study was closed by it.
    pub fn restart(&mut self, params: &Params) -> bool {
        let row = params.model.is_row();
        let was_study = self.is_mistuning();
        match self {
            Screen::Damper => {}
            Screen::Couple(h) if !row => h.samples.clear(),
            Screen::Wheel(frame) | Screen::Mistuning(frame) if row => *frame = None,
            _ => *self = Screen::of(params),
        }
        was_study && !self.is_mistuning()
    }

    /// Whether this is the damper view.
    pub fn is_damper(&self) -> bool {
        matches!(self, Screen::Damper)
    }

    /// Whether this is the mistuning study.
    pub fn is_mistuning(&self) -> bool {
        matches!(self, Screen::Mistuning(_))
    }

    /// Whether the response chart is shown.
    pub fn has_response_chart(&self) -> bool {
        !self.is_mistuning() && !self.is_damper()
    }

    /// The couple's time history, if this view has one.
    pub fn history(&self) -> Option<&TimeHistory> {
        match self {
            Screen::Couple(h) => Some(h),
            _ => None,
        }
    }

    /// The wheel's latest frame, if this view has one.
    pub fn wheel(&self) -> Option<&RingFrame> {
        match self {
            Screen::Wheel(f) | Screen::Mistuning(f) => f.as_ref(),
            Screen::Couple(_) | Screen::Damper => None,
        }
    }

    /// Opens the study over a wheel; false (and nothing changes) on any other view.
    pub fn open_study(&mut self) -> bool {
        match self {
            Screen::Wheel(f) => {
                *self = Screen::Mistuning(f.take());
                true
            }
            Screen::Mistuning(_) => true,
            Screen::Couple(_) | Screen::Damper => false,
        }
    }

    /// Closes the study, back to its wheel; whether it was open.
    pub fn close_study(&mut self) -> bool {
        match self {
            Screen::Mistuning(f) => {
                *self = Screen::Wheel(f.take());
                true
            }
            _ => false,
        }
    }

    /// A time sample chunk from the worker (kept by the couple's view).
    pub fn samples(&mut self, chunk: Vec<Sample>) {
        if let Screen::Couple(h) = self {
            h.extend(chunk);
        }
    }

    /// A wheel frame from the worker (kept by a wheel's views).
    pub fn frame(&mut self, frame: RingFrame) {
        if let Screen::Wheel(f) | Screen::Mistuning(f) = self {
            *f = Some(frame);
        }
    }

    /// The keys that mean something only on some views. `None`: not this view's key, the
    /// app's own handling applies (for the cursor keys: the response cursor).
    pub fn act(&mut self, action: Action) -> Option<Reply> {
        use Action::*;
        let step = |a: Action| match a {
            CursorLeft => -0.01,
            CursorRight => 0.01,
            CursorLeftCoarse => -0.1,
            _ => 0.1,
        };
        match self {
            Screen::Couple(h) => match action {
                // Back to the response cursor: the app's own key.
                CursorFocus if h.focused => {
                    h.focused = false;
                    None
                }
                CursorFocus => {
                    h.focused = true;
                    h.move_cursor(0.0);
                    Some(Reply::Say(
                        "cursor keys , . < > move the time-history cursor",
                    ))
                }
                CursorLeft | CursorRight | CursorLeftCoarse | CursorRightCoarse if h.focused => {
                    h.move_cursor(step(action));
                    Some(Reply::Quiet)
                }
                CycleSignals => {
                    h.signal = match h.signal {
                        Signal::Displacement => Signal::RelativeVelocity,
                        Signal::RelativeVelocity => Signal::FrictionForce,
                        Signal::FrictionForce => Signal::Displacement,
                    };
                    Some(Reply::Quiet)
                }
                _ => None,
            },
            Screen::Wheel(_) | Screen::Mistuning(_) => match action {
                CursorFocus => Some(Reply::Say(
                    "a row of blades has no time history: , . < > move the response cursor",
                )),
                CycleSignals => Some(Reply::Say(
                    "a row of blades shows its wheel, not a time history: the wave is the blades now",
                )),
                Restart if self.is_mistuning() => Some(Reply::RestartStudy),
                _ => None,
            },
            Screen::Damper => None,
        }
    }

    /// The response cursor takes the keys (a click on the response chart).
    pub fn focus_response(&mut self) {
        if let Screen::Couple(h) = self {
            h.focused = false;
        }
    }

    /// This view's own key hints for the footer, before the common ones.
    pub fn hints(&self, unicode: bool) -> Vec<(&'static str, &'static str)> {
        let (select, change) = if unicode {
            (("↑↓", "select"), ("←→", "change"))
        } else {
            (("Up/Dn", "select"), ("Lt/Rt", "change"))
        };
        match self {
            Screen::Couple(_) => vec![select, change, (", .", "cursor")],
            Screen::Damper => vec![select, change, (", .", "read a value"), ("D", "back")],
            Screen::Wheel(_) => vec![select, change, (", .", "cursor"), ("M", "mistuning")],
            Screen::Mistuning(_) => vec![
                select,
                change,
                ("n/N", "samples K"),
                ("M", "wheel view"),
                ("r", "restart"),
                ("Space", "pause"),
                ("Enter", "type"),
                ("p", "presets"),
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preset::Preset;

    #[test]
    fn the_view_follows_the_model_and_keeps_its_choices_within_it() {
        let couple = Preset::load("fig07", &[]).unwrap().base;
        let ring = Preset::load("ring-eo", &[]).unwrap().base;
        let mut s = Screen::of(&couple);
        assert_eq!(s.act(Action::CycleSignals), Some(Reply::Quiet));
        assert_eq!(s.act(Action::CursorFocus).map(|_| ()), Some(()));
        // Another couple's run keeps the signals and the focus.
        assert!(!s.restart(&couple));
        let h = s.history().unwrap();
        assert_eq!((h.signal, h.focused), (Signal::RelativeVelocity, true));
        // A ring has its wheel; the study opens over it and a couple closes it.
        assert!(!s.restart(&ring));
        assert!(s.history().is_none() && !s.is_mistuning());
        assert!(s.open_study());
        assert_eq!(s.act(Action::Restart), Some(Reply::RestartStudy));
        assert!(!s.restart(&ring), "a new ring run keeps the study open");
        assert!(s.restart(&couple), "a couple closes the study");
        assert_eq!(s.history().unwrap().signal, Signal::Displacement);
        assert!(!s.open_study());
    }

    #[test]
    fn the_history_keeps_the_latest_samples() {
        let mut h = TimeHistory::default();
        let sample = |t: f64| Sample {
            t_s: t,
            ..Sample::default()
        };
        h.extend(
            (0..HISTORY_CAPACITY + 5)
                .map(|i| sample(i as f64))
                .collect(),
        );
        assert_eq!(h.samples.len(), HISTORY_CAPACITY);
        assert_eq!(h.samples[0].t_s, 5.0);
        h.extend(vec![sample(-1.0)]);
        assert_eq!(h.samples.len(), HISTORY_CAPACITY);
        assert_eq!(h.samples.back().unwrap().t_s, -1.0);
        assert_eq!(h.samples[0].t_s, 6.0);
    }
}
