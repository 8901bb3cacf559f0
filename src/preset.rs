//! Presets: TOML files describing a family of runs (base parameters plus the values of one
//! varied parameter), embedded in the binary and also loadable from a path.

use std::path::Path;

use serde::Deserialize;

use crate::model::params::{ParamError, Params};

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
        /// What the parser said.
        message: String,
    },
    /// A parameter in it is bad.
    #[error("preset `{name}`{member}: {source}")]
    Param {
        /// The preset.
        name: String,
        /// " (ratio = 0.5)" naming the member, or "".
        member: String,
        /// The parameter error.
        source: ParamError,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetFile {
    title: String,
    description: String,
    #[serde(default)]
    note: String,
    base: toml::Table,
    vary: Option<VaryFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VaryFile {
    key: String,
    values: Vec<toml::Value>,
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
}

/// ` (key = value)`: how messages name a member of a family, after its preset's name.
fn member_suffix(key: &str, value: &str) -> String {
    format!(" ({key} = {value})")
}

/// `x` with at most four decimals and no trailing zeros (`0.7`, `112.5`, `0.3333`): numbers in
/// legends and figure subtitles.
pub(crate) fn trim_num(x: f64) -> String {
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

impl Preset {
    /// Parses a preset from TOML text, applying `overrides` (key, value) to its base values.
    /// Overriding the varied key leaves a single run with that value.
    pub fn parse(
        name: &str,
        text: &str,
        overrides: &[(String, String)],
    ) -> Result<Self, PresetError> {
        let file: PresetFile = toml::from_str(text).map_err(|e| PresetError::Malformed {
            name: name.to_string(),
            message: e.to_string(),
        })?;
        let param_err = |member: String| {
            let name = name.to_string();
            move |source| PresetError::Param {
                name,
                member,
                source,
            }
        };
        let mut base = Params::default();
        // Model first, so that the rest is read in its context; then in file order.
        let mut entries: Vec<(&String, &toml::Value)> = file.base.iter().collect();
        entries.sort_by_key(|(k, _)| k.as_str() != "model");
        for (k, v) in entries {
            base.set(k, &value_text(v))
                .map_err(param_err(String::new()))?;
        }
        for (k, v) in overrides {
            base.set(k, v).map_err(param_err(" (--set)".into()))?;
        }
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
                    let mut p = base.clone();
                    // A value is either the varied key's value, or a table that sets it
                    // together with the keys that must change with it.
                    let (value, extra) = match v {
                        toml::Value::Table(t) => {
                            let Some(own) = t.get(&vary.key) else {
                                return Err(PresetError::Malformed {
                                    name: name.into(),
                                    message: format!("a [vary] table value lacks `{}`", vary.key),
                                });
                            };
                            (
                                value_text(own),
                                t.iter().filter(|(k, _)| **k != vary.key).collect(),
                            )
                        }
                        _ => (value_text(v), Vec::new()),
                    };
                    let label = member_suffix(&vary.key, &value);
                    for (k, x) in extra {
                        p.set(k, &value_text(x)).map_err(param_err(label.clone()))?;
                    }
                    p.set(&vary.key, &value).map_err(param_err(label.clone()))?;
                    p.validate().map_err(param_err(label))?;
                    members.push(Member { value, params: p });
                }
                (Some(vary.key.clone()), members)
            }
            _ => {
                base.validate().map_err(param_err(String::new()))?;
                (
                    None,
                    vec![Member {
                        value: String::new(),
                        params: base.clone(),
                    }],
                )
            }
        };
        Ok(Preset {
            name: name.to_string(),
            title: file.title,
            description: file.description,
            note: file.note,
            base,
            vary_key,
            members,
        })
    }

    /// An embedded preset by name, or a preset file by path, with `overrides`.
    pub fn load(name_or_path: &str, overrides: &[(String, String)]) -> Result<Self, PresetError> {
        if let Some((name, text)) = EMBEDDED.iter().find(|(n, _)| *n == name_or_path) {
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
            return Self::parse(&name, &text, overrides);
        }
        Err(PresetError::Unknown {
            name: name_or_path.to_string(),
            known: EMBEDDED
                .iter()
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
        PresetError::Param {
            name: self.name.clone(),
            member: self.member_part(i),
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
}
