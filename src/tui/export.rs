//! The explorer's CSV export: every curve on the chart, in the command line's columns (the
//! curves' channels, [`crate::export::csv`]); in the mistuning view the study's samples and
//! summary, as `mistuning` writes them; and file names that are never taken twice.

use std::path::{Path, PathBuf};

use crate::export::csv::{point_row, union};
use crate::model::topology;

use super::curves::{Curve, curve_labels};
use super::mistuning::MistuningState;
use crate::report::mistuning::MistuningSpec;
use crate::report::mistuning::files::{self, StudyInfo};

/// CSV of `curves` (the kept ones, the ghost and the current one, as on the chart), units in
/// the column names: each curve's sweep rows (`study` = sweep), then its steady-state rows in
/// continuation order (`study` = hb, with `stable` 1 or 0). The amplitude columns are what the
/// curves keep ([`Channels::kept`](crate::model::channel::Channels::kept)): `run`'s for a
/// couple, a ring's amax and arel_max. Curves of several models share the widest one's
/// columns and any others' after them; a curve leaves what it has not empty (direct
/// contact's a3 among element curves, a ring's a1), and every curve gives amax and arel_max.
pub fn curves_csv(curves: &[&Curve]) -> Vec<u8> {
    let labels = curve_labels(&curves.iter().map(|c| &c.params).collect::<Vec<_>>());
    let channels: Vec<_> = curves
        .iter()
        .map(|c| topology::channels(&c.params))
        .collect();
    let columns = union(&channels, |c| &c.kept);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = ["curve", "label", "model", "study", "f_hz"]
        .map(String::from)
        .to_vec();
    header.extend(columns.iter().map(|c| c.column()));
    header.push("stable".into());
    w.write_record(&header).expect("memory");
    for (i, ((c, label), own)) in curves.iter().zip(&labels).zip(&channels).enumerate() {
        let sweep = c.points.iter().map(|p| (p, "sweep", None));
        let steady = c.steady.iter().map(|q| (&q.point, "hb", q.stable));
        for (p, study, stable) in sweep.chain(steady) {
            let mut row = vec![
                (i + 1).to_string(),
                label.clone(),
                c.params.model.name().to_string(),
                study.to_string(),
            ];
            row.extend(point_row(p, &own.kept, own.blades, &columns));
            row.push(stable.map(|s| u8::from(s).to_string()).unwrap_or_default());
            w.write_record(&row).expect("memory");
        }
    }
    w.into_inner().expect("memory")
}

/// The mistuning view's study as the command line writes it: the samples' CSV (those solved
/// so far, in order, after the study's info line) and the summary CSV of them; `None` before
/// the tuned peak is known.
pub fn mistuning_csv(state: &MistuningState) -> Option<(Vec<u8>, Vec<u8>)> {
    let params = state.params.as_ref()?;
    let Some(Ok(tuned)) = &state.tuned else {
        return None;
    };
    let spec = MistuningSpec::new(params.clone(), "explorer".into(), state.samples).ok()?;
    let info = StudyInfo::new(&spec, tuned);
    let rows: Vec<Vec<String>> = state.results.iter().map(files::row).collect();
    Some((
        files::to_csv(&info, None, &rows),
        files::summary_csv(&info, state.summary.as_ref(), state.failed()),
    ))
}

