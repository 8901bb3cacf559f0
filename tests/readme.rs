//! The README stays true: it lists every parameter key with its unit and default, and every
//! embedded preset.

use blade_couple::model::Params;
use blade_couple::model::params::SPECS;
use blade_couple::preset::EMBEDDED;

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

/// The README row of a key: `| `key` | unit | default | help |`.
fn row(key: &str) -> String {
    let s = SPECS.iter().find(|s| s.key == key).unwrap();
    let unit = if s.unit.is_empty() { "–" } else { s.unit };
    let default = Params::default().get(key).unwrap_or_else(|| "unset".into());
    format!("| `{key}` | {unit} | {default} | {} |", s.help)
}

#[test]
fn readme_lists_every_parameter_key_with_unit_and_default() {
    let text = readme();
    let missing: Vec<String> = SPECS
        .iter()
        .map(|s| row(s.key))
        .filter(|r| !text.contains(r.as_str()))
        .collect();
    assert!(
        missing.is_empty(),
        "README lacks these rows:\n{}",
        missing.join("\n")
    );
}

#[test]
fn readme_lists_every_preset() {
    let text = readme();
    for (name, _) in EMBEDDED {
        assert!(
            text.contains(&format!("`{name}`")),
            "README does not name preset {name}"
        );
    }
}
