//! The paper's claims as data: each preset that reproduces a figure lists, beside its runs,
//! what the paper says they show (`[[claim]]` in its TOML) and the check that judges it. The
//! report ([`super::doc`]) judges every claim on the figure's numbers; this module holds the
//! checks, which know nothing of any one figure.
//!
//! ```toml
//! [[claim]]
//! says = "fig13: a1 = a2, and a larger Ft (0.2 … 0.6 N) strongly lowers the peaks"
//! check = { kind = "trend", of = "blade_peak", trend = "falls", min_spread_pct = 20 }
//! ```

use std::fmt::Write as _;

use serde::Deserialize;

use super::{CurveResult, FigureResult, pct};

/// A claim of the paper about a preset's runs.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// The claim, close to the paper's words.
    pub says: String,
    /// The report's heading for it when it is not the preset's name (a claim about several
    /// figures, "fig06-08").
    #[serde(default)]
    pub group: Option<String>,
    /// How it is judged.
    pub check: Check,
}

/// What a trend is measured on, one value per member.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// The steady (harmonic-balance) peak of the larger blade, max(a1, a2) [mm].
    BladePeak,
    /// The friction element's a3, averaged over the sweep [mm].
    MeanElement,
}

/// Which way a trend goes from one member to the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Trend {
    /// Every value above the one before.
    Rises,
    /// Every value below the one before.
    Falls,
}

/// How a claim is judged.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Check {
    /// Two members, swept up and down: their a1 sweep peaks at most `max_shift_hz` apart, and
    /// the up-sweep's peak within `max_lag_pct` of its steady peak.
    SweepDirection {
        /// Largest shift of the peak between the directions [Hz].
        max_shift_hz: f64,
        /// Largest gap between the sweep's peak and the steady one [%].
        max_lag_pct: f64,
    },
    /// A measure rises or falls from member to member (by more than [`TREND`] each time).
    Trend {
        /// What is measured.
        of: Measure,
        /// Which way.
        trend: Trend,
        /// The least spread (max − min)/max over the members [%].
        #[serde(default)]
        min_spread_pct: Option<f64>,
        /// The range the change from the first member to the last must fall in [%].
        #[serde(default)]
        change_pct: Option<[f64; 2]>,
    },
    /// The first member (the blades in phase) has no relative motion at its contact.
    NoRelativeMotion,
    /// The blade peaks of every member but the first fall from one preset to the next of
    /// `presets` (the same family at a growing friction force).
    FallsAcross {
        /// The presets, in the order the peaks should fall.
        presets: Vec<String>,
    },
    /// a1(f) and a2(f) coincide within `tolerance` of the largest peak over every sweep.
    BladesEqual {
        /// Largest |a1 − a2| as a fraction of the peak.
        tolerance: f64,
    },
    /// Every member's blade peak is below the same member's of `preset`.
    Below {
        /// The preset compared with.
        preset: String,
    },
    /// a1 hardly changes across the members (spread below `spread_pct`) and a1, a2 peaks
    /// differ by less than `pair_pct`.
    BladesAlike {
        /// Largest spread of the a1 peaks [%].
        spread_pct: f64,
        /// Largest difference of a member's a1 and a2 peaks [%].
        pair_pct: f64,
    },
    /// Some member's friction element moves irregularly: the jaggedness of a3 above `above`.
    Jagged {
        /// The jaggedness that counts as irregular (1 = smooth).
        above: f64,
    },
    /// Only the first member's element moves irregularly: its a3 jaggedness above `above` and
    /// more than `ratio` times every other member's.
    JaggedFirst {
        /// The jaggedness that counts as irregular.
        above: f64,
        /// How much more jagged than the rest.
        ratio: f64,
    },
}

/// A claim of the paper and what our numbers say.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The claim, close to the paper's words.
    pub claim: String,
    /// Whether the numbers confirm it (`None`: the figure was not run).
    pub confirmed: Option<bool>,
    /// The numbers behind the verdict.
    pub evidence: String,
}

/// Smallest relative change that counts as a rise or fall: well above the steady state's
/// settling tolerance, so that two equal peaks (a locked contact, say) are not read as a trend.
pub const TREND: f64 = 1e-3;

