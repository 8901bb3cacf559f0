//! docs/REPRODUCTION.md: the generated report. Every verdict is computed from the run's
//! numbers; the text around it only says what was compared.

use std::fmt::Write as _;
use std::path::Path;

use super::{CurveResult, FigureResult, SteadyPlan, checks_table_md, peaks_table_md, plan_text};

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

fn find<'a>(figs: &'a [FigureResult], name: &str) -> Option<&'a FigureResult> {
    figs.iter().find(|f| f.preset.name == name)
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

/// The name of Fig. 14 run with the friction force of the paper's text (0.8 N) instead of its
/// caption's (0.3 N).
pub const FIG14_TEXT: &str = "fig14-ft0.8";

/// A total rise [%] that reads as "moderate": clearly more than no change, less than doubling.
const MODERATE_PCT: (f64, f64) = (1.0, 100.0);

/// Smallest relative change that counts as a rise or fall: well above the steady state's
/// settling tolerance, so that two equal peaks (a locked contact, say) are not read as a trend.
const TREND: f64 = 1e-3;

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

/// The claims of the paper about each figure, judged on `figs` (names `figNN` and
/// `figNN-sign` for the plain-sign variants).
pub fn verdicts(figs: &[FigureResult], suffix: &str) -> Vec<(String, Vec<Verdict>)> {
    let mut out = Vec::new();
    let name = |n: &str| format!("{n}{suffix}");
    let none = |claim: &str| Verdict {
        claim: claim.into(),
        confirmed: None,
        evidence: "figure not run".into(),
    };
    // fig05
    let claim = "Fig. 5: sweeping up and down at 0.5 rad/s^2 shifts the peaks by only ~0.03 Hz, \
                 so the sweep is close to stationary";
    let mut v = Vec::new();
    if let Some(f) = find(figs, &name("fig05")).filter(|f| f.curves.len() == 2) {
        let (u, d) = (&f.curves[0], &f.curves[1]);
        let shift = (u.sweep_peaks[0].f_hz - d.sweep_peaks[0].f_hz).abs();
        let lag = super::pct(sw(u, 0), st(u, 0));
        v.push(Verdict {
            claim: claim.into(),
            confirmed: Some(shift <= 0.06 && lag.abs() <= 5.0),
            evidence: format!(
                "a1 peak up {:.3} Hz, down {:.3} Hz: shift {shift:.3} Hz; sweep-up peak {:.3} mm \
                 is {lag:+.1} % off the steady peak {:.3} mm",
                u.sweep_peaks[0].f_hz,
                d.sweep_peaks[0].f_hz,
                sw(u, 0),
                st(u, 0)
            ),
        });
    } else {
        v.push(none(claim));
    }
    out.push((name("fig05"), v));
    // fig06-08
    for (fig, ft) in [("fig06", 0.2), ("fig07", 0.3), ("fig08", 0.4)] {
        let mut v = Vec::new();
        let claim =
            format!("{fig} (Ft = {ft} N): damping grows as ls/lr falls from 1 to 0.5 (peaks fall)");
        if let Some(f) = find(figs, &name(fig)) {
            let (s, w) = (blade_peaks(f, true), blade_peaks(f, false));
            v.push(Verdict {
                claim,
                confirmed: Some(decreasing(&s)),
                evidence: format!(
                    "max(a1, a2) steady peaks [mm] for ls/lr = 1 … 0.5: {}; sweep peaks: {} \
                     (monotone in the sweep: {})",
                    list(&s),
                    list(&w),
                    decreasing(&w)
                ),
            });
            let c0 = &f.curves[0];
            let claim = format!(
                "{fig}: at ls/lr = 1 there is no relative motion, only the blades' own damping acts"
            );
            v.push(Verdict {
                claim,
                confirmed: Some(st(c0, 2) < 1e-6 * st(c0, 0).max(1e-12) + 1e-9),
                evidence: format!(
                    "relative amplitude |u1 - u2| at ls/lr = 1: {:.2e} mm; steady a1 peak {:.4} mm \
                     (linear theory F0/(b w) = {:.4} mm)",
                    st(c0, 2),
                    st(c0, 0),
                    linear_peak_mm(&c0.params)
                ),
            });
        } else {
            v.push(none(&claim));
        }
        out.push((name(fig), v));
    }
    // Ft effect across fig06-08
    {
        let claim = "Figs. 6-8: damping grows with the friction force Ft = 0.2, 0.3, 0.4 N \
                     (at every ls/lr < 1)";
        let fs: Vec<_> = ["fig06", "fig07", "fig08"]
            .iter()
            .filter_map(|n| find(figs, &name(n)))
            .collect();
        let mut v = Vec::new();
        if fs.len() == 3 {
            let mut ok = true;
            let mut ev = String::new();
            let mut locks = String::new();
            for i in 1..fs[0].curves.len() {
                let p: Vec<f64> = fs.iter().map(|f| blade_peaks(f, true)[i]).collect();
                ok &= decreasing(&p);
                let _ = write!(ev, "ls/lr = {}: {}; ", fs[0].curves[i].value, list(&p));
                // Identical blades stay stuck as long as Ft covers |F1 - F2|/2 = F0 |sin(pi ls/lr)|;
                // a locked pair moves as one body under (F1 + F2)/2 and friction dissipates
                // nothing: its steady peak is |cos(pi ls/lr)| F0/(b w).
                let params = &fs[0].curves[i].params;
                let r = params.blade_ratio();
                let lock_n = crate::model::samples::lock_threshold_n(params.f0_n, r);
                let locked: Vec<String> = fs
                    .iter()
                    .map(|f| f.curves[i].params.ft_n[0])
                    .filter(|&ft| ft >= lock_n)
                    .map(|ft| format!("{ft}"))
                    .collect();
                if !locked.is_empty() {
                    let _ = write!(
                        locks,
                        "at ls/lr = {r} the contact locks for Ft >= F0 |sin(pi ls/lr)| = {lock_n:.3} N \
                         (here Ft = {} N), and a locked pair's steady peak is |cos(pi ls/lr)| F0/(b w) \
                         = {:.3} mm; ",
                        locked.join(", "),
                        linear_peak_mm(params) * (std::f64::consts::PI * r).cos().abs()
                    );
                }
            }
            let why = if locks.is_empty() {
                String::new()
            } else {
                format!(
                    " Why it can fail: a stuck contact dissipates nothing, so a friction force \
                     large enough to lock the contact removes the friction damping: {locks}"
                )
            };
            v.push(Verdict {
                claim: claim.into(),
                confirmed: Some(ok),
                evidence: format!("steady max(a1, a2) peaks [mm] at Ft = 0.2, 0.3, 0.4: {ev}{why}"),
            });
        } else {
            v.push(none(claim));
        }
        out.push((name("fig06-08"), v));
    }
    // fig09, fig10
    for (fig, r) in [("fig09", 0.7), ("fig10", 0.5)] {
        let mut v = Vec::new();
        let claim = format!(
            "{fig} (ls/lr = {r}): the greater vr, the smaller the damping (peaks rise with vr), \
             but the influence is rather small"
        );
        if let Some(f) = find(figs, &name(fig)) {
            let s = blade_peaks(f, true);
            let rise = super::pct(*s.last().unwrap_or(&0.0), s[0]);
            v.push(Verdict {
                claim,
                confirmed: Some(increasing(&s)),
                evidence: format!(
                    "steady max(a1, a2) peaks [mm] for vr = 0, 2, 4, 6: {}; vr = 0 -> 6 changes \
                     the peak by {rise:+.1} %",
                    list(&s)
                ),
            });
            if fig == "fig10" {
                let diff = f
                    .curves
                    .iter()
                    .flat_map(|c| c.sweep.iter())
                    .map(|p| (p.amp_m[0] - p.amp_m[1]).abs())
                    .fold(0.0, f64::max)
                    * 1e3;
                let top = f.curves.iter().map(|c| sw(c, 0)).fold(0.0, f64::max);
                v.push(Verdict {
                    claim: "fig10: at ls/lr = 0.5 the curves a1(f) and a2(f) are identical".into(),
                    confirmed: Some(diff <= 1e-3 * top),
                    evidence: format!(
                        "largest |a1 - a2| over all sweep periods and curves: {diff:.2e} mm \
                         (peak {top:.3} mm)"
                    ),
                });
                if let Some(g) = find(figs, &name("fig09")) {
                    let (a, b) = (blade_peaks(g, true), blade_peaks(f, true));
                    let ok = a.iter().zip(&b).all(|(x, y)| y < x);
                    v.push(Verdict {
                        claim: "fig10 vs fig09: the quenching is greater at ls/lr = 0.5 than at \
                                0.7 (for every vr)"
                            .into(),
                        confirmed: Some(ok),
                        evidence: format!(
                            "steady peaks [mm] at 0.7: {}; at 0.5: {}",
                            list(&a),
                            list(&b)
                        ),
                    });
                }
            }
        } else {
            v.push(none(&claim));
        }
        out.push((name(fig), v));
    }
    // fig12
    {
        let mut v = Vec::new();
        let claim = "fig12: a1 and a2 almost identical and hardly changed by the delay \
                     (ls/lr = 1, 0.8, 0.6, 0.5)";
        if let Some(f) = find(figs, &name("fig12")) {
            let a1: Vec<f64> = f.curves.iter().map(|c| st(c, 0)).collect();
            let d12 = f
                .curves
                .iter()
                .map(|c| super::pct(st(c, 0), st(c, 1)).abs())
                .fold(0.0, f64::max);
            v.push(Verdict {
                claim: claim.into(),
                confirmed: Some(spread(&a1) < 5.0 && d12 < 2.0),
                evidence: format!(
                    "steady a1 peaks [mm]: {} (spread {:.2} %); largest a1/a2 peak difference \
                     {d12:.2} %",
                    list(&a1),
                    spread(&a1)
                ),
            });
            let m3: Vec<f64> = f.curves.iter().map(mean_a3).collect();
            v.push(Verdict {
                claim: "fig12: a3 of the element changes strongly with the delay; fewer stator \
                        blades (smaller ls/lr) decrease it"
                    .into(),
                confirmed: Some(decreasing(&m3) && spread(&m3) > 20.0),
                evidence: format!(
                    "mean a3 over the sweep [mm] for ls/lr = 1 … 0.5: {}",
                    list(&m3)
                ),
            });
            let j: Vec<f64> = f.curves.iter().map(|c| c.jaggedness[2]).collect();
            v.push(Verdict {
                claim: "fig12: a3 contains chaotic components".into(),
                confirmed: Some(j.iter().any(|&x| x > 5.0)),
                evidence: format!(
                    "jaggedness of a3 (1 = smooth): {}; unstable/all points of the steady curves (HB): {}",
                    list(&j),
                    unstable(f)
                ),
            });
        } else {
            v.push(none(claim));
        }
        out.push((name("fig12"), v));
    }
    // fig13
    {
        let mut v = Vec::new();
        let claim = "fig13: a1 = a2, and a larger Ft (0.2 … 0.6 N) strongly lowers the peaks";
        if let Some(f) = find(figs, &name("fig13")) {
            let s = blade_peaks(f, true);
            v.push(Verdict {
                claim: claim.into(),
                confirmed: Some(decreasing(&s) && spread(&s) > 20.0),
                evidence: format!(
                    "steady max(a1, a2) peaks [mm]: {} (spread {:.1} %)",
                    list(&s),
                    spread(&s)
                ),
            });
            let m3: Vec<f64> = f.curves.iter().map(mean_a3).collect();
            v.push(Verdict {
                claim: "fig13: a3 is flat, without resonance peak, and its mean rises with Ft"
                    .into(),
                confirmed: Some(increasing(&m3)),
                evidence: format!("mean a3 over the sweep [mm]: {}", list(&m3)),
            });
        } else {
            v.push(none(claim));
        }
        out.push((name("fig13"), v));
    }
    // fig14, under both readings of its friction force
    for (fig, reading) in [
        ("fig14", "caption's Ft = 0.3 N"),
        (FIG14_TEXT, "text's Ft = 0.8 N"),
    ] {
        let mut v = Vec::new();
        let claim = format!(
            "fig14 ({reading}): vr = 0 … 0.8 m/s moderately raises the peaks of both blades"
        );
        if let Some(f) = find(figs, &name(fig)) {
            let (s, w) = (blade_peaks(f, true), blade_peaks(f, false));
            let rise = super::pct(*s.last().unwrap_or(&0.0), s[0]);
            let rise_w = super::pct(*w.last().unwrap_or(&0.0), w[0]);
            v.push(Verdict {
                claim,
                confirmed: Some(increasing(&s) && (MODERATE_PCT.0..MODERATE_PCT.1).contains(&rise)),
                evidence: format!(
                    "steady max(a1, a2) peaks [mm] for vr = 0 … 0.8: {} ({rise:+.1} %); sweep \
                     peaks: {} ({rise_w:+.1} %); \"moderately\" read as a steady rise at every \
                     step, by {} … {} % in all",
                    list(&s),
                    list(&w),
                    MODERATE_PCT.0,
                    MODERATE_PCT.1
                ),
            });
            let j: Vec<f64> = f.curves.iter().map(|c| c.jaggedness[2]).collect();
            let j0 = j[0];
            let rest = j[1..].iter().copied().fold(0.0, f64::max);
            v.push(Verdict {
                claim: format!(
                    "fig14 ({reading}): at vr = 0 the element moves irregularly (chaotic); at \
                     vr > 0 it oscillates harmonically with smoothly varying amplitude"
                ),
                confirmed: Some(j0 > 5.0 && j0 > 2.0 * rest),
                evidence: format!(
                    "jaggedness of a3 for vr = 0, 0.2, … 0.8: {}; unstable/all points of the \
                     steady curves (HB): {}",
                    list(&j),
                    unstable(f)
                ),
            });
        } else {
            v.push(none(&claim));
        }
        out.push((name(fig), v));
    }
    out
}

