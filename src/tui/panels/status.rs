//! The status bar: model, law, delay, friction, frequency, progress, speed, run state, the
//! steady-state (HB) peaks.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget};

use crate::model::Direction;
use crate::model::friction::Law;
use crate::model::params::Params;
use crate::model::topology;
use crate::tui::app::{App, RunState};
use crate::tui::panels::text::whole_items;
use crate::tui::ring::{Wave, nodal_diameter};
use crate::tui::stepping::format_number;
use crate::tui::theme::Theme;

/// Status pieces packed greedily into as many lines as the width needs (at most three).
pub struct StatusBar<'a> {
    app: &'a App,
    theme: &'a Theme,
}

impl<'a> StatusBar<'a> {
    /// The status of `app`.
    pub fn new(app: &'a App, theme: &'a Theme) -> Self {
        Self { app, theme }
    }

    /// Lines the status takes at `width`: a function of the width alone, so that a changed
    /// parameter or a new note never makes the layout below it jump (what does not fit is
    /// left off the end).
    pub fn height(width: u16) -> u16 {
        match width {
            200.. => 1,
            80.. => 2,
            _ => 3,
        }
    }

    fn lines(&self, width: u16) -> Vec<Line<'static>> {
        let (app, theme) = (self.app, self.theme);
        let u = theme.unicode;
        let p = &app.params;
        let dir = match (p.direction, u) {
            (Direction::Up, true) => "↑",
            (Direction::Down, true) => "↓",
            (Direction::Up, false) => "up",
            (Direction::Down, false) => "down",
        };
        let requested = app.speed();
        // The achieved speed while running; the requested one until it is measured.
        let speed = match (app.achieved_speed, requested, &app.run_state) {
            (Some(a), None, RunState::Running) => format!("max {} real time", speed_text(a, u)),
            (Some(a), Some(r), RunState::Running) if a < 0.8 * r => {
                format!("{} real time (set {})", speed_text(a, u), speed_text(r, u))
            }
            (_, Some(r), _) => format!("{} real time", speed_text(r, u)),
            (_, None, _) => "max speed".to_string(),
        };
        let (state, state_style) = match &app.run_state {
            RunState::Running => ("running".to_string(), theme.fg(Color::LightGreen)),
            RunState::Paused => (
                "PAUSED".to_string(),
                theme.fg(Color::Yellow).add_modifier(Modifier::BOLD),
            ),
            RunState::Finished => ("finished".to_string(), theme.fg(Color::LightBlue)),
            RunState::Error(e) => (format!("ERROR: {e}"), theme.error()),
        };
        let ratio = format_number(p.blade_ratio());
        let phi = app.phase_deg();
        let phi_red = phi.rem_euclid(360.0);
        let phi_text = if (phi - phi_red).abs() > 1e-9 {
            format!(
                "{phi:.0}{0} = {phi_red:.0}{0}",
                if u { "°" } else { " deg" }
            )
        } else {
            format!("{phi:.0}{}", if u { "°" } else { " deg" })
        };
        let delay = format!(
            "ls/lr {ratio} {} {phi_text} {} {:.2} ms",
            if u { "φ" } else { "phi" },
            if u { "Δt" } else { "delay" },
            app.delay_s() * 1e3
        );
        // Two friction forces where a friction element sits between the blades.
        let two_contacts = topology::applies(p, "ft1");
        let ft = if p.law == Law::Contact2d {
            contact2d_piece(app, u)
        } else if two_contacts {
            format!(
                "Ft {}/{} N",
                format_number(p.ft_n[0]),
                format_number(p.ft_n[1])
            )
        } else {
            format!("Ft {} N", format_number(p.ft_n[0]))
        };
        let bold = Style::new().add_modifier(Modifier::BOLD);
        let run = if app.screen.is_mistuning() {
            study_pieces(app, theme)
        } else if app.screen.is_damper() {
            let d = &app.damper;
            let (state, style) = if d.error.is_some() {
                ("refused", theme.error())
            } else if d.done() == d.values.len() {
                ("curve done", theme.fg(Color::LightBlue))
            } else {
                ("solving", theme.fg(Color::LightGreen))
            };
            vec![
                (
                    format!("damper curve {}/{}", d.done(), d.values.len()),
                    Style::new().add_modifier(Modifier::BOLD),
                ),
                (state.to_string(), style),
                ("sweep waits (D)".to_string(), theme.dim()),
            ]
        } else {
            vec![
                (format!("f {:.3} Hz {dir}", app.frequency_hz), bold),
                (format!("{:.0}%", 100.0 * app.progress), Style::new()),
                (state, state_style),
                (speed, Style::new()),
            ]
        };
        let mut pieces: Vec<(String, Style)> = if p.model.is_row() {
            // The wheel's own pieces, the run, then the ring's other parameters: so that at
            // 80 columns the frequency and the run state stay on the two lines.
            let (wave, extras) = ring_pieces(app, u);
            let mut v = vec![
                (ring_name(p), bold),
                (p.law.name().to_string(), Style::new()),
            ];
            v.extend(wave.into_iter().map(|t| (t, Style::new())));
            v.push((ft, Style::new()));
            v.extend(run);
            v.extend(extras.into_iter().map(|t| (t, Style::new())));
            v
        } else {
            let mut v = vec![
                (topology::caption(p).to_string(), bold),
                (p.law.name().to_string(), Style::new()),
                (delay, Style::new()),
                (ft, Style::new()),
            ];
            // The 2-D law's piece is long: after the run's, so that the frequency and the run
            // state keep their place on the two lines.
            let law = law_piece(p, u).map(|t| (t, Style::new()));
            if p.law == Law::Contact2d {
                v.extend(run);
                v.extend(law);
            } else {
                v.extend(law);
                v.extend(run);
            }
            v
        };
        if let Some(f) = &app.family {
            pieces.push((
                format!("{} run {}/{}", f.name, f.index + 1, f.count),
                theme.fg(Color::LightBlue),
            ));
        }
        if app.demo {
            pieces.push((
                "DEMO: any key takes over".into(),
                theme.fg(Color::LightGreen).add_modifier(Modifier::BOLD),
            ));
        }
        if app.show_steady && app.screen.has_response_chart() {
            pieces.extend(steady_pieces(app, theme));
        }
        // The separators stay what they are; what does not fit wraps onto the next line.
        let sep = theme.sep();
        let mut lines = Vec::new();
        let mut spans: Vec<Span<'static>> = Vec::new();
        let mut used = 0usize;
        let last = pieces.len().saturating_sub(1);
        let height = Self::height(width) as usize;
        for (i, (mut text, style)) in pieces.into_iter().enumerate() {
            let mut w = text.chars().count();
            let room = (width as usize).saturating_sub(used + sep.chars().count());
            // The last piece (a note on the steady state, say) is cut to what is left of the
            // last line rather than left off.
            if i == last && lines.len() + 1 == height && used > 0 && w > room && room >= 16 {
                text = cut_at_word(&text, room, if u { "…" } else { "~" });
                w = text.chars().count();
            }
            if used > 0 && used + sep.chars().count() + w > width as usize {
                lines.push(Line::from(std::mem::take(&mut spans)));
                used = 0;
            }
            if used > 0 {
                spans.push(Span::styled(sep, theme.dim()));
                used += sep.chars().count();
            }
            spans.push(Span::styled(text, style));
            used += w;
        }
        lines.push(Line::from(spans));
        lines.truncate(Self::height(width) as usize);
        lines
    }
}