impl Claim {
    /// The claim judged on `fig`, whose name ends in `suffix` (the presets it names are looked
    /// up in `figs` with the same suffix); not run where a figure it needs is missing.
    pub fn judge(
        &self,
        fig: Option<&FigureResult>,
        figs: &[FigureResult],
        suffix: &str,
    ) -> Verdict {
        let find = |n: &str| {
            figs.iter()
                .find(|f| f.preset.name == format!("{n}{suffix}"))
        };
        let judged = fig.and_then(|f| match &self.check {
            Check::SweepDirection {
                max_shift_hz,
                max_lag_pct,
            } => sweep_direction(f, *max_shift_hz, *max_lag_pct),
            Check::Trend {
                of,
                trend,
                min_spread_pct,
                change_pct,
            } => Some(trend_of(f, *of, *trend, *min_spread_pct, *change_pct)),
            Check::NoRelativeMotion => Some(no_relative_motion(f)),
            Check::FallsAcross { presets } => {
                let fs: Option<Vec<&FigureResult>> = presets.iter().map(|n| find(n)).collect();
                fs.map(|fs| falls_across(&fs))
            }
            Check::BladesEqual { tolerance } => Some(blades_equal(f, *tolerance)),
            Check::Below { preset } => find(preset).map(|g| below(f, g)),
            Check::BladesAlike {
                spread_pct,
                pair_pct,
            } => Some(blades_alike(f, *spread_pct, *pair_pct)),
            Check::Jagged { above } => Some(jagged(f, *above)),
            Check::JaggedFirst { above, ratio } => Some(jagged_first(f, *above, *ratio)),
        });
        let (confirmed, evidence) = match judged {
            Some((ok, evidence)) => (Some(ok), evidence),
            None => (None, "figure not run".into()),
        };
        Verdict {
            claim: self.says.clone(),
            confirmed,
            evidence,
        }
    }
}

/// Steady peak of response k [mm].
fn st(c: &CurveResult, k: usize) -> f64 {
    c.steady.peaks[k].a_m * 1e3
}
/// Sweep peak of response k [mm].
fn sw(c: &CurveResult, k: usize) -> f64 {
    c.sweep_peaks[k].a_m * 1e3
}
fn mean_a3(c: &CurveResult) -> f64 {
    c.sweep.iter().map(|p| p.amp_m[2]).sum::<f64>() / c.sweep.len().max(1) as f64 * 1e3
}
fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}
/// "unstable/points" of each curve's harmonic-balance steady state.
fn unstable(f: &FigureResult) -> String {
    f.curves
        .iter()
        .map(|c| format!("{}/{}", c.steady.unstable, c.steady.points.len()))
        .collect::<Vec<_>>()
        .join(", ")
}
/// Every value below the one before by more than [`TREND`].
fn decreasing(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] < w[0] * (1.0 - TREND))
}
/// Every value above the one before by more than [`TREND`].
fn increasing(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] > w[0] * (1.0 + TREND))
}
fn spread(v: &[f64]) -> f64 {
    let max = v.iter().copied().fold(f64::MIN, f64::max);
    let min = v.iter().copied().fold(f64::MAX, f64::min);
    if max > 0.0 {
        100.0 * (max - min) / max
    } else {
        0.0
    }
}
fn blade_peaks(f: &FigureResult, steady: bool) -> Vec<f64> {
    f.curves
        .iter()
        .map(|c| {
            let g = |k| if steady { st(c, k) } else { sw(c, k) };
            g(0).max(g(1))
        })
        .collect()
}
/// The members' values in words: "vr = 0 … 6" (the varied key from the first to the last).
fn members(f: &FigureResult) -> String {
    let key = f.preset.vary_key.as_deref().unwrap_or("value");
    match (f.curves.first(), f.curves.last()) {
        (Some(a), Some(b)) if f.curves.len() > 1 => format!("{key} = {} … {}", a.value, b.value),
        _ => key.to_string(),
    }
}

fn sweep_direction(
    f: &FigureResult,
    max_shift_hz: f64,
    max_lag_pct: f64,
) -> Option<(bool, String)> {
    let [u, d] = f.curves.as_slice() else {
        return None;
    };
    let shift = (u.sweep_peaks[0].f_hz - d.sweep_peaks[0].f_hz).abs();
    let lag = pct(sw(u, 0), st(u, 0));
    Some((
        shift <= max_shift_hz && lag.abs() <= max_lag_pct,
        format!(
            "a1 peak up {:.3} Hz, down {:.3} Hz: shift {shift:.3} Hz; sweep-up peak {:.3} mm \
             is {lag:+.1} % off the steady peak {:.3} mm",
            u.sweep_peaks[0].f_hz,
            d.sweep_peaks[0].f_hz,
            sw(u, 0),
            st(u, 0)
        ),
    ))
}

