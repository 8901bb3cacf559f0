//! The damper curve: the resonance peak of a couple or a wheel (its largest blade amplitude
//! over the band, and the frequency) against one parameter — the slip force Ft above all, or
//! kt, kc, the delay ratio, any numeric key — with the optimum (the value that gives the
//! lowest peak) refined between the grid's values (a real-valued key's), the free (Ft = 0) and fully stuck limits
//! when Ft is varied, each peak's stability, and optionally the distribution of the mistuned
//! wheels' peaks at each value.
//!
//! Each value's peak is the mistuning study's peak search ([`peak_as_set`]: a linear wheel by
//! its modes; a frictional one by a first-harmonic scout of the band, every maximum that can
//! be the highest solved again with the study's harmonics and refined at fixed frequency by
//! Brent's method), a tuned ring by its cyclic reduction. The values are independent and solved
//! in parallel. The optimum is refined by Brent's method in the parameter between the grid's
//! neighbours of its lowest value, every trial a peak search of its own.
//!
//! With mistuned samples the same K random blade patterns (the mistuning study's seeds) serve
//! every value, so the statistics change smoothly along the axis; each sample is the full
//! ring's balance, and its amplification factor is its peak over the tuned peak of the value.

pub mod study;
pub mod track;

use rayon::prelude::*;

use self::track::{Found, PeakFold, Tracker};

use super::map::Axis;
use super::mistuning::peak::{is_linear, judged, peak_as_set};
use super::mistuning::{MistuningSpec, Summary, WheelPeak, solve_sample};
use crate::model::params::{ParamError, Params};
use crate::preset::trim_num;
use crate::sim::hb::peak::maximise;
use crate::sim::run::RunError;

/// A bad damper-curve request; the message names the flag or key, the value and what is
/// allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct DamperError(pub String);

/// The slip force of the fully stuck limit [N]: the largest `ft` takes, far above any contact
/// force of the model's excitation.
pub const STUCK_FT_N: f64 = 1e4;

/// A damper-curve request: the wheel, the parameter axis and the mistuned samples per value.
#[derive(Debug, Clone)]
pub struct DamperSpec {
    /// The couple or wheel; `mistuning` and `seed` set the samples' draws.
    pub base: Params,
    /// The parameter and its values.
    pub axis: Axis,
    /// Mistuned wheels per value (0: the tuned curve alone).
    pub samples: usize,
}

/// The peak at one value of the parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct DamperPoint {
    /// The parameter's value.
    pub value: f64,
    /// The tuned wheel's peak, with its stability.
    pub peak: WheelPeak,
    /// The mistuned samples' AF statistics (peak over `peak.peak_m`), if any was solved.
    pub mistuned: Option<Summary>,
    /// Mistuned samples that could not be solved.
    pub failed: usize,
}

/// The lowest tuned peak along the axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// The parameter's value there.
    pub value: f64,
    /// The peak there.
    pub peak: WheelPeak,
    /// Whether it was refined between grid values (not at an end of the axis, nor on a
    /// whole-number key such as `eo`).
    pub refined: bool,
    /// Whether it is at an end of the axis (the lowest peak may lie beyond).
    pub at_end: bool,
}

/// The free (Ft = 0) and fully stuck (Ft = [`STUCK_FT_N`]) limits of a curve against Ft.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// The peak without friction.
    pub free: WheelPeak,
    /// The peak with every contact stuck.
    pub stuck: WheelPeak,
}

/// A damper curve.
#[derive(Debug, Clone, PartialEq)]
pub struct DamperCurve {
    /// The parameter's key.
    pub key: String,
    /// One point per value, in axis order.
    pub points: Vec<DamperPoint>,
    /// The lowest tuned peak.
    pub optimum: Optimum,
    /// The limits, when the key is `ft`.
    pub limits: Option<Limits>,
    /// The folds of the peak curve (where a resonance's maximum ends), in parameter order;
    /// empty where the peaks were searched per value.
    pub folds: Vec<PeakFold>,
    /// Whether the peaks were continued in the parameter ([`track`]) rather than searched
    /// afresh at every value (a whole-number key, or a wheel without friction).
    pub tracked: bool,
}