/// `text` in at most `room` characters, cut after a whole word and marked with `ellipsis`
/// (never inside a word: "(run --mode hb judges it…", not "(run --mode hb jud…").
fn cut_at_word(text: &str, room: usize, ellipsis: &str) -> String {
    if text.chars().count() <= room {
        return text.to_string();
    }
    let room = room.saturating_sub(ellipsis.chars().count());
    let kept = whole_items(text, " ", room, "").unwrap_or_default();
    format!("{}{ellipsis}", kept.trim_end_matches([',', ';', ':', '(']))
}

impl Widget for StatusBar<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        Paragraph::new(self.lines(area.width)).render(area, buf);
    }
}

/// The mistuning study in place of the sweep (which waits while the view is open): how far
/// it is and whether it runs.
fn study_pieces(app: &App, theme: &Theme) -> Vec<(String, Style)> {
    let st = &app.mistuning;
    let (state, style) = if st.error.is_some() || matches!(st.tuned, Some(Err(_))) {
        ("study failed", theme.error())
    } else if st.is_complete() {
        ("study done", theme.fg(Color::LightBlue))
    } else if app.run_state == RunState::Paused {
        (
            "PAUSED",
            theme.fg(Color::Yellow).add_modifier(Modifier::BOLD),
        )
    } else {
        ("solving", theme.fg(Color::LightGreen))
    };
    vec![
        (
            format!("mistuning study {}/{}", st.delivered(), st.samples),
            Style::new().add_modifier(Modifier::BOLD),
        ),
        (state.to_string(), style),
        ("sweep waits (M)".to_string(), theme.dim()),
    ]
}

/// Where the steady-state (HB) curve is (its peaks are in the read-out table under the
/// response chart): "steady (HB) ..." while it is computed, and the note on it if any.
fn steady_pieces(app: &App, theme: &Theme) -> Vec<(String, Style)> {
    let c = &app.current;
    let mut out = Vec::new();
    if !c.steady_finished && app.steady_note.is_none() {
        out.push(("steady (HB) ...".into(), theme.dim()));
    }
    if let Some(n) = &app.steady_note {
        out.push((n.clone(), theme.fg(Color::Yellow)));
    }
    out
}

/// "ring N 24 shroud": the wheel's size and coupling.
fn ring_name(p: &Params) -> String {
    format!(
        "{} N {} {}",
        p.model.name(),
        p.ring_blades(),
        p.coupling.name()
    )
}

