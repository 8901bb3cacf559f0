//! Presets: TOML files describing a family of runs (base parameters plus the values of one
//! varied parameter), embedded in the binary and also loadable from a path.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::model::params::{Direction, Kind, ParamError, Params, spec};
use crate::report::claim::Claim;

/// The embedded presets: (name, TOML text).
pub const EMBEDDED: &[(&str, &str)] = &[
    ("demo", include_str!("../presets/demo.toml")),
    ("fig05", include_str!("../presets/fig05.toml")),
    ("fig06", include_str!("../presets/fig06.toml")),
    ("fig07", include_str!("../presets/fig07.toml")),
    ("fig08", include_str!("../presets/fig08.toml")),
    ("fig09", include_str!("../presets/fig09.toml")),
    ("fig10", include_str!("../presets/fig10.toml")),
    ("fig12", include_str!("../presets/fig12.toml")),
    ("fig13", include_str!("../presets/fig13.toml")),
    ("fig14", include_str!("../presets/fig14.toml")),
];

/// The embedded presets beyond the paper's figures (the wheels, the 2-D contact), (name, TOML
/// text): loaded by name and listed by `presets`, kept apart from [`EMBEDDED`] (which the
/// reproduction report plays).
pub const EMBEDDED_BEYOND: &[(&str, &str)] = &[
    ("ring-eo", include_str!("../presets/ring-eo.toml")),
    ("ring-damper", include_str!("../presets/ring-damper.toml")),
    (
        "ring-mistuned",
        include_str!("../presets/ring-mistuned.toml"),
    ),
    (
        "ring-mistuning",
        include_str!("../presets/ring-mistuning.toml"),
    ),
    ("chain", include_str!("../presets/chain.toml")),
    ("zshroud", include_str!("../presets/zshroud.toml")),
    ("zshroud-ring", include_str!("../presets/zshroud-ring.toml")),
    ("ring-speed", include_str!("../presets/ring-speed.toml")),
    ("beam-couple", include_str!("../presets/beam-couple.toml")),
    ("beam-ring", include_str!("../presets/beam-ring.toml")),
];

/// A problem with a preset.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PresetError {
    /// No embedded preset and no file of that name.
    #[error("unknown preset `{name}`: not a file, and not one of {known}")]
    Unknown {
        /// What was asked for.
        name: String,
        /// The embedded names.
        known: String,
    },
    /// The file could not be read.
    #[error("cannot read preset file `{path}`: {message}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        message: String,
    },
    /// The TOML is malformed or has unknown fields.
    #[error("preset `{name}` is malformed: {message}")]
    Malformed {
        /// The preset.
        name: String,
        /// What the parser said, after the line and the field it happened at.
        message: String,
    },
    /// A parameter in it is bad.
    #[error("{at}: {source}")]
    Param {
        /// Where: ``preset `fig06` (ratio = 0.5), line 12`` — the preset, the member of a
        /// family, the line of the file that set the value — or `--set` for the run of `--set`
        /// values alone.
        at: String,
        /// The parameter error.
        source: ParamError,
    },
    /// Two inputs that say one thing two ways, or a sweep whose ends face the wrong way.
    #[error("{}{message}", if at.is_empty() { String::new() } else { format!("{at}: ") })]
    Conflict {
        /// Where, as for [`PresetError::Param`]; empty for the `--set` values alone, which the
        /// message names.
        at: String,
        /// What conflicts, naming both inputs, and what to do.
        message: String,
    },
}

