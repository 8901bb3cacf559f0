//! Output files from the command line damage nothing that is there: a regular file is replaced
//! atomically and keeps its mode, a link is followed (and stays a link), a device, a named pipe,
//! a socket or /dev/stdout is written directly, a directory or a missing parent is exit 2
//! naming it; `--out -` is standard output wherever one file is written.
//!
//! No test here writes outside its temporary directory: the device test makes its own node
//! (`mknod c 1 3`, the null device) inside one, so the machine's /dev/null is never the target.

mod skip;

use std::fs;
use std::io::Read;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_blade-couple"))
}

/// A quick single run (two seconds of sweep at 20 rad/s^2).
const RUN: &[&str] = &["run", "--set", "accel=20"];

fn run_to(out: &Path) -> Output {
    bin().args(RUN).arg("--out").arg(out).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The CSV that `RUN` writes to standard output: what every target must receive.
fn expected_csv() -> Vec<u8> {
    let o = bin().args(RUN).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.starts_with(b"f_hz,"));
    o.stdout
}

#[test]
fn a_regular_file_is_replaced_whole_and_keeps_its_mode() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("kept.csv");
    fs::write(&p, "old").unwrap();
    fs::set_permissions(&p, fs::Permissions::from_mode(0o600)).unwrap();
    let o = run_to(&p);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(fs::read(&p).unwrap(), expected_csv());
    assert_eq!(fs::metadata(&p).unwrap().mode() & 0o7777, 0o600);
    // A new file gets the usual mode, and no temporary file is left beside either.
    let fresh = dir.path().join("new.csv");
    assert!(run_to(&fresh).status.success());
    assert!(fs::metadata(&fresh).unwrap().is_file());
    let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn a_link_is_followed_and_stays_a_link() {
    let dir = tempfile::tempdir().unwrap();
    fs::create_dir(dir.path().join("data")).unwrap();
    let target = dir.path().join("data/real.csv");
    fs::write(&target, "old").unwrap();
    fs::set_permissions(&target, fs::Permissions::from_mode(0o640)).unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("data/real.csv", &link).unwrap();
    let o = run_to(&link);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(fs::read(&target).unwrap(), expected_csv());
    assert_eq!(fs::metadata(&target).unwrap().mode() & 0o7777, 0o640);
    // A dangling link: its target is created, the link kept.
    let dangling = dir.path().join("dangling.csv");
    std::os::unix::fs::symlink("data/later.csv", &dangling).unwrap();
    assert!(run_to(&dangling).status.success());
    assert!(
        fs::symlink_metadata(&dangling)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(
        fs::read(dir.path().join("data/later.csv")).unwrap(),
        expected_csv()
    );
    assert_eq!(fs::read_dir(dir.path().join("data")).unwrap().count(), 2);
}

#[test]
fn a_named_pipe_is_written_to_its_reader() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe");
    let made = Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut got = Vec::new();
            fs::File::open(&fifo)
                .unwrap()
                .read_to_end(&mut got)
                .unwrap();
            got
        })
    };
    let o = run_to(&fifo);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(reader.join().unwrap(), expected_csv());
    assert!(
        fs::metadata(&fifo).unwrap().file_type().is_fifo(),
        "still a pipe"
    );
}

#[test]
fn a_character_device_is_written_not_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let node = dir.path().join("null");
    // A null device of our own (major 1, minor 3), so the real /dev/null is never at stake.
    let made = Command::new("mknod")
        .arg(&node)
        .args(["c", "1", "3"])
        .stderr(Stdio::null())
        .status();
    if !made.is_ok_and(|s| s.success()) {
        skip::cannot_run(
            "a_character_device_is_written_not_replaced",
            "mknod is not allowed here (not root, or the filesystem has no device nodes)",
        );
        return;
    }
    let before = fs::metadata(&node).unwrap();
    let o = run_to(&node);
    assert!(o.status.success(), "{}", stderr(&o));
    let after = fs::symlink_metadata(&node).unwrap();
    assert!(after.file_type().is_char_device(), "the node was replaced");
    assert_eq!((after.rdev(), after.ino()), (before.rdev(), before.ino()));
    assert_eq!(
        fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file"
    );
}

#[test]
fn a_socket_is_connected_to_and_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sock");
    let listener = std::os::unix::net::UnixListener::bind(&path).unwrap();
    let server = std::thread::spawn(move || {
        let (mut s, _) = listener.accept().unwrap();
        let mut got = Vec::new();
        s.read_to_end(&mut got).unwrap();
        got
    });
    let o = run_to(&path);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(server.join().unwrap(), expected_csv());
    assert!(fs::metadata(&path).unwrap().file_type().is_socket());
}

#[test]
fn dev_stdout_is_the_standard_output_as_the_shell_opened_it() {
    let o = bin()
        .args(RUN)
        .args(["--out", "/dev/stdout"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, expected_csv());
    // Redirected to a file in append mode, it appends, as `>>` asks.
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("log.csv");
    fs::write(&log, "first\n").unwrap();
    let f = fs::OpenOptions::new().append(true).open(&log).unwrap();
    let o = bin()
        .args(RUN)
        .args(["--out", "/dev/stdout"])
        .stdout(f)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let mut want = b"first\n".to_vec();
    want.extend(expected_csv());
    assert_eq!(fs::read(&log).unwrap(), want);
}

#[test]
fn a_directory_or_a_missing_parent_is_exit_2_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let o = run_to(dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
    assert!(stderr(&o).contains(&dir.path().display().to_string()));
    let missing = dir.path().join("no/such/out.csv");
    let o = run_to(&missing);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("does not exist") && e.contains("no/such"), "{e}");
    // A link to a directory is a directory too.
    let link = dir.path().join("to-dir");
    std::os::unix::fs::symlink(".", &link).unwrap();
    let o = run_to(&link);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
    // Nothing was created by the refusals.
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn dash_is_standard_output_for_figure_and_map() {
    let o = bin()
        .args(["figure", "demo", "--set", "accel=20", "--out", "-"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = String::from_utf8(o.stdout).unwrap();
    roxmltree::Document::parse(&svg).expect("an SVG on standard output");
    let o = bin()
        .args(["figure", "demo", "--set", "accel=20", "--format", "png"])
        .args(["--out", "-"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.starts_with(b"\x89PNG\r\n\x1a\n"));

    let dir = tempfile::tempdir().unwrap();
    let o = bin()
        .current_dir(dir.path())
        .args(["map", "--x", "ratio=0.5:1:0.5", "--y", "ft=0:0.4:0.4"])
        .args(["--set", "accel=20", "--out", "-"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("no heat map"), "{}", stderr(&o));
    let csv = String::from_utf8(o.stdout).unwrap();
    assert!(csv.starts_with("ix,iy,ratio,ft,"), "{csv}");
    assert_eq!(csv.lines().count(), 1 + 4);
    assert_eq!(
        fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no image, no CSV file"
    );
}

#[test]
fn reproduce_refuses_dash_with_a_reason() {
    let o = bin().args(["reproduce", "--out", "-"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("directory") && e.contains("standard output"),
        "{e}"
    );
}

#[test]
fn map_image_beside_the_csv_only_and_never_over_it() {
    let dir = tempfile::tempdir().unwrap();
    let o = bin()
        .args(["map", "--x", "ratio=0.5:1:0.5", "--y", "ft=0:0.4:0.4"])
        .args(["--set", "accel=20", "--out"])
        .arg(dir.path().join("m.svg"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("heat map"), "{}", stderr(&o));
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
}
