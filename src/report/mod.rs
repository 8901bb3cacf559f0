//! Reproduction of the paper: resonance peaks from sweeps and from the steady state (harmonic
//! balance, cross-checked by the stepped sine), the `reproduce` run over every preset,
//! parameter maps and the generated report.

pub mod claim;
pub mod damper;
pub mod doc;
pub mod interference;
pub mod map;
pub mod mistuning;
pub mod modes;
pub mod queue;
pub mod reduce;
pub mod steady;
pub mod verdict;

use crate::figure::panel_values;
use crate::model::friction::Law;
use crate::model::params::Params;
use crate::model::topology;
use crate::preset::Preset;
use crate::sim::PeriodPoint;
use crate::sim::Sweep;
use crate::sim::hb::peak::curve_peak;
use crate::sim::hb::{Hb, HbPoint};
use crate::sim::run::{RunError, RunOutput, run_typed};

pub use steady::{CrossCheck, SteadyCurve, SteadyPlan};

/// A resonance peak: the largest amplitude of one response and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Frequency of the maximum [Hz].
    pub f_hz: f64,
    /// Maximum amplitude [m].
    pub a_m: f64,
}

/// The peaks of the three panel responses (a1, a2, arel or a3) of a sweep.
pub fn sweep_peaks(base: &Params, pts: &[PeriodPoint]) -> [Peak; 3] {
    let mut best = [Peak {
        f_hz: 0.0,
        a_m: 0.0,
    }; 3];
    let ch = topology::channels(base);
    for p in pts {
        let r = panel_values(&ch, p);
        for k in 0..3 {
            if r[k] > best[k].a_m {
                best[k] = Peak {
                    f_hz: p.f_hz,
                    a_m: r[k],
                };
            }
        }
    }
    best
}

/// The peaks of a harmonic-balance curve of `base` solved by `solver` (the curve's own
/// balance, best [`Hb::without_stability`]): each panel response's highest value along the
/// curve, refined at fixed frequency by Newton between the points about every candidate
/// maximum ([`crate::sim::hb::peak::curve_peak`]).
pub fn hb_peaks(base: &Params, solver: &Hb, curve: &[HbPoint]) -> [Peak; 3] {
    let ch = topology::channels(base);
    std::array::from_fn(
        |k| match curve_peak(solver, curve, |q| panel_values(&ch, &q.point)[k]) {
            Some((f_hz, a_m)) if a_m > 0.0 => Peak { f_hz, a_m },
            _ => Peak {
                f_hz: 0.0,
                a_m: 0.0,
            },
        },
    )
}

/// [`sweep_peaks`] of a smooth curve (a harmonic-balance continuation), each refined to the
/// vertex of the parabola through the highest point and its two neighbours in (f, a), where
/// that vertex lies between them.
pub fn refined_peaks(base: &Params, pts: &[PeriodPoint]) -> [Peak; 3] {
    let ch = topology::channels(base);
    let values: Vec<[f64; 3]> = pts.iter().map(|p| panel_values(&ch, p)).collect();
    std::array::from_fn(|k| {
        let series: Vec<(f64, f64)> = pts
            .iter()
            .zip(&values)
            .map(|(p, r)| (p.f_hz, r[k]))
            .collect();
        let (f_hz, a_m) = refined_peak(&series).unwrap_or((0.0, 0.0));
        if a_m > 0.0 {
            Peak { f_hz, a_m }
        } else {
            Peak {
                f_hz: 0.0,
                a_m: 0.0,
            }
        }
    })
}

/// The peak (x, y) of a smooth curve given as points in order along it: its highest point,
/// refined to the vertex of the parabola through it and its two neighbours where they are
/// ordered in x, the parabola opens downwards and its vertex lies between them (and within 1 %
/// above the point). `None` for no points.
pub fn refined_peak(series: &[(f64, f64)]) -> Option<(f64, f64)> {
    let i = (0..series.len()).max_by(|&a, &b| series[a].1.total_cmp(&series[b].1))?;
    // The first of equal maxima, as a scan would find it.
    let i = (0..=i).find(|&j| series[j].1 == series[i].1).unwrap_or(i);
    let best = series[i];
    if i == 0 || i + 1 >= series.len() {
        return Some(best);
    }
    let ((x0, y0), (x1, y1), (x2, y2)) = (series[i - 1], series[i], series[i + 1]);
    // Vertex of the parabola through three points (divided differences).
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let c2 = (d12 - d01) / (x2 - x0);
    // A maximum (c2 < 0, false for NaN) between ordered neighbours only.
    if !(c2 < 0.0 && x0 < x1 && x1 < x2) {
        return Some(best);
    }
    let xv = 0.5 * (x0 + x1) - d01 / (2.0 * c2);
    if xv <= x0 || xv >= x2 {
        return Some(best);
    }
    let yv = y0 + d01 * (xv - x0) + c2 * (xv - x0) * (xv - x1);
    if yv >= y1 && yv <= 1.01 * y1 {
        Some((xv, yv))
    } else {
        Some(best)
    }
}