/// How errors name where they happened: ``preset `fig06` (ratio = 0.5), line 12``, or `--set`
/// for the run of `--set` values alone.
fn place(name: Option<&str>, member: &str, line: Option<usize>) -> String {
    match name {
        Some(n) => {
            let line = line.map(|l| format!(", line {l}")).unwrap_or_default();
            format!("preset `{n}`{member}{line}")
        }
        None => "--set".into(),
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetFile {
    title: Option<String>,
    description: Option<String>,
    #[serde(default)]
    note: String,
    #[serde(default)]
    base: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
    vary: Option<VaryFile>,
    #[serde(default)]
    claim: Vec<Claim>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VaryFile {
    key: String,
    values: Vec<Spanned<toml::Value>>,
}

/// Where a preset comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// Built into the binary.
    Embedded,
    /// A file the user named.
    File(String),
    /// No preset: the one run that `--set` values describe.
    Sets,
}

/// One run of a family.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// The varied parameter's value as text ("" when nothing varies).
    pub value: String,
    /// The complete parameters of this run.
    pub params: Params,
}

/// A loaded, validated preset.
#[derive(Debug, Clone, PartialEq)]
pub struct Preset {
    /// Short name (file stem).
    pub name: String,
    /// Where it was loaded from.
    pub source: Source,
    /// Title, as the figure's.
    pub title: String,
    /// One line on what the figure shows.
    pub description: String,
    /// Choices made where the paper is ambiguous.
    pub note: String,
    /// Base parameters (with overrides applied).
    pub base: Params,
    /// The varied key, if the preset is a family.
    pub vary_key: Option<String>,
    /// The runs, one per value of the varied key.
    pub members: Vec<Member>,
    /// What the paper says these runs show, each with its check (`[[claim]]`; the report
    /// judges them).
    pub claims: Vec<Claim>,
}

/// ` (key = value)`: how messages name a member of a family, after its preset's name.
fn member_suffix(key: &str, value: &str) -> String {
    format!(" ({key} = {value})")
}

/// `x` with at most four decimals and no trailing zeros (`0.7`, `112.5`, `0.3333`): numbers in
/// legends and figure subtitles.
pub fn trim_num(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        other => other.to_string(),
    }
}

/// The 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// A TOML error as "line N, `field`: what is wrong" (the field being the key or table header
/// that the line starts with).
fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let what = e
        .message()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ");
    let Some(span) = e.span() else {
        return what;
    };
    let line = line_of(text, span.start);
    let content = text.lines().nth(line - 1).unwrap_or("").trim();
    let field = if content.starts_with('[') {
        content
    } else {
        content.split_once('=').map_or(content, |(k, _)| k.trim())
    };
    if field.is_empty() {
        format!("line {line}: {what}")
    } else {
        format!("line {line}, `{field}`: {what}")
    }
}

/// Where a value was given, for messages and for the line of a parameter error.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Origin {
    /// `[base]` of the preset, at a line.
    Base(usize),
    /// `--set`.
    Set,
    /// A `[vary]` value, at a line.
    Vary(usize),
}

/// One value as given: key, value text and where.
#[derive(Debug, Clone)]
struct Given {
    key: String,
    value: String,
    origin: Origin,
}

impl Given {
    fn describe(&self) -> String {
        match self.origin {
            Origin::Base(l) => format!("`{} = {}` (line {l})", self.key, self.value),
            Origin::Set => format!("`--set {}={}`", self.key, self.value),
            Origin::Vary(l) => format!("`{} = {}` of [vary] (line {l})", self.key, self.value),
        }
    }

    fn line(&self) -> Option<usize> {
        match self.origin {
            Origin::Base(l) | Origin::Vary(l) => Some(l),
            Origin::Set => None,
        }
    }
}

/// The keys that say the same thing two ways: the blade ratio and the blade counts, and the
/// friction force of every contact and that of one contact.
const GROUPS: [&[&str]; 2] = [&["ratio", "ls", "lr"], &["ft", "ft1", "ft2"]];

fn same_group(a: &str, b: &str) -> bool {
    a == b || GROUPS.iter().any(|g| g.contains(&a) && g.contains(&b))
}

/// [`same_group`], and on a ring the engine order with the blade ratio (there ratio = eo/N:
/// the demo's `ratio` family sets `eo` on a ring).
fn same_thing(a: &str, b: &str, ring: bool) -> bool {
    let ratio = |k: &str| GROUPS[0].contains(&k);
    same_group(a, b) || (ring && ((a == "eo" && ratio(b)) || (b == "eo" && ratio(a))))
}

