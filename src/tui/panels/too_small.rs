//! What is shown instead of the layout when the terminal is too small for it.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget};

/// The size of the terminal and the size needed, centred.
pub struct TooSmall {
    /// Smallest width the layout supports.
    pub min_width: u16,
    /// Smallest height the layout supports.
    pub min_height: u16,
}

impl Widget for TooSmall {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let Self {
            min_width,
            min_height,
        } = self;
        let text = vec![
            Line::from(format!(
                "Terminal too small: {}x{}",
                area.width, area.height
            )),
            Line::from(format!(
                "blade-couple needs at least {min_width}x{min_height}"
            )),
            Line::from("(q quits)"),
        ];
        let h = (text.len() as u16).min(area.height);
        let [_, mid, _] = Layout::vertical([
            Constraint::Fill(1),
            Constraint::Length(h),
            Constraint::Fill(1),
        ])
        .areas(area);
        Paragraph::new(text).centered().render(mid, buf);
    }
}