/// Jaggedness of a response curve: its total variation over that of the smooth unimodal curve
/// through the same first, largest and last values. 1 for a smooth single-peaked curve, large
/// when the amplitude jumps from period to period (irregular, possibly chaotic motion).
pub fn jaggedness(values: &[f64]) -> f64 {
    if values.len() < 3 {
        return 1.0;
    }
    let tv: f64 = values.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let smooth = (max - values[0]).abs() + (max - values[values.len() - 1]).abs();
    let floor = 1e-3 * max.abs().max(1e-300);
    tv / smooth.max(floor)
}

/// The law the paper's fixed-step RK4 evidently used for a member: the plain sign function
/// wherever the member's friction has true stick (Coulomb, or modified with vr = 0), whose force
/// jumps at v = 0. `None` when it has no stick (a smooth law, or already the plain sign), so the
/// variant would not differ.
pub fn plain_sign_variant(p: &Params) -> Option<Params> {
    p.friction().has_stick().then(|| {
        let mut q = p.clone();
        q.law = Law::Sign;
        q
    })
}

/// A preset with the paper's plain-sign law in every member whose friction jumps at v = 0;
/// `None` if no member does. Named `<name>-sign`.
pub fn sign_preset(p: &Preset) -> Option<Preset> {
    let mut q = p.clone();
    let mut any = false;
    for m in &mut q.members {
        if let Some(s) = plain_sign_variant(&m.params) {
            m.params = s;
            any = true;
        }
    }
    if let Some(b) = plain_sign_variant(&q.base) {
        q.base = b;
    }
    any.then(|| {
        q.name = format!("{}-sign", p.name);
        q.title = format!("{} (plain sign law, as the paper's RK4)", p.title);
        q
    })
}

/// Fig. 14 under the friction force of the paper's text (Ft = 0.8 N) rather than its caption's
/// (0.3 N), named [`doc::FIG14_TEXT`].
pub fn fig14_text_reading() -> Result<Preset, crate::preset::PresetError> {
    let mut p = Preset::load("fig14", &[("ft".to_string(), "0.8".to_string())])?;
    p.name = doc::FIG14_TEXT.into();
    p.title = p
        .title
        .replace("Ft = 0.3 N", "Ft = 0.8 N (the text's reading)");
    p.note = "The text's reading of Fig. 14: Ft = 0.8 N instead of the caption's 0.3 N.".into();
    for c in &mut p.claims {
        c.says = c.says.replace("caption's Ft = 0.3 N", "text's Ft = 0.8 N");
    }
    Ok(p)
}

/// Makes a preset cheap to run for tests: a sweep `accel_factor` times faster.
pub fn quicken(p: &mut Preset, accel_factor: f64) {
    p.base.accel_rad_s2 *= accel_factor;
    for m in &mut p.members {
        m.params.accel_rad_s2 *= accel_factor;
    }
}

/// One curve of a reproduced figure: its sweep and both sets of peaks.
#[derive(Debug, Clone)]
pub struct CurveResult {
    /// The varied value ("" for a single run).
    pub value: String,
    /// Legend text.
    pub label: String,
    /// The member's parameters.
    pub params: Params,
    /// The sweep, one point per period.
    pub sweep: Vec<PeriodPoint>,
    /// Peaks of the sweep.
    pub sweep_peaks: [Peak; 3],
    /// The steady state by harmonic balance, with its peaks.
    pub steady: SteadyCurve,
    /// Jaggedness of each response's sweep curve.
    pub jaggedness: [f64; 3],
}

/// One reproduced figure.
#[derive(Debug, Clone)]
pub struct FigureResult {
    /// The preset run.
    pub preset: Preset,
    /// Its curves in member order.
    pub curves: Vec<CurveResult>,
    /// Harmonic balance against the stepped sine at a few frequencies (none for the plain-sign
    /// variants, whose stepped sine chatters where the periodic solution sticks).
    pub checks: Vec<CrossCheck>,
}

