//! How the charts are looked at, apart from what they show: the cursors, the zoomed frequency
//! band, the amplitude scale and which responses the response chart draws. Plain state; the
//! keys change it in `app/update.rs`, the panels read it.

use crate::model::params::Model;
use crate::model::topology;
use crate::sim::PeriodPoint;

use super::protocol::SCOPE_PERIODS;

/// One response of a curve: a body's amplitude or a contact's relative displacement. A ring's
/// curve keeps one of each ([`summary`](super::ring::summary)): `Body(0)` is its largest
/// blade amplitude amax, `Relative(0)` the largest relative displacement of any contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Response {
    /// Amplitude a_i of body i (0: blade 1, 1: blade 2, 2: the friction element).
    Body(usize),
    /// Amplitude of the relative displacement of contact i.
    Relative(usize),
}

impl Response {
    /// Its name on the charts and in the CSV (without unit): a1, a2, a3, arel, arel1, arel2;
    /// on a ring amax and arel (the largest over the blades and the contacts).
    pub fn name(self, model: Model) -> &'static str {
        let element = topology::element_couple(model);
        match self {
            Self::Body(_) if model.is_row() => "amax",
            Self::Body(0) => "a1",
            Self::Body(1) => "a2",
            Self::Body(_) => "a3",
            Self::Relative(_) if !element => "arel",
            Self::Relative(0) => "arel1",
            Self::Relative(_) => "arel2",
        }
    }

    /// Its value at a period point [m].
    pub fn of(self, p: &PeriodPoint) -> f64 {
        match self {
            Self::Body(i) => p.amp_m.get(i).copied().unwrap_or(0.0),
            Self::Relative(i) => p.arel_m.get(i).copied().unwrap_or(0.0),
        }
    }
}

/// Which responses the response chart draws (each set on its own axis, so the element's and
/// the contacts' small amplitudes are not flat lines on the blades' scale).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResponseSet {
    /// a1, a2 of the blades.
    Blades,
    /// a3 of the friction element (element model only).
    Element,
    /// Relative displacement of each contact.
    Relative,
}

impl ResponseSet {
    /// The responses of the set for `model` (the element set is empty for direct contact).
    pub fn responses(self, model: Model) -> Vec<Response> {
        let element = topology::element_couple(model);
        match self {
            Self::Blades if model.is_row() => vec![Response::Body(0)],
            Self::Blades => vec![Response::Body(0), Response::Body(1)],
            Self::Element if element => vec![Response::Body(2)],
            Self::Element => Vec::new(),
            Self::Relative if element => vec![Response::Relative(0), Response::Relative(1)],
            Self::Relative => vec![Response::Relative(0)],
        }
    }

    /// The next set for `model` (the element set is skipped without a friction element).
    pub fn next(self, model: Model) -> Self {
        match self {
            Self::Blades if topology::element_couple(model) => Self::Element,
            Self::Blades | Self::Element => Self::Relative,
            Self::Relative => Self::Blades,
        }
    }

    /// What the set is, for the footer.
    pub fn describe(self, model: Model) -> &'static str {
        match self {
            Self::Blades if model.is_row() => "the largest blade amplitude amax",
            Self::Relative if model.is_row() => "the largest relative displacement of any contact",
            Self::Blades => "blades a1, a2",
            Self::Element => "friction element a3",
            Self::Relative => "relative displacement of the contacts",
        }
    }
}

/// Which chart the cursor keys move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Focus {
    /// The response chart (cursor in frequency).
    Response,
    /// The time history (cursor in excitation periods).
    History,
}

/// How the charts are looked at.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartView {
    /// Response cursor [Hz]; `None` until a cursor key is pressed.
    pub cursor_hz: Option<f64>,
    /// Time-history cursor [excitation periods since the trigger, 0 … SCOPE_PERIODS].
    pub history_cursor: Option<f64>,
    /// Which cursor the keys move.
    pub focus: Focus,
    /// Amplitudes in dB re 1 mm instead of linear.
    pub log_amplitude: bool,
    /// The frequency band shown [Hz], when zoomed in.
    pub zoom_hz: Option<(f64, f64)>,
    /// The responses drawn.
    pub responses: ResponseSet,
}

impl Default for ChartView {
    fn default() -> Self {
        Self {
            cursor_hz: None,
            history_cursor: None,
            focus: Focus::Response,
            log_amplitude: false,
            zoom_hz: None,
            responses: ResponseSet::Blades,
        }
    }
}

/// Each zoom step narrows the band to this fraction.
pub const ZOOM_FACTOR: f64 = 0.25;
/// Narrowest band a zoom goes to [Hz].
pub const MIN_BAND_HZ: f64 = 0.01;

impl ChartView {
    /// The band shown, given the whole band `full` [Hz].
    pub fn band(&self, full: (f64, f64)) -> (f64, f64) {
        self.zoom_hz.unwrap_or(full)
    }

    /// Moves the focused cursor by `fraction` of the band it lives in (placing it mid-band
    /// first if it is not shown yet).
    pub fn move_cursor(&mut self, full: (f64, f64), fraction: f64) {
        match self.focus {
            Focus::Response => {
                let (lo, hi) = self.band(full);
                let c = self.cursor_hz.unwrap_or((lo + hi) / 2.0);
                let moved = if self.cursor_hz.is_some() {
                    c + fraction * (hi - lo)
                } else {
                    c
                };
                self.cursor_hz = Some(round_to(moved.clamp(lo, hi), 1e-3));
            }
            Focus::History => {
                let n = SCOPE_PERIODS as f64;
                let c = self.history_cursor.unwrap_or(n / 2.0);
                let moved = if self.history_cursor.is_some() {
                    c + fraction * n
                } else {
                    c
                };
                self.history_cursor = Some(round_to(moved.clamp(0.0, n), 1e-3));
            }
        }
    }

