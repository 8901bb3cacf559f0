//! Reproduction of the paper: resonance peaks from sweeps and from the stepped-sine steady state,
//! the `reproduce` run over every preset, parameter maps and the generated report.

pub mod doc;
pub mod map;

use crate::figure::responses;
use crate::model::friction::Law;
use crate::model::params::{Model, Params};
use crate::preset::Preset;
use crate::sim::PeriodPoint;
use crate::sim::run::{RunError, RunOutput, run_typed};
use crate::sim::steady::SteadyPoint;
use crate::sim::{Steady, Sweep};

/// A resonance peak: the largest amplitude of one response and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Frequency of the maximum [Hz].
    pub f_hz: f64,
    /// Maximum amplitude [m].
    pub a_m: f64,
}

/// The peaks of the three panel responses (a1, a2, arel or a3) of a sweep.
pub fn sweep_peaks(model: Model, pts: &[PeriodPoint]) -> [Peak; 3] {
    let mut best = [Peak {
        f_hz: 0.0,
        a_m: 0.0,
    }; 3];
    for p in pts {
        let r = responses(model, p);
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

/// [`sweep_peaks`] of a smooth curve (a harmonic-balance continuation), each refined to the
/// vertex of the parabola through the highest point and its two neighbours in (f, a), where
/// that vertex lies between them.
pub fn refined_peaks(model: Model, pts: &[PeriodPoint]) -> [Peak; 3] {
    let mut best = sweep_peaks(model, pts);
    for (k, peak) in best.iter_mut().enumerate() {
        let Some(i) = pts
            .iter()
            .position(|p| responses(model, p)[k] == peak.a_m && p.f_hz == peak.f_hz)
        else {
            continue;
        };
        if i == 0 || i + 1 >= pts.len() {
            continue;
        }
        let (x0, x1, x2) = (pts[i - 1].f_hz, pts[i].f_hz, pts[i + 1].f_hz);
        let (y0, y1, y2) = (
            responses(model, &pts[i - 1])[k],
            responses(model, &pts[i])[k],
            responses(model, &pts[i + 1])[k],
        );
        // Vertex of the parabola through three points (divided differences).
        let d01 = (y1 - y0) / (x1 - x0);
        let d12 = (y2 - y1) / (x2 - x1);
        let c2 = (d12 - d01) / (x2 - x0);
        // A maximum (c2 < 0, false for NaN) between ordered neighbours only.
        let concave = c2 < 0.0;
        if !(concave && x0 < x1 && x1 < x2) {
            continue;
        }
        let xv = 0.5 * (x0 + x1) - d01 / (2.0 * c2);
        if xv <= x0 || xv >= x2 {
            continue;
        }
        let yv = y0 + d01 * (xv - x0) + c2 * (xv - x0) * (xv - x1);
        if yv >= y1 && yv <= 1.01 * y1 {
            *peak = Peak { f_hz: xv, a_m: yv };
        }
    }
    best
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

/// How the stepped-sine peak search samples frequencies around a sweep's peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyPlan {
    /// Half-width of the coarse window around each response's sweep peak [Hz].
    pub half_width_hz: f64,
    /// Coarse step [Hz].
    pub coarse_step_hz: f64,
    /// Half-width of the fine window around the coarse maximum [Hz]; 0 skips the fine stage.
    pub fine_half_hz: f64,
    /// Fine step [Hz].
    pub fine_step_hz: f64,
    /// Settling tolerance (the engine's `tol`).
    pub tol: f64,
    /// Cap on periods per frequency (the engine's `max_periods`).
    pub max_periods: u64,
}

impl SteadyPlan {
    /// The plan `reproduce` uses: ±0.1 Hz at 0.01 Hz, then ±0.01 Hz at 0.002 Hz, and a parabola
    /// through the three highest fine points.
    pub const FULL: SteadyPlan = SteadyPlan {
        half_width_hz: 0.1,
        coarse_step_hz: 0.01,
        fine_half_hz: 0.01,
        fine_step_hz: 0.002,
        tol: 1e-5,
        max_periods: 6000,
    };
    /// A cheap plan for tests (`--quick`).
    pub const QUICK: SteadyPlan = SteadyPlan {
        half_width_hz: 0.04,
        coarse_step_hz: 0.02,
        fine_half_hz: 0.0,
        fine_step_hz: 0.01,
        tol: 1e-3,
        max_periods: 400,
    };
}

/// The stepped-sine peaks of the three responses, with how well the points settled.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyPeaks {
    /// Peak of each response.
    pub peaks: [Peak; 3],
    /// Frequencies held in all.
    pub points: usize,
    /// How many of them reached `max_periods` without settling.
    pub unsettled: usize,
}

fn steady_window(p: &Params, lo: f64, hi: f64, step: f64, plan: &SteadyPlan) -> Params {
    // Stay within the figure's own frequency range.
    let (a, b) = (p.f_start_hz.min(p.f_end_hz), p.f_start_hz.max(p.f_end_hz));
    let (lo, hi) = (lo.clamp(a, b), hi.clamp(a, b));
    let mut q = p.clone();
    q.direction = crate::model::params::Direction::Up;
    q.f_start_hz = lo.max(1e-3);
    q.f_end_hz = hi.max(q.f_start_hz);
    q.f_step_hz = step;
    q.tol = plan.tol;
    q.max_periods = plan.max_periods;
    q
}

fn run_steady(q: &Params) -> Result<Vec<SteadyPoint>, RunError> {
    run_typed(q, Steady::new)
}

/// Merges overlapping intervals.
fn merge_intervals(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (lo, hi) in v {
        match out.last_mut() {
            Some(last) if lo <= last.1 + 1e-9 => last.1 = last.1.max(hi),
            _ => out.push((lo, hi)),
        }
    }
    out
}

/// The stepped-sine peaks of `p` near the given sweep peaks: a coarse window around each
/// response's sweep peak, then a fine window around each coarse maximum, and a parabola through
/// the highest fine point and its neighbours.
pub fn steady_peaks(
    p: &Params,
    around: &[Peak; 3],
    plan: &SteadyPlan,
) -> Result<SteadyPeaks, RunError> {
    let model = p.model;
    let mut all: Vec<SteadyPoint> = Vec::new();
    let wins: Vec<(f64, f64)> = around
        .iter()
        .filter(|pk| pk.a_m > 0.0)
        .map(|pk| (pk.f_hz - plan.half_width_hz, pk.f_hz + plan.half_width_hz))
        .collect();
    let (fa, fb) = (p.f_start_hz.min(p.f_end_hz), p.f_start_hz.max(p.f_end_hz));
    let mut intervals: Vec<(f64, f64)> = merge_intervals(wins)
        .into_iter()
        .map(|(lo, hi)| (lo.max(fa), hi.min(fb)))
        .collect();
    for &(lo, hi) in &intervals {
        all.extend(run_steady(&steady_window(
            p,
            lo,
            hi,
            plan.coarse_step_hz,
            plan,
        ))?);
    }
    // A sweep lags the stationary response, so the true peak may lie outside its window: while
    // a response's maximum sits on the edge of the window it came from, extend that window past
    // the edge (each window on its own: a response that peaks at the start of the range must
    // not hide another window's edge).
    let w = 2.0 * plan.half_width_hz;
    for _ in 0..4 {
        let best = best_points(model, &all);
        let at = |f: f64| {
            best.iter()
                .flatten()
                .any(|b| (b - f).abs() < plan.coarse_step_hz / 2.0)
        };
        let mut grown = false;
        for iv in intervals.iter_mut() {
            let (lo, hi) = *iv;
            if at(lo) && lo - plan.coarse_step_hz >= fa - 1e-9 {
                let new_lo = (lo - w).max(fa);
                all.extend(run_steady(&steady_window(
                    p,
                    new_lo,
                    lo - plan.coarse_step_hz,
                    plan.coarse_step_hz,
                    plan,
                ))?);
                iv.0 = new_lo;
                grown = true;
            }
            if at(hi) && hi + plan.coarse_step_hz <= fb + 1e-9 {
                let new_hi = (hi + w).min(fb);
                all.extend(run_steady(&steady_window(
                    p,
                    hi + plan.coarse_step_hz,
                    new_hi,
                    plan.coarse_step_hz,
                    plan,
                ))?);
                iv.1 = new_hi;
                grown = true;
            }
        }
        if !grown {
            break;
        }
    }
    let coarse_best = best_points(model, &all);
    let mut fine: [Vec<SteadyPoint>; 3] = Default::default();
    if plan.fine_half_hz > 0.0 {
        let mut done: Vec<(f64, usize)> = Vec::new();
        for k in 0..3 {
            let Some(fc) = coarse_best[k] else { continue };
            if let Some(&(_, j)) = done.iter().find(|(f, _)| (f - fc).abs() < 1e-9) {
                fine[k] = fine[j].clone();
                continue;
            }
            let q = steady_window(
                p,
                fc - plan.fine_half_hz,
                fc + plan.fine_half_hz,
                plan.fine_step_hz,
                plan,
            );
            fine[k] = run_steady(&q)?;
            all.extend(fine[k].iter().cloned());
            done.push((fc, k));
        }
    }
    let mut peaks = [Peak {
        f_hz: 0.0,
        a_m: 0.0,
    }; 3];
    for k in 0..3 {
        let from_all = all
            .iter()
            .map(|s| (s.point.f_hz, responses(model, &s.point)[k]))
            .fold(
                Peak {
                    f_hz: 0.0,
                    a_m: 0.0,
                },
                |b, (f, a)| {
                    if a > b.a_m {
                        Peak { f_hz: f, a_m: a }
                    } else {
                        b
                    }
                },
            );
        peaks[k] = refine(model, k, &fine[k])
            .filter(|r| r.a_m >= from_all.a_m)
            .unwrap_or(from_all);
    }
    Ok(SteadyPeaks {
        peaks,
        points: all.len(),
        unsettled: all.iter().filter(|s| !s.settled).count(),
    })
}

fn best_points(model: Model, pts: &[SteadyPoint]) -> [Option<f64>; 3] {
    let mut best: [Option<(f64, f64)>; 3] = [None; 3];
    for s in pts {
        let r = responses(model, &s.point);
        for k in 0..3 {
            if r[k] > 0.0 && best[k].is_none_or(|(_, a)| r[k] > a) {
                best[k] = Some((s.point.f_hz, r[k]));
            }
        }
    }
    best.map(|b| b.map(|(f, _)| f))
}

/// The vertex of the parabola through the highest interior point of an evenly spaced run and
/// its two neighbours.
fn refine(model: Model, k: usize, pts: &[SteadyPoint]) -> Option<Peak> {
    let ys: Vec<f64> = pts.iter().map(|s| responses(model, &s.point)[k]).collect();
    let (i, _) = ys.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    if i == 0 || i + 1 >= ys.len() {
        return None;
    }
    let (y0, y1, y2) = (ys[i - 1], ys[i], ys[i + 1]);
    let h = pts[i + 1].point.f_hz - pts[i].point.f_hz;
    let denom = y0 - 2.0 * y1 + y2;
    if denom >= 0.0 {
        return None;
    }
    let d = 0.5 * (y0 - y2) / denom;
    Some(Peak {
        f_hz: pts[i].point.f_hz + d * h,
        a_m: y1 - 0.25 * (y0 - y2) * d,
    })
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
    /// Peaks of the stepped-sine steady state.
    pub steady: SteadyPeaks,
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
            element: self.preset.base.model == Model::Element,
            runs: self
                .curves
                .iter()
                .map(|c| c.value.as_str())
                .zip(outs.iter())
                .collect(),
        };
        crate::export::csv::to_csv(&table)
    }

    /// The figure, each curve decimated to at most `buckets` min/max pairs.
    pub fn figure(&self, offset_mm: f64, buckets: usize) -> crate::figure::Figure {
        let pts: Vec<Vec<PeriodPoint>> = self
            .curves
            .iter()
            .map(|c| decimate(self.preset.base.model, &c.sweep, buckets))
            .collect();
        let refs: Vec<&[PeriodPoint]> = pts.iter().map(|v| v.as_slice()).collect();
        crate::figure::from_sweeps(&self.preset, &refs, offset_mm)
    }
}

