//! The explorer's CSV export: every curve on the chart, in the command line's amplitude
//! columns for the model (`arel_m` for direct contact; a3 and each contact for the element),
//! and a file name that is never taken twice.

use std::path::{Path, PathBuf};

use crate::export::csv::{amplitude_header, amplitude_row};
use crate::model::topology;

use super::curves::{Curve, curve_labels};

/// CSV of `curves` (the kept ones, the ghost and the current one, as on the chart), units in
/// the column names: each curve's sweep rows (`study` = sweep), then its steady-state rows in
/// continuation order (`study` = hb, with `stable` 1 or 0). The amplitude columns are `run`'s
/// for the model; when direct-contact and element curves are exported together, the
/// element's, with the fields direct contact has not (a3, the second contact, phase 3) left
/// empty. With a ring among them, the ring's columns instead ([`ring_csv`]).
pub fn curves_csv(curves: &[&Curve]) -> Vec<u8> {
    if curves.iter().any(|c| c.params.model.is_row()) {
        return ring_csv(curves);
    }
    let labels = curve_labels(&curves.iter().map(|c| &c.params).collect::<Vec<_>>());
    let element = curves.iter().any(|c| topology::has_element_body(&c.params));
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["curve", "label", "model", "study"];
    header.extend(amplitude_header(element, false));
    header.push("stable");
    w.write_record(&header).expect("memory");
    for (i, (c, label)) in curves.iter().zip(&labels).enumerate() {
        let direct_among_element = element && !topology::has_element_body(&c.params);
        let sweep = c.points.iter().map(|p| (p, "sweep", None));
        let steady = c.steady.iter().map(|q| (&q.point, "hb", q.stable));
        for (p, study, stable) in sweep.chain(steady) {
            let mut row = vec![
                (i + 1).to_string(),
                label.clone(),
                c.params.model.name().to_string(),
                study.to_string(),
            ];
            if direct_among_element {
                // f, a1, a2, a3, arel1, arel2, phase1..3 from the direct columns.
                let d = amplitude_row(p, false);
                row.extend([&d[0], &d[1], &d[2]].map(String::clone));
                row.extend([String::new(), d[3].clone(), String::new()]);
                row.extend([d[4].clone(), d[5].clone(), String::new()]);
            } else {
                row.extend(amplitude_row(p, element));
            }
            row.push(stable.map(|s| u8::from(s).to_string()).unwrap_or_default());
            w.write_record(&row).expect("memory");
        }
    }
    w.into_inner().expect("memory")
}

/// The CSV of curves with a ring among them: what a ring's curve keeps, `f_hz, amax_m`
/// (the largest blade amplitude) and `arel_max_m` (the largest relative displacement of any
/// contact), after `curve, label, model, study`, and `stable` last; a couple's curve in the
/// same file gives the larger of a1, a2 and of its contacts.
fn ring_csv(curves: &[&Curve]) -> Vec<u8> {
    let labels = curve_labels(&curves.iter().map(|c| &c.params).collect::<Vec<_>>());
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "curve",
        "label",
        "model",
        "study",
        "f_hz",
        "amax_m",
        "arel_max_m",
        "stable",
    ])
    .expect("memory");
    let e = |x: f64| format!("{x:e}");
    for (i, (c, label)) in curves.iter().zip(&labels).enumerate() {
        // A couple's blades are its first two bodies (the element's third is not a blade).
        let blades = if c.params.model.is_row() { 1 } else { 2 };
        let sweep = c.points.iter().map(|p| (p, "sweep", None));
        let steady = c.steady.iter().map(|q| (&q.point, "hb", q.stable));
        for (p, study, stable) in sweep.chain(steady) {
            let amax = p.amp_m.iter().take(blades).copied().fold(0.0, f64::max);
            let arel = p.arel_m.iter().copied().fold(0.0, f64::max);
            w.write_record([
                (i + 1).to_string(),
                label.clone(),
                c.params.model.name().to_string(),
                study.to_string(),
                format!("{:.6}", p.f_hz),
                e(amax),
                e(arel),
                stable.map(|s| u8::from(s).to_string()).unwrap_or_default(),
            ])
            .expect("memory");
        }
    }
    w.into_inner().expect("memory")
}

/// `dir/blade-couple-curves-<secs>.csv`, or with `-2`, `-3`, … the first name not taken.
pub fn free_path(dir: &Path, secs: u64) -> PathBuf {
    let base = format!("blade-couple-curves-{secs}");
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
            "1,,direct,sweep,112.000000,1e-3,1e-3,5e-4,0.000,0.000,"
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
            lines[1].ends_with(",112.000000,1e-3,1e-3,,5e-4,,0.000,0.000,,"),
            "{}",
            lines[1]
        );
        assert!(lines[2].ends_with(",112.000000,1e-3,1e-3,2e-5,5e-4,3e-4,0.000,0.000,0.000,"));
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
            "curve,label,model,study,f_hz,amax_m,arel_max_m,stable"
        );
        assert!(
            lines[1].ends_with(",direct,sweep,112.000000,2e-3,5e-4,"),
            "{}",
            lines[1]
        );
        assert!(
            lines[2].ends_with(",ring,sweep,112.000000,4e-3,6e-4,"),
            "{}",
            lines[2]
        );
    }

    #[test]
    fn a_taken_name_gets_a_number() {
        let dir = tempfile::tempdir().unwrap();
        let a = free_path(dir.path(), 7);
        assert!(a.ends_with("blade-couple-curves-7.csv"));
        std::fs::write(&a, "x").unwrap();
        let b = free_path(dir.path(), 7);
        assert!(b.ends_with("blade-couple-curves-7-2.csv"));
    }
}