/// What a ring's status adds after its law: the engine order and the nodal diameter it
/// excites (forward, backward or standing), the inter-blade phase σ and the delay Δt between
/// neighbours; and, to go after the run, the contact stiffness (jenkins) or vr, the disk
/// spring and the mistuning when there are any.
fn ring_pieces(app: &App, u: bool) -> (Vec<String>, Vec<String>) {
    let p = &app.params;
    let (n, eo) = (p.ring_blades(), p.engine_order());
    let (nd, wave) = nodal_diameter(eo, n);
    let how = match wave {
        Wave::Forward => "forward",
        Wave::Backward => "backward",
        Wave::Standing if nd == 0 => "standing (in phase)",
        Wave::Standing => "standing (anti-phase)",
    };
    let deg = if u { "°" } else { " deg" };
    // To a tenth of a degree (360/7 = 51.4°).
    let sigma = (3600.0 * eo as f64 / n as f64).round() / 10.0;
    let folded = sigma.rem_euclid(360.0);
    let name = if u { "σ" } else { "sigma" };
    let sigma_text = if (sigma - folded).abs() > 1e-9 {
        format!(
            "{name} {}{deg} = {}{deg}",
            format_number(sigma),
            format_number(folded)
        )
    } else {
        format!("{name} {}{deg}", format_number(sigma))
    };
    // Nodal diameters are a wheel's: an open chain's forcing has the phases, not the wave.
    let order = if topology::is_wheel(p) {
        format!("eo {eo}: {nd} ND {how}")
    } else {
        format!("eo {eo}")
    };
    let wave = vec![
        order,
        format!(
            "{sigma_text} {} {:.2} ms",
            if u { "Δt" } else { "delay" },
            app.delay_s() * 1e3
        ),
    ];
    let mut out: Vec<String> = law_piece(p, u).into_iter().collect();
    if p.kc_n_m > 0.0 {
        out.push(format!("kc {} N/m", format_number(p.kc_n_m)));
    }
    if p.deltas.is_some() {
        out.push("mistuned (deltas)".into());
    } else if p.mistuning > 0.0 {
        out.push(format!(
            "mistuned {}% seed {}",
            format_number(100.0 * p.mistuning),
            p.seed
        ));
    }
    (wave, out)
}

fn speed_text(x: f64, u: bool) -> String {
    let times = if u { "×" } else { "x" };
    let v = if x >= 10.0 {
        format!("{x:.0}")
    } else if x >= 0.095 {
        format!("{x:.1}")
    } else {
        format!("{x:.2}")
    };
    format!("{v}{times}")
}

/// The 2-D contact's preload and what the last period's contacts did: the normal load's range
/// and the largest share of the period open (over the contacts), "n0 1 N: N 0.00–2.94 N open
/// 35%" (μ and α are the law's piece, after the run's).
fn contact2d_piece(app: &App, u: bool) -> String {
    let p = &app.params;
    let mut text = format!("n0 {} N", format_number(p.preload_n()));
    if let Some(last) = app.current.points.last().filter(|q| !q.contacts.is_empty()) {
        let low = last
            .contacts
            .iter()
            .map(|c| c.normal_min_n)
            .fold(f64::INFINITY, f64::min);
        let high = last
            .contacts
            .iter()
            .map(|c| c.normal_max_n)
            .fold(0.0, f64::max);
        let open = last.contacts.iter().map(|c| c.open).fold(0.0, f64::max);
        text.push_str(&format!(
            ": N {:.2}{}{:.2} N open {:.0}%",
            low,
            if u { "–" } else { "-" },
            high,
            100.0 * open
        ));
    }
    text
}

/// The law's own parameters, where it has them: the contact stiffness kt (jenkins), μ, α, kt
/// and kn (contact2d) or the velocity scale vr (modified, atan, tanh).
fn law_piece(p: &Params, u: bool) -> Option<String> {
    if topology::applies(p, "kn") {
        let (mu, alpha, deg) = if u {
            ("μ", "α", "°")
        } else {
            ("mu", "alpha", " deg")
        };
        Some(format!(
            "{mu} {} {alpha} {}{deg} kt {} kn {} N/m",
            format_number(p.mu),
            format_number(p.alpha_deg),
            format_number(p.kt_n_m),
            format_number(p.kn_n_m)
        ))
    } else if topology::applies(p, "kt") {
        Some(format!("kt {} N/m", format_number(p.kt_n_m)))
    } else if topology::applies(p, "vr") {
        Some(format!("vr {} m/s", format_number(p.vr_m_s)))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_note_is_cut_after_a_whole_word() {
        let note = "steady (HB): no verdict on this wheel (run --mode hb judges it)";
        let cut = cut_at_word(note, 50, "…");
        assert_eq!(cut, "steady (HB): no verdict on this wheel (run --mode…");
        assert!(cut.chars().count() <= 50);
        assert_eq!(cut_at_word("short", 50, "…"), "short");
        assert_eq!(cut_at_word("one, two three", 9, "~"), "one, two~");
        assert_eq!(cut_at_word("one, two three", 8, "~"), "one~");
    }
}