impl FigureResult {
    /// The sweep CSV of the figure.
    pub fn csv(&self) -> Vec<u8> {
        let outs: Vec<RunOutput> = self
            .curves
            .iter()
            .map(|c| RunOutput::Sweep(c.sweep.clone()))
            .collect();
        let table = crate::export::csv::Table {
            vary_key: self.preset.vary_key.as_deref(),
            runs: self
                .curves
                .iter()
                .zip(&self.preset.members)
                .zip(outs.iter())
                .map(|((c, m), o)| (c.value.as_str(), &m.params, o))
                .collect(),
        };
        crate::export::csv::to_csv(&table)
    }

    /// The figure, each curve decimated to at most `buckets` min/max pairs.
    pub fn figure(&self, offset_mm: f64, buckets: usize) -> crate::figure::Figure {
        let pts: Vec<Vec<PeriodPoint>> = self
            .curves
            .iter()
            .map(|c| decimate(&self.preset.base, &c.sweep, buckets))
            .collect();
        let refs: Vec<&[PeriodPoint]> = pts.iter().map(|v| v.as_slice()).collect();
        let mut fig = crate::figure::from_sweeps(&self.preset, &refs, offset_mm);
        for (s, c) in fig.series.iter_mut().zip(&self.curves) {
            s.steady = Some(crate::figure::SteadyLine::of(
                &self.preset.base,
                &c.steady.points,
            ));
        }
        fig
    }
}

/// Keeps, in each of `buckets` runs of consecutive points, the points holding the minimum and
/// the maximum of each response, so that peaks and the envelope of jumpy curves survive.
pub fn decimate(base: &Params, pts: &[PeriodPoint], buckets: usize) -> Vec<PeriodPoint> {
    if buckets == 0 || pts.len() <= 2 * buckets {
        return pts.to_vec();
    }
    let size = pts.len().div_ceil(buckets);
    let ch = topology::channels(base);
    let mut out = Vec::new();
    for chunk in pts.chunks(size) {
        let mut keep: Vec<usize> = Vec::new();
        let values: Vec<[f64; 3]> = chunk.iter().map(|p| panel_values(&ch, p)).collect();
        for k in 0..3 {
            let vals: Vec<f64> = values.iter().map(|r| r[k]).collect();
            let imax = (0..vals.len()).max_by(|&a, &b| vals[a].total_cmp(&vals[b]));
            let imin = (0..vals.len()).min_by(|&a, &b| vals[a].total_cmp(&vals[b]));
            keep.extend(imax);
            keep.extend(imin);
        }
        keep.sort_unstable();
        keep.dedup();
        out.extend(keep.into_iter().map(|i| chunk[i].clone()));
    }
    out
}

/// A unit of `reproduce` work: member `member` of figure `figure`.
#[derive(Debug, Clone, Copy)]
struct Job {
    /// Index into the figure list.
    figure: usize,
    /// Member index.
    member: usize,
}

/// Runs one curve: its sweep, the sweep's peaks, and the steady-state curve.
pub fn run_curve(
    preset: &Preset,
    member: usize,
    plan: &SteadyPlan,
) -> Result<CurveResult, RunError> {
    let m = &preset.members[member];
    let sweep = run_typed(&m.params, Sweep::new)?;
    let base = &m.params;
    let sp = sweep_peaks(base, &sweep);
    let steady = steady::steady_curve(&m.params, plan.hb)?;
    let mut jag = [1.0; 3];
    let ch = topology::channels(base);
    let values: Vec<[f64; 3]> = sweep.iter().map(|p| panel_values(&ch, p)).collect();
    for k in 0..3 {
        let v: Vec<f64> = values.iter().map(|r| r[k]).collect();
        jag[k] = jaggedness(&v);
    }
    Ok(CurveResult {
        value: m.value.clone(),
        label: preset.member_legend(member),
        params: m.params.clone(),
        sweep,
        sweep_peaks: sp,
        steady,
        jaggedness: jag,
    })
}

/// The cross-checks of one figure's curves (see [`steady::check_frequencies`]); none for curves
/// of the plain sign law, whose stepped sine chatters where the periodic solution sticks.
pub fn figure_checks(
    curves: &[CurveResult],
    plan: &SteadyPlan,
) -> Result<Vec<CrossCheck>, RunError> {
    let pairs: Vec<(&Params, &SteadyCurve)> =
        curves.iter().map(|c| (&c.params, &c.steady)).collect();
    steady::check_frequencies(&pairs)
        .into_iter()
        .filter(|&(i, _)| curves[i].params.law != Law::Sign)
        .map(|(i, f)| steady::cross_check(&curves[i].params, i, f, plan))
        .collect()
}

