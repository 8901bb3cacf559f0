//! What a stepped-sine hold reports and when it counts as settled.

use super::period::PeriodPoint;

/// Periods per settling window: amplitudes are the maxima over a window.
pub const WINDOW_PERIODS: u64 = 10;
/// Consecutive windows whose change must stay below the tolerance.
pub const SETTLED_WINDOWS: u32 = 3;

/// The steady response at one held frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyPoint {
    /// Amplitudes over the last window (max over its periods) and the last period's phases.
    pub point: PeriodPoint,
    /// Periods held at this frequency.
    pub periods: u64,
    /// Whether the amplitudes settled within the tolerance before the cap on periods.
    pub settled: bool,
}

/// Settling rules of a hold.
#[derive(Debug, Clone, Copy)]
pub struct Rules {
    /// Relative change of the strobe points that counts as settled.
    pub tol: f64,
    /// Cap on periods held at one frequency.
    pub max_periods: u64,
}
