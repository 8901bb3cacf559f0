//! CSV tables of runs, one writer for every model: the columns are the model's channels
//! ([`topology::channels`]), units in the column names. Frequencies and amplitudes are written
//! in the shortest form that reads back to the same f64 (round-trip exact); formatting is
//! fixed, so the same run gives byte-identical files.
//!
//! A table of several runs has the columns of its widest member (a ring of the most blades,
//! the friction element among direct-contact couples); a run leaves the columns it has not
//! (a smaller ring's last blades, direct contact's a3) empty.

use crate::model::Params;
use crate::model::channel::{Channel, Channels, Unit};
use crate::model::topology;
use crate::sim::PeriodPoint;
use crate::sim::hb::verdict_word;
use crate::sim::run::RunOutput;

/// One table's worth of runs: the varied key (if any) and (value, parameters, output) per run.
pub struct Table<'a> {
    /// Name of the first column, when runs differ in one key.
    pub vary_key: Option<&'a str>,
    /// (varied value, the run's parameters, its output) for each run.
    pub runs: Vec<(&'a str, &'a Params, &'a RunOutput)>,
}

/// The columns of rows from models with channels `members`: the widest member's `list`, then
/// any other member's channels it lacks.
pub fn union(members: &[Channels], list: impl Fn(&Channels) -> &[Channel]) -> Vec<&Channel> {
    let widest = members.iter().max_by_key(|c| list(c).len());
    let mut columns: Vec<&Channel> = widest.map(|c| list(c).iter().collect()).unwrap_or_default();
    for m in members {
        for c in list(m) {
            if !columns.iter().any(|k| k.read == c.read) {
                columns.push(c);
            }
        }
    }
    columns
}

/// A value in its unit's fixed format: metres and the like round-trip exact, degrees to three
/// decimals, numbers as integers.
pub fn format_value(unit: Unit, x: f64) -> String {
    match unit {
        Unit::Degree => format!("{x:.3}"),
        Unit::Number => format!("{}", x as u64),
        Unit::Share => format!("{x:.6}"),
        _ => format!("{x:e}"),
    }
}

/// One point's fields in the order of `columns`, from a model of `blades` blades whose point
/// has the channels `has`: the frequency, then each column's value, empty where the point
/// has not that channel (a reduction, the largest blade or contact, every point has).
pub fn point_row(
    p: &PeriodPoint,
    has: &[Channel],
    blades: usize,
    columns: &[&Channel],
) -> Vec<String> {
    let mut r = vec![format!("{}", p.f_hz)];
    r.extend(columns.iter().map(|c| {
        (c.read.is_reduction() || has.iter().any(|k| k.read == c.read))
            .then(|| p.read(c.read, blades))
            .flatten()
            .map_or(String::new(), |x| format_value(c.unit, x))
    }));
    r
}

