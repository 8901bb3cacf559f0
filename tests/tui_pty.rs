//! End-to-end: the real binary in a pseudo-terminal, its screen parsed by vt100. Switches the
//! model, changes a parameter, quits, and checks the screen and a clean exit. Also measures
//! the bytes the explorer writes per second while a sweep runs at 120x40.

use std::io::{Read, Write};
use std::num::NonZeroU16;
use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

use portable_pty::{Child, CommandBuilder, MasterPty, PtySize, native_pty_system};

struct Session {
    child: Box<dyn Child + Send + Sync>,
    writer: Box<dyn Write + Send>,
    output: mpsc::Receiver<Vec<u8>>,
    parser: vt100::Parser,
    bytes: usize,
    _master: Box<dyn MasterPty + Send>,
}

impl Session {
    fn start(rows: u16, cols: u16, args: &[&str]) -> Self {
        Self::start_in(rows, cols, args, None, &[])
    }

    /// Starts the binary with its working directory `cwd` (where exports go) and `env` set.
    fn start_in(
        rows: u16,
        cols: u16,
        args: &[&str],
        cwd: Option<&std::path::Path>,
        env: &[(&str, &str)],
    ) -> Self {
        let pair = native_pty_system()
            .openpty(PtySize {
                rows,
                cols,
                pixel_width: 0,
                pixel_height: 0,
            })
            .expect("openpty");
        let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_blade-couple"));
        cmd.args(args);
        cmd.env("TERM", "xterm-256color");
        cmd.env("LANG", "C.UTF-8");
        cmd.env_remove("LC_ALL");
        cmd.env_remove("NO_COLOR");
        if let Some(dir) = cwd {
            cmd.cwd(dir);
        }
        for (k, v) in env {
            cmd.env(k, v);
        }
        let child = pair.slave.spawn_command(cmd).expect("spawn");
        drop(pair.slave); // so reads end once the child exits
        let mut reader = pair.master.try_clone_reader().expect("reader");
        let writer = pair.master.take_writer().expect("writer");
        let (tx, output) = mpsc::channel();
        thread::spawn(move || {
            let mut buf = [0u8; 16384];
            while let Ok(n) = reader.read(&mut buf) {
                if n == 0 || tx.send(buf[..n].to_vec()).is_err() {
                    break;
                }
            }
        });
        let parser = vt100::Parser::new(
            NonZeroU16::new(rows).unwrap(),
            NonZeroU16::new(cols).unwrap(),
            0,
        );
        Session {
            child,
            writer,
            output,
            parser,
            bytes: 0,
            _master: pair.master,
        }
    }

    fn pump(&mut self, wait: Duration) {
        if let Ok(b) = self.output.recv_timeout(wait) {
            self.bytes += b.len();
            self.parser.process(&b);
        }
    }

    fn wait_for(&mut self, what: &str, pred: impl Fn(&str) -> bool) -> String {
        let deadline = Instant::now() + Duration::from_secs(20);
        loop {
            let screen = self.parser.screen().contents();
            if pred(&screen) {
                return screen;
            }
            assert!(
                Instant::now() < deadline,
                "timed out waiting for {what}; screen:\n{screen}"
            );
            self.pump(Duration::from_millis(50));
        }
    }

    fn send(&mut self, keys: &[u8]) {
        self.writer.write_all(keys).unwrap();
        self.writer.flush().unwrap();
    }

    fn wait_exit(&mut self) -> portable_pty::ExitStatus {
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            if let Some(status) = self.child.try_wait().expect("try_wait") {
                while let Ok(b) = self.output.recv_timeout(Duration::from_millis(200)) {
                    self.parser.process(&b);
                }
                return status;
            }
            if Instant::now() > deadline {
                self.child.kill().ok();
                panic!("process did not exit");
            }
            self.pump(Duration::from_millis(20));
        }
    }
}

#[test]
fn switches_model_changes_a_parameter_and_quits_cleanly() {
    let mut s = Session::start(30, 100, &[]);
    s.wait_for("start-up screen", |t| {
        t.contains("direct contact") && t.contains("parameters") && t.contains("demo run 1/3")
    });
    s.send(b"m");
    s.wait_for("element model", |t| {
        t.contains("friction element") && t.contains("y1 y2 y3 [mm]") && t.contains("ft2")
    });
    // Select `ft1` (the 12th row of the element panel) and type a value.
    let down = "j".repeat(11);
    s.send(down.as_bytes());
    s.send(b"\r0.5\r");
    s.wait_for("ft1 = 0.5", |t| t.contains("Ft 0.5/0.3 N"));
    // A wrong value is refused in place.
    s.send(b"\rabc\r");
    s.wait_for("rejection", |t| {
        t.contains("parameter `ft1` = `abc`") && t.contains("not allowed")
    });
    s.send(b"\x1b"); // cancel typing
    s.wait_for("typing cancelled", |t| !t.contains("`abc`"));
    s.send(b"q");
    let status = s.wait_exit();
    assert!(status.success(), "exit status {status:?}");
    assert!(
        !s.parser.screen().alternate_screen(),
        "terminal not restored"
    );
}

