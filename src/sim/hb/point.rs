//! One point of a harmonic-balance curve, and how its stability verdict is written and read
//! back in the CSV columns `stable` and `multiplier`.

use super::Bifurcation;
use crate::sim::period::PeriodPoint;

/// One point of a harmonic-balance curve.
#[derive(Debug, Clone, PartialEq)]
pub struct HbPoint {
    /// Frequency, amplitudes (max |y| over the synthesised period), relative displacements of
    /// the contacts and first-harmonic phases against F1, as every study reports them.
    pub point: PeriodPoint,
    /// Whether the periodic solution is stable (`None` when not computed).
    pub stable: Option<bool>,
    /// Largest Floquet multiplier modulus (`NaN` when not computed).
    pub multiplier: f64,
    /// That multiplier's angle |arg μ| in [0, π] [rad]: 0 real positive, π real negative, a
    /// complex pair between (`NaN` when not computed or not known).
    pub multiplier_angle_rad: f64,
    /// Where this point is a located bifurcation of the curve (see [`super::bifurcation`]).
    pub bifurcation: Option<Bifurcation>,
    /// On a tuned wheel judged per wave number: the least stable perturbation's wave-number
    /// offset p from the engine order (its motion holds wave numbers eo ± p; 0 is the
    /// travelling wave's own pattern). `None` elsewhere.
    pub wave_offset: Option<usize>,
    /// Whether multipliers 1 by structure (the sliders of Jenkins contacts that never slip)
    /// were set aside from `multiplier`: stable is then neutrally stable.
    pub neutral: bool,
    /// Share of the highest harmonic in Σ h²(a² + b²), the largest over the bodies: the
    /// convergence indicator (small when the harmonics suffice).
    pub top_harmonic_share: f64,
    /// Newton iterations the point took.
    pub iterations: usize,
    /// Work per period [J]: input by the forcing, viscous and friction dissipation.
    pub energy_j: [f64; 3],
    /// The solution's coefficients X (see [`super::balance`] for their order).
    pub coefficients: Vec<f64>,
}

/// A stability verdict as the CSV columns `stable` write it: `1` stable, `0` unstable,
/// `neutral` (stable, with multipliers 1 by structure set aside), empty where not judged.
pub fn verdict_word(stable: Option<bool>, neutral: bool) -> String {
    match stable {
        Some(true) if neutral => "neutral".to_string(),
        Some(s) => u8::from(s).to_string(),
        None => String::new(),
    }
}

/// A multiplier modulus as the CSV columns `multiplier` write it: 6 decimals, empty where not
/// judged (not finite).
pub fn multiplier_text(mu: f64) -> String {
    if mu.is_finite() {
        format!("{mu:.6}")
    } else {
        String::new()
    }
}

/// Reads [`verdict_word`] back: (stable, neutral); `None` for another word.
pub fn parse_verdict(word: &str) -> Option<(Option<bool>, bool)> {
    match word {
        "1" => Some((Some(true), false)),
        "0" => Some((Some(false), false)),
        "neutral" => Some((Some(true), true)),
        "" => Some((None, false)),
        _ => None,
    }
}

impl From<HbPoint> for PeriodPoint {
    /// The amplitudes and phases of a harmonic-balance point.
    fn from(p: HbPoint) -> Self {
        p.point
    }
}
