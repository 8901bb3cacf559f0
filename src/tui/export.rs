//! The explorer's CSV export: every curve on the chart, in the engine's amplitude columns.

use super::curves::{Curve, curve_labels};

/// CSV of `curves` (the kept ones, the ghost and the current one, as on the chart), units in
/// the column names.
pub fn curves_csv(curves: &[&Curve]) -> Vec<u8> {
    let labels = curve_labels(&curves.iter().map(|c| &c.params).collect::<Vec<_>>());
    let mut w = csv::Writer::from_writer(Vec::new());
    // The engine's element columns for every curve (a3 and contact 2 are zero for direct contact).
    let mut header = vec!["curve", "label", "model"];
    header.extend(crate::export::csv::amplitude_header(true, false));
    w.write_record(&header).expect("memory");
    for (i, (c, label)) in curves.iter().zip(&labels).enumerate() {
        for p in &c.points {
            let mut row = vec![
                (i + 1).to_string(),
                label.clone(),
                c.params.model.name().to_string(),
            ];
            row.extend(crate::export::csv::amplitude_row(p, true));
            w.write_record(&row).expect("memory");
        }
    }
    w.into_inner().expect("memory")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::Params;
    use crate::sim::PeriodPoint;

    #[test]
    fn csv_has_units_and_one_row_per_point() {
        let mut kept = Curve::new(Params::default());
        kept.push(PeriodPoint {
            f_hz: 112.0,
            t_s: 1.0,
            amp_m: vec![1e-3, 1e-3, 0.0],
            arel_m: vec![0.0; 2],
            phase_deg: vec![0.0; 3],
        });
        // A kept copy of the current curve: two curves alike, so no labels.
        let current = kept.clone();
        let text = String::from_utf8(curves_csv(&[&kept, &current])).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "curve,label,model,f_hz,a1_m,a2_m,a3_m,arel1_m,arel2_m,phase1_deg,phase2_deg,phase3_deg"
        );
        assert_eq!(
            lines.next().unwrap(),
            "1,,direct,112.000000,1e-3,1e-3,0e0,0e0,0e0,0.000,0.000,0.000"
        );
        assert_eq!(
            lines.next().unwrap(),
            "2,,direct,112.000000,1e-3,1e-3,0e0,0e0,0e0,0.000,0.000,0.000"
        );
        assert_eq!(lines.count(), 0);
    }
}