/// Why `a = va` and `b = vb`, given together, contradict each other (`None` if they do not):
/// `ratio` with `ls` or `lr`; `ft` with `ft1` or `ft2` at another value; a key given twice with
/// two values.
pub fn conflict(a: &str, va: &str, b: &str, vb: &str) -> Option<&'static str> {
    let pair = |x: &str, y: &str| (a == x && b == y) || (a == y && b == x);
    let differ = || match (va.trim().parse::<f64>(), vb.trim().parse::<f64>()) {
        (Ok(x), Ok(y)) => x != y,
        _ => va.trim() != vb.trim(),
    };
    if a == b {
        return differ().then_some("the same key with two values; give it once");
    }
    if pair("ratio", "ls") || pair("ratio", "lr") {
        return Some("ratio is ls/lr; give either ratio, or both ls and lr");
    }
    if (pair("ft", "ft1") || pair("ft", "ft2")) && differ() {
        return Some(
            "ft sets the friction force of every contact; give ft, or ft1 and ft2, not both at \
             other values",
        );
    }
    None
}

/// Refuses two values of one layer (the base table, the `--set` values, or one `[vary]`
/// value) that contradict each other.
fn check_layer(layer: &[Given]) -> Result<(), String> {
    for (i, a) in layer.iter().enumerate() {
        for b in &layer[i + 1..] {
            if let Some(why) = conflict(&a.key, &a.value, &b.key, &b.value) {
                return Err(format!(
                    "{} and {} conflict: {why}",
                    a.describe(),
                    b.describe()
                ));
            }
        }
    }
    Ok(())
}

/// Refuses a ring's layer that gives the engine order and the blade ratio both.
fn check_ring_layer(layer: &[Given]) -> Result<(), String> {
    let eo = layer.iter().find(|g| g.key == "eo");
    let ratio = layer.iter().find(|g| GROUPS[0].contains(&g.key.as_str()));
    match (eo, ratio) {
        (Some(a), Some(b)) => Err(format!(
            "{} and {} conflict: on a ring ratio = eo/blades; give eo, or ratio (or ls and lr)",
            a.describe(),
            b.describe()
        )),
        _ => Ok(()),
    }
}

/// Lays `layer` over `effective`: a key replaces its own earlier value, `ratio` replaces the
/// blade counts and either count the ratio, and `ft` replaces `ft1` and `ft2` (which refine an
/// earlier `ft`).
fn lay(effective: &mut Vec<Given>, layer: &[Given]) {
    for g in layer {
        let replaces = |k: &str| match g.key.as_str() {
            "ratio" => k == "ratio" || k == "ls" || k == "lr",
            "ls" | "lr" => k == g.key || k == "ratio",
            "ft" => k == "ft" || k == "ft1" || k == "ft2",
            own => k == own,
        };
        effective.retain(|e| !replaces(&e.key));
        effective.push(g.clone());
    }
}

/// The relations between keys that no single value can break: each blade count needs the
/// other, and rpm needs both.
fn check_counts(effective: &[Given]) -> Result<(), String> {
    let find = |k: &str| effective.iter().find(|g| g.key == k);
    match (find("ls"), find("lr")) {
        (Some(g), None) => {
            return Err(format!(
                "{} needs `lr` as well: the blade ratio is ls/lr (or give `ratio` alone)",
                g.describe()
            ));
        }
        (None, Some(g)) => {
            return Err(format!(
                "{} needs `ls` as well: the blade ratio is ls/lr (or give `ratio` alone)",
                g.describe()
            ));
        }
        _ => {}
    }
    if let (Some(g), None) = (find("rpm"), find("ls")) {
        return Err(format!(
            "{} needs the blade counts `ls` and `lr`: f = n ls / 60",
            g.describe()
        ));
    }
    Ok(())
}

