//! Oscilloscope-style triggering of the time history on the excitation phase.

use std::collections::VecDeque;
use std::f64::consts::TAU;

use super::protocol::Sample;

/// Start of the triggered window in excitation periods (an integer k, the
/// window is θ ∈ [2πk, 2π(k+n)]). It is the most recent rising crossing of θ
/// through a multiple of 2π that still has `n_periods` full periods after it,
/// so the waveform stands still while new samples arrive. With less history
/// it is the first crossing in the buffer.
pub fn trigger_period(samples: &VecDeque<Sample>, n_periods: usize) -> Option<f64> {
    let first = samples.front()?.theta_rad / TAU;
    let last = samples.back()?.theta_rad / TAU;
    let latest_crossing = last.floor();
    let wanted = latest_crossing - n_periods as f64;
    Some(if wanted >= first {
        wanted
    } else {
        first.ceil()
    })
}

/// Points (phase in periods since the trigger, value) of the window.
pub fn window_points(
    samples: &VecDeque<Sample>,
    n_periods: usize,
    value: impl Fn(&Sample) -> f64,
) -> Vec<(f64, f64)> {
    let Some(k0) = trigger_period(samples, n_periods) else {
        return Vec::new();
    };
    let end = n_periods as f64;
    samples
        .iter()
        .map(|s| (s.theta_rad / TAU - k0, s))
        .filter(|(x, _)| (0.0..=end).contains(x))
        .map(|(x, s)| (x, value(s)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(n: usize, per_period: usize, phase0: f64) -> VecDeque<Sample> {
        (0..n)
            .map(|i| {
                let theta_rad = phase0 + TAU * i as f64 / per_period as f64;
                Sample {
                    theta_rad,
                    y_m: [theta_rad.sin(), 0.0, 0.0],
                    ..Sample::default()
                }
            })
            .collect()
    }

    #[test]
    fn window_starts_on_a_rising_crossing_and_stands_still() {
        let mut s = samples(64 * 10 + 5, 64, 0.3);
        let a = window_points(&s, 4, |s| s.y_m[0]);
        // One more partial period of data: the window must not move.
        for _ in 0..20 {
            let next = s.back().unwrap().theta_rad + TAU / 64.0;
            s.push_back(Sample {
                theta_rad: next,
                y_m: [next.sin(), 0.0, 0.0],
                ..Sample::default()
            });
        }
        let b = window_points(&s, 4, |s| s.y_m[0]);
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(&b) {
            assert!((p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9);
        }
        // First point just after phase 0 of a period: sine starts near 0, rising.
        assert!(a[0].0 < 1.0 / 64.0 && a[0].1.abs() < 0.1 && a[1].1 > a[0].1);
        assert!(a.last().unwrap().0 <= 4.0);
    }

    #[test]
    fn short_history_starts_at_first_crossing() {
        let s = samples(100, 64, 0.3);
        assert_eq!(trigger_period(&s, 4), Some(1.0));
        assert!(window_points(&VecDeque::new(), 4, |s| s.y_m[0]).is_empty());
    }
}
