//! CSV tables of runs, units in the column names. Amplitudes are written in the shortest form
//! that reads back to the same f64 (round-trip exact); formatting is fixed, so the same run gives
//! byte-identical files.

use crate::sim::run::RunOutput;
use crate::sim::{PeriodPoint, TimeSample};

/// One table's worth of runs: the varied key (if any) and (value, output) per run.
pub struct Table<'a> {
    /// Name of the first column, when runs differ in one key.
    pub vary_key: Option<&'a str>,
    /// Whether the columns are those of the friction-element model.
    pub element: bool,
    /// (varied value, output) for each run.
    pub runs: Vec<(&'a str, &'a RunOutput)>,
}

/// Column names of per-period (or per-frequency) points; `steady` adds `periods, settled`.
pub fn amplitude_header(element: bool, steady: bool) -> Vec<&'static str> {
    let mut h = vec!["f_hz", "a1_m", "a2_m"];
    if element {
        h.extend([
            "a3_m",
            "arel1_m",
            "arel2_m",
            "phase1_deg",
            "phase2_deg",
            "phase3_deg",
        ]);
    } else {
        h.extend(["arel_m", "phase1_deg", "phase2_deg"]);
    }
    if steady {
        h.extend(["periods", "settled"]);
    }
    h
}

/// One point's fields, in [`amplitude_header`]'s order (without the steady columns).
pub fn amplitude_row(p: &PeriodPoint, element: bool) -> Vec<String> {
    let e = |x: f64| format!("{x:e}");
    let d = |x: f64| format!("{x:.3}");
    let mut r = vec![format!("{:.6}", p.f_hz), e(p.amp_m[0]), e(p.amp_m[1])];
    if element {
        r.extend([e(p.amp_m[2]), e(p.arel_m[0]), e(p.arel_m[1])]);
        r.extend([d(p.phase_deg[0]), d(p.phase_deg[1]), d(p.phase_deg[2])]);
    } else {
        r.extend([e(p.arel_m[0]), d(p.phase_deg[0]), d(p.phase_deg[1])]);
    }
    r
}

fn time_header(element: bool) -> Vec<&'static str> {
    let mut h = vec!["t_s", "y1_m", "y2_m"];
    if element {
        h.extend([
            "y3_m",
            "v1_m_s",
            "v2_m_s",
            "v3_m_s",
            "vrel1_m_s",
            "vrel2_m_s",
            "g1_n",
            "g2_n",
        ]);
    } else {
        h.extend(["v1_m_s", "v2_m_s", "vrel_m_s", "g_n"]);
    }
    h.extend(["e_in_j", "e_visc_j", "e_fric_j", "e_stored_j"]);
    h
}

fn time_row(s: &TimeSample, element: bool) -> Vec<String> {
    let e = |x: f64| format!("{x:e}");
    let mut r = vec![format!("{:.6}", s.t_s), e(s.y_m[0]), e(s.y_m[1])];
    if element {
        r.extend([e(s.y_m[2]), e(s.v_m_s[0]), e(s.v_m_s[1]), e(s.v_m_s[2])]);
        r.extend([e(s.vrel_m_s[0]), e(s.vrel_m_s[1]), e(s.g_n[0]), e(s.g_n[1])]);
    } else {
        r.extend([e(s.v_m_s[0]), e(s.v_m_s[1]), e(s.vrel_m_s[0]), e(s.g_n[0])]);
    }
    let en = &s.energy;
    r.extend([
        e(en.input_j),
        e(en.viscous_j),
        e(en.friction_j),
        e(en.stored_j),
    ]);
    r
}

/// Renders the table as CSV bytes.
pub fn to_csv(table: &Table) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let Some((_, first)) = table.runs.first() else {
        return Vec::new();
    };
    let mut header: Vec<&str> = table.vary_key.into_iter().collect();
    header.extend(match first {
        RunOutput::Sweep(_) => amplitude_header(table.element, false),
        RunOutput::Steady(_) => amplitude_header(table.element, true),
        RunOutput::Time(_) => time_header(table.element),
        RunOutput::Hb { .. } => {
            let mut h = amplitude_header(table.element, false);
            h.extend(["stable", "multiplier", "top_harmonic_share"]);
            h
        }
    });
    w.write_record(&header).expect("writing to memory");
    for (value, out) in &table.runs {
        let lead = |mut r: Vec<String>| {
            if table.vary_key.is_some() {
                r.insert(0, value.to_string());
            }
            r
        };
        match out {
            RunOutput::Sweep(points) => {
                for p in points {
                    w.write_record(lead(amplitude_row(p, table.element)))
                        .expect("memory");
                }
            }
            RunOutput::Steady(points) => {
                for s in points {
                    let mut r = amplitude_row(&s.point, table.element);
                    r.push(s.periods.to_string());
                    r.push(u8::from(s.settled).to_string());
                    w.write_record(lead(r)).expect("memory");
                }
            }
            RunOutput::Time(samples) => {
                for s in samples {
                    w.write_record(lead(time_row(s, table.element)))
                        .expect("memory");
                }
            }
            RunOutput::Hb { points, .. } => {
                for q in points {
                    let mut r = amplitude_row(&q.point, table.element);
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