/// The CSV files exported into `dir`.
fn exports(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    v.sort();
    v
}

#[test]
fn cursor_zoom_two_exports_and_esc_with_kept_curves() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = Session::start_in(40, 120, &[], Some(dir.path()), &[]);
    s.wait_for("start-up", |t| t.contains("demo run 1/3"));
    // The cursor: shown mid-band, then moved 1 % of the band.
    s.send(b".");
    s.wait_for("cursor shown", |t| t.contains("cursor 112.500 Hz"));
    s.send(b".");
    s.wait_for("cursor moved", |t| t.contains("cursor 112.515 Hz"));
    // Zoom around it, and back.
    s.send(b"z");
    s.wait_for("zoomed", |t| t.contains("zoom (Z: whole band)"));
    // Two exports in one write (well within a second): two files.
    s.send(b"ee");
    let deadline = Instant::now() + Duration::from_secs(20);
    while exports(dir.path()).len() < 2 {
        assert!(
            Instant::now() < deadline,
            "files: {:?}",
            exports(dir.path())
        );
        s.pump(Duration::from_millis(50));
    }
    let files = exports(dir.path());
    assert_eq!(files.len(), 2, "{files:?}");
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        assert!(
            text.starts_with(
                "curve,label,model,study,f_hz,a1_m,a2_m,arel_m,phase1_deg,phase2_deg,stable\n"
            ),
            "{f:?}: {text:.200}"
        );
    }
    s.send(b"Z");
    s.wait_for("whole band", |t| !t.contains("zoom (Z: whole band)"));
    // Keep the curve (once the family's first sweep is done and kept, so there is one to
    // keep), then Esc: it must not quit.
    s.wait_for("second sweep under way", |t| {
        t.contains("demo run 2/3") && t.contains("f 112.")
    });
    s.send(b"c");
    s.wait_for("kept", |t| t.contains("kept curve "));
    s.send(b"\x1b");
    // Esc clears the footer message (and nothing else); then a key that changes the screen,
    // sent apart so it does not read as Alt-g: once it shows, the explorer is still running.
    s.wait_for("message cleared by Esc", |t| !t.contains("kept curve "));
    s.send(b"g");
    s.wait_for("log axis after Esc", |t| t.contains("[dB re 1 mm]"));
    assert!(
        s.child.try_wait().unwrap().is_none(),
        "Esc quit the explorer"
    );
    // q asks once (kept curves would be lost); y quits.
    s.send(b"q");
    s.wait_for("quit question", |t| {
        t.contains("Quit and lose") && t.contains("kept curve")
    });
    s.send(b"y");
    assert!(s.wait_exit().success());
}

#[test]
fn bytes_per_second_while_sweeping_at_120x40() {
    let mut s = Session::start(40, 120, &[]);
    s.wait_for("start-up", |t| t.contains("demo run 1/3"));
    // At 1x real time (the default is 10x), as docs/PERFORMANCE.md measures it.
    s.send(b"1");
    s.wait_for("1x", |t| t.contains("1.0× real time"));
    // Let the first frames go by, then count 5 s of steady sweeping.
    let settle = Instant::now();
    while settle.elapsed() < Duration::from_secs(1) {
        s.pump(Duration::from_millis(20));
    }
    let (start, b0) = (Instant::now(), s.bytes);
    while start.elapsed() < Duration::from_secs(5) {
        s.pump(Duration::from_millis(20));
    }
    let rate = (s.bytes - b0) as f64 / start.elapsed().as_secs_f64();
    eprintln!("bytes written to the terminal: {rate:.0} B/s at 120x40, 1x real time");
    assert!(rate < 100_000.0, "{rate:.0} B/s");
    assert!(rate > 1_000.0, "the screen must be changing: {rate:.0} B/s");
    s.send(b"q");
    assert!(s.wait_exit().success());
}