/// `dir/blade-couple-<what>-<secs>.csv`, or with `-2`, `-3`, … the first name not taken.
pub fn free_path(dir: &Path, what: &str, secs: u64) -> PathBuf {
    let base = format!("blade-couple-{what}-{secs}");
    let mut p = dir.join(format!("{base}.csv"));
    let mut n = 2;
    while p.exists() {
        p = dir.join(format!("{base}-{n}.csv"));
        n += 1;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::Params;
    use crate::sim::PeriodPoint;

    fn point() -> PeriodPoint {
        PeriodPoint {
            f_hz: 112.0,
            t_s: 1.0,
            amp_m: vec![1e-3, 1e-3, 2e-5],
            arel_m: vec![5e-4, 3e-4],
            phase_deg: vec![0.0; 3],
            contacts: Vec::new(),
        }
    }

    #[test]
    fn direct_contact_has_the_cli_columns() {
        let mut kept = Curve::new(Params::default());
        kept.push(point());
        // A kept copy of the current curve: two curves alike, so no labels.
        let current = kept.clone();
        let text = String::from_utf8(curves_csv(&[&kept, &current])).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "curve,label,model,study,f_hz,a1_m,a2_m,arel_m,phase1_deg,phase2_deg,stable"
        );
        assert_eq!(
            lines.next().unwrap(),
            "1,,direct,sweep,112,1e-3,1e-3,5e-4,0.000,0.000,"
        );
        assert_eq!(lines.count(), 1);
    }

    #[test]
    fn steady_rows_follow_each_curve_with_their_stability() {
        use crate::tui::protocol::SteadyPoint;
        let mut c = Curve::new(Params::default());
        c.push(point());
        for stable in [Some(true), Some(false)] {
            c.steady.push(SteadyPoint {
                point: point(),
                stable,
                bifurcation: None,
            });
        }
        let text = String::from_utf8(curves_csv(&[&c])).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4);
        assert!(lines[1].starts_with("1,,direct,sweep,") && lines[1].ends_with(','));
        assert!(lines[2].starts_with("1,,direct,hb,") && lines[2].ends_with(",1"));
        assert!(lines[3].ends_with(",0"), "{}", lines[3]);
    }

    #[test]
    fn mixed_models_leave_what_direct_contact_has_not_empty() {
        let mut direct = Curve::new(Params::default());
        direct.push(point());
        let mut p = Params::default();
        p.set("model", "element").unwrap();
        let mut element = Curve::new(p);
        element.push(point());
        let text = String::from_utf8(curves_csv(&[&direct, &element])).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].ends_with("a3_m,arel1_m,arel2_m,phase1_deg,phase2_deg,phase3_deg,stable"));
        assert!(
            lines[1].ends_with(",112,1e-3,1e-3,,5e-4,,0.000,0.000,,"),
            "{}",
            lines[1]
        );
        assert!(lines[2].ends_with(",112,1e-3,1e-3,2e-5,5e-4,3e-4,0.000,0.000,0.000,"));
    }

    #[test]
    fn a_ring_exports_its_largest_blade() {
        let mut p = Params::default();
        p.set("model", "ring").unwrap();
        let mut ring = Curve::new(p);
        // A ring's curve keeps the summary of its points: [amax], [arel max].
        ring.push(PeriodPoint {
            f_hz: 112.0,
            t_s: 1.0,
            amp_m: vec![4e-3],
            arel_m: vec![6e-4],
            phase_deg: vec![0.0],
            contacts: Vec::new(),
        });
        let mut direct = Curve::new(Params::default());
        direct.push(PeriodPoint {
            amp_m: vec![1e-3, 2e-3, 9e-3],
            ..point()
        });
        let text = String::from_utf8(curves_csv(&[&direct, &ring])).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "curve,label,model,study,f_hz,a1_m,a2_m,arel_m,phase1_deg,phase2_deg,\
             amax_m,arel_max_m,stable"
        );
        // The couple's amax is its larger blade (not the 9e-3 of a third body).
        assert!(
            lines[1].ends_with(",direct,sweep,112,1e-3,2e-3,5e-4,0.000,0.000,2e-3,5e-4,"),
            "{}",
            lines[1]
        );
        assert!(
            lines[2].ends_with(",ring,sweep,112,,,,,,4e-3,6e-4,"),
            "{}",
            lines[2]
        );
    }

    #[test]
    fn a_taken_name_gets_a_number() {
        let dir = tempfile::tempdir().unwrap();
        let a = free_path(dir.path(), "curves", 7);
        assert!(a.ends_with("blade-couple-curves-7.csv"));
        std::fs::write(&a, "x").unwrap();
        let b = free_path(dir.path(), "curves", 7);
        assert!(b.ends_with("blade-couple-curves-7-2.csv"));
    }
}