/// Linear steady-state peak F0 / (b·sqrt(k/m − b²/4m²)) of blade 1 [mm].
pub fn linear_peak_mm(p: &crate::model::params::Params) -> f64 {
    let (m, k, b) = (p.mass_kg[0], p.stiffness_n_m[0], p.damping_ns_m[0]);
    crate::model::samples::linear_peak_m(m, k, b, p.f0_n) * 1e3
}

fn mark(c: Option<bool>) -> &'static str {
    match c {
        Some(true) => "**confirmed**",
        Some(false) => "**not confirmed**",
        None => "not run",
    }
}

/// The report text.
pub fn reproduction_md(
    figs: &[FigureResult],
    plan: &SteadyPlan,
    image_dir: &str,
    info: &RunInfo,
) -> String {
    let mut s = String::new();
    s.push_str("# Reproduction of the paper's figures\n\n");
    s.push_str(
        "Generated by `blade-couple reproduce --out docs/figures --doc docs/REPRODUCTION.md` \
         (do not edit by hand). Every verdict below is computed from the numbers of that run; \
         \"rise\" and \"fall\" mean by more than 0.1 % from one curve to the next.\n\n",
    );
    let _ = writeln!(
        s,
        "Run: {} figures, {} curves, {:.0} s wall on {} threads{}.\n",
        figs.len(),
        figs.iter().map(|f| f.curves.len()).sum::<usize>(),
        info.wall_s,
        info.threads,
        if info.quick {
            " (--quick test run: shortened sweeps, coarse steady state)"
        } else {
            ""
        }
    );
    s.push_str(&plan_text(plan));
    s.push_str(
        "\n\nThe presets use Coulomb friction with true stick (a stuck contact has zero relative \
         velocity). The paper's fixed-step RK4 evidently used a plain sign function; every preset \
         whose friction jumps at v = 0 is therefore also run with `law=sign` (`figNN-sign`), and \
         the claims are judged on both; the harmonic balance solves the plain sign law as \
         Coulomb with true stick (the sign law's chatter is an artifact of the fixed-step RK4 that \
         a periodic solution does not have), so the `-sign` figures' steady curves are those of \
         true stick. Fig. 14 is run under both readings of its friction force (the caption's \
         Ft = 0.3 N as `fig14`, the text's 0.8 N as `fig14-ft0.8`). The figures draw the steady \
         state as dashed lines over the sweeps. Sweep CSVs are written next to the images by \
         the command but not committed (they are large and regenerated in seconds).\n\n",
    );
    s.push_str(&checks_summary(figs));
    s.push_str("## Claims and verdicts\n\n");
    s.push_str("| claim | true stick (presets) | plain sign (paper's RK4) |\n|---|---|---|\n");
    let a = verdicts(figs, "");
    let b = verdicts(figs, "-sign");
    for ((_, va), (_, vb)) in a.iter().zip(&b) {
        for (x, y) in va.iter().zip(vb) {
            let _ = writeln!(
                s,
                "| {} | {} | {} |",
                x.claim,
                mark(x.confirmed),
                mark(y.confirmed)
            );
        }
    }
    s.push_str("\n### Evidence\n\n");
    for ((fig, va), (_, vb)) in a.iter().zip(&b) {
        for (x, y) in va.iter().zip(vb) {
            let _ = writeln!(
                s,
                "- **{}** ({fig})\n  - true stick: {} — {}\n  - plain sign: {} — {}",
                x.claim,
                mark(x.confirmed),
                x.evidence,
                mark(y.confirmed),
                y.evidence
            );
        }
    }
    s.push_str(WHY);
    for f in figs {
        let _ = writeln!(s, "\n## {} — {}\n", f.preset.name, f.preset.title);
        let _ = writeln!(s, "{}\n", f.preset.description);
        if !f.preset.note.is_empty() {
            let _ = writeln!(s, "*Note:* {}\n", f.preset.note);
        }
        let _ = writeln!(
            s,
            "![{}]({}/{}.svg)\n",
            f.preset.name,
            image_dir.trim_end_matches('/'),
            f.preset.name
        );
        s.push_str(&peaks_table_md(f));
        let checks = checks_table_md(f);
        if !checks.is_empty() {
            s.push_str("\nHarmonic balance against the stepped sine at single frequencies:\n\n");
            s.push_str(&checks);
        }
    }
    s
}