#[test]
fn sigterm_restores_the_terminal() {
    let mut s = Session::start(24, 80, &["tui", "--preset", "fig06", "--marker", "dot"]);
    s.wait_for("start-up", |t| t.contains("fig06 run 1/6"));
    let pid = s.child.process_id().expect("pid");
    // The `kill` command sends SIGTERM to our own child only.
    let ok = std::process::Command::new("kill")
        .args(["-TERM", &pid.to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let status = s.wait_exit();
    assert!(status.success(), "{status:?}");
    assert!(!s.parser.screen().alternate_screen());
}

#[test]
fn bad_preset_is_a_clear_error_with_exit_code_2() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
        .args(["tui", "--preset", "fig99"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown preset `fig99`") && err.contains("fig06"),
        "{err}"
    );
}

#[test]
fn tui_takes_set_values_as_run_does() {
    // `--set` overrides the preset's base values: the ring's law shows on the status line.
    let mut s = Session::start(
        40,
        120,
        &[
            "tui", "--preset", "ring-eo", "--set", "law=tanh", "--set", "vr=0.02",
        ],
    );
    s.wait_for("the ring with tanh", |t| {
        t.contains("ring N 24 shroud") && t.contains("│ tanh │")
    });
    s.send(b"q");
    assert!(s.wait_exit().success());
    // A bad value is refused before the screen opens, naming the key, exit 2.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
        .args([
            "tui", "--preset", "ring-eo", "--set", "law=tanh", "--set", "vr=0",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("vr") && err.contains("tanh"), "{err}");
}

#[test]
fn a_dropped_terminal_ends_the_process_within_a_second() {
    let pair = native_pty_system()
        .openpty(PtySize {
            rows: 24,
            cols: 80,
            pixel_width: 0,
            pixel_height: 0,
        })
        .expect("openpty");
    let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_blade-couple"));
    cmd.env("TERM", "xterm-256color");
    cmd.env("LANG", "C.UTF-8");
    let mut child = pair.slave.spawn_command(cmd).expect("spawn");
    drop(pair.slave);
    let mut reader = pair.master.try_clone_reader().expect("reader");
    // Wait until it has drawn something, then hang up: close every handle on the master side,
    // as sshd does when the connection drops.
    let mut buf = [0u8; 4096];
    let mut seen = 0;
    while seen < 2000 {
        seen += reader.read(&mut buf).expect("read");
    }
    let writer = pair.master.take_writer().expect("writer");
    drop(writer);
    drop(reader);
    drop(pair.master);
    let closed = Instant::now();
    loop {
        if child.try_wait().expect("try_wait").is_some() {
            break;
        }
        if closed.elapsed() > Duration::from_secs(1) {
            child.kill().ok();
            panic!("still running 1 s after the terminal went away");
        }
        thread::sleep(Duration::from_millis(20));
    }
    eprintln!("exited {:?} after the hang-up", closed.elapsed());
}

#[test]
fn with_mouse_a_click_on_the_response_chart_places_the_cursor() {
    // `--mouse` asks the terminal for mouse reports; an SGR click (as xterm sends it) in the
    // middle of the response chart puts the cursor there, read out on the chart's border.
    let mut s = Session::start(40, 120, &["tui", "--mouse"]);
    s.wait_for("the explorer", |t| t.contains("f [Hz]"));
    assert!(!s.parser.screen().contents().contains("cursor 1"));
    // Column 80, row 30 (1-based in SGR): inside the response graph at 120x40.
    s.send(b"\x1b[<0;80;30M\x1b[<0;80;30m");
    let screen = s.wait_for("the cursor", |t| t.contains(" cursor 11"));
    let at = screen.find(" cursor 11").unwrap();
    let f: f64 = screen[at + 8..at + 15].trim().parse().unwrap();
    assert!((111.75..=113.25).contains(&f), "{f}");
    s.send(b"q");
    assert!(s.wait_exit().success());
}

/// A long run shows its progress on a terminal's stderr, one line redrawn in place, cleared
/// before the run's last words; the same run into a pipe says nothing of it.
#[test]
fn a_long_run_shows_its_progress_on_a_terminal_only() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("steady.csv");
    let out = out.to_str().unwrap();
    let args = ["run", "--mode", "steady", "--out", out];
    // Shown from the start (the test's setting of the one-second wait) on the terminal.
    let mut s = Session::start_in(24, 80, &args, None, &[("BLADE_COUPLE_PROGRESS_AFTER", "0")]);
    let mut raw = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        if let Ok(b) = s.output.recv_timeout(Duration::from_millis(20)) {
            raw.extend_from_slice(&b);
        }
        if s.child.try_wait().expect("try_wait").is_some() {
            while let Ok(b) = s.output.recv_timeout(Duration::from_millis(200)) {
                raw.extend_from_slice(&b);
            }
            break;
        }
        assert!(Instant::now() < deadline, "the run did not end");
    }
    let text = String::from_utf8_lossy(&raw);
    assert!(text.contains("run --mode steady: "), "{text}");
    let lines: Vec<&str> = text.split("\r\x1b[K").filter(|l| l.contains('%')).collect();
    assert!(lines.len() >= 2, "redrawn as it goes: {text}");
    let percent = |l: &str| -> f64 {
        let at = l.find(" %").unwrap();
        l[..at].rsplit(' ').next().unwrap().parse().unwrap()
    };
    assert!(
        percent(lines[0]) <= percent(lines[lines.len() - 1]),
        "{text}"
    );
    assert!(lines.iter().any(|l| l.contains("left")), "{text}");
    // Cleared: the screen's text ends without it.
    s.parser.process(&raw);
    assert!(!s.parser.screen().contents().contains('%'), "{text}");
    // Into a pipe: nothing but what was there before.
    let piped = std::process::Command::new(env!("CARGO_BIN_EXE_blade-couple"))
        .args(args)
        .env("BLADE_COUPLE_PROGRESS_AFTER", "0")
        .output()
        .unwrap();
    assert!(piped.status.success());
    let err = String::from_utf8_lossy(&piped.stderr);
    assert!(!err.contains('%') && !err.contains('\r'), "{err}");
}
