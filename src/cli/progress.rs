//! A long run's progress on stderr: one line, redrawn in place, that says what runs, how much
//! is done and about how long is left. Shown only when stderr is a terminal and the run has
//! taken more than [`SHOW_AFTER`]; silent otherwise (a pipe or a file never sees it), and
//! cleared before anything else is written.

use std::io::{IsTerminal, Write};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// A run shorter than this shows no progress (`BLADE_COUPLE_PROGRESS_AFTER`, in seconds,
/// changes it; the tests set 0).
pub const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Least time between two redraws.
const REDRAW: Duration = Duration::from_millis(100);

/// The progress line of one run (safe to update from the solver's threads).
pub struct Progress {
    what: String,
    started: Instant,
    show_after: Option<Duration>,
    line: Mutex<Line>,
}

/// What the terminal shows now.
#[derive(Default)]
struct Line {
    drawn_at: Option<Instant>,
}

impl Progress {
    /// The progress of `what` (say "run --mode steady"), from now.
    pub fn new(what: impl Into<String>) -> Self {
        let show_after = std::io::stderr().is_terminal().then(|| {
            std::env::var("BLADE_COUPLE_PROGRESS_AFTER")
                .ok()
                .and_then(|v| v.parse::<f64>().ok())
                .filter(|s| s.is_finite() && *s >= 0.0)
                .map_or(SHOW_AFTER, Duration::from_secs_f64)
        });
        Self {
            what: what.into(),
            started: Instant::now(),
            show_after,
            line: Mutex::new(Line::default()),
        }
    }

    /// Says that `fraction` (0 to 1) of the run is done; `detail` (such as "3/8 curves", or
    /// nothing) is asked for only when the line is drawn.
    pub fn update(&self, fraction: f64, detail: impl FnOnce() -> String) {
        let Some(after) = self.show_after else {
            return;
        };
        let elapsed = self.started.elapsed();
        if elapsed < after {
            return;
        }
        let Ok(mut line) = self.line.lock() else {
            return;
        };
        if line.drawn_at.is_some_and(|t| t.elapsed() < REDRAW) {
            return;
        }
        let detail = detail();
        let text = if detail.is_empty() {
            format!("{}: {}", self.what, timing(fraction, elapsed))
        } else {
            format!("{}: {detail} · {}", self.what, timing(fraction, elapsed))
        };
        let mut err = std::io::stderr().lock();
        // Carriage return and erase-line: the line is redrawn in place.
        let _ = write!(err, "\r\x1b[K{text}");
        let _ = err.flush();
        line.drawn_at = Some(Instant::now());
    }

    /// Takes the line off the terminal, so that what follows starts on a clean line.
    pub fn clear(&self) {
        let Ok(mut line) = self.line.lock() else {
            return;
        };
        if line.drawn_at.take().is_some() {
            let mut err = std::io::stderr().lock();
            let _ = write!(err, "\r\x1b[K");
            let _ = err.flush();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.clear();
    }
}

/// "37 % · 12 s, about 20 s left": the share done, the time so far and the time left at the
/// mean rate so far (not said before anything is done).
pub fn timing(fraction: f64, elapsed: Duration) -> String {
    let f = if fraction.is_finite() {
        fraction.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let spent = elapsed.as_secs_f64();
    let mut s = format!("{:.0} % · {}", 100.0 * f, duration(spent));
    if f > 0.0 && f < 1.0 {
        s += &format!(", about {} left", duration(spent * (1.0 - f) / f));
    }
    s
}

/// A duration for people: "8 s", "2 min 05 s", "1 h 04 min".
pub fn duration(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_people_say_them() {
        assert_eq!(duration(0.4), "0 s");
        assert_eq!(duration(8.4), "8 s");
        assert_eq!(duration(59.6), "1 min 00 s");
        assert_eq!(duration(125.0), "2 min 05 s");
        assert_eq!(duration(3840.0), "1 h 04 min");
        assert_eq!(duration(-3.0), "0 s");
    }

    #[test]
    fn the_time_left_follows_the_mean_rate_so_far() {
        // A quarter done in 10 s: 30 s left.
        assert_eq!(
            timing(0.25, Duration::from_secs(10)),
            "25 % · 10 s, about 30 s left"
        );
        // Nothing done yet, or all done: no estimate.
        assert_eq!(timing(0.0, Duration::from_secs(3)), "0 % · 3 s");
        assert_eq!(timing(1.0, Duration::from_secs(3)), "100 % · 3 s");
        assert_eq!(timing(f64::NAN, Duration::from_secs(3)), "0 % · 3 s");
    }
}
