//! How a parameter key is declared: what kind of value it takes ([`Kind`], [`Spec`]), where it
//! lives in [`Params`] ([`Field`]) and how its text is parsed and range-checked.

use super::{ParamError, Params};

/// What kind of value a parameter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A real number within `[min, max]`; `min_open` excludes `min` itself.
    Real {
        /// Lower bound.
        min: f64,
        /// Upper bound (inclusive).
        max: f64,
        /// Whether `min` itself is excluded.
        min_open: bool,
    },
    /// A whole number within `[min, max]`.
    Int {
        /// Lower bound (inclusive).
        min: u64,
        /// Upper bound (inclusive).
        max: u64,
    },
    /// One word of a fixed list.
    Choice(&'static [&'static str]),
    /// A comma-separated list of real numbers, each within `[min, max]` (presets and `--set`).
    List {
        /// Lower bound of every entry (inclusive).
        min: f64,
        /// Upper bound of every entry (inclusive).
        max: f64,
    },
    /// A file's path (read when set).
    File,
}

/// Description of one parameter key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spec {
    /// The key as written in presets and `--set`.
    pub key: &'static str,
    /// Unit as shown to people ("" for dimensionless).
    pub unit: &'static str,
    /// One line saying what it is.
    pub help: &'static str,
    /// Allowed values.
    pub kind: Kind,
}

/// The allowed interval of a real parameter: `(min, max]` when `min_open`, else `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Range {
    pub(super) min: f64,
    pub(super) max: f64,
    pub(super) min_open: bool,
}

pub(super) const fn pos(max: f64) -> Range {
    Range {
        min: 0.0,
        max,
        min_open: true,
    }
}
pub(super) const fn nonneg(max: f64) -> Range {
    Range {
        min: 0.0,
        max,
        min_open: false,
    }
}
pub(super) const fn closed(min: f64, max: f64) -> Range {
    Range {
        min,
        max,
        min_open: false,
    }
}

/// Where a parameter lives in [`Params`]: the type and allowed values of its text, how to read
/// the field and how to store a checked value. `get` gives `None` for an unset option.
#[derive(Clone, Copy)]
pub(super) enum Field {
    /// A real number within a range.
    Real {
        range: Range,
        get: fn(&Params) -> Option<f64>,
        set: fn(&mut Params, f64),
    },
    /// A whole number within `[min, max]`.
    Int {
        min: u64,
        max: u64,
        get: fn(&Params) -> Option<u64>,
        set: fn(&mut Params, u64),
    },
    /// One word of a fixed list; `set` is given one of `words`.
    Choice {
        words: &'static [&'static str],
        get: fn(&Params) -> &'static str,
        set: fn(&mut Params, &str),
    },
    /// A real number whose store can refuse it (a relation with another field).
    Checked {
        range: Range,
        get: fn(&Params) -> Option<f64>,
        set: fn(&mut Params, &str, f64) -> Result<(), ParamError>,
    },
    /// A list of reals, each within `[min, max]`; `get` gives `None` while unset.
    List {
        min: f64,
        max: f64,
        get: fn(&Params) -> Option<&[f64]>,
        set: fn(&mut Params, Vec<f64>),
    },
    /// A file's path, read (and refused with its fault) by `set`; `get` gives `None` while
    /// unset.
    File {
        get: fn(&Params) -> Option<String>,
        set: fn(&mut Params, &str) -> Result<(), ParamError>,
    },
}

impl Field {
    /// The allowed values, as the spec shows them.
    pub(super) const fn kind(&self) -> Kind {
        match *self {
            Field::Real { range, .. } => Kind::Real {
                min: range.min,
                max: range.max,
                min_open: range.min_open,
            },
            Field::Int { min, max, .. } => Kind::Int { min, max },
            Field::Choice { words, .. } => Kind::Choice(words),
            Field::Checked { range, .. } => Kind::Real {
                min: range.min,
                max: range.max,
                min_open: range.min_open,
            },
            Field::List { min, max, .. } => Kind::List { min, max },
            Field::File { .. } => Kind::File,
        }
    }

