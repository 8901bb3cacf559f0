//! The panels of the explorer's screen, each a ratatui [`Widget`](ratatui::widgets::Widget)
//! that borrows the [`App`](super::app::App) (or what it shows) and the
//! [`Theme`](super::theme::Theme) and only reads them. [`draw`](super::draw::draw) lays them
//! out.

mod damper;
mod footer;
mod help;
mod history;
mod legend;
mod mistuning;
mod params;
mod plot;
mod presets;
mod quit;
mod readout;
mod response;
mod status;
mod text;
mod too_small;
mod wheel;
mod zzenf;

pub use damper::DamperPanel;
pub use footer::Footer;
pub use help::HelpOverlay;
pub use history::HistoryChart;
pub use mistuning::MistuningPanel;
pub use params::ParamPanel;
pub use presets::PresetPicker;
pub use quit::QuitQuestion;
pub use response::ResponseChart;
pub use status::StatusBar;
pub use too_small::TooSmall;
pub use wheel::WheelPanel;
pub use zzenf::ZzenfPanel;
