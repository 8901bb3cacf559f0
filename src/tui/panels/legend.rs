//! How the responses of one curve are told apart without relying on colour: the first drawn
//! solid, the second dashed, and the key naming them in the chart's bottom border.

use ratatui::text::{Line, Span};

use crate::tui::theme::{STEADY, Theme, UNSTABLE};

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
/// `steady` is `None` when no steady curve is drawn, else whether any of it is unstable.
pub fn style_key(
    names: &[&str],
    steady: Option<bool>,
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
    }
    [Line::from(long), Line::from(short)]
        .into_iter()
        .find(|l| l.width() <= width)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_leave_gaps() {
        let s: Vec<(f64, f64)> = (0..32).map(|i| (i as f64 / 8.0, 1.0)).collect();
        let d = dashed(&s, 0.0, 0.5);
        assert_eq!(d.len(), 8);
        assert!(d.iter().all(|p| p.len() == 3), "{d:?}");
    }
}
