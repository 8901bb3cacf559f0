//! docs/REPRODUCTION.md: the generated report.

use std::path::Path;

use super::{FigureResult, SteadyPlan};

/// How the report's run was made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunInfo {
    /// Wall time of the run [s].
    pub wall_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Whether it was the quick test run.
    pub quick: bool,
}

/// The path of `dir` as seen from the directory of `doc` (for image links), with `/`.
pub fn relative_dir(doc: &Path, dir: &Path) -> String {
    let base = doc.parent().unwrap_or(Path::new(""));
    match dir.strip_prefix(base) {
        Ok(rel) => rel.to_string_lossy().replace('\\', "/"),
        Err(_) => dir.to_string_lossy().replace('\\', "/"),
    }
}

/// The report text.
pub fn reproduction_md(figs: &[FigureResult], plan: &SteadyPlan, image_dir: &str, info: &RunInfo) -> String {
    let _ = (figs, plan, image_dir, info);
    String::new()
}