/// Refuses a sweep whose ends face the other way than its direction, saying to swap them
/// (the explorer's `d` key swaps them itself).
fn check_ends(p: &Params) -> Result<(), String> {
    if p.rpm.is_some() {
        return Ok(());
    }
    let (fs, fe) = (p.f_start_hz, p.f_end_hz);
    match p.direction {
        Direction::Down if fs < fe => Err(format!(
            "direction = down sweeps from f_start down to f_end, but f_start = {fs} Hz < f_end = \
             {fe} Hz: swap the ends (f_start = {fe}, f_end = {fs})"
        )),
        Direction::Up if fe < fs => Err(format!(
            "direction = up sweeps from f_start up to f_end, but f_end = {fe} Hz < f_start = \
             {fs} Hz: swap the ends (f_start = {fe}, f_end = {fs}), or sweep with direction = down"
        )),
        _ => Ok(()),
    }
}

impl Preset {
    /// Parses a preset from TOML text, applying `overrides` (key, value) to its base values.
    /// Overriding the varied key leaves a single run with that value.
    pub fn parse(
        name: &str,
        text: &str,
        overrides: &[(String, String)],
    ) -> Result<Self, PresetError> {
        Self::parse_from(name, Source::Embedded, text, overrides)
    }

    /// The one run that `overrides` describe on top of the defaults, without a preset; its
    /// errors are named `--set`, not as a preset's.
    pub fn from_sets(overrides: &[(String, String)]) -> Result<Self, PresetError> {
        Self::parse_from("--set", Source::Sets, "", overrides)
    }

