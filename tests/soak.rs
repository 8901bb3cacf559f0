//! Long-run soak test of the explorer's worker: at full speed, with a parameter change every
//! second (a new sweep and a new steady-state curve each time, on couples and on a ring) and a
//! mistuning study restarted every few changes, the resident memory must stay flat. Ignored by
//! default; CI runs it for a short time:
//!
//!     SOAK_SECONDS=20 cargo test --test soak -- --ignored
//!
//! and for hours: `SOAK_SECONDS=14400 cargo test --release --test soak -- --ignored --nocapture`.

use std::time::{Duration, Instant};

use blade_couple::model::Params;
use blade_couple::tui::protocol::{Command, Report};
use blade_couple::tui::worker;

/// Resident set size of this process [bytes], from /proc/self/statm.
fn rss_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

/// The parameter sets the soak cycles through, each `(key, value)` over the defaults: the
/// paper's couple at several ratios, the friction element, and a 12-blade Jenkins shroud ring.
const CYCLE: [&[(&str, &str)]; 6] = [
    &[("ratio", "1")],
    &[("ratio", "0.75"), ("model", "element")],
    &[
        ("model", "ring"),
        ("blades", "12"),
        ("eo", "3"),
        ("coupling", "shroud"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("ft", "0.3"),
        ("f_start", "111.5"),
        ("f_end", "117.5"),
        ("accel", "2"),
    ],
    &[("ratio", "0.6")],
    &[("ratio", "0.5"), ("model", "element")],
    &[("ratio", "0.9")],
];

/// The wheel of the mistuning study started every [`CYCLE`]: 8 Jenkins blades, 2 % mistuning.
fn mistuned_wheel(seed: u64) -> Params {
    let mut p = Params::default();
    for (k, v) in [
        ("model", "ring"),
        ("blades", "8"),
        ("eo", "2"),
        ("kc", "500"),
        ("coupling", "shroud"),
        ("law", "jenkins"),
        ("kt", "2000"),
        ("ft", "0.2"),
        ("mistuning", "0.02"),
        ("f_start", "110"),
        ("f_end", "116"),
        ("samples", "256"),
    ] {
        p.set(k, v).unwrap();
    }
    p.set("seed", &seed.to_string()).unwrap();
    p
}

#[test]
#[ignore = "long-running: set SOAK_SECONDS and pass --ignored"]
fn worker_memory_stays_flat_under_parameter_changes() {
    // One whole cycle fills the allocator's pools and every study's buffers; the growth is
    // measured after it, over at least as long again.
    let warm_up = CYCLE.len() as u64;
    let seconds: u64 = std::env::var("SOAK_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    assert!(
        seconds >= 2 * warm_up,
        "SOAK_SECONDS = {seconds}: must be at least {} (a warm-up cycle of {warm_up} s, then \
         as long again to measure)",
        2 * warm_up
    );
    let w = worker::spawn();
    w.commands.send(Command::SetSpeed(None)).unwrap();
    let start = Instant::now();
    let mut baseline = None;
    let mut peak = 0u64;
    let (mut chunks, mut mistuned) = (0u64, 0usize);
    let mut run_id = 0u64;
    while start.elapsed() < Duration::from_secs(seconds) {
        let mut p = Params::default();
        for (k, v) in CYCLE[run_id as usize % CYCLE.len()] {
            p.set(k, v).unwrap();
        }
        let turn = run_id as usize % CYCLE.len();
        if turn == 0 {
            w.commands
                .send(Command::StartMistuning {
                    study_id: run_id,
                    params: Box::new(mistuned_wheel(run_id)),
                    samples: 40,
                    next: 0,
                    tuned_m: None,
                })
                .unwrap();
        } else if turn == 3 {
            w.commands.send(Command::StopMistuning).unwrap();
        }
        run_id += 1;
        w.commands
            .send(Command::Start {
                run_id,
                params: Box::new(p),
            })
            .unwrap();
        let second = Instant::now();
        while second.elapsed() < Duration::from_secs(1) {
            while let Ok(r) = w.reports.try_recv() {
                match r.report {
                    Report::Chunk { .. } => chunks += 1,
                    Report::MistuningSamples(s) => mistuned += s.len(),
                    Report::MistuningFailed(e) => panic!("the mistuning study failed: {e}"),
                    _ => {}
                }
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let rss = rss_bytes();
        if baseline.is_none() && start.elapsed() >= Duration::from_secs(warm_up) {
            baseline = Some(rss);
        } else if baseline.is_some() {
            peak = peak.max(rss);
        }
    }
    w.stop();
    let base = baseline.expect("the warm-up ended before the soak did");
    eprintln!(
        "soak: {seconds} s, {run_id} parameter changes, {chunks} chunks, {mistuned} mistuned \
         wheels, RSS after the warm-up {} MB, peak after it {} MB",
        base / 1_000_000,
        peak / 1_000_000
    );
    assert!(chunks > 0, "the worker reported no sweep");
    assert!(mistuned > 0, "the mistuning study reported no wheel");
    assert!(peak > 0, "nothing was measured after the warm-up");
    assert!(
        peak <= base + 32_000_000,
        "resident memory grew from {base} to {peak} bytes after the warm-up"
    );
}
