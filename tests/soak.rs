//! Long-run soak test of the explorer's worker: at full speed, with a parameter change every
//! second (a new sweep and a new steady-state curve each time), the resident memory must stay
//! flat. Ignored by default; CI runs it for a short time:
//!
//!     SOAK_SECONDS=20 cargo test --test soak -- --ignored
//!
//! and for hours: `SOAK_SECONDS=14400 cargo test --release --test soak -- --ignored --nocapture`.

use std::time::{Duration, Instant};

use blade_couple::model::Params;
use blade_couple::tui::protocol::Command;
use blade_couple::tui::worker;

/// Resident set size of this process [bytes], from /proc/self/statm.
fn rss_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

#[test]
#[ignore = "long-running: set SOAK_SECONDS and pass --ignored"]
fn worker_memory_stays_flat_under_parameter_changes() {
    let seconds: u64 = std::env::var("SOAK_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let w = worker::spawn();
    w.commands.send(Command::SetSpeed(None)).unwrap();
    let start = Instant::now();
    let mut baseline = None;
    let mut peak = 0u64;
    let mut reports = 0u64;
    let mut run_id = 0u64;
    let ratios = ["1", "0.9", "0.75", "0.6", "0.5"];
    while start.elapsed() < Duration::from_secs(seconds) {
        let mut p = Params::default();
        p.set("ratio", ratios[run_id as usize % ratios.len()])
            .unwrap();
        if run_id % 2 == 1 {
            p.set("model", "element").unwrap();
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
            while w.reports.try_recv().is_ok() {
                reports += 1;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let rss = rss_bytes();
        // The first seconds fill the allocator's pools; measure growth after them.
        if start.elapsed() >= Duration::from_secs(3) && baseline.is_none() {
            baseline = Some(rss);
        }
        peak = peak.max(rss);
    }
    w.stop();
    let base = baseline.unwrap_or(peak);
    eprintln!(
        "soak: {seconds} s, {run_id} parameter changes, {reports} reports, RSS after 3 s {} MB, \
         peak {} MB",
        base / 1_000_000,
        peak / 1_000_000
    );
    assert!(reports > 0, "the worker reported nothing");
    assert!(
        peak <= base + 32_000_000,
        "resident memory grew from {base} to {peak} bytes"
    );
}