fn trend_of(
    f: &FigureResult,
    of: Measure,
    trend: Trend,
    min_spread_pct: Option<f64>,
    change_pct: Option<[f64; 2]>,
) -> (bool, String) {
    let goes = |v: &[f64]| match trend {
        Trend::Rises => increasing(v),
        Trend::Falls => decreasing(v),
    };
    let v: Vec<f64> = match of {
        Measure::BladePeak => blade_peaks(f, true),
        Measure::MeanElement => f.curves.iter().map(mean_a3).collect(),
    };
    let change = pct(*v.last().unwrap_or(&0.0), v.first().copied().unwrap_or(0.0));
    let mut ok = goes(&v);
    ok &= min_spread_pct.is_none_or(|m| spread(&v) > m);
    ok &= change_pct.is_none_or(|[lo, hi]| (lo..hi).contains(&change));
    let mut evidence = match of {
        Measure::BladePeak => format!(
            "steady max(a1, a2) peaks [mm] for {}: {}",
            members(f),
            list(&v)
        ),
        Measure::MeanElement => format!(
            "mean a3 over the sweep [mm] for {}: {}",
            members(f),
            list(&v)
        ),
    };
    let _ = write!(
        evidence,
        " (spread {:.1} %, first to last {change:+.1} %",
        spread(&v)
    );
    if let Some([lo, hi]) = change_pct {
        let _ = write!(evidence, "; asked: {lo} … {hi} %");
    }
    evidence.push(')');
    if of == Measure::BladePeak {
        let w = blade_peaks(f, false);
        let _ = write!(
            evidence,
            "; sweep peaks: {} (the same trend in the sweep: {})",
            list(&w),
            goes(&w)
        );
    }
    (ok, evidence)
}

fn no_relative_motion(f: &FigureResult) -> (bool, String) {
    let c0 = &f.curves[0];
    (
        st(c0, 2) < 1e-6 * st(c0, 0).max(1e-12) + 1e-9,
        format!(
            "relative amplitude |u1 - u2| at {} = {}: {:.2e} mm; steady a1 peak {:.4} mm (linear \
             theory F0/(b w) = {:.4} mm)",
            f.preset.vary_key.as_deref().unwrap_or("value"),
            c0.value,
            st(c0, 2),
            st(c0, 0),
            super::doc::linear_peak_mm(&c0.params)
        ),
    )
}

fn falls_across(fs: &[&FigureResult]) -> (bool, String) {
    let mut ok = true;
    let mut ev = String::new();
    let mut locks = String::new();
    let fts: Vec<f64> = fs.iter().map(|f| f.preset.base.ft_n[0]).collect();
    for i in 1..fs[0].curves.len() {
        let p: Vec<f64> = fs.iter().map(|f| blade_peaks(f, true)[i]).collect();
        ok &= decreasing(&p);
        let _ = write!(ev, "{}: {}; ", fs[0].curves[i].label, list(&p));
        // Identical blades stay stuck as long as Ft covers |F1 - F2|/2 = F0 |sin(pi ls/lr)|;
        // a locked pair moves as one body under (F1 + F2)/2 and friction dissipates nothing:
        // its steady peak is |cos(pi ls/lr)| F0/(b w).
        let params = &fs[0].curves[i].params;
        let r = params.blade_ratio();
        let lock_n = crate::model::samples::lock_threshold_n(params.f0_n, r);
        let locked: Vec<String> = fts
            .iter()
            .filter(|&&ft| ft >= lock_n)
            .map(|ft| format!("{ft}"))
            .collect();
        if !locked.is_empty() {
            let _ = write!(
                locks,
                "at ls/lr = {r} the contact locks for Ft >= F0 |sin(pi ls/lr)| = {lock_n:.3} N \
                 (here Ft = {} N), and a locked pair's steady peak is |cos(pi ls/lr)| F0/(b w) = \
                 {:.3} mm; ",
                locked.join(", "),
                super::doc::linear_peak_mm(params) * (std::f64::consts::PI * r).cos().abs()
            );
        }
    }
    let why = if locks.is_empty() {
        String::new()
    } else {
        format!(
            " Why it can fail: a stuck contact dissipates nothing, so a friction force large \
             enough to lock the contact removes the friction damping: {locks}"
        )
    };
    let fts: Vec<String> = fts.iter().map(|x| x.to_string()).collect();
    (
        ok,
        format!(
            "steady max(a1, a2) peaks [mm] at Ft = {}: {ev}{why}",
            fts.join(", ")
        ),
    )
}

fn blades_equal(f: &FigureResult, tolerance: f64) -> (bool, String) {
    let diff = f
        .curves
        .iter()
        .flat_map(|c| c.sweep.iter())
        .map(|p| (p.amp_m[0] - p.amp_m[1]).abs())
        .fold(0.0, f64::max)
        * 1e3;
    let top = f.curves.iter().map(|c| sw(c, 0)).fold(0.0, f64::max);
    (
        diff <= tolerance * top,
        format!(
            "largest |a1 - a2| over all sweep periods and curves: {diff:.2e} mm (peak {top:.3} mm)"
        ),
    )
}