/// Runs every member of every preset in one parallel pool; `on_figure(i)` is called when all
/// curves of figure `i` are done.
pub fn reproduce_all(
    presets: &[Preset],
    plan: &SteadyPlan,
    on_figure: &(dyn Fn(usize, &Result<FigureResult, RunError>) + Sync),
) -> Vec<Result<FigureResult, RunError>> {
    use rayon::prelude::*;
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let jobs: Vec<Job> = presets
        .iter()
        .enumerate()
        .flat_map(|(f, p)| {
            (0..p.members.len()).map(move |m| Job {
                figure: f,
                member: m,
            })
        })
        .collect();
    // Longest first (the friction element, and friction without true stick — the plain sign
    // law's chatter, a smooth law's creep — settle slowest), so that no long curve starts last
    // and leaves the other cores idle.
    let cost = |j: &Job| {
        let p = &presets[j.figure].members[j.member].params;
        let mut c = 1;
        if topology::has_element_body(p) {
            c += 2;
        }
        if !p.friction().has_stick() {
            c += 2;
        }
        c
    };
    let mut jobs = jobs;
    jobs.sort_by_key(|j| std::cmp::Reverse(cost(j)));
    let remaining: Vec<AtomicUsize> = presets
        .iter()
        .map(|p| AtomicUsize::new(p.members.len()))
        .collect();
    type Slot = Mutex<Vec<Option<Result<CurveResult, RunError>>>>;
    let slots: Vec<Slot> = presets
        .iter()
        .map(|p| Mutex::new(vec![None; p.members.len()]))
        .collect();
    let finished: Mutex<Vec<Option<Result<FigureResult, RunError>>>> =
        Mutex::new(vec![None; presets.len()]);
    jobs.par_iter().for_each(|j| {
        let r = run_curve(&presets[j.figure], j.member, plan);
        slots[j.figure].lock().unwrap()[j.member] = Some(r);
        if remaining[j.figure].fetch_sub(1, Ordering::SeqCst) == 1 {
            let curves: Vec<Result<CurveResult, RunError>> =
                std::mem::take(&mut *slots[j.figure].lock().unwrap())
                    .into_iter()
                    .map(|c| c.expect("every member ran"))
                    .collect();
            let fig = curves
                .into_iter()
                .collect::<Result<Vec<_>, _>>()
                .and_then(|curves| {
                    let checks = figure_checks(&curves, plan)?;
                    Ok(FigureResult {
                        preset: presets[j.figure].clone(),
                        curves,
                        checks,
                    })
                });
            on_figure(j.figure, &fig);
            finished.lock().unwrap()[j.figure] = Some(fig);
        }
    });
    finished
        .into_inner()
        .unwrap()
        .into_iter()
        .map(|f| f.expect("every figure finished"))
        .collect()
}

/// Header of `peaks.csv`.
pub const PEAKS_HEADER: &[&str] = &[
    "figure",
    "law",
    "vary_key",
    "value",
    "response",
    "sweep_f_hz",
    "sweep_peak_m",
    "steady_f_hz",
    "steady_peak_m",
    "sweep_minus_steady_pct",
    "steady_points",
    "steady_unstable",
    "steady_under_resolved",
    "jaggedness",
];

/// `peaks.csv`: one row per curve and response; the steady columns are the harmonic balance.
pub fn peaks_csv(figs: &[FigureResult]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(PEAKS_HEADER).expect("memory");
    for fig in figs {
        let names = crate::figure::response_names(&fig.preset.base);
        for c in &fig.curves {
            for k in 0..3 {
                let (s, t) = (c.sweep_peaks[k], c.steady.peaks[k]);
                w.write_record([
                    fig.preset.name.clone(),
                    c.params.law.name().to_string(),
                    fig.preset.vary_key.clone().unwrap_or_default(),
                    c.value.clone(),
                    names[k].to_string(),
                    format!("{:.4}", s.f_hz),
                    format!("{:.6e}", s.a_m),
                    format!("{:.4}", t.f_hz),
                    format!("{:.6e}", t.a_m),
                    format!("{:.2}", pct(s.a_m, t.a_m)),
                    c.steady.points.len().to_string(),
                    c.steady.unstable.to_string(),
                    c.steady.under_resolved.to_string(),
                    format!("{:.2}", c.jaggedness[k]),
                ])
                .expect("memory");
            }
        }
    }
    w.into_inner().expect("memory")
}

