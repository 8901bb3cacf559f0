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
