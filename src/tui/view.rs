//! How the response chart is looked at, apart from what it shows: its cursor, the zoomed frequency
//! band, the amplitude scale and which responses the response chart draws. Plain state; the
//! keys change it in `app/update.rs`, the panels read it.

use crate::model::channel::{Channel, Group, Read};
use crate::model::params::Params;
use crate::model::topology;
use crate::sim::PeriodPoint;

/// Which responses the response chart draws: a group of the model's chart channels (each
/// group on its own axis, so the element's and the contacts' small amplitudes are not flat
/// lines on the blades' scale).
pub type ResponseSet = Group;

/// The channels of `set` the chart draws for `p` (the element set is empty for direct
/// contact; a row of blades draws its largest blade amax and its largest contact arel_max).
pub fn responses(set: ResponseSet, p: &Params) -> Vec<Channel> {
    topology::channels(p)
        .of_group(set)
        .into_iter()
        .cloned()
        .collect()
}

/// The set after `set` for `p` (a set without channels is skipped).
pub fn next_set(set: ResponseSet, p: &Params) -> ResponseSet {
    let order = [Group::Blades, Group::Element, Group::Relative];
    let at = order.iter().position(|g| *g == set).unwrap_or(0);
    (1..=order.len())
        .map(|k| order[(at + k) % order.len()])
        .find(|g| !responses(*g, p).is_empty())
        .unwrap_or(Group::Blades)
}

/// What the set is, for the footer: "blades a1, a2", "the largest blade amplitude amax", …
pub fn describe(set: ResponseSet, p: &Params) -> String {
    let channels = responses(set, p);
    let names: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
    match channels.as_slice() {
        [c] if c.read.is_reduction() => format!("the {} {}", c.caption, c.name),
        _ => {
            let words = match set {
                Group::Blades => "blades",
                Group::Element => "friction element",
                Group::Relative => "relative displacement of the contacts",
            };
            format!("{words} {}", names.join(", "))
        }
    }
}

/// The value of `read` at a point of a model of `blades` blades [m] (0 where it has none).
pub fn value(read: Read, p: &PeriodPoint, blades: usize) -> f64 {
    p.read(read, blades).unwrap_or(0.0)
}

/// How the charts are looked at.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartView {
    /// Response cursor [Hz]; `None` until a cursor key is pressed.
    pub cursor_hz: Option<f64>,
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

    /// Moves the response cursor by `fraction` of the band shown (placing it mid-band first
    /// if it is not shown yet).
    pub fn move_cursor(&mut self, full: (f64, f64), fraction: f64) {
        let (lo, hi) = self.band(full);
        let c = self.cursor_hz.unwrap_or((lo + hi) / 2.0);
        let moved = if self.cursor_hz.is_some() {
            c + fraction * (hi - lo)
        } else {
            c
        };
        self.cursor_hz = Some(round_to(moved.clamp(lo, hi), 1e-3));
    }

    /// Puts the response cursor at `f_hz` (a mouse click), kept inside the band shown.
    pub fn place_cursor(&mut self, full: (f64, f64), f_hz: f64) {
        let (lo, hi) = self.band(full);
        let (lo, hi) = (lo.min(hi), lo.max(hi));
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

/// `x` rounded to a multiple of `q`.
pub(crate) fn round_to(x: f64, q: f64) -> f64 {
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
        let params = |name: &str| {
            let mut p = crate::model::Params::default();
            p.set("model", name).unwrap();
            p
        };
        let names = |set, p: &Params| -> Vec<String> {
            responses(set, p).into_iter().map(|c| c.name).collect()
        };
        let (direct, element, ring) = (params("direct"), params("element"), params("ring"));
        let s = next_set(ResponseSet::Blades, &direct);
        assert_eq!(
            s,
            ResponseSet::Relative,
            "direct contact has no element set"
        );
        assert_eq!(names(s, &direct), ["arel"]);
        assert_eq!(next_set(s, &direct), ResponseSet::Blades);
        assert_eq!(
            next_set(ResponseSet::Blades, &element),
            ResponseSet::Element
        );
        assert_eq!(names(ResponseSet::Relative, &element), ["arel1", "arel2"]);
        // A ring draws its largest blade only (the CSV's amax), and skips the element set.
        assert_eq!(names(ResponseSet::Blades, &ring), ["amax"]);
        assert_eq!(
            responses(ResponseSet::Blades, &ring)[0].read,
            Read::LargestBlade
        );
        assert_eq!(next_set(ResponseSet::Blades, &ring), ResponseSet::Relative);
        assert_eq!(
            describe(ResponseSet::Blades, &ring),
            "the largest blade amplitude amax"
        );
        assert_eq!(describe(ResponseSet::Blades, &direct), "blades a1, a2");
    }
}
