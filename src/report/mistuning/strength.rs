//! AF statistics against the mistuning strength: for each disk coupling kc, the wheel without
//! friction (Ft = 0, linear) and with its friction, K samples at each strength. The same K
//! random patterns z_j serve every strength (δ_j = mistuning·z_j), so the curves are smooth in
//! the strength rather than redrawn at each.

use rayon::prelude::*;

use super::{MistuningError, MistuningSpec, Summary, solve_sample, tuned_peak};
use crate::model::params::Params;
use crate::sim::run::RunError;

/// A strength sweep: the wheel, the strengths, the couplings and the samples per point.
#[derive(Debug, Clone)]
pub struct StrengthSpec {
    /// The wheel (its Ft is the frictional family's).
    pub base: Params,
    /// Mistuning strengths (standard deviations of δ).
    pub strengths: Vec<f64>,
    /// Disk couplings kc [N/m].
    pub couplings: Vec<f64>,
    /// Samples per point.
    pub samples: usize,
}

/// One point of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct StrengthPoint {
    /// kc [N/m].
    pub kc_n_m: f64,
    /// Ft [N] (0: the linear family).
    pub ft_n: f64,
    /// Mistuning strength.
    pub mistuning: f64,
    /// Tuned peak of this kc and Ft [m].
    pub tuned_peak_m: f64,
    /// Samples that failed.
    pub failed: usize,
    /// Their statistics (`None` if none was solved).
    pub summary: Option<Summary>,
}

impl StrengthSpec {
    /// The families: (kc, Ft) for each coupling, linear (Ft = 0) first, then with the base's
    /// friction (if it has any; Ft is then the first contact's).
    pub fn families(&self) -> Vec<(f64, f64)> {
        let ft = self.base.ft_n[0].max(self.base.ft_n[1]);
        let mut f = Vec::new();
        for &kc in &self.couplings {
            f.push((kc, 0.0));
            if ft > 0.0 {
                f.push((kc, self.base.ft_n[0]));
            }
        }
        f
    }

    fn study(&self, kc: f64, ft: f64, mistuning: f64) -> Result<MistuningSpec, MistuningError> {
        let mut p = self.base.clone();
        let bad = |e: crate::model::params::ParamError| MistuningError(e.to_string());
        p.set("kc", &kc.to_string()).map_err(bad)?;
        p.set("mistuning", &mistuning.to_string()).map_err(bad)?;
        if ft == 0.0 {
            p.set("ft", "0").map_err(bad)?;
        }
        MistuningSpec::new(p, String::new(), self.samples)
    }

    /// Checks every point's study before anything runs.
    pub fn check(&self) -> Result<(), MistuningError> {
        if self.strengths.is_empty() || self.couplings.is_empty() {
            return Err(MistuningError(
                "a strength sweep needs at least one strength and one kc".into(),
            ));
        }
        for (kc, ft) in self.families() {
            for &m in &self.strengths {
                self.study(kc, ft, m)?;
            }
        }
        Ok(())
    }

    /// Runs the sweep, all samples of all points in parallel; points family by family, each
    /// family's in strength order. `done` is called (from any thread) as each sample finishes.
    pub fn run(&self, done: &(dyn Fn() + Sync)) -> Result<Vec<StrengthPoint>, RunError> {
        let families = self.families();
        let tuned: Vec<f64> = families
            .par_iter()
            .map(|&(kc, ft)| {
                let s = self.study(kc, ft, 0.0).expect("checked");
                tuned_peak(&s).map(|p| p.peak_m)
            })
            .collect::<Result<_, _>>()?;
        // Each point's study once (checking it builds a harmonic balance), not once a sample.
        let points: Vec<(usize, f64, MistuningSpec)> = (0..families.len())
            .flat_map(|f| self.strengths.iter().map(move |&m| (f, m)))
            .map(|(f, m)| {
                let (kc, ft) = families[f];
                (f, m, self.study(kc, ft, m).expect("checked"))
            })
            .collect();
        let jobs: Vec<(usize, usize)> = (0..points.len())
            .flat_map(|p| (0..self.samples).map(move |s| (p, s)))
            .collect();
        // In job order: each point's samples are one chunk.
        let results: Vec<Option<(f64, f64, Option<bool>)>> = jobs
            .par_iter()
            .map(|&(pi, s)| {
                let (f, _, spec) = &points[pi];
                let r = solve_sample(spec, tuned[*f], s);
                done();
                r.outcome.ok().map(|x| (x.af, x.ipr, x.peak.verdict.stable))
            })
            .collect();
        Ok(points
            .iter()
            .zip(results.chunks(self.samples))
            .map(|(&(f, m, _), mine)| {
                let ok: Vec<(f64, f64, Option<bool>)> = mine.iter().filter_map(|v| *v).collect();
                StrengthPoint {
                    kc_n_m: families[f].0,
                    ft_n: families[f].1,
                    mistuning: m,
                    tuned_peak_m: tuned[f],
                    failed: mine.len() - ok.len(),
                    summary: Summary::of(&ok),
                }
            })
            .collect())
    }
}

/// The sweep's CSV: one row per point.
pub fn to_csv(points: &[StrengthPoint]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec![
        "kc_n_m",
        "ft_n",
        "mistuning",
        "samples",
        "failed",
        "tuned_peak_m",
    ];
    header.extend(super::stats::COLUMNS);
    w.write_record(&header).expect("memory");
    for p in points {
        let mut r = vec![
            p.kc_n_m.to_string(),
            p.ft_n.to_string(),
            p.mistuning.to_string(),
            p.summary.as_ref().map_or(0, |s| s.samples).to_string(),
            p.failed.to_string(),
            p.tuned_peak_m.to_string(),
        ];
        r.extend(super::stats::fields(p.summary.as_ref()));
        w.write_record(&r).expect("memory");
    }
    w.into_inner().expect("memory")
}