/// Header of `checks.csv`.
pub const CHECKS_HEADER: &[&str] = &[
    "figure",
    "law",
    "vary_key",
    "value",
    "f_hz",
    "response",
    "hb_m",
    "hb_fine_m",
    "stepped_m",
    "hb_minus_stepped_pct",
    "hb_minus_fine_pct",
    "stepped_periods",
    "stepped_settled",
];

/// `checks.csv`: harmonic balance against the stepped sine, one row per checked frequency and
/// response.
pub fn checks_csv(figs: &[FigureResult]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(CHECKS_HEADER).expect("memory");
    for fig in figs {
        let names = crate::figure::response_names(&fig.preset.base);
        for x in &fig.checks {
            let c = &fig.curves[x.curve];
            for k in 0..3 {
                w.write_record([
                    fig.preset.name.clone(),
                    c.params.law.name().to_string(),
                    fig.preset.vary_key.clone().unwrap_or_default(),
                    c.value.clone(),
                    format!("{:.4}", x.f_hz),
                    names[k].to_string(),
                    format!("{:.6e}", x.hb_m[k]),
                    format!("{:.6e}", x.hb_fine_m[k]),
                    format!("{:.6e}", x.stepped_m[k]),
                    format!("{:.3}", pct(x.hb_m[k], x.stepped_m[k])),
                    format!("{:.3}", pct(x.hb_m[k], x.hb_fine_m[k])),
                    x.periods.to_string(),
                    u8::from(x.settled).to_string(),
                ])
                .expect("memory");
            }
        }
    }
    w.into_inner().expect("memory")
}

/// (a − b)/b in percent (0 when b = 0).
pub fn pct(a: f64, b: f64) -> f64 {
    if b == 0.0 { 0.0 } else { 100.0 * (a - b) / b }
}

/// The peak table of one figure as Markdown.
pub fn peaks_table_md(fig: &FigureResult) -> String {
    let names = crate::figure::response_names(&fig.preset.base);
    let mut s = String::from(
        "| curve | response | sweep peak [mm] at f [Hz] | steady peak (HB) [mm] at f [Hz] | sweep vs steady | jaggedness | HB points, unstable |\n|---|---|---|---|---|---|---|\n",
    );
    for c in &fig.curves {
        for k in 0..3 {
            let (a, b) = (c.sweep_peaks[k], c.steady.peaks[k]);
            s.push_str(&format!(
                "| {} | {} | {} | {} | {} | {:.1} | {}, {} |\n",
                c.label,
                names[k],
                peak_md(a),
                peak_md(b),
                if moved(a) && moved(b) {
                    format!("{:+.1} %", pct(a.a_m, b.a_m))
                } else {
                    "–".into()
                },
                c.jaggedness[k],
                c.steady.points.len(),
                c.steady.unstable,
            ));
        }
    }
    for c in fig.curves.iter().filter(|c| c.steady.stopped.is_some()) {
        s.push_str(&format!(
            "\n*{}: the continuation stopped early: {}.*\n",
            c.label,
            c.steady.stopped.as_deref().unwrap_or_default()
        ));
    }
    s
}

/// Below this a response never moved [m]: a picometre, far under any motion here (the blades'
/// are millimetres) and far over the solvers' rounding (a stuck contact's HB relative
/// displacement comes out at 1e-18 m).
const STILL_M: f64 = 1e-12;

/// Whether the response of peak `p` moved at all.
fn moved(p: Peak) -> bool {
    p.a_m > STILL_M
}

/// A peak as the peak table writes it, "a at f" [mm, Hz], a below 0.01 mm in three
/// significant digits (a contact that barely slips: 4.27e-6, not 0.0000); "no peak" for a
/// response that never moved (a contact that stays stuck).
fn peak_md(p: Peak) -> String {
    let mm = p.a_m * 1e3;
    if !moved(p) {
        "no peak".into()
    } else if mm >= 0.01 {
        format!("{mm:.4} at {:.3}", p.f_hz)
    } else {
        format!("{mm:.2e} at {:.3}", p.f_hz)
    }
}

