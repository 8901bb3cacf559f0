//! The one key table: every key of normal mode, what it does, and how the help overlay and the
//! footer name it. Key handling ([`App::action_for_key`](super::app::App::action_for_key)) and
//! the help screen both read [`KEY_TABLE`], so they never disagree.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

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
    /// Show or hide the steady-state (HB) curves.
    ToggleSteady,
    /// Next time-history signal set.
    CycleSignals,
    /// Open or close the help overlay.
    ToggleHelp,
    /// The damper view (the resonance peak against Ft) on or off.
    ToggleDamper,
    /// A ring's wheel panel ↔ its interference diagram (ZZENF).
    ToggleZzenf,
    /// A ring's wheel view ↔ its mistuning study.
    ToggleMistuning,
    /// More samples K in the mistuning study.
    MoreSamples,
    /// Fewer samples K.
    FewerSamples,
    /// Move the cursor of the focused chart right (fine).
    CursorRight,
    /// Move it left (fine).
    CursorLeft,
    /// Move it right (coarse).
    CursorRightCoarse,
    /// Move it left (coarse).
    CursorLeftCoarse,
    /// Move the cursor between the response chart and the time history.
    CursorFocus,
    /// Zoom into the frequency band around the cursor.
    ZoomIn,
    /// Back to the whole band.
    ZoomOut,
    /// Linear / logarithmic (dB re 1 mm) amplitude axis.
    ToggleLogAxis,
    /// Next set of responses on the chart: blades, element, relative displacement.
    CycleResponses,
    /// 1× real time, or back to the default speed.
    RealTime,
    /// Esc: closes what is open; never quits.
    Dismiss,
    /// Quit (q); asks once when kept curves would be lost.
    Quit,
    /// Confirms a quit question (y).
    ConfirmQuit,
    /// Ctrl-C: quits from any mode.
    ForceQuit,
    /// A typed character (input mode).
    InputChar(char),
    /// Backspace (input mode).
    InputBackspace,
    /// Ctrl-U (input mode): clears the text.
    InputClear,
    /// An arrow, Home or End while typing: keeps the text, no longer selected.
    InputKeep,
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
    kb(&[K::ch('r')], "r", Action::Restart, "restart the sweep / study", None),
    kb(&[K::ch('d')], "d", Action::FlipDirection, "flip sweep direction", None),
    kb(&[K::ch('1')], "1", Action::RealTime, "1x real time / default 10x", Some("1x")),
    kb(&[K::ch('[')], "[", Action::Slower, "slower (down to 0.01x)", Some("slower")),
    kb(&[K::ch(']')], "]", Action::Faster, "faster (up to max)", Some("faster")),
    kb(&[K::ch('c')], "c", Action::KeepCurve, "keep current curve", Some("keep")),
    kb(&[K::ch('x')], "x", Action::ClearKept, "clear kept curves", None),
    kb(&[K::ch('p')], "p", Action::OpenPresets, "presets (paper figures)", Some("presets")),
    kb(&[K::ch('e')], "e", Action::ExportCsv, "export what is shown (CSV)", Some("export")),
    kb(&[K::ch('s')], "s", Action::ToggleSteady, "steady (HB) curve on / off", Some("steady")),
    kb(&[K::ch('t')], "t", Action::CycleSignals, "time history: y, v, g", Some("signals")),
    kb(&[K::ch('M')], "M", Action::ToggleMistuning, "ring: mistuning view on/off", Some("mistuning")),
    kb(&[K::ch('i')], "i", Action::ToggleZzenf, "ring: ZZENF diagram / wheel", Some("zzenf")),
    kb(&[K::ch('D')], "D", Action::ToggleDamper, "damper view: peak against Ft", Some("damper")),
    kb(&[K::ch('N')], "N", Action::MoreSamples, "mistuning: more samples K", None),
    kb(&[K::ch('n')], "n", Action::FewerSamples, "mistuning: fewer samples K", None),
    kb(&[K::ch(',')], ",", Action::CursorLeft, "cursor left (fine)", None),
    kb(&[K::ch('.')], ".", Action::CursorRight, "cursor right (fine)", None),
    kb(&[K::ch('<')], "<", Action::CursorLeftCoarse, "cursor left (coarse)", None),
    kb(&[K::ch('>')], ">", Action::CursorRightCoarse, "cursor right (coarse)", None),
    kb(&[K::key(KeyCode::Tab)], "Tab", Action::CursorFocus, "cursor on response / time", None),
    kb(&[K::ch('z')], "z", Action::ZoomIn, "zoom in around the cursor", Some("zoom")),
    kb(&[K::ch('Z')], "Z", Action::ZoomOut, "whole band (zoom out)", None),
    kb(&[K::ch('g')], "g", Action::ToggleLogAxis, "amplitude: linear / dB", Some("log")),
    kb(&[K::ch('a')], "a", Action::CycleResponses, "responses: blades, a3, arel", Some("resp")),
    kb(&[K::key(KeyCode::Esc)], "Esc", Action::Dismiss, "close, cancel; never quits", None),
    kb(&[K::ch('q')], "q", Action::Quit, "quit (asks if curves kept)", Some("quit")),
    kb(&[K(KeyCode::Char('c'), KeyModifiers::CONTROL)], "Ctrl-C", Action::ForceQuit, "quit (always)", None),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_key_is_bound_twice() {
        let all: Vec<&KeyPattern> = KEY_TABLE.iter().flat_map(|b| b.keys).collect();
        for (i, a) in all.iter().enumerate() {
            assert!(!all[i + 1..].contains(a), "{a:?} bound twice");
        }
    }
}