/// Keeps, in each of `buckets` runs of consecutive points, the points holding the minimum and
/// the maximum of each response, so that peaks and the envelope of jumpy curves survive.
pub fn decimate(model: Model, pts: &[PeriodPoint], buckets: usize) -> Vec<PeriodPoint> {
    if buckets == 0 || pts.len() <= 2 * buckets {
        return pts.to_vec();
    }
    let size = pts.len().div_ceil(buckets);
    let mut out = Vec::new();
    for chunk in pts.chunks(size) {
        let mut keep: Vec<usize> = Vec::new();
        for k in 0..3 {
            let vals: Vec<f64> = chunk.iter().map(|p| responses(model, p)[k]).collect();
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

/// Runs one curve: its sweep, the sweep's peaks, and the steady peaks around them.
pub fn run_curve(
    preset: &Preset,
    member: usize,
    plan: &SteadyPlan,
) -> Result<CurveResult, RunError> {
    let m = &preset.members[member];
    let sweep = run_typed(&m.params, Sweep::new)?;
    let model = m.params.model;
    let sp = sweep_peaks(model, &sweep);
    let steady = steady_peaks(&m.params, &sp, plan)?;
    let mut jag = [1.0; 3];
    for k in 0..3 {
        let v: Vec<f64> = sweep.iter().map(|p| responses(model, p)[k]).collect();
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
        if p.model == Model::Element {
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
                .map(|curves| FigureResult {
                    preset: presets[j.figure].clone(),
                    curves,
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
    "steady_unsettled",
    "jaggedness",
];

/// `peaks.csv`: one row per curve and response.
pub fn peaks_csv(figs: &[FigureResult]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(PEAKS_HEADER).expect("memory");
    for fig in figs {
        let names = crate::figure::response_names(fig.preset.base.model);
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
                    c.steady.points.to_string(),
                    c.steady.unsettled.to_string(),
                    format!("{:.2}", c.jaggedness[k]),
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
    let names = crate::figure::response_names(fig.preset.base.model);
    let mut s = String::from(
        "| curve | response | sweep peak [mm] at f [Hz] | steady peak [mm] at f [Hz] | sweep vs steady | jaggedness | steady unsettled |\n|---|---|---|---|---|---|---|\n",
    );
    for c in &fig.curves {
        for k in 0..3 {
            let (a, b) = (c.sweep_peaks[k], c.steady.peaks[k]);
            s.push_str(&format!(
                "| {} | {} | {:.4} at {:.3} | {:.4} at {:.3} | {:+.1} % | {:.1} | {}/{} |\n",
                c.label,
                names[k],
                a.a_m * 1e3,
                a.f_hz,
                b.a_m * 1e3,
                b.f_hz,
                pct(a.a_m, b.a_m),
                c.jaggedness[k],
                c.steady.unsettled,
                c.steady.points
            ));
        }
    }
    s
}

/// `peaks.md`: every figure's peak table.
pub fn peaks_md(figs: &[FigureResult], plan: &SteadyPlan) -> String {
    let mut s = String::from("# Resonance peaks: sweep against stepped-sine steady state\n\n");
    s.push_str(&plan_text(plan));
    s.push_str("\n\n");
    for f in figs {
        s.push_str(&format!("## {} — {}\n\n", f.preset.name, f.preset.title));
        s.push_str(&peaks_table_md(f));
        s.push('\n');
    }
    s
}

/// How the steady peaks were found, in words.
pub fn plan_text(plan: &SteadyPlan) -> String {
    let fine = if plan.fine_half_hz > 0.0 {
        format!(
            ", then ±{} Hz at {} Hz around each coarse maximum and a parabola through the highest \
             fine point and its neighbours",
            plan.fine_half_hz, plan.fine_step_hz
        )
    } else {
        String::new()
    };
    format!(
        "Steady peaks: stepped sine only near the sweep's peak of each response (±{} Hz at {} Hz{}), \
         each frequency held until the stroboscopic amplitudes change by less than {:e} over {} \
         windows, at most {} periods. Jaggedness: total variation of the sweep curve over that of \
         a smooth single-peaked curve through the same first, largest and last values (1 = smooth).",
        plan.half_width_hz,
        plan.coarse_step_hz,
        fine,
        plan.tol,
        crate::sim::steady::SETTLED_WINDOWS,
        plan.max_periods
    )
}

#[cfg(test)]
mod tests {
    use super::*;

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
