//! A test that cannot run where it is: said on stderr outside CI, a failure in CI.

use std::io::Write;

/// Whether this is a CI run: `CI` set to anything but empty, `0` or `false` (as CI services
/// and `.ci/run` set it), or `BLADE_COUPLE_REQUIRE_ALL` set.
pub fn in_ci() -> bool {
    let ci = std::env::var("CI").unwrap_or_default();
    let ci = !matches!(ci.trim().to_ascii_lowercase().as_str(), "" | "0" | "false");
    ci || std::env::var_os("BLADE_COUPLE_REQUIRE_ALL").is_some()
}

/// Ends the test `name` that cannot run because of `why`: in CI it fails; elsewhere it says
/// SKIPPED straight to stderr, past the harness's capture, so a skip is never silent.
pub fn cannot_run(name: &str, why: &str) {
    if in_ci() {
        panic!("{name} must run in CI, but {why}");
    }
    let _ = writeln!(
        std::io::stderr(),
        "SKIPPED {name}: {why}; nothing was checked (in CI, with CI=true, this fails)"
    );
}
