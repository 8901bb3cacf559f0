//! How the responses of one curve are told apart without relying on colour: the first drawn
//! solid, the second dashed, and the key naming them in the chart's bottom border.

use ratatui::style::Modifier;
use ratatui::text::{Line, Span};

use crate::sim::hb::Bifurcation;
use crate::tui::theme::{BACKBONE, BIFURCATION, STEADY, Theme, UNSTABLE};

/// `series` cut into dashes: the pieces whose frequency falls in the first two thirds of each
/// `period_hz` counted from `f0` (two cells on, one off on the screen).
pub fn dashed(series: &[(f64, f64)], f0: f64, period_hz: f64) -> Vec<Vec<(f64, f64)>> {
    let on = |f: f64| ((f - f0) / period_hz).rem_euclid(1.0) < 2.0 / 3.0;
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for p in series {
        if on(p.0) {
            if !open {
                out.push(Vec::new());
                open = true;
            }
            out.last_mut().unwrap().push(*p);
        } else {
            open = false;
        }
    }
    out
}

/// The key of the line styles, " a1 ━━━  a2 ╍╍╍  grey: steady (HB) ", if it fits in `width`.
/// `steady` is `None` when no steady curve is drawn, else whether any of it is unstable;
/// `backbone` whether the nonlinear mode's backbone is drawn over it; `bifurcations` the kinds
/// marked on it (each named by its letter).
/// `lag` is the sweep rate [rad/s²] where the current sweep stayed well below the steady
/// curve it passed (see [`sweep_lags`]): the key then says so, in the long or the short form,
/// before it drops the words.
pub fn style_key(
    names: &[&str],
    steady: Option<bool>,
    backbone: bool,
    bifurcations: &[Bifurcation],
    lag: Option<f64>,
    theme: &Theme,
    width: usize,
) -> Option<Line<'static>> {
    let styles: [&str; 2] = if theme.unicode {
        ["━━━", "╍╍╍"]
    } else {
        ["solid", "dashed"]
    };
    let mut long = vec![Span::raw(" ")];
    for (j, n) in names.iter().enumerate() {
        long.push(Span::raw(format!("{n} {}  ", styles[j.min(1)])));
    }
    let mut short = long.clone();
    // With a steady curve drawn, how it and its unstable stretches look.
    let (steady_long, steady_short, unstable_long, unstable_short, style) = if theme.color {
        (
            "grey: steady (HB) ",
            "grey: HB ",
            "red: unstable ",
            "red: unst. ",
            Some((theme.fg(STEADY), theme.fg(UNSTABLE))),
        )
    } else {
        (
            "+: steady (HB) ",
            "+: HB ",
            "x: unstable ",
            "x: unst. ",
            None,
        )
    };
    let span = |text: &'static str, i: usize| match style {
        Some((s, u)) => Span::styled(text, if i == 0 { s } else { u }),
        None => Span::raw(text),
    };
    if let Some(unstable) = steady {
        long.push(span(steady_long, 0));
        short.push(span(steady_short, 0));
        if unstable {
            long.push(span(unstable_long, 1));
            short.push(span(unstable_short, 1));
        }
        for &kind in bifurcations {
            let letter = bifurcation_letter(kind);
            // Long: its name; short: the CSV's word.
            let (name, brief) = (kind.name(), kind.word());
            let bold = theme.fg(BIFURCATION).add_modifier(Modifier::BOLD);
            long.push(Span::styled(letter.to_string(), bold));
            long.push(Span::raw(format!(": {name} ")));
            short.push(Span::styled(letter.to_string(), bold));
            short.push(Span::raw(format!(" {brief} ")));
        }
    }
    let mut lines = Vec::new();
    if let Some(accel) = lag.filter(|_| steady.is_some()) {
        let with = |mut spans: Vec<Span<'static>>, text: String| {
            spans.push(span_owned(text, style.map(|s| s.0)));
            Line::from(spans)
        };
        let dot = if theme.unicode { "·" } else { "-" };
        lines.push(with(
            long.clone(),
            format!("{dot} the sweep at {accel} rad/s² lags the steady state "),
        ));
        lines.push(with(long.clone(), format!("{dot} the sweep lags it ")));
        lines.push(with(short.clone(), format!("{dot} sweep lags ")));
    }
    // The backbone is named where the key has room beside the rest (not beside the lag).
    if backbone && steady.is_some() {
        let (long_text, short_text) = if theme.color {
            ("green: backbone ", "green: NNM ")
        } else {
            ("o: backbone ", "o: NNM ")
        };
        let green = theme.fg(BACKBONE);
        let with = |mut spans: Vec<Span<'static>>, text: &'static str| {
            spans.push(Span::styled(text, green));
            Line::from(spans)
        };
        lines.push(with(long.clone(), long_text));
        lines.push(with(short.clone(), short_text));
    }
    lines.extend([Line::from(long), Line::from(short)]);
    lines.into_iter().find(|l| l.width() <= width)
}

