//! The parameter panel's rows: which keys it lists, how a value steps (fine, coarse, through
//! a choice), and how a number is printed.

use crate::model::params::{Kind, Params, SPECS, Spec};
use crate::model::topology;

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

/// The parameter keys the panel lists for the model and law of `params`, in [`SPECS`] order:
/// those that apply to it ([`topology::applies`]), less the run-mode keys and the ring's list
/// of blade deviations (set in a preset, not stepped).
pub fn visible_specs(params: &Params) -> Vec<&'static Spec> {
    SPECS
        .iter()
        .filter(|s| !HIDDEN_KEYS.contains(&s.key) && s.key != "deltas")
        .filter(|s| topology::applies(params, s.key))
        .collect()
}

/// How a number steps: by fixed amounts (fine, coarse) to their multiples, or on round values
/// (fine: two significant digits; coarse: the 1-2-5 series).
#[derive(Debug, Clone, Copy, PartialEq)]
enum StepRule {
    Linear(f64, f64),
    Round,
    /// Round values, from 0 up to the first one given (and down from it to 0).
    RoundFromZero(f64),
}

fn step_rule(key: &str) -> StepRule {
    match key {
        "ratio" => StepRule::Linear(0.01, 0.1),
        "f_start" | "f_end" => StepRule::Linear(0.05, 0.5),
        "ft" | "ft1" | "ft2" | "b1" | "b2" | "rise" => StepRule::Linear(0.01, 0.1),
        "vr" | "f0" => StepRule::Linear(0.1, 1.0),
        "mistuning" => StepRule::Linear(0.005, 0.05),
        "kc" => StepRule::RoundFromZero(100.0),
        _ => StepRule::Round,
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

/// One step of `v` up (`up`) or down to the next multiple of `step` (from a value off the
/// grid, the nearest multiple that way).
fn linear_step(v: f64, step: f64, up: bool) -> f64 {
    let k = v / step;
    let on_grid = (k - k.round()).abs() < 1e-6;
    let k = match (on_grid, up) {
        (true, true) => k.round() + 1.0,
        (true, false) => k.round() - 1.0,
        (false, true) => k.ceil(),
        (false, false) => k.floor(),
    };
    round_sig(k * step)
}

/// One fine step of a positive `v` on values of two significant digits (0.2 → 0.21,
/// 0.2 → 0.19, 1e-4 → 1.1e-4, 1e-4 → 9.9e-5).
fn fine_round_step(v: f64, up: bool) -> f64 {
    let decade = 10f64.powf(v.log10().floor());
    let mantissa = v / decade;
    // At the start of a decade a step down uses the finer grid of the decade below.
    let grid = if !up && (mantissa - 1.0).abs() < 1e-9 {
        decade / 100.0
    } else {
        decade / 10.0
    };
    linear_step(v, grid, up)
}

/// One coarse step of a positive `v` along 1, 2, 5, 10, 20, … (from a value between them,
/// the nearest one that way).
fn coarse_round_step(v: f64, up: bool) -> f64 {
    let decade = 10f64.powf(v.log10().floor() - 1.0);
    let series: Vec<f64> = (0..3)
        .flat_map(|d| [1.0, 2.0, 5.0].map(|m| round_sig(m * decade * 10f64.powi(d))))
        .collect();
    let next = if up {
        series.iter().copied().find(|s| *s > v * (1.0 + 1e-9))
    } else {
        series.iter().rev().copied().find(|s| *s < v * (1.0 - 1e-9))
    };
    next.unwrap_or(v)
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
        Kind::List { .. } | Kind::File => None,
        Kind::Int { min, max } => {
            // In i128: the seed's range reaches u64::MAX − 1.
            let v: i128 = now.parse().ok()?;
            let d = if coarse { 10 } else { 1 };
            let new = (v + i128::from(steps) * d).clamp(i128::from(min), i128::from(max));
            (new != v).then(|| new.to_string())
        }
        Kind::Real { min, max, min_open } => {
            let v: f64 = now.parse().ok()?;
            let up = steps > 0;
            let mut new = v;
            for _ in 0..steps.unsigned_abs() {
                new = match step_rule(spec.key) {
                    StepRule::Linear(f, c) => linear_step(new, if coarse { c } else { f }, up),
                    StepRule::RoundFromZero(first) if new <= 0.0 && up => first,
                    StepRule::RoundFromZero(first) if new <= first * (1.0 + 1e-9) && !up => 0.0,
                    StepRule::RoundFromZero(_) if new <= 0.0 => return None,
                    StepRule::RoundFromZero(_) if coarse => coarse_round_step(new, up),
                    StepRule::RoundFromZero(_) => fine_round_step(new, up),
                    StepRule::Round if new <= 0.0 => return None,
                    StepRule::Round if coarse => coarse_round_step(new, up),
                    StepRule::Round => fine_round_step(new, up),
                };
            }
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
        let keys = |m: &str| {
            let mut p = Params::default();
            p.set("model", m).unwrap();
            visible_specs(&p).iter().map(|s| s.key).collect::<Vec<_>>()
        };
        let d = keys("direct");
        let e = keys("element");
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

    #[test]
    fn ring_keys_step_up_from_zero() {
        let mut p = Params::default();
        p.set("model", "ring").unwrap();
        let spec = |k: &str| SPECS.iter().find(|s| s.key == k).unwrap();
        assert_eq!(stepped(&p, spec("kc"), 1, false).as_deref(), Some("100"));
        assert_eq!(stepped(&p, spec("kc"), -1, false), None, "0 is the bound");
        p.set("kc", "100").unwrap();
        assert_eq!(stepped(&p, spec("kc"), 1, false).as_deref(), Some("110"));
        assert_eq!(stepped(&p, spec("kc"), -1, false).as_deref(), Some("0"));
        assert_eq!(
            stepped(&p, spec("mistuning"), 1, false).as_deref(),
            Some("0.005")
        );
        assert_eq!(stepped(&p, spec("eo"), 1, false).as_deref(), Some("2"));
        assert_eq!(stepped(&p, spec("blades"), 1, true).as_deref(), Some("34"));
        assert_eq!(
            stepped(&p, spec("coupling"), 1, false).as_deref(),
            Some("element")
        );
        assert_eq!(stepped(&p, spec("seed"), 1, false).as_deref(), Some("2"));
        // Every ring key has its row, and kt its row under the Jenkins law.
        let rows = |p: &Params| visible_specs(p).iter().map(|s| s.key).collect::<Vec<_>>();
        for k in [
            "blades",
            "eo",
            "coupling",
            "kc",
            "mistuning",
            "seed",
            "reduction",
        ] {
            assert!(rows(&p).contains(&k), "{k}");
        }
        assert!(!rows(&p).contains(&"kt"));
        p.set("law", "jenkins").unwrap();
        assert!(rows(&p).contains(&"kt"));
    }

    #[test]
    fn steps_go_to_round_values() {
        assert_eq!(fine_round_step(0.2, true), 0.21);
        assert_eq!(fine_round_step(0.2, false), 0.19);
        assert_eq!(fine_round_step(0.198, false), 0.19);
        assert_eq!(fine_round_step(1e-4, true), 1.1e-4);
        assert_eq!(fine_round_step(1e-4, false), 9.9e-5);
        assert_eq!(fine_round_step(100000.0, true), 110000.0);
        assert_eq!(coarse_round_step(0.2, true), 0.5);
        assert_eq!(coarse_round_step(0.2, false), 0.1);
        assert_eq!(coarse_round_step(0.25, true), 0.5);
        assert_eq!(coarse_round_step(0.25, false), 0.2);
        assert_eq!(coarse_round_step(1e-4, true), 2e-4);
        assert_eq!(coarse_round_step(100.0, false), 50.0);
        assert_eq!(linear_step(0.3, 0.01, true), 0.31);
        assert_eq!(linear_step(1.01, 0.1, false), 1.0);
        assert_eq!(linear_step(111.75, 0.5, true), 112.0);
    }
}
