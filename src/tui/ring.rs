//! What the explorer shows of a bladed wheel (`model = ring`), apart from drawing it: the
//! nodal diameter an engine order excites, the one-number summary of a ring's response point
//! that the response chart draws (the largest blade amplitude), the per-blade state the worker
//! keeps between frames ([`RingTracker`]) and how many blades share a column on a narrow
//! screen ([`blades_per_column`]).

use crate::model::channel::Read;
use crate::sim::PeriodPoint;

use super::protocol::RingFrame;

/// Which way the excited wave runs round the wheel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wave {
    /// A travelling wave in the direction of rotation (eo mod N below N/2).
    Forward,
    /// A travelling wave against it (eo mod N above N/2: aliased onto N − eo mod N).
    Backward,
    /// No travelling wave: eo mod N = 0 (every blade in phase) or N/2 (neighbours in
    /// anti-phase).
    Standing,
}

/// The nodal diameter excited by engine order `eo` on a wheel of `blades` blades: eo folded
/// into 0 … N/2 (nd = eo mod N; above N/2 it is N − nd and the wave runs backward), and the
/// direction of the wave.
pub fn nodal_diameter(eo: u64, blades: u64) -> (u64, Wave) {
    let n = blades.max(1);
    let nd = eo % n;
    if nd == 0 || 2 * nd == n {
        (nd, Wave::Standing)
    } else if 2 * nd > n {
        (n - nd, Wave::Backward)
    } else {
        (nd, Wave::Forward)
    }
}

/// The response point a ring's curve keeps: `amp_m = [amax]`, the largest amplitude of the
/// first `blades` bodies (the blades; an element ring's friction elements follow them and are
/// left out), `arel_m = [the largest relative displacement of any contact]` and `phase_deg`
/// the phase of the blade that moves most, and under the 2-D law one contact's period: the
/// normal load's range over every contact, with the shares of the contact that opens most.
/// Sweep and steady (HB) points alike, so the curves stay small whatever N is.
pub fn summary(p: &PeriodPoint, blades: usize) -> PeriodPoint {
    let read = |r: Read| p.read(r, blades).unwrap_or(0.0);
    let j = read(Read::LargestBladeNumber) as usize - 1;
    PeriodPoint {
        f_hz: p.f_hz,
        t_s: p.t_s,
        amp_m: vec![read(Read::LargestBlade)],
        arel_m: vec![read(Read::LargestRelative)],
        phase_deg: vec![p.phase_deg.get(j).copied().unwrap_or(0.0)],
        contacts: p
            .contacts
            .iter()
            .copied()
            .reduce(|a, b| {
                let (low, high) = (
                    a.normal_min_n.min(b.normal_min_n),
                    a.normal_max_n.max(b.normal_max_n),
                );
                let mut most = if b.open > a.open { b } else { a };
                (most.normal_min_n, most.normal_max_n) = (low, high);
                most
            })
            .into_iter()
            .collect(),
    }
}

/// Blades per screen column for `blades` bars in `columns` columns (1 when they all fit).
pub fn blades_per_column(blades: usize, columns: usize) -> usize {
    blades.div_ceil(columns.max(1)).max(1)
}

/// What the worker keeps of a ring's run between frames: each blade's amplitude in the latest
/// finished period and the largest so far.
#[derive(Debug, Clone, PartialEq)]
pub struct RingTracker {
    blades: usize,
    gaps: usize,
    period_m: Vec<f64>,
    peak_m: Vec<f64>,
    f_hz: f64,
    open: Vec<f64>,
}

impl RingTracker {
    /// A tracker of a row of `blades` blades and `gaps` gaps, nothing seen yet.
    pub fn new(blades: usize, gaps: usize) -> Self {
        Self {
            blades,
            gaps,
            period_m: vec![0.0; blades],
            peak_m: vec![0.0; blades],
            f_hz: 0.0,
            open: Vec::new(),
        }
    }

    /// Number of blades.
    pub fn blades(&self) -> usize {
        self.blades
    }

    /// Takes in one finished period of the whole ring.
    pub fn observe(&mut self, p: &PeriodPoint) {
        let n = self.blades.min(p.amp_m.len());
        self.period_m[..n].copy_from_slice(&p.amp_m[..n]);
        for (peak, a) in self.peak_m.iter_mut().zip(&p.amp_m[..n]) {
            *peak = peak.max(*a);
        }
        self.f_hz = p.f_hz;
        // A gap's contacts are consecutive: one a gap (shroud), two (an element's).
        let gaps = self.gaps;
        let per = p.contacts.len().checked_div(gaps).unwrap_or(0);
        self.open = (0..if per > 0 { gaps } else { 0 })
            .map(|g| {
                (p.contacts[g * per..(g + 1) * per].iter())
                    .map(|c| c.open)
                    .fold(0.0, f64::max)
            })
            .collect();
    }

