//! Verdicts: each claim a preset lists ([`Claim`]) judged on the numbers of its figure.

use std::fmt::Write as _;

use super::claim::{Check, Claim, Measure, Trend};
use super::{CurveResult, FigureResult, pct};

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

/// `claim` judged on `fig`, whose name ends in `suffix` (the presets it names are looked up
/// in `figs` with the same suffix); not run where a figure it needs is missing.
pub fn judge(
    claim: &Claim,
    fig: Option<&FigureResult>,
    figs: &[FigureResult],
    suffix: &str,
) -> Verdict {
    let find = |n: &str| {
        figs.iter()
            .find(|f| f.preset.name == format!("{n}{suffix}"))
    };
    let judged = fig.and_then(|f| match &claim.check {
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
        claim: claim.says.clone(),
        confirmed,
        evidence,
    }
}

/// Linear steady-state peak F0 / (b·sqrt(k/m − b²/4m²)) of blade 1 [mm].
pub fn linear_peak_mm(p: &crate::model::params::Params) -> f64 {
    let (m, k, b) = (p.mass_kg[0], p.stiffness_n_m[0], p.damping_ns_m[0]);
    crate::model::samples::linear_peak_m(m, k, b, p.f0_n) * 1e3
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
            linear_peak_mm(&c0.params)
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
                linear_peak_mm(params) * (std::f64::consts::PI * r).cos().abs()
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
    fn trends_need_more_than_the_settling_tolerance() {
        assert!(decreasing(&[3.0, 2.0, 1.0]));
        assert!(!decreasing(&[3.0, 3.0 * (1.0 - TREND / 2.0)]));
        assert!(increasing(&[1.0, 1.01]));
        assert_eq!(spread(&[2.0, 1.0]), 50.0);
    }
}