    /// [`Preset::parse`] for a preset from `source`. Only `[base]` (and `[vary]`, for a family)
    /// is needed: the title defaults to the name and the description to where it came from.
    /// Inputs that contradict each other are refused, naming both (see [`conflict`]): within
    /// `[base]`, within the `--set` values or within one `[vary]` value, and a `--set` value that
    /// a `[vary]` value would override. `--set` values override `[base]`.
    pub fn parse_from(
        name: &str,
        source: Source,
        text: &str,
        overrides: &[(String, String)],
    ) -> Result<Self, PresetError> {
        let file: PresetFile = toml::from_str(text).map_err(|e| PresetError::Malformed {
            name: name.to_string(),
            message: toml_message(text, &e),
        })?;
        let shown = (source != Source::Sets).then(|| name.to_string());
        let conflict_err = |member: String| {
            let at = match &shown {
                Some(n) => place(Some(n), &member, None),
                None => String::new(),
            };
            move |message| PresetError::Conflict { at, message }
        };
        let mut base_layer: Vec<Given> = file
            .base
            .iter()
            .map(|(k, v)| Given {
                key: k.get_ref().clone(),
                value: value_text(v.get_ref()),
                origin: Origin::Base(line_of(text, k.span().start)),
            })
            .collect();
        // In file order, so that messages name the earlier line first.
        base_layer.sort_by_key(|g| g.line());
        // A preset file's own files (a matrix blade's `mass_file`, …) lie beside it.
        if let Source::File(path) = &source {
            let dir = Path::new(path).parent().unwrap_or(Path::new(""));
            let is_file = |key: &str| spec(key).is_some_and(|s| s.kind == Kind::File);
            for g in base_layer.iter_mut().filter(|g| is_file(&g.key)) {
                let inline = crate::model::blade::inline::is_inline(&g.value);
                if !inline && Path::new(&g.value).is_relative() {
                    g.value = dir.join(&g.value).to_string_lossy().into_owned();
                }
            }
        }
        let set_layer: Vec<Given> = overrides
            .iter()
            .map(|(k, v)| Given {
                key: k.clone(),
                value: v.clone(),
                origin: Origin::Set,
            })
            .collect();
        check_layer(&base_layer).map_err(conflict_err(String::new()))?;
        check_layer(&set_layer).map_err(conflict_err(String::new()))?;
        let mut effective = Vec::new();
        lay(&mut effective, &base_layer);
        lay(&mut effective, &set_layer);
        let build = |effective: &[Given], member: &str| -> Result<Params, PresetError> {
            let mut p = Params::default();
            // Model first, so that the rest is read in its context, and a ring's blade count
            // next (a ratio on a ring is read against it); then in order.
            let mut ordered: Vec<&Given> = effective.iter().collect();
            ordered.sort_by_key(|g| match g.key.as_str() {
                "model" => 0,
                "blades" => 1,
                _ => 2,
            });
            for g in ordered {
                p.set(&g.key, &g.value).map_err(|source| {
                    let member = match (g.origin, member) {
                        (Origin::Set, "") => " (--set)",
                        _ => member,
                    };
                    PresetError::Param {
                        at: place(shown.as_deref(), member, g.line()),
                        source,
                    }
                })?;
            }
            Ok(p)
        };
        let base = build(&effective, "")?;
        // On a ring `eo` and the blade ratio are one thing (ratio = eo/blades): both in one
        // layer would be settled by their order.
        if base.model.is_row() {
            check_ring_layer(&base_layer).map_err(conflict_err(String::new()))?;
            check_ring_layer(&set_layer).map_err(conflict_err(String::new()))?;
        }
        let validate = |effective: &[Given], p: &Params, member: &str| {
            check_counts(effective).map_err(conflict_err(member.to_string()))?;
            check_ends(p).map_err(conflict_err(member.to_string()))?;
            p.validate().map_err(|source| PresetError::Param {
                at: place(shown.as_deref(), member, None),
                source,
            })
        };
        let overridden = |key: &str| overrides.iter().any(|(k, _)| k == key);
        let (vary_key, members) = match &file.vary {
            Some(vary) if !overridden(&vary.key) => {
                if vary.values.is_empty() {
                    return Err(PresetError::Malformed {
                        name: name.into(),
                        message: format!("[vary] of `{}` lists no values", vary.key),
                    });
                }
                let mut members = Vec::new();
                for v in &vary.values {
                    let line = line_of(text, v.span().start);
                    let given = |key: &str, x: &toml::Value| Given {
                        key: key.to_string(),
                        value: value_text(x),
                        origin: Origin::Vary(line),
                    };
                    // A value is either the varied key's value, or a table that sets it
                    // together with the keys that must change with it.
                    let (value, mut layer) = match v.get_ref() {
                        toml::Value::Table(t) => {
                            let Some(own) = t.get(&vary.key) else {
                                return Err(PresetError::Malformed {
                                    name: name.into(),
                                    message: format!(
                                        "line {line}: a [vary] table value lacks `{}`",
                                        vary.key
                                    ),
                                });
                            };
                            let extra: Vec<Given> = t
                                .iter()
                                .filter(|(k, _)| **k != vary.key)
                                .map(|(k, x)| given(k, x))
                                .collect();
                            (value_text(own), extra)
                        }
                        other => (value_text(other), Vec::new()),
                    };
                    layer.push(Given {
                        key: vary.key.clone(),
                        value: value.clone(),
                        origin: Origin::Vary(line),
                    });
                    let label = member_suffix(&vary.key, &value);
                    check_layer(&layer).map_err(conflict_err(label.clone()))?;
                    let ring = base.model.is_row();
                    for g in &layer {
                        let found = set_layer.iter().find(|s| same_thing(&s.key, &g.key, ring));
                        if let Some(s) = found {
                            let how = if s.key == g.key || same_group(&s.key, &g.key) {
                                ""
                            } else {
                                " (on a ring ratio = eo/blades sets the engine order)"
                            };
                            return Err(conflict_err(label)(format!(
                                "{} would be overridden by the varied value {}{how}; set the \
                                 varied key `{}` itself for one run, or write a preset of your \
                                 own",
                                s.describe(),
                                g.describe(),
                                vary.key
                            )));
                        }
                    }
                    let mut own = effective.clone();
                    lay(&mut own, &layer);
                    let p = build(&own, &label)?;
                    validate(&own, &p, &label)?;
                    members.push(Member { value, params: p });
                }
                (Some(vary.key.clone()), members)
            }
            _ => {
                validate(&effective, &base, "")?;
                (
                    None,
                    vec![Member {
                        value: String::new(),
                        params: base.clone(),
                    }],
                )
            }
        };
        let description = file.description.unwrap_or_else(|| match &source {
            Source::File(path) => format!("preset file {path}"),
            Source::Sets => "the --set values".into(),
            Source::Embedded => String::new(),
        });
        Ok(Preset {
            name: name.to_string(),
            title: file.title.unwrap_or_else(|| name.to_string()),
            description,
            note: file.note,
            source,
            base,
            vary_key,
            members,
            claims: file.claim,
        })
    }