/// Renders the table as CSV bytes.
pub fn to_csv(table: &Table) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let Some((_, _, first)) = table.runs.first() else {
        return Vec::new();
    };
    let channels: Vec<Channels> = table
        .runs
        .iter()
        .map(|(_, p, _)| topology::channels(p))
        .collect();
    let time = matches!(first, RunOutput::Time(_));
    // A wheel's harmonic balance says which wave number is least stable.
    let wheels = table.runs.iter().any(|(_, p, _)| topology::is_wheel(p));
    let columns = if time {
        union(&channels, |c| &c.time)
    } else {
        union(&channels, |c| &c.point)
    };
    let mut header: Vec<String> = table.vary_key.map(String::from).into_iter().collect();
    header.push(if time { "t_s" } else { "f_hz" }.into());
    header.extend(columns.iter().map(|c| c.column()));
    header.extend(
        match first {
            RunOutput::Steady(_) => &["periods", "settled"][..],
            RunOutput::Hb { .. } if wheels => &[
                "stable",
                "multiplier",
                "wave_offset",
                "top_harmonic_share",
                "bifurcation",
            ][..],
            RunOutput::Hb { .. } => {
                &["stable", "multiplier", "top_harmonic_share", "bifurcation"][..]
            }
            _ => &[][..],
        }
        .iter()
        .map(|s| s.to_string()),
    );
    w.write_record(&header).expect("writing to memory");
    for ((value, _, out), own) in table.runs.iter().zip(&channels) {
        let lead = |mut r: Vec<String>| {
            if table.vary_key.is_some() {
                r.insert(0, value.to_string());
            }
            r
        };
        match out {
            RunOutput::Sweep(points) => {
                for p in points {
                    w.write_record(lead(point_row(p, &own.point, own.blades, &columns)))
                        .expect("memory");
                }
            }
            RunOutput::Steady(points) => {
                for s in points {
                    let mut r = point_row(&s.point, &own.point, own.blades, &columns);
                    r.push(s.periods.to_string());
                    r.push(u8::from(s.settled).to_string());
                    w.write_record(lead(r)).expect("memory");
                }
            }
            RunOutput::Time(samples) => {
                for s in samples {
                    let mut r = vec![format!("{:.6}", s.t_s)];
                    r.extend(columns.iter().map(|c| {
                        own.time
                            .iter()
                            .any(|k| k.read == c.read)
                            .then(|| s.read(c.read))
                            .flatten()
                            .map_or(String::new(), |x| format_value(c.unit, x))
                    }));
                    w.write_record(lead(r)).expect("memory");
                }
            }
            RunOutput::Hb { points, .. } => {
                for q in points {
                    let mut r = point_row(&q.point, &own.point, own.blades, &columns);
                    r.push(verdict_word(q.stable, q.neutral));
                    r.push(format!("{:.6}", q.multiplier));
                    if wheels {
                        r.push(q.wave_offset.map_or(String::new(), |p| p.to_string()));
                    }
                    r.push(format!("{:e}", q.top_harmonic_share));
                    r.push(q.bifurcation.map_or("", |b| b.word()).to_string());
                    w.write_record(lead(r)).expect("memory");
                }
            }
        }
    }
    w.into_inner().expect("flushing to memory")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(sets: &[(&str, &str)]) -> Params {
        let mut p = Params::default();
        for (k, v) in sets {
            p.set(k, v).unwrap();
        }
        p
    }

    #[test]
    fn a_ring_row_names_the_largest_blade_and_leaves_the_elements_out() {
        let p = PeriodPoint {
            f_hz: 112.0,
            t_s: 1.0,
            // Three blades, then three friction elements (one larger than every blade).
            amp_m: vec![1e-3, 3e-3, 2e-3, 9e-3, 0.0, 0.0],
            arel_m: vec![1e-4, 5e-4, 2e-4],
            phase_deg: vec![0.0; 6],
            contacts: Vec::new(),
        };
        let ring = |n: &str| {
            topology::channels(&params(&[
                ("model", "ring"),
                ("blades", n),
                ("coupling", "element"),
            ]))
        };
        let members = [ring("3"), ring("4")];
        let columns = union(&members, |c| &c.point);
        let names: Vec<String> = columns.iter().map(|c| c.column()).collect();
        assert_eq!(
            names,
            [
                "amax_m",
                "blade_max",
                "a1_m",
                "a2_m",
                "a3_m",
                "a4_m",
                "arel_max_m"
            ]
        );
        let r = point_row(&p, &members[0].point, members[0].blades, &columns);
        // The frequency in full: it reads back to the same f64.
        let off_grid = PeriodPoint {
            f_hz: 112.00289712345678,
            ..p.clone()
        };
        let f = &point_row(&off_grid, &members[0].point, members[0].blades, &columns)[0];
        assert_eq!(f.parse::<f64>().unwrap(), off_grid.f_hz);
        assert_eq!(r, ["112", "3e-3", "2", "1e-3", "3e-3", "2e-3", "", "5e-4"]);
    }

    #[test]
    fn direct_contact_among_element_couples_fills_the_columns_it_has() {
        let members = [
            topology::channels(&params(&[("model", "direct")])),
            topology::channels(&params(&[("model", "element")])),
        ];
        let columns = union(&members, |c| &c.point);
        let names: Vec<String> = columns.iter().map(|c| c.column()).collect();
        assert_eq!(
            names,
            [
                "a1_m",
                "a2_m",
                "a3_m",
                "arel1_m",
                "arel2_m",
                "phase1_deg",
                "phase2_deg",
                "phase3_deg"
            ]
        );
        let p = PeriodPoint {
            f_hz: 112.5,
            t_s: 1.0,
            amp_m: vec![1e-3, 2e-3],
            arel_m: vec![5e-4],
            phase_deg: vec![-90.0, 45.5],
            contacts: Vec::new(),
        };
        assert_eq!(
            point_row(&p, &members[0].point, members[0].blades, &columns),
            [
                "112.5", "1e-3", "2e-3", "", "5e-4", "", "-90.000", "45.500", ""
            ]
        );
    }
}
