//! CSV tables of ring runs: per point the largest blade amplitude and its blade, every blade's
//! amplitude and the largest relative displacement of any contact; per time sample every
//! blade's displacement and the energy audit. Blades are the ring's first N bodies (an element
//! ring's friction elements are left out of the blade columns). Formatting as in
//! [`super::csv`]: round-trip exact, byte-identical for the same run.

use crate::sim::run::RunOutput;
use crate::sim::{PeriodPoint, TimeSample};

/// One table of ring runs: the varied key (if any), and (value, blade count, output) per run.
pub struct RingTable<'a> {
    /// Name of the first column, when runs differ in one key.
    pub vary_key: Option<&'a str>,
    /// (varied value, number of blades N, output) for each run.
    pub runs: Vec<(&'a str, usize, &'a RunOutput)>,
}

/// Columns of per-period (or per-frequency) points of rings of up to `blades` blades.
pub fn ring_amplitude_header(blades: usize, steady: bool) -> Vec<String> {
    let mut h: Vec<String> = ["f_hz", "amax_m", "blade_max"].map(String::from).to_vec();
    h.extend((1..=blades).map(|j| format!("a{j}_m")));
    h.push("arel_max_m".into());
    if steady {
        h.extend(["periods".into(), "settled".into()]);
    }
    h
}

/// The largest blade amplitude [m] of a point and its 1-based blade (the first of equals).
pub fn max_blade(p: &PeriodPoint, blades: usize) -> (f64, usize) {
    p.amp_m[..blades].iter().enumerate().fold(
        (0.0, 1),
        |(a, j), (i, &x)| if x > a { (x, i + 1) } else { (a, j) },
    )
}

/// One point's fields for a ring of `blades` blades, padded with empty fields to `width` blades.
pub fn ring_amplitude_row(p: &PeriodPoint, blades: usize, width: usize) -> Vec<String> {
    let e = |x: f64| format!("{x:e}");
    let (amax, j) = max_blade(p, blades);
    let mut r = vec![format!("{:.6}", p.f_hz), e(amax), j.to_string()];
    r.extend(p.amp_m[..blades].iter().map(|&a| e(a)));
    r.extend((blades..width).map(|_| String::new()));
    r.push(e(p.arel_m.iter().copied().fold(0.0, f64::max)));
    r
}

fn time_header(blades: usize) -> Vec<String> {
    let mut h = vec!["t_s".to_string()];
    h.extend((1..=blades).map(|j| format!("y{j}_m")));
    h.extend(["e_in_j", "e_visc_j", "e_fric_j", "e_stored_j"].map(String::from));
    h
}

fn time_row(s: &TimeSample, blades: usize, width: usize) -> Vec<String> {
    let e = |x: f64| format!("{x:e}");
    let mut r = vec![format!("{:.6}", s.t_s)];
    r.extend(s.y_m[..blades].iter().map(|&y| e(y)));
    r.extend((blades..width).map(|_| String::new()));
    let en = &s.energy;
    r.extend([en.input_j, en.viscous_j, en.friction_j, en.stored_j].map(e));
    r
}

/// Renders the table as CSV bytes (harmonic-balance points with their stability, the largest
/// multiplier and the convergence indicator, as for the couples).
pub fn ring_to_csv(table: &RingTable) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let Some((_, _, first)) = table.runs.first() else {
        return Vec::new();
    };
    let width = table.runs.iter().map(|r| r.1).max().unwrap_or(0);
    let mut header: Vec<String> = table.vary_key.map(String::from).into_iter().collect();
    header.extend(match first {
        RunOutput::Time(_) => time_header(width),
        RunOutput::Steady(_) => ring_amplitude_header(width, true),
        RunOutput::Hb { .. } => {
            let mut h = ring_amplitude_header(width, false);
            h.extend(["stable", "multiplier", "top_harmonic_share"].map(String::from));
            h
        }
        _ => ring_amplitude_header(width, false),
    });
    w.write_record(&header).expect("writing to memory");
    for (value, blades, out) in &table.runs {
        let lead = |mut r: Vec<String>| {
            if table.vary_key.is_some() {
                r.insert(0, value.to_string());
            }
            r
        };
        match out {
            RunOutput::Sweep(points) => {
                for p in points {
                    let r = ring_amplitude_row(p, *blades, width);
                    w.write_record(lead(r)).expect("memory");
                }
            }
            RunOutput::Steady(points) => {
                for s in points {
                    let mut r = ring_amplitude_row(&s.point, *blades, width);
                    r.push(s.periods.to_string());
                    r.push(u8::from(s.settled).to_string());
                    w.write_record(lead(r)).expect("memory");
                }
            }
            RunOutput::Time(samples) => {
                for s in samples {
                    w.write_record(lead(time_row(s, *blades, width)))
                        .expect("memory");
                }
            }
            RunOutput::Hb { points, .. } => {
                for q in points {
                    let mut r = ring_amplitude_row(&q.point, *blades, width);
                    r.push(q.stable.map_or(String::new(), |s| u8::from(s).to_string()));
                    r.push(format!("{:.6}", q.multiplier));
                    r.push(format!("{:e}", q.top_harmonic_share));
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

    #[test]
    fn the_largest_blade_is_named_one_based_and_elements_are_left_out() {
        let p = PeriodPoint {
            f_hz: 112.0,
            t_s: 1.0,
            // Three blades, then three friction elements (one larger than every blade).
            amp_m: vec![1e-3, 3e-3, 2e-3, 9e-3, 0.0, 0.0],
            arel_m: vec![1e-4, 5e-4, 2e-4],
            phase_deg: vec![0.0; 6],
        };
        assert_eq!(max_blade(&p, 3), (3e-3, 2));
        let r = ring_amplitude_row(&p, 3, 4);
        assert_eq!(
            r,
            [
                "112.000000",
                "3e-3",
                "2",
                "1e-3",
                "3e-3",
                "2e-3",
                "",
                "5e-4"
            ]
        );
        assert_eq!(ring_amplitude_header(4, false).len(), r.len());
    }
}