fn below(f: &FigureResult, g: &FigureResult) -> (bool, String) {
    let (a, b) = (blade_peaks(g, true), blade_peaks(f, true));
    (
        a.iter().zip(&b).all(|(x, y)| y < x),
        format!(
            "steady peaks [mm] of {}: {}; of {}: {}",
            g.preset.name,
            list(&a),
            f.preset.name,
            list(&b)
        ),
    )
}

fn blades_alike(f: &FigureResult, spread_pct: f64, pair_pct: f64) -> (bool, String) {
    let a1: Vec<f64> = f.curves.iter().map(|c| st(c, 0)).collect();
    let d12 = f
        .curves
        .iter()
        .map(|c| pct(st(c, 0), st(c, 1)).abs())
        .fold(0.0, f64::max);
    (
        spread(&a1) < spread_pct && d12 < pair_pct,
        format!(
            "steady a1 peaks [mm]: {} (spread {:.2} %); largest a1/a2 peak difference {d12:.2} %",
            list(&a1),
            spread(&a1)
        ),
    )
}

fn jaggedness(f: &FigureResult) -> Vec<f64> {
    f.curves.iter().map(|c| c.jaggedness[2]).collect()
}

fn jagged(f: &FigureResult, above: f64) -> (bool, String) {
    let j = jaggedness(f);
    (
        j.iter().any(|&x| x > above),
        format!(
            "jaggedness of a3 (1 = smooth): {}; unstable/all points of the steady curves (HB): {}",
            list(&j),
            unstable(f)
        ),
    )
}

fn jagged_first(f: &FigureResult, above: f64, ratio: f64) -> (bool, String) {
    let j = jaggedness(f);
    let j0 = j[0];
    let rest = j[1..].iter().copied().fold(0.0, f64::max);
    (
        j0 > above && j0 > ratio * rest,
        format!(
            "jaggedness of a3 for {}: {}; unstable/all points of the steady curves (HB): {}",
            members(f),
            list(&j),
            unstable(f)
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_claim_reads_its_check_from_toml() {
        let c: Claim = toml::from_str(
            "says = \"peaks fall\"\n\
             check = { kind = \"trend\", of = \"blade_peak\", trend = \"falls\", min_spread_pct = 20 }",
        )
        .unwrap();
        assert_eq!(
            c.check,
            Check::Trend {
                of: Measure::BladePeak,
                trend: Trend::Falls,
                min_spread_pct: Some(20.0),
                change_pct: None
            }
        );
        let across: Claim = toml::from_str(
            "says = \"x\"\ngroup = \"fig06-08\"\n\
             check = { kind = \"falls_across\", presets = [\"fig06\", \"fig07\"] }",
        )
        .unwrap();
        assert_eq!(across.group.as_deref(), Some("fig06-08"));
        // A check that does not exist, a misspelt field and a field outside the check are refused.
        for bad in [
            "says = \"x\"\ncheck = { kind = \"no_such_check\" }",
            "says = \"x\"\ncheck = { kind = \"jagged\", abov = 5 }",
            "says = \"x\"\nabove = 5\ncheck = { kind = \"jagged\", above = 5 }",
        ] {
            assert!(toml::from_str::<Claim>(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn every_figure_preset_has_claims_and_every_preset_they_name_exists() {
        let presets = crate::preset::Preset::all_embedded().unwrap();
        let exists = |n: &str| presets.iter().any(|p| p.name == n);
        for p in presets.iter().filter(|p| p.name.starts_with("fig")) {
            assert!(!p.claims.is_empty(), "{} lists no claim", p.name);
            for c in &p.claims {
                let named = match &c.check {
                    Check::FallsAcross { presets } => presets.clone(),
                    Check::Below { preset } => vec![preset.clone()],
                    _ => Vec::new(),
                };
                for n in named {
                    assert!(exists(&n), "{}: `{}` names {n}", p.name, c.says);
                }
            }
        }
    }

    #[test]
    fn trends_need_more_than_the_settling_tolerance() {
        assert!(decreasing(&[3.0, 2.0, 1.0]));
        assert!(!decreasing(&[3.0, 3.0 * (1.0 - TREND / 2.0)]));
        assert!(increasing(&[1.0, 1.01]));
        assert_eq!(spread(&[2.0, 1.0]), 50.0);
    }
}