    /// An embedded preset by name, or a preset file by path, with `overrides`.
    pub fn load(name_or_path: &str, overrides: &[(String, String)]) -> Result<Self, PresetError> {
        if let Some((name, text)) = EMBEDDED
            .iter()
            .chain(EMBEDDED_BEYOND)
            .find(|(n, _)| *n == name_or_path)
        {
            return Self::parse(name, text, overrides);
        }
        let path = Path::new(name_or_path);
        if path.is_file() {
            let text = std::fs::read_to_string(path).map_err(|e| PresetError::Io {
                path: name_or_path.to_string(),
                message: e.to_string(),
            })?;
            let name = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            return Self::parse_from(&name, Source::File(name_or_path.into()), &text, overrides);
        }
        Err(PresetError::Unknown {
            name: name_or_path.to_string(),
            known: EMBEDDED
                .iter()
                .chain(EMBEDDED_BEYOND)
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })
    }

    /// How messages name member `i`: the preset and, for a family, the varied key's value —
    /// `fig06 (ratio = 0.5)`, or `fig06` for a single run. Loading errors name members the same
    /// way.
    pub fn member_label(&self, i: usize) -> String {
        format!("{}{}", self.name, self.member_part(i))
    }

    /// The parameter error `source` of member `i`, named as loading names it:
    /// ``preset `fig06` (ratio = 0.5): …``.
    pub fn member_error(&self, i: usize, source: ParamError) -> PresetError {
        let name = (self.source != Source::Sets).then_some(self.name.as_str());
        PresetError::Param {
            at: place(name, &self.member_part(i), None),
            source,
        }
    }

    /// ` (ratio = 0.5)` for member `i` of a family, `` for a single run.
    fn member_part(&self, i: usize) -> String {
        match &self.vary_key {
            Some(k) => member_suffix(k, &self.members[i].value),
            None => String::new(),
        }
    }

    /// The legend text of member `i` in figures and reports: the varied key, its value and unit
    /// (`Ft = 0.3 N`; for the blade ratio also the phase delay, `ls/lr = 0.5 (phi = 180 deg)`), or
    /// `single run`.
    pub fn member_legend(&self, i: usize) -> String {
        let Member { value, params: p } = &self.members[i];
        match self.vary_key.as_deref() {
            None => "single run".into(),
            Some("ratio") | Some("ls") | Some("lr") => format!(
                "ls/lr = {} (phi = {:.0} deg)",
                trim_num(p.blade_ratio()),
                (p.blade_ratio() * 360.0) % 360.0
            ),
            Some("direction") => format!("sweep {value}"),
            Some("ft") => format!("Ft = {value} N"),
            Some("vr") => format!("vr = {value} m/s"),
            Some(k) => {
                let unit = crate::model::params::spec(k).map(|s| s.unit).unwrap_or("");
                format!("{k} = {value} {unit}").trim_end().to_string()
            }
        }
    }