    /// The frame to show, with the blades' displacements `y_m` now (the first `blades` of the
    /// ring's bodies) at time `t_s`.
    pub fn frame(&self, t_s: f64, y_m: &[f64]) -> RingFrame {
        let n = self.blades.min(y_m.len());
        RingFrame {
            t_s,
            period_f_hz: self.f_hz,
            period_m: self.period_m.clone(),
            peak_m: self.peak_m.clone(),
            y_m: y_m[..n].to_vec(),
            open: self.open.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engine_orders_fold_into_nodal_diameters() {
        let n = 24;
        assert_eq!(nodal_diameter(3, n), (3, Wave::Forward));
        assert_eq!(nodal_diameter(21, n), (3, Wave::Backward));
        assert_eq!(nodal_diameter(12, n), (12, Wave::Standing));
        assert_eq!(nodal_diameter(0, n), (0, Wave::Standing));
        assert_eq!(nodal_diameter(24, n), (0, Wave::Standing));
        assert_eq!(nodal_diameter(27, n), (3, Wave::Forward));
        assert_eq!(nodal_diameter(13, n), (11, Wave::Backward));
        // An odd wheel has no N/2: (N − 1)/2 forward, (N + 1)/2 backward.
        assert_eq!(nodal_diameter(3, 7), (3, Wave::Forward));
        assert_eq!(nodal_diameter(4, 7), (3, Wave::Backward));
    }

    /// A gap's mark is its contact's open share: one contact a gap on a shroud ring, the
    /// larger of a friction element's two.
    #[test]
    fn each_gap_carries_the_open_share_of_its_contacts() {
        use crate::model::friction::ContactPeriod;
        let open = |o: f64| ContactPeriod {
            open: o,
            ..ContactPeriod::default()
        };
        let mut shroud = point(vec![1e-3; 3]);
        shroud.contacts = vec![open(0.0), open(0.25), open(0.5)];
        let mut t = RingTracker::new(3, 3);
        t.observe(&shroud);
        assert_eq!(t.frame(0.0, &[0.0; 3]).open, vec![0.0, 0.25, 0.5]);
        let mut element = point(vec![1e-3; 6]);
        element.contacts = [0.1, 0.0, 0.0, 0.3, 0.0, 0.0].map(open).to_vec();
        t.observe(&element);
        assert_eq!(t.frame(0.0, &[0.0; 3]).open, vec![0.1, 0.3, 0.0]);
        t.observe(&point(vec![1e-3; 3]));
        assert!(
            t.frame(0.0, &[0.0; 3]).open.is_empty(),
            "no 2-D contacts, no marks"
        );
        // A chain of three blades with a friction element in each of its two gaps.
        let mut chain = RingTracker::new(3, 2);
        let mut elements = point(vec![1e-3; 5]);
        elements.contacts = [0.0, 0.2, 0.4, 0.0].map(open).to_vec();
        chain.observe(&elements);
        assert_eq!(chain.frame(0.0, &[0.0; 3]).open, vec![0.2, 0.4]);
    }

    fn point(amp_m: Vec<f64>) -> PeriodPoint {
        let k = amp_m.len();
        PeriodPoint {
            f_hz: 112.0,
            t_s: 1.0,
            arel_m: vec![1e-5, 4e-5, 2e-5],
            phase_deg: (0..k).map(|i| -(i as f64)).collect(),
            contacts: Vec::new(),
            amp_m,
        }
    }

    #[test]
    fn the_summary_is_the_largest_blade_and_ignores_the_elements() {
        // Three blades, then three friction elements, one of them moving more than any blade.
        let p = point(vec![1e-3, 3e-3, 2e-3, 9e-3, 0.0, 0.0]);
        let s = summary(&p, 3);
        assert_eq!(s.amp_m, [3e-3]);
        assert_eq!(s.arel_m, [4e-5]);
        assert_eq!(s.phase_deg, [-1.0], "the phase of blade 2, the largest");
        assert_eq!((s.f_hz, s.t_s), (112.0, 1.0));
    }

    #[test]
    fn the_peak_so_far_never_falls_below_the_period() {
        let mut t = RingTracker::new(3, 3);
        t.observe(&point(vec![1e-3, 5e-3, 2e-3]));
        t.observe(&point(vec![2e-3, 1e-3, 2e-3]));
        let f = t.frame(0.5, &[1e-4, -2e-4, 3e-4, 7.0]);
        assert_eq!(f.period_m, [2e-3, 1e-3, 2e-3]);
        assert_eq!(f.peak_m, [2e-3, 5e-3, 2e-3]);
        assert_eq!(f.y_m, [1e-4, -2e-4, 3e-4], "only the blades");
    }

    #[test]
    fn blades_share_columns_only_past_the_width() {
        assert_eq!(blades_per_column(120, 48), 3);
        assert_eq!(blades_per_column(24, 80), 1);
    }
}
