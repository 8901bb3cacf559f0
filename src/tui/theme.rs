//! The explorer's styles: colours that honour NO_COLOR, borders and glyphs that honour the
//! locale, the chart markers, and the response palette.

use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::{Marker, border};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders};

use super::display::{DisplayOptions, MarkerChoice};

const ASCII_BORDER: border::Set = border::Set {
    top_left: "+",
    top_right: "+",
    bottom_left: "+",
    bottom_right: "+",
    vertical_left: "|",
    vertical_right: "|",
    horizontal_top: "-",
    horizontal_bottom: "-",
};

/// Colours of a1, a2, a3 of the current curve.
pub const RESPONSE: [Color; 3] = [Color::LightCyan, Color::LightYellow, Color::LightMagenta];
/// Colour of the stable stretches of a steady-state (HB) curve.
pub const STEADY: Color = Color::Gray;
/// Colour of its unstable stretches.
pub const UNSTABLE: Color = Color::LightRed;
/// Colour of the backbone of the current parameters' nonlinear mode.
pub const BACKBONE: Color = Color::LightGreen;
/// Colour of the letters that mark its bifurcations.
pub const BIFURCATION: Color = Color::White;
/// Colours of kept curves (the non-bright ANSI colours: dimmer, and theme-following).
pub const KEPT: [Color; 6] = [
    Color::Green,
    Color::Magenta,
    Color::Red,
    Color::Blue,
    Color::Yellow,
    Color::Cyan,
];

/// Styles honouring NO_COLOR (then modifiers only) and the locale.
pub struct Theme {
    /// Colours allowed (NO_COLOR unset).
    pub color: bool,
    /// UTF-8 locale: box drawing, braille, symbols.
    pub unicode: bool,
}

impl Theme {
    /// The theme of these display options.
    pub fn new(display: &DisplayOptions) -> Self {
        Self {
            color: display.color,
            unicode: display.unicode,
        }
    }

    /// Foreground `c`, or the default style without colour.
    pub fn fg(&self, c: Color) -> Style {
        if self.color {
            Style::new().fg(c)
        } else {
            Style::new()
        }
    }
    /// Borders, axes, separators, help text.
    pub fn dim(&self) -> Style {
        self.fg(Color::DarkGray)
    }
    /// Key names in the footer and the help.
    pub fn key(&self) -> Style {
        self.fg(Color::LightCyan).add_modifier(Modifier::BOLD)
    }
    /// Errors: a refused value, a failed run.
    pub fn error(&self) -> Style {
        self.fg(Color::LightRed).add_modifier(Modifier::BOLD)
    }
    /// The highlighted row (reversed, so it shows without colour too).
    pub fn selected(&self) -> Style {
        Style::new().add_modifier(Modifier::REVERSED)
    }
    /// A bordered block titled `title`, with ASCII borders outside UTF-8 locales.
    pub fn block<'a>(&self, title: impl Into<Line<'a>>) -> Block<'a> {
        let b = Block::new()
            .borders(Borders::ALL)
            .title(title)
            .border_style(self.dim());
        if self.unicode {
            b
        } else {
            b.border_set(ASCII_BORDER)
        }
    }
    /// Separator between status pieces.
    pub fn sep(&self) -> &'static str {
        if self.unicode { " │ " } else { " | " }
    }
    /// The line drawn as a legend swatch.
    pub fn line_glyph(&self) -> &'static str {
        // Not "-": "-1" would read as a negative number.
        if self.unicode { "━" } else { "=" }
    }
    /// The chart marker for `choice`; a kept curve gets `o` instead of `*` in ASCII (where the
    /// grid is dotted).
    pub fn marker(&self, choice: MarkerChoice, kept: bool) -> Marker {
        if !self.unicode {
            return Marker::Custom(if kept { 'o' } else { '*' });
        }
        match choice {
            MarkerChoice::Braille => Marker::Braille,
            MarkerChoice::Halfblock => Marker::HalfBlock,
            MarkerChoice::Dot => Marker::Dot,
            MarkerChoice::Block => Marker::Block,
        }
    }
    /// The marker of the live point at the end of the current curve.
    pub fn point_marker(&self) -> Marker {
        Marker::Custom(if self.unicode { '◆' } else { 'O' })
    }
}

/// The names in the response colours (a1, a2, a3 or y1, y2, y3), each followed by a space.
pub fn coloured_names(names: &[&str], theme: &Theme) -> Vec<Span<'static>> {
    names
        .iter()
        .enumerate()
        .map(|(i, n)| Span::styled(format!("{n} "), theme.fg(RESPONSE[i])))
        .collect()
}
