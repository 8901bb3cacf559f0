//! The parameter panel's rows: which keys it lists, how a value steps (fine, coarse, through
//! a choice), and how a number is printed.

use crate::model::params::{Kind, Model, Params, SPECS, Spec};

/// Keys never shown: run modes other than the sweep, and the blade counts / disk speed (the
/// panel sets the delay through `ratio`).
pub(super) const HIDDEN_KEYS: &[&str] = &[
    "f_step",
    "duration",
    "tol",
    "max_periods",
    "decimate",
    "ls",
    "lr",
    "rpm",
];

/// The parameter keys the panel lists for `model`, in [`SPECS`] order. Direct contact has one
/// friction force `ft`; the element has one per contact and its own mass and spring.
pub fn visible_specs(model: Model) -> Vec<&'static Spec> {
    SPECS
        .iter()
        .filter(|s| !HIDDEN_KEYS.contains(&s.key))
        .filter(|s| match model {
            Model::Direct => !matches!(s.key, "m3" | "k3" | "ft1" | "ft2") && !ring_key(s.key),
            Model::Element => s.key != "ft" && !ring_key(s.key),
            Model::Ring => !matches!(s.key, "m2" | "k2" | "b2" | "ft" | "deltas"),
        })
        .collect()
}

/// Keys only a ring (or the Jenkins law) reads, hidden from the couples' panel.
fn ring_key(key: &str) -> bool {
    matches!(
        key,
        "blades" | "eo" | "coupling" | "kc" | "kt" | "mistuning" | "seed" | "deltas"
    )
}

/// How a number steps: fixed amounts, or a relative factor.
#[derive(Debug, Clone, Copy, PartialEq)]
enum StepRule {
    Linear(f64, f64),
    Relative(f64, f64),
}

fn step_rule(key: &str) -> StepRule {
    match key {
        "ratio" => StepRule::Linear(0.01, 0.1),
        "f_start" | "f_end" => StepRule::Linear(0.05, 0.5),
        "ft" | "ft1" | "ft2" | "b1" | "b2" | "rise" => StepRule::Linear(0.01, 0.1),
        "vr" | "f0" => StepRule::Linear(0.1, 1.0),
        _ => StepRule::Relative(0.01, 0.1),
    }
}

/// Rounds to 9 significant digits so repeated steps do not print float residue.
fn round_sig(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e = 8 - x.abs().log10().floor() as i32;
    let s = 10f64.powi(e);
    (x * s).round() / s
}

/// The value of `key` moved `steps` fine or coarse steps, as text for [`Params::set`];
/// `None` when it cannot move that way (at a bound).
pub(super) fn stepped(params: &Params, spec: &Spec, steps: i32, coarse: bool) -> Option<String> {
    let now = params.get(spec.key)?;
    match spec.kind {
        Kind::Choice(options) => {
            let i = options.iter().position(|o| *o == now).unwrap_or(0) as i32;
            let n = options.len() as i32;
            Some(options[(i + steps).rem_euclid(n) as usize].to_string())
        }
        Kind::List { .. } => None,
        Kind::Int { min, max } => {
            let v: i64 = now.parse().ok()?;
            let d = if coarse { 10 } else { 1 };
            Some(
                (v + i64::from(steps) * d)
                    .clamp(min as i64, max as i64)
                    .to_string(),
            )
        }
        Kind::Real { min, max, min_open } => {
            let v: f64 = now.parse().ok()?;
            let new = match step_rule(spec.key) {
                StepRule::Linear(f, c) => v + f64::from(steps) * if coarse { c } else { f },
                StepRule::Relative(f, c) => v * (1.0 + if coarse { c } else { f }).powi(steps),
            };
            let new = round_sig(new).min(max);
            let new = if new < min || (min_open && new <= min) {
                if min_open { return None } else { min }
            } else {
                new
            };
            (new != v).then(|| format!("{new}"))
        }
    }
}

/// Compact number: up to 6 significant digits, exponent when huge or tiny.
pub fn format_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e6).contains(&a) {
        let s = format!("{v:.3e}");
        // 1.000e5 -> 1e5, 2.500e-4 -> 2.5e-4
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    } else {
        let decimals = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panel_shows_element_keys_only_for_the_element() {
        let keys = |m| visible_specs(m).iter().map(|s| s.key).collect::<Vec<_>>();
        let d = keys(Model::Direct);
        let e = keys(Model::Element);
        for k in ["m3", "k3", "ft1", "ft2"] {
            assert!(!d.contains(&k) && e.contains(&k), "{k}");
        }
        assert!(d.contains(&"ft") && !e.contains(&"ft"));
        for k in HIDDEN_KEYS {
            assert!(!d.contains(k) && !e.contains(k));
        }
    }

    #[test]
    fn number_format() {
        assert_eq!(format_number(111.75), "111.75");
        assert_eq!(format_number(100000.0), "100000");
        assert_eq!(format_number(1e-4), "1e-4");
        assert_eq!(format_number(2.5e-4), "2.5e-4");
        assert_eq!(format_number(0.7), "0.7");
        assert_eq!(round_sig(0.1 + 0.2), 0.3);
    }
}