/// A span of `text`, styled where colour is used.
fn span_owned(text: String, style: Option<ratatui::style::Style>) -> Span<'static> {
    match style {
        Some(s) => Span::styled(text, s),
        None => Span::raw(text),
    }
}

/// Whether a sweep whose peak is `sweep_peak` lags the steady curve whose peak is
/// `steady_peak` at `steady_f_hz`: it has points on both sides of that frequency (it passed
/// the resonance) and stayed below 80 % of the steady peak (swept through faster than the
/// response builds up).
pub fn sweep_lags(
    sweep: &[(f64, f64)],
    sweep_peak: f64,
    steady_f_hz: f64,
    steady_peak: f64,
) -> bool {
    let passed = sweep.iter().any(|p| p.0 < steady_f_hz) && sweep.iter().any(|p| p.0 > steady_f_hz);
    passed && sweep_peak < 0.8 * steady_peak
}

/// The letter that marks a bifurcation on the chart.
pub fn bifurcation_letter(kind: Bifurcation) -> char {
    match kind {
        Bifurcation::Fold => 'F',
        Bifurcation::NeimarkSacker => 'N',
        Bifurcation::PeriodDoubling => 'P',
        Bifurcation::BranchPoint => 'B',
        Bifurcation::StabilityChange => '?',
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_key_says_when_the_sweep_lags_and_drops_it_before_the_styles() {
        let theme = Theme::new(&crate::tui::display::DisplayOptions::default());
        let key = |lag, width| {
            style_key(&["a1"], Some(false), false, &[], lag, &theme, width).map(|l| l.to_string())
        };
        let long = key(Some(2.0), 200).unwrap();
        let middle = key(Some(2.0), 50).unwrap();
        assert!(
            middle.contains("steady (HB) · the sweep lags it"),
            "{middle}"
        );
        assert!(
            long.contains("the sweep at 2 rad/s² lags the steady state"),
            "{long}"
        );
        let narrow = key(Some(2.0), 34).unwrap();
        assert!(
            narrow.contains("sweep lags") && narrow.contains("HB"),
            "{narrow}"
        );
        assert!(!key(None, 200).unwrap().contains("lags"));
        // No steady curve drawn: nothing to lag.
        let bare = style_key(&["a1"], None, false, &[], Some(2.0), &theme, 200)
            .unwrap()
            .to_string();
        assert!(!bare.contains("lags"), "{bare}");
    }

    #[test]
    fn a_sweep_lags_only_once_past_the_steady_peak_and_well_below_it() {
        let sweep: Vec<(f64, f64)> = (0..11).map(|i| (110.0 + 0.5 * i as f64, 1.0)).collect();
        assert!(sweep_lags(&sweep, 3.0, 112.5, 4.0));
        assert!(!sweep_lags(&sweep, 3.5, 112.5, 4.0), "above 80 %");
        assert!(
            !sweep_lags(&sweep[..4], 3.0, 112.5, 4.0),
            "not yet past the peak"
        );
    }

    #[test]
    fn dashes_leave_gaps() {
        let s: Vec<(f64, f64)> = (0..32).map(|i| (i as f64 / 8.0, 1.0)).collect();
        let d = dashed(&s, 0.0, 0.5);
        assert_eq!(d.len(), 8);
        assert!(d.iter().all(|p| p.len() == 3), "{d:?}");
    }
}
