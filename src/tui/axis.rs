//! Chart axes at round values: 1-2-2.5-5 tick steps, their labels, the dB scale of the
//! logarithmic amplitude axis, and how read-out values are printed.

/// The round step (1, 2, 2.5 or 5 times a power of ten) that cuts `range` into at most
/// `max_ticks` intervals.
pub fn nice_step(range: f64, max_ticks: usize) -> f64 {
    let raw = range.abs().max(1e-300) / max_ticks.max(1) as f64;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * p)
}

/// Multiples of `step` inside [lo, hi].
pub fn ticks_within(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// An upper bound for data up to `max`, rounded up to a whole `step` of at most `max_ticks`
/// intervals from 0, with that step: (bound, step).
pub fn rounded_top(max: f64, max_ticks: usize) -> (f64, f64) {
    let max = if max > 0.0 { max } else { 1.0 };
    let step = nice_step(max, max_ticks);
    let top = (max / step - 1e-9).ceil() * step;
    (top.max(step), step)
}

/// Decimals that print every multiple of `step` exactly.
pub fn decimals(step: f64) -> usize {
    (0..=6)
        .find(|d| {
            let s = step * 10f64.powi(*d);
            (s - s.round()).abs() < 1e-6
        })
        .unwrap_or(6) as usize
}

/// A tick label: `v` with the decimals of `step`.
pub fn label(v: f64, step: f64) -> String {
    let d = decimals(step);
    let s = format!("{v:.d$}");
    // No "-0".
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// dB re 1 mm of an amplitude in mm; very small or zero amplitudes go to `floor_db`.
pub fn db_re_1mm(a_mm: f64, floor_db: f64) -> f64 {
    if a_mm > 0.0 {
        (20.0 * a_mm.log10()).max(floor_db)
    } else {
        floor_db
    }
}

/// A read-out value in at most 5 characters, about 3 significant digits.
pub fn value_text(v: f64) -> String {
    let a = v.abs();
    if a >= 9999.5 {
        format!("{v:.0e}")
    } else if a >= 99.95 {
        format!("{v:.0}")
    } else if a >= 9.995 {
        format!("{v:.1}")
    } else if a >= 0.9995 || a == 0.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

/// Span of the dB axis below its top.
pub const DB_SPAN: f64 = 60.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_round() {
        assert_eq!(nice_step(1.5, 6), 0.25);
        assert_eq!(nice_step(15.6, 4), 5.0);
        assert_eq!(nice_step(0.0375, 4), 0.01);
        assert_eq!(ticks_within(111.75, 113.25, 0.5), [112.0, 112.5, 113.0]);
        assert_eq!(rounded_top(15.6, 4), (20.0, 5.0));
        assert_eq!(rounded_top(0.9, 4), (1.0, 0.25));
        assert_eq!(label(112.0, 0.25), "112.00");
        assert_eq!(label(-0.0, 1.0), "0");
        assert_eq!(decimals(2.5), 1);
        assert_eq!(db_re_1mm(10.0, -60.0), 20.0);
        assert_eq!(db_re_1mm(0.0, -60.0), -60.0);
        assert_eq!(value_text(14.123), "14.1");
        assert_eq!(value_text(0.9451), "0.945");
        assert_eq!(value_text(8.74), "8.74");
    }
}
