//! The physics tests' shared set-up: parameters from `key=value` pairs, a harmonic-balance curve.
#![allow(dead_code)] // each test file uses its own share of these

use blade_couple::model::Params;
use blade_couple::sim::hb::{Hb, HbPoint, HbSettings};

/// The defaults with `sets` applied, validated.
pub fn params(sets: &[(&str, &str)]) -> Params {
    let mut p = Params::default();
    for (k, v) in sets {
        p.set(k, v).unwrap();
    }
    p.validate().unwrap();
    p
}

/// Every point of `p`'s harmonic-balance curve under `settings`.
pub fn curve(p: &Params, settings: HbSettings) -> Vec<HbPoint> {
    Hb::new(p, settings).unwrap().map(|r| r.unwrap()).collect()
}

/// The one point of `sets` (on the defaults) at `f_hz`: the balance solved at one frequency.
pub fn at(sets: &[(&str, &str)], f_hz: f64, settings: HbSettings) -> HbPoint {
    let f = format!("{f_hz}");
    let mut all = sets.to_vec();
    all.extend([("f_start", f.as_str()), ("f_end", f.as_str())]);
    let pts = curve(&params(&all), settings);
    assert_eq!(pts.len(), 1);
    pts[0].clone()
}

/// The default settings without stability.
pub fn no_stability() -> HbSettings {
    HbSettings {
        stability: false,
        ..HbSettings::default()
    }
}