impl DamperCurve {
    /// The value whose mistuned 95th-percentile peak (AF p95 × the tuned peak) is the lowest
    /// on the grid, and that peak [m]; `None` without samples.
    pub fn mistuned_optimum(&self) -> Option<(f64, f64)> {
        self.points
            .iter()
            .filter_map(|p| {
                p.mistuned
                    .as_ref()
                    .map(|s| (p.value, s.p95 * p.peak.peak_m))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

impl DamperSpec {
    /// The base with the parameter at `value`.
    fn at(&self, value: f64) -> Result<Params, ParamError> {
        let mut p = self.base.clone();
        p.set(&self.axis.key, &value.to_string())?;
        p.validate()?;
        Ok(p)
    }

    /// The mistuning study of `value` (tuned wheels have none).
    fn study(&self, value: f64) -> Result<Option<MistuningSpec>, DamperError> {
        if self.samples == 0 {
            return Ok(None);
        }
        let p = self.at(value).map_err(|e| DamperError(e.to_string()))?;
        MistuningSpec::new(p, String::new(), self.samples)
            .map(Some)
            .map_err(|e| DamperError(e.0))
    }

    /// Checks the request and every value's parameters (and its mistuning study) before
    /// anything runs: at least two values, and samples only on a mistuned wheel.
    pub fn check(&self) -> Result<(), DamperError> {
        if self.axis.values.len() < 2 {
            return Err(DamperError(format!(
                "--vary {}={}: a damper curve needs at least two values",
                self.axis.key, self.axis.spec
            )));
        }
        if self.samples > 0 && self.base.mistuning == 0.0 {
            return Err(DamperError(
                "--samples: mistuning is 0, so every sample would be the tuned wheel; set \
                 mistuning > 0 (e.g. --set mistuning=0.03)"
                    .into(),
            ));
        }
        for &v in &self.axis.values {
            let p = self.at(v).map_err(|e| {
                DamperError(format!("--vary {} = {}: {e}", self.axis.key, trim_num(v)))
            })?;
            super::mistuning::peak::check(&p).map_err(|e| DamperError(e.to_string()))?;
            self.study(v)?;
        }
        Ok(())
    }

    /// The tuned wheel at `value`: the base's mistuning (which the samples draw) and explicit
    /// blade deviations set aside.
    pub(crate) fn tuned(&self, value: f64) -> Result<Params, RunError> {
        let mut p = self.at(value)?;
        p.mistuning = 0.0;
        p.deltas = None;
        Ok(p)
    }

    /// The tuned peak at `value`, searched afresh ([`peak_as_set`]).
    pub(crate) fn peak(&self, value: f64) -> Result<WheelPeak, RunError> {
        peak_as_set(&self.tuned(value)?)
    }

    /// Whether the axis's key takes whole numbers only (`eo`, `blades`).
    fn whole(&self) -> bool {
        crate::model::params::spec(&self.axis.key)
            .is_some_and(|s| matches!(s.kind, crate::model::params::Kind::Int { .. }))
    }

    /// Whether the tuned peaks are continued in the parameter: a real-valued key and a
    /// wheel with friction at some value.
    pub(crate) fn tracks(&self) -> Result<bool, RunError> {
        if self.whole() {
            return Ok(false);
        }
        for &v in &self.axis.values {
            if !is_linear(&self.tuned(v)?) {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// The tuned peak of value `i` from the tracked maxima there (the highest, judged), or
    /// searched afresh where the wheel is linear there or no maximum was found.
    pub(crate) fn tracked_peak(
        &self,
        tracker: &mut Tracker,
        value: f64,
        found: &[Found],
    ) -> Result<WheelPeak, RunError> {
        let q = self.tuned(value)?;
        let best = found
            .iter()
            .max_by(|a, b| a.point.point.amp_m[a.blade].total_cmp(&b.point.point.amp_m[b.blade]));
        match (is_linear(&q), best, tracker.balance_at(value)) {
            (false, Some(f), Some(hb)) => Ok(judged(&q, hb, &f.point)),
            _ => peak_as_set(&q),
        }
    }

    /// Runs the curve (a request [`DamperSpec::check`] passed): every value's tuned peak (and
    /// its samples) in parallel, then the optimum's refinement and the limits. `done` is called
    /// (from any thread) as each job (a value's tuned peak, or one sample) finishes.
    pub fn run(&self, done: &(dyn Fn() + Sync)) -> Result<DamperCurve, RunError> {
        let values = &self.axis.values;
        let tracking = self.tracks()?;
        let (tuned, found, folds) = if tracking {
            let mut tracker = Tracker::new(self.clone())?.run(done);
            let at = tracker.found().at.clone();
            let tuned: Vec<WheelPeak> = values
                .iter()
                .zip(&at)
                .map(|(&v, f)| self.tracked_peak(&mut tracker, v, f))
                .collect::<Result<_, _>>()?;
            let mut folds = tracker.found().folds.clone();
            folds.sort_by(|a, b| a.value.total_cmp(&b.value));
            (tuned, Some((tracker, at)), folds)
        } else {
            let tuned: Vec<WheelPeak> = values
                .par_iter()
                .map(|&v| {
                    let r = self.peak(v);
                    done();
                    r
                })
                .collect::<Result<_, _>>()?;
            (tuned, None, Vec::new())
        };
        let studies: Vec<Option<MistuningSpec>> = values
            .iter()
            .map(|&v| self.study(v).ok().flatten())
            .collect();
        let jobs: Vec<(usize, usize)> = (0..values.len())
            .flat_map(|i| (0..self.samples).map(move |s| (i, s)))
            .collect();
        let results: Vec<Option<(f64, f64, Option<bool>)>> = jobs
            .par_iter()
            .map(|&(i, s)| {
                // A value whose study does not stand (not checked) has its samples failed.
                let r = studies[i]
                    .as_ref()
                    .and_then(|spec| solve_sample(spec, tuned[i].peak_m, s).outcome.ok());
                done();
                r.map(|x| (x.af, x.ipr, x.peak.verdict.stable))
            })
            .collect();
        let points: Vec<DamperPoint> = (0..values.len())
            .map(|i| {
                let mine = &results[i * self.samples..(i + 1) * self.samples];
                let ok: Vec<(f64, f64, Option<bool>)> = mine.iter().filter_map(|v| *v).collect();
                DamperPoint {
                    value: values[i],
                    peak: tuned[i].clone(),
                    mistuned: Summary::of(&ok),
                    failed: mine.len() - ok.len(),
                }
            })
            .collect();
        let optimum = self.optimum(&points, found)?;
        let limits = match self.axis.key.as_str() {
            "ft" => Some(Limits {
                free: self.peak(0.0)?,
                stuck: self.peak(STUCK_FT_N)?,
            }),
            _ => None,
        };
        Ok(DamperCurve {
            key: self.axis.key.clone(),
            points,
            optimum,
            limits,
            folds,
            tracked: tracking,
        })
    }

    /// The lowest tuned peak: the grid's lowest, refined by Brent's method between its
    /// neighbours where it is inside the axis (the lowest trial kept; a trial whose peak
    /// search fails counts as no lower). Each trial's peak is the tracked maxima of the
    /// grid's lowest continued to the trial value where the peaks were tracked, else searched
    /// afresh.
    fn optimum(
        &self,
        points: &[DamperPoint],
        mut tracked: Option<(Tracker, Vec<Vec<Found>>)>,
    ) -> Result<Optimum, RunError> {
        let i = (0..points.len())
            .min_by(|&a, &b| points[a].peak.peak_m.total_cmp(&points[b].peak.peak_m))
            .expect("at least two values");
        let at_end = i == 0 || i + 1 == points.len();
        let grid = Optimum {
            value: points[i].value,
            peak: points[i].peak.clone(),
            refined: false,
            at_end,
        };
        if at_end || self.whole() {
            return Ok(grid);
        }
        let mut best = grid;
        let mut trial = |v: f64| -> f64 {
            let peak = match tracked.as_mut() {
                Some((tracker, at)) => {
                    let q = self.tuned(v);
                    match (q, tracker.peak_at(v, &at[i])) {
                        (Ok(q), Some(pt)) if !is_linear(&q) => match tracker.balance_at(v) {
                            Some(hb) => Ok(judged(&q, hb, &pt)),
                            None => self.peak(v),
                        },
                        _ => self.peak(v),
                    }
                }
                None => self.peak(v),
            };
            match peak {
                Ok(pk) => {
                    let a = pk.peak_m;
                    if a < best.peak.peak_m {
                        best = Optimum {
                            value: v,
                            peak: pk,
                            refined: true,
                            at_end: false,
                        };
                    }
                    -a
                }
                Err(_) => f64::NEG_INFINITY,
            }
        };
        let (a, b, c) = (points[i - 1].value, points[i].value, points[i + 1].value);
        maximise(&mut trial, a, b, c, -points[i].peak.peak_m);
        best.refined = true;
        Ok(best)
    }
}

/// The curve's CSV: one row per value (the columns of the samples' statistics only with
/// samples).
pub fn to_csv(curve: &DamperCurve, samples: usize) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        curve.key.as_str(),
        "peak_m",
        "f_hz",
        "blade",
        "stable",
        "multiplier",
        "event",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if samples > 0 {
        header.extend(
            [
                "samples", "failed", "mean_m", "p95_m", "max_m", "af_mean", "af_p95", "af_max",
            ]
            .iter()
            .map(|s| s.to_string()),
        );
    }
    w.write_record(&header).expect("memory");
    let width = header.len();
    let mut folds = curve.folds.iter().peekable();
    let ascending = curve.points.first().map(|p| p.value) <= curve.points.last().map(|p| p.value);
    let before = |f: &PeakFold, v: f64| if ascending { f.value < v } else { f.value > v };
    for p in &curve.points {
        while let Some(f) = folds.next_if(|f| before(f, p.value)) {
            w.write_record(fold_row(f, width)).expect("memory");
        }
        let v = &p.peak.verdict;
        let mut r = vec![
            p.value.to_string(),
            p.peak.peak_m.to_string(),
            p.peak.f_hz.to_string(),
            (p.peak.blade + 1).to_string(),
            crate::sim::hb::verdict_word(v.stable, v.neutral),
            crate::sim::hb::multiplier_text(v.multiplier),
            String::new(),
        ];
        if samples > 0 {
            let s = p.mistuned.as_ref();
            let stat = |f: fn(&Summary) -> f64, scale: f64| {
                s.map_or(String::new(), |s| (f(s) * scale).to_string())
            };
            let tuned = p.peak.peak_m;
            r.extend([
                s.map_or(0, |s| s.samples).to_string(),
                p.failed.to_string(),
                stat(|s| s.mean, tuned),
                stat(|s| s.p95, tuned),
                stat(|s| s.max, tuned),
                stat(|s| s.mean, 1.0),
                stat(|s| s.p95, 1.0),
                stat(|s| s.max, 1.0),
            ]);
        }
        w.write_record(&r).expect("memory");
    }
    for f in folds {
        w.write_record(fold_row(f, width)).expect("memory");
    }
    w.into_inner().expect("memory")
}

/// A fold's CSV row: the value, the blade's amplitude and frequency there, the blade, the
/// event `fold`, the other columns empty.
fn fold_row(f: &PeakFold, width: usize) -> Vec<String> {
    let mut r = vec![
        f.value.to_string(),
        f.peak_m.to_string(),
        f.f_hz.to_string(),
        (f.blade + 1).to_string(),
        String::new(),
        String::new(),
        if f.appears {
            "fold_appears"
        } else {
            "fold_ends"
        }
        .to_string(),
    ];
    r.resize(width, String::new());
    r
}

/// The answer in words: the optimum, the limits and the mistuned optimum, one line each.
pub fn summary_text(curve: &DamperCurve) -> String {
    let mm = |m: f64| m * 1e3;
    let o = &curve.optimum;
    let mut s = format!(
        "optimum{}: {} = {} -> peak {:.4} mm at {:.4} Hz (blade {}, {})\n",
        match (o.at_end, o.refined) {
            (true, _) => " (an end of the axis)",
            (false, false) => " (on the grid of whole numbers)",
            (false, true) => "",
        },
        curve.key,
        trim_num(o.value),
        mm(o.peak.peak_m),
        o.peak.f_hz,
        o.peak.blade + 1,
        verdict_text(&o.peak),
    );
    if let Some(l) = &curve.limits {
        s += &format!(
            "free (ft = 0): peak {:.4} mm at {:.4} Hz; fully stuck (ft = {STUCK_FT_N}): peak {:.4} \
             mm at {:.4} Hz\n",
            mm(l.free.peak_m),
            l.free.f_hz,
            mm(l.stuck.peak_m),
            l.stuck.f_hz
        );
    }
    for f in &curve.folds {
        s += &format!(
            "fold of the peak curve: {} = {} (blade {}'s maximum at {:.4} Hz, {:.4} mm, {} there)\n",
            curve.key,
            trim_num(f.value),
            f.blade + 1,
            f.f_hz,
            mm(f.peak_m),
            if f.appears { "appears" } else { "ends" }
        );
    }
    if let Some((v, p95)) = curve.mistuned_optimum() {
        s += &format!(
            "mistuned optimum (lowest 95th-percentile peak on the grid): {} = {} -> {:.4} mm\n",
            curve.key,
            trim_num(v),
            mm(p95)
        );
    }
    s
}

/// A peak's verdict in words.
fn verdict_text(p: &WheelPeak) -> String {
    match p.verdict.stable {
        Some(true) if p.verdict.neutral => format!(
            "stable, |mu| {:.6} beside contacts stuck all period",
            p.verdict.multiplier
        ),
        Some(true) => format!("stable, |mu| {:.6}", p.verdict.multiplier),
        Some(false) => format!("UNSTABLE, |mu| {:.6}", p.verdict.multiplier),
        None => "not judged".into(),
    }
}
