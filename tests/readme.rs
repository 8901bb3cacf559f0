//! The manuals stay true: docs/CLI.md lists every parameter key with its unit and default, and
//! every embedded preset.

use blade_couple::model::Params;
use blade_couple::model::params::SPECS;
use blade_couple::preset::EMBEDDED;

fn cli_manual() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/CLI.md")).unwrap()
}

/// The docs/CLI.md row of a key: `| `key` | unit | default | help |`.
fn row(key: &str) -> String {
    let s = SPECS.iter().find(|s| s.key == key).unwrap();
    let unit = if s.unit.is_empty() { "–" } else { s.unit };
    let default = Params::default().get(key).unwrap_or_else(|| "unset".into());
    format!("| `{key}` | {unit} | {default} | {} |", s.help)
}

#[test]
fn cli_manual_lists_every_parameter_key_with_unit_and_default() {
    let text = cli_manual();
    let missing: Vec<String> = SPECS
        .iter()
        .map(|s| row(s.key))
        .filter(|r| !text.contains(r.as_str()))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/CLI.md lacks these rows:\n{}",
        missing.join("\n")
    );
}

#[test]
fn cli_manual_lists_every_preset() {
    let text = cli_manual();
    for (name, _) in EMBEDDED {
        assert!(
            text.contains(&format!("`{name}`")),
            "docs/CLI.md does not name preset {name}"
        );
    }
}
