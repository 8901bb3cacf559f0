//! The README and the manuals in docs/ stay true: docs/CLI.md lists every parameter key with its
//! unit and default, and every embedded preset (the rings' too); the README links every manual; and no relative
//! link in README.md or docs/*.md points to a file (or a heading) that is not there.

use std::path::{Path, PathBuf};

use blade_couple::model::Params;
use blade_couple::model::params::SPECS;
use blade_couple::preset::{EMBEDDED, EMBEDDED_BEYOND};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The manual that holds the parameter table and the preset list.
const CLI_MANUAL: &str = "docs/CLI.md";

fn read(rel: &str) -> String {
    std::fs::read_to_string(Path::new(ROOT).join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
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
    let text = read(CLI_MANUAL);
    let missing: Vec<String> = SPECS
        .iter()
        .map(|s| row(s.key))
        .filter(|r| !text.contains(r.as_str()))
        .collect();
    assert!(
        missing.is_empty(),
        "{CLI_MANUAL} lacks these rows:\n{}",
        missing.join("\n")
    );
}

#[test]
fn cli_manual_lists_every_preset() {
    let text = read(CLI_MANUAL);
    for (name, _) in EMBEDDED.iter().chain(EMBEDDED_BEYOND) {
        assert!(
            text.contains(&format!("`{name}`")),
            "{CLI_MANUAL} does not name preset {name}"
        );
    }
}

/// The markdown files checked: README.md and every docs/*.md, as paths relative to the root.
fn markdown_files() -> Vec<String> {
    let mut files = vec!["README.md".to_string()];
    let mut docs: Vec<String> = std::fs::read_dir(Path::new(ROOT).join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    assert!(!docs.is_empty(), "no docs/*.md found");
    files.extend(docs);
    files
}

/// The lines of a markdown text outside fenced code blocks.
fn prose_lines(text: &str) -> impl Iterator<Item = &str> {
    let mut fenced = false;
    text.lines().filter(move |line| {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            return false;
        }
        !fenced
    })
}

/// The targets of the markdown links `](target)` in `text`, outside fenced code blocks, with
/// any title (`](path "title")`) dropped.
fn link_targets(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in prose_lines(text) {
        let mut rest = line;
        while let Some(i) = rest.find("](") {
            rest = &rest[i + 2..];
            let Some(end) = rest.find(')') else { break };
            let target = rest[..end].split_whitespace().next().unwrap_or("");
            out.push(target.to_string());
            rest = &rest[end..];
        }
    }
    out
}

/// Whether a link target is relative (not a URL, not an anchor in the same file).
fn is_relative(target: &str) -> bool {
    !(target.is_empty()
        || target.starts_with('#')
        || target.starts_with("http://")
        || target.starts_with("https://")
        || target.starts_with("mailto:"))
}

/// GitHub's anchor of a heading: lower case, everything but letters, digits, spaces, `-` and `_`
/// dropped, spaces made `-`.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The anchors of the headings of a markdown text (outside fenced code blocks).
fn anchors(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in prose_lines(text) {
        if line.starts_with('#') {
            let heading = line.trim_start_matches('#');
            if heading.starts_with(' ') {
                out.push(slug(heading));
            }
        }
    }
    out
}

/// Every relative link of `file` whose target (or heading) does not exist, as `file: target`.
fn broken_links(file: &str) -> Vec<String> {
    let text = read(file);
    let dir = Path::new(file).parent().unwrap_or(Path::new(""));
    let mut broken = Vec::new();
    for target in link_targets(&text) {
        if let Some(anchor) = target.strip_prefix('#') {
            if !anchors(&text).iter().any(|a| a == anchor) {
                broken.push(format!("{file}: {target} (no such heading)"));
            }
            continue;
        }
        if !is_relative(&target) {
            continue;
        }
        let (path, anchor) = match target.split_once('#') {
            Some((p, a)) => (p, Some(a)),
            None => (target.as_str(), None),
        };
        let rel: PathBuf = dir.join(path);
        let full = Path::new(ROOT).join(&rel);
        if !full.exists() {
            broken.push(format!("{file}: {target} (no file {})", rel.display()));
            continue;
        }
        if let Some(anchor) = anchor
            && path.ends_with(".md")
        {
            let there = std::fs::read_to_string(&full).unwrap();
            if !anchors(&there).contains(&anchor.to_string()) {
                broken.push(format!("{file}: {target} (no such heading)"));
            }
        }
    }
    broken
}

#[test]
fn every_relative_link_in_readme_and_docs_points_to_an_existing_file() {
    let broken: Vec<String> = markdown_files()
        .iter()
        .flat_map(|f| broken_links(f))
        .collect();
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

/// The docs/*.md files README.md links to, as paths relative to the root.
fn manuals_linked_from_readme() -> Vec<String> {
    link_targets(&read("README.md"))
        .into_iter()
        .map(|t| t.split('#').next().unwrap().to_string())
        .filter(|t| t.starts_with("docs/") && t.ends_with(".md"))
        .collect()
}

#[test]
fn every_manual_the_readme_links_to_exists() {
    let linked = manuals_linked_from_readme();
    assert!(
        linked.contains(&CLI_MANUAL.to_string()),
        "README does not link {CLI_MANUAL}"
    );
    let missing: Vec<&String> = linked
        .iter()
        .filter(|m| !Path::new(ROOT).join(m).is_file())
        .collect();
    assert!(
        missing.is_empty(),
        "README links manuals that do not exist: {missing:?}"
    );
}

#[test]
fn the_readme_links_every_manual_in_docs() {
    let linked = manuals_linked_from_readme();
    let unlinked: Vec<String> = markdown_files()
        .into_iter()
        .filter(|f| f.starts_with("docs/") && !linked.contains(f))
        .collect();
    assert!(
        unlinked.is_empty(),
        "README's Manuals list lacks: {unlinked:?}"
    );
}

/// The link checker itself finds what it should: a link to a missing file and to a missing
/// heading are broken, URLs and existing files and headings are not.
#[test]
fn the_link_checker_sees_broken_links() {
    let text = "[a](docs/CLI.md) [b](https://x.org/y) [c](#t) ![d](docs/nope.svg)\n\
                ```\n[e](in/code.md)\n```\n[f](x.md \"title\")";
    assert_eq!(
        link_targets(text),
        [
            "docs/CLI.md",
            "https://x.org/y",
            "#t",
            "docs/nope.svg",
            "x.md"
        ]
    );
    assert!(!is_relative("https://x.org/y") && !is_relative("#t"));
    assert!(is_relative("docs/CLI.md"));
    assert_eq!(
        slug(" The bladed wheel: `model = ring`"),
        "the-bladed-wheel-model--ring"
    );
    assert_eq!(
        slug(" Mistuning statistics: `mistuning`"),
        "mistuning-statistics-mistuning"
    );
    assert!(anchors(&read(CLI_MANUAL)).contains(&"parameter-keys".to_string()));
}