/// The cross-check in one paragraph: how many frequencies, and the largest differences of the
/// blades' amplitudes between harmonic balance and stepped sine.
fn checks_summary(figs: &[FigureResult]) -> String {
    let all: Vec<(&FigureResult, &super::CrossCheck)> = figs
        .iter()
        .flat_map(|f| f.checks.iter().map(move |c| (f, c)))
        .collect();
    if all.is_empty() {
        return String::new();
    }
    let settled: Vec<_> = all.iter().filter(|(_, c)| c.settled).collect();
    let worst = settled.iter().max_by(|a, b| {
        a.1.blade_difference()
            .abs()
            .total_cmp(&b.1.blade_difference().abs())
    });
    let mut s = format!(
        "**Cross-check.** At {} frequencies ({} figures, the first and last curve of each, at the \
         steady a1 peak and halfway to it from the band's start) the harmonic balance was solved \
         alone and compared with the stepped sine; {} of them settled",
        all.len(),
        figs.iter().filter(|f| !f.checks.is_empty()).count(),
        settled.len()
    );
    if let Some((f, c)) = worst {
        let _ = write!(
            s,
            ", and among those the largest difference of a blade amplitude is {:+.3} % ({}, {}, \
             {:.3} Hz)",
            100.0 * c.blade_difference(),
            f.preset.name,
            f.curves[c.curve].label,
            c.f_hz
        );
    }
    let refined = all.iter().max_by(|a, b| {
        a.1.blade_refinement()
            .abs()
            .total_cmp(&b.1.blade_refinement().abs())
    });
    if let Some((f, c)) = refined {
        let _ = write!(
            s,
            ". The largest change of a blade amplitude from H to 2H + 1 harmonics is {:+.3} % \
             ({}, {}, {:.3} Hz): where the two differ, the harmonic balance is not converged in H \
             (the friction element's stick–slip motion has corners whose harmonics fall off \
             slowly) and the stepped sine is the better answer",
            100.0 * c.blade_refinement(),
            f.preset.name,
            f.curves[c.curve].label,
            c.f_hz
        );
    }
    s.push_str(". Every figure's table below lists its checks.\n\n");
    s
}

const WHY: &str = "
### Why some claims are not confirmed

- **Sweep rate.** With b = 0.1 N s/m the blades' time constant 2m/b is 4 s, and 0.25 rad/s^2
  crosses the 0.04 Hz half-power band in about 2 s: a sweep lags the steady state and its peaks
  fall short (see the `sweep vs steady` column). The paper's claim that the sweep is 'very close to
  stationary' is judged from the up/down shift only; the steady-state column is the stationary
  answer, and the verdicts on peak heights use it.
- **True stick against plain sign.** With true stick a contact whose friction limit is not
  reached sticks exactly, so a symmetric or in-phase configuration has no slip and no friction
  loss. The plain sign function chatters around v = 0 at the RK4 step and dissipates energy even
  where the exact solution sticks; it also makes the light friction element jump from one wall
  to the other every few steps. Differences between the two columns come from this.
- **Frequency ranges, Ft of Fig. 14, Fig. 5's Ft and ls/lr** are not given in the paper; the
  presets' notes say what we chose.
";