    /// Parses and range-checks `value`, then stores it.
    pub(super) fn write(&self, p: &mut Params, key: &str, value: &str) -> Result<(), ParamError> {
        match *self {
            Field::Real { range, set, .. } => set(p, parse_real(key, value, range)?),
            Field::Int { min, max, set, .. } => set(p, parse_int(key, value, min, max)?),
            Field::Choice { words, set, .. } => set(p, parse_choice(key, value, words)?),
            Field::Checked { range, set, .. } => {
                let x = parse_real(key, value, range)?;
                let mut q = p.clone();
                set(&mut q, value, x)?;
                *p = q;
            }
            Field::List { min, max, set, .. } => set(p, parse_list(key, value, min, max)?),
            Field::File { set, .. } => set(p, value.trim())?,
        }
        Ok(())
    }

    /// The value as text, in the form `write` accepts: reals by `Display`, which round-trips.
    pub(super) fn read(&self, p: &Params) -> Option<String> {
        match *self {
            Field::Real { get, .. } => get(p).map(|x| format!("{x}")),
            Field::Int { get, .. } => get(p).map(|x| x.to_string()),
            Field::Choice { get, .. } => Some(get(p).to_string()),
            Field::Checked { get, .. } => get(p).map(|x| format!("{x}")),
            Field::List { get, .. } => get(p).map(|xs| {
                xs.iter()
                    .map(|x| format!("{x}"))
                    .collect::<Vec<_>>()
                    .join(",")
            }),
            Field::File { get, .. } => get(p),
        }
    }
}

/// One parameter, declared once: its spec, its default and its field.
pub(super) struct Param {
    pub(super) key: &'static str,
    pub(super) unit: &'static str,
    pub(super) help: &'static str,
    /// The default as text, applied through the field's own setter by [`Params::default`];
    /// `None` leaves an option unset. Written as `get` reports it (a unit test checks).
    pub(super) default: Option<&'static str>,
    pub(super) field: Field,
}

impl Param {
    pub(super) const fn spec(&self) -> Spec {
        Spec {
            key: self.key,
            unit: self.unit,
            help: self.help,
            kind: self.field.kind(),
        }
    }
}

pub(super) fn parse_real(key: &str, value: &str, range: Range) -> Result<f64, ParamError> {
    let Range { min, max, min_open } = range;
    let range = if min_open {
        format!("a number > {min} and <= {max}")
    } else {
        format!("a number >= {min} and <= {max}")
    };
    let x: f64 = value
        .trim()
        .parse()
        .map_err(|_| ParamError::bad(key, value, range.clone()))?;
    let below = if min_open { x <= min } else { x < min };
    if !x.is_finite() || below || x > max {
        return Err(ParamError::bad(key, value, range));
    }
    Ok(x)
}

pub(super) fn parse_int(key: &str, value: &str, min: u64, max: u64) -> Result<u64, ParamError> {
    let range = format!("a whole number from {min} to {max}");
    let x: u64 = value
        .trim()
        .parse()
        .map_err(|_| ParamError::bad(key, value, range.clone()))?;
    if x < min || x > max {
        return Err(ParamError::bad(key, value, range));
    }
    Ok(x)
}

pub(super) fn parse_list(
    key: &str,
    value: &str,
    min: f64,
    max: f64,
) -> Result<Vec<f64>, ParamError> {
    let allowed = format!("a comma-separated list of numbers, each >= {min} and <= {max}");
    let inner = value.trim().trim_start_matches('[').trim_end_matches(']');
    let xs: Result<Vec<f64>, _> = inner.split(',').map(|t| t.trim().parse::<f64>()).collect();
    match xs {
        Ok(xs) if xs.iter().all(|x| x.is_finite() && (min..=max).contains(x)) => Ok(xs),
        _ => Err(ParamError::bad(key, value, allowed)),
    }
}

pub(super) fn parse_choice<'a>(
    key: &str,
    value: &str,
    choices: &[&'a str],
) -> Result<&'a str, ParamError> {
    let v = value.trim();
    choices
        .iter()
        .copied()
        .find(|c| *c == v)
        .ok_or_else(|| ParamError::bad(key, value, format!("one of {}", choices.join(", "))))
}
