//! Display options fixed at start-up (environment, command line): colour, locale, chart marker.

/// Chart marker (`--marker`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MarkerChoice {
    /// 2×4 dots per cell (needs a font with braille).
    Braille,
    /// Upper/lower half blocks.
    Halfblock,
    /// One dot per cell.
    Dot,
    /// One full block per cell.
    Block,
}

/// Display options fixed at start-up (environment, command line), so that drawing stays a
/// pure function of [`App`](super::app::App).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DisplayOptions {
    /// False when NO_COLOR is set: no colours at all.
    pub color: bool,
    /// False when the locale is not UTF-8: ASCII borders and markers.
    pub unicode: bool,
    /// Chart marker.
    pub marker: MarkerChoice,
}

impl Default for DisplayOptions {
    fn default() -> Self {
        Self {
            color: true,
            unicode: true,
            marker: MarkerChoice::Braille,
        }
    }
}

impl DisplayOptions {
    /// Reads NO_COLOR and LC_ALL / LC_CTYPE / LANG (first non-empty wins).
    pub fn from_env(marker: MarkerChoice) -> Self {
        let var = |k: &str| std::env::var(k).ok().filter(|v| !v.is_empty());
        let locale = var("LC_ALL")
            .or_else(|| var("LC_CTYPE"))
            .or_else(|| var("LANG"))
            .unwrap_or_default()
            .to_ascii_lowercase();
        Self {
            color: var("NO_COLOR").is_none(),
            unicode: locale.contains("utf-8") || locale.contains("utf8"),
            marker,
        }
    }
}