/// The cross-check table of one figure as Markdown (empty without checks).
pub fn checks_table_md(fig: &FigureResult) -> String {
    if fig.checks.is_empty() {
        return String::new();
    }
    let names = crate::figure::response_names(&fig.preset.base);
    let mut s = format!(
        "| curve | f [Hz] | {n0} HB / stepped [mm] | {n1} HB / stepped [mm] | {n2} HB / stepped [mm] | blades: HB vs stepped | blades: H vs 2H+1 | stepped periods |\n|---|---|---|---|---|---|---|---|\n",
        n0 = names[0],
        n1 = names[1],
        n2 = names[2]
    );
    for x in &fig.checks {
        let cell = |k: usize| format!("{:.4} / {:.4}", x.hb_m[k] * 1e3, x.stepped_m[k] * 1e3);
        s.push_str(&format!(
            "| {} | {:.3} | {} | {} | {} | {:+.3} % | {:+.3} % | {}{} |\n",
            fig.curves[x.curve].label,
            x.f_hz,
            cell(0),
            cell(1),
            cell(2),
            100.0 * x.blade_difference(),
            100.0 * x.blade_refinement(),
            x.periods,
            if x.settled { "" } else { " (unsettled)" }
        ));
    }
    s
}

/// `peaks.md`: every figure's peak table.
pub fn peaks_md(figs: &[FigureResult], plan: &SteadyPlan) -> String {
    let mut s = String::from("# Resonance peaks: sweep against the steady state\n\n");
    s.push_str(&plan_text(plan));
    s.push_str("\n\n");
    for f in figs {
        s.push_str(&format!("## {} — {}\n\n", f.preset.name, f.preset.title));
        s.push_str(&peaks_table_md(f));
        s.push('\n');
        let checks = checks_table_md(f);
        if !checks.is_empty() {
            s.push_str("Harmonic balance against the stepped sine:\n\n");
            s.push_str(&checks);
            s.push('\n');
        }
    }
    s
}

/// How the steady peaks were found, in words.
pub fn plan_text(plan: &SteadyPlan) -> String {
    format!(
        "{} Jaggedness: total variation of the sweep curve over that of a smooth single-peaked \
         curve through the same first, largest and last values (1 = smooth).",
        plan.text()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_response_that_never_moved_has_no_peak_in_the_table() {
        let none = Peak {
            f_hz: 0.0,
            a_m: 0.0,
        };
        assert_eq!(peak_md(none), "no peak");
        let p = Peak {
            f_hz: 112.5401,
            a_m: 1.23456e-3,
        };
        assert_eq!(peak_md(p), "1.2346 at 112.540");
        let tiny = Peak {
            f_hz: 111.75,
            a_m: 4.2731e-9,
        };
        assert_eq!(peak_md(tiny), "4.27e-6 at 111.750", "not 0.0000");
        let noise = Peak {
            f_hz: 112.441,
            a_m: 1.77e-18,
        };
        assert_eq!(peak_md(noise), "no peak", "a stuck contact's rounding");
    }

    #[test]
    fn refined_peak_finds_the_vertex_of_a_sampled_parabola() {
        let y = |x: f64| 2.0 - 3.0 * (x - 0.31) * (x - 0.31);
        let s: Vec<(f64, f64)> = [0.0, 0.1, 0.25, 0.4, 0.6]
            .iter()
            .map(|&x| (x, y(x)))
            .collect();
        let (x, v) = refined_peak(&s).unwrap();
        assert!(
            (x - 0.31).abs() < 1e-12 && (v - 2.0).abs() < 1e-12,
            "{x} {v}"
        );
        // At an end, or along a fold (neighbours out of order), the highest point itself.
        assert_eq!(refined_peak(&s[..2]), Some(s[1]));
        let fold = [(0.0, 1.0), (0.5, 3.0), (0.2, 2.0)];
        assert_eq!(refined_peak(&fold), Some((0.5, 3.0)));
        assert_eq!(refined_peak(&[]), None);
    }

    #[test]
    fn the_plain_sign_variant_replaces_true_stick_only() {
        let cases = [
            (Law::Coulomb, 0.0, true),
            (Law::Coulomb, 0.5, true),
            (Law::Modified, 0.0, true),
            (Law::Modified, 0.5, false),
            (Law::Sign, 0.0, false),
            (Law::Atan, 0.5, false),
            (Law::Tanh, 0.5, false),
        ];
        for (law, vr, variant) in cases {
            let p = Params {
                law,
                vr_m_s: vr,
                ..Params::default()
            };
            let v = plain_sign_variant(&p);
            assert_eq!(v.is_some(), variant, "{law:?}, vr = {vr}");
            if let Some(q) = v {
                assert_eq!((q.law, q.vr_m_s), (Law::Sign, vr));
            }
        }
    }
}