    /// Puts the response cursor at `f_hz` (a mouse click), kept inside the band shown.
    pub fn place_cursor(&mut self, full: (f64, f64), f_hz: f64) {
        let (lo, hi) = self.band(full);
        let (lo, hi) = (lo.min(hi), lo.max(hi));
        self.focus = Focus::Response;
        self.cursor_hz = Some(round_to(f_hz.clamp(lo, hi), 1e-3));
    }

    /// Narrows the band to [`ZOOM_FACTOR`] of itself around the cursor (which it places
    /// mid-band if not shown).
    pub fn zoom_in(&mut self, full: (f64, f64)) {
        let (lo, hi) = self.band(full);
        let c = self.cursor_hz.unwrap_or((lo + hi) / 2.0).clamp(lo, hi);
        self.cursor_hz = Some(c);
        let w = ((hi - lo) * ZOOM_FACTOR).max(MIN_BAND_HZ);
        // Keep the band inside the whole one.
        let (flo, fhi) = (full.0.min(full.1), full.0.max(full.1));
        let a = (c - w / 2.0).max(flo).min(fhi - w);
        self.zoom_hz = Some((a.max(flo), (a + w).min(fhi)));
    }

    /// Back to the whole band.
    pub fn zoom_out(&mut self) {
        self.zoom_hz = None;
    }
}

fn round_to(x: f64, q: f64) -> f64 {
    (x / q).round() * q
}

/// The value of `series` (f, y) at `f` by linear interpolation between the neighbours that
/// bracket it, the highest where the curve passes `f` more than once (a steady curve that
/// folds); `None` outside the curve.
pub fn value_at(series: &[(f64, f64)], f: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    for w in series.windows(2) {
        let ((f0, y0), (f1, y1)) = (w[0], w[1]);
        let (lo, hi) = (f0.min(f1), f0.max(f1));
        if f < lo || f > hi {
            continue;
        }
        let y = if hi > lo {
            y0 + (y1 - y0) * (f - f0) / (f1 - f0)
        } else {
            y0.max(y1)
        };
        best = Some(best.map_or(y, |b: f64| b.max(y)));
    }
    if best.is_none() && series.len() == 1 && (series[0].0 - f).abs() < 1e-9 {
        return Some(series[0].1);
    }
    best
}

/// The peak of `series`: (f, y) of its largest y.
pub fn peak(series: &[(f64, f64)]) -> Option<(f64, f64)> {
    series.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_at_interpolates_and_takes_the_upper_branch() {
        let s = [(1.0, 0.0), (2.0, 10.0), (3.0, 0.0)];
        assert_eq!(value_at(&s, 1.5), Some(5.0));
        assert_eq!(value_at(&s, 2.0), Some(10.0));
        assert_eq!(value_at(&s, 3.5), None);
        // A fold: back from 3 to 2 at a higher level.
        let fold = [(1.0, 1.0), (3.0, 3.0), (2.0, 8.0)];
        assert_eq!(value_at(&fold, 2.5), Some(5.5));
        assert_eq!(peak(&s), Some((2.0, 10.0)));
    }

    #[test]
    fn zoom_keeps_the_cursor_and_the_band_inside() {
        let full = (111.75, 113.25);
        let mut v = ChartView::default();
        v.move_cursor(full, 0.01);
        assert_eq!(v.cursor_hz, Some(112.5), "first press shows it mid-band");
        v.move_cursor(full, 0.1);
        assert!((v.cursor_hz.unwrap() - 112.65).abs() < 1e-9);
        v.zoom_in(full);
        let (lo, hi) = v.zoom_hz.unwrap();
        assert!((hi - lo - 0.375).abs() < 1e-9 && lo < 112.65 && hi > 112.65);
        v.cursor_hz = Some(113.25);
        v.zoom_in(full);
        let (lo, hi) = v.zoom_hz.unwrap();
        assert!(hi <= 113.25 + 1e-12 && lo >= 111.75, "{lo} {hi}");
        v.zoom_out();
        assert_eq!(v.band(full), full);
    }

    #[test]
    fn response_sets_cycle_per_model() {
        let model = |name: &str| {
            let mut p = crate::model::Params::default();
            p.set("model", name).unwrap();
            p.model
        };
        let mut s = ResponseSet::Blades;
        s = s.next(model("direct"));
        assert_eq!(s, ResponseSet::Relative);
        assert_eq!(s.responses(model("direct")), [Response::Relative(0)]);
        assert_eq!(
            ResponseSet::Blades.next(model("element")),
            ResponseSet::Element
        );
        assert_eq!(Response::Relative(0).name(model("direct")), "arel");
        // A ring draws its largest blade only, and skips the element set.
        assert_eq!(
            ResponseSet::Blades.responses(model("ring")),
            [Response::Body(0)]
        );
        assert_eq!(Response::Body(0).name(model("ring")), "amax");
        assert_eq!(
            ResponseSet::Blades.next(model("ring")),
            ResponseSet::Relative
        );
    }
}