    /// Every embedded preset, parsed.
    pub fn all_embedded() -> Result<Vec<Preset>, PresetError> {
        EMBEDDED
            .iter()
            .map(|(n, t)| Self::parse(n, t, &[]))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn members_are_named_one_way_in_messages_and_one_way_in_legends() {
        let fig06 = Preset::load("fig06", &[]).unwrap();
        assert_eq!(fig06.member_label(5), "fig06 (ratio = 0.5)");
        assert_eq!(fig06.member_legend(5), "ls/lr = 0.5 (phi = 180 deg)");
        let bad = ParamError::BadValue {
            key: "dt".into(),
            value: "1".into(),
            allowed: "a step".into(),
        };
        assert_eq!(
            fig06.member_error(1, bad.clone()).to_string(),
            format!("preset `fig06` (ratio = 0.9): {bad}")
        );
        let fig13 = Preset::load("fig13", &[]).unwrap();
        assert_eq!(fig13.member_legend(0), "Ft = 0.2 N");
        let one = Preset::load("fig06", &[("ratio".into(), "0.7".into())]).unwrap();
        assert_eq!(one.member_label(0), "fig06");
        assert_eq!(one.member_legend(0), "single run");
    }

    fn sets(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn conflicts_are_the_two_ways_of_saying_one_thing() {
        assert!(conflict("ratio", "0.5", "ls", "3").is_some());
        assert!(conflict("lr", "4", "ratio", "0.5").is_some());
        assert!(conflict("ft", "0.3", "ft1", "0.2").is_some());
        assert!(conflict("ft2", "0.2", "ft", "0.3").is_some());
        assert!(conflict("ft", "0.3", "ft1", "0.30").is_none(), "same value");
        assert!(conflict("ft", "0.3", "ft", "0.4").is_some());
        assert!(conflict("ft", "0.3", "ft", "0.3").is_none());
        assert!(conflict("ls", "3", "lr", "4").is_none());
        assert!(conflict("ft1", "0.1", "ft2", "0.2").is_none());
        assert!(conflict("ratio", "0.5", "ft", "0.2").is_none());
    }

    #[test]
    fn set_values_override_base_values_whichever_way_they_say_it() {
        let text = "[base]\nratio = 0.8\nft = 0.3\nmodel = \"element\"\n";
        let p = Preset::parse("x", text, &sets(&[("ls", "3"), ("lr", "4")])).unwrap();
        assert_eq!(p.base.blade_ratio(), 0.75);
        let p = Preset::parse("x", text, &sets(&[("ft1", "0.1")])).unwrap();
        assert_eq!(p.base.ft_n, [0.1, 0.3]);
        let counts = "[base]\nls = 3\nlr = 4\nft1 = 0.1\n";
        let p = Preset::parse("x", counts, &sets(&[("ratio", "0.5"), ("ft", "0.2")])).unwrap();
        assert_eq!((p.base.blade_ratio(), p.base.ft_n), (0.5, [0.2, 0.2]));
        // Half of the counts over a ratio leaves a count without its partner.
        let e = Preset::parse("x", text, &sets(&[("ls", "3")])).unwrap_err();
        assert!(e.to_string().contains("needs `lr`"), "{e}");
    }

    #[test]
    fn set_errors_name_set_and_file_errors_their_line() {
        let e = Preset::from_sets(&sets(&[("m1", "0")])).unwrap_err();
        assert!(e.to_string().starts_with("--set: parameter `m1`"), "{e}");
        let e = Preset::parse("x", "[base]\nf0 = 1\n\nm2 = -1\n", &[]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("preset `x`, line 4: parameter `m2`"),
            "{e}"
        );
        let e = Preset::parse("x", "[base]\nf0 = 1\n", &sets(&[("m2", "-1")])).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("preset `x` (--set): parameter `m2`"),
            "{e}"
        );
        let e = Preset::parse("x", "[base]\nf0 = = 1\n", &[]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("preset `x` is malformed: line 2, `f0`"),
            "{e}"
        );
    }
}
