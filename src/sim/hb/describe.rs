//! What a solved point of the balance reports: amplitudes, relative displacements, phases,
//! the convergence indicator, the energy per period and the stability.

use std::f64::consts::TAU;

use super::balance::Balance;
use super::bloch::Split;
use super::stability::Leading;
use super::{HbSettings, hill, rigid, stability, switching};
use crate::model::System;
use crate::sim::period::PeriodPoint;

/// The exact switching monodromy of rigid stick up to this many bodies of the cell it is
/// taken on (a wheel's whole, also under the cyclic reduction, its contacts' forces turned
/// from the sector's; a tuned wheel's cell of N/gcd(eo, N) sectors, [`Split`]); the monodromy
/// of the integrator beyond (2n runs of one period). Shroud rings, Coulomb, a whole
/// `run --mode hb` curve of 83 points (2026-12-24), cells whole (eo = N/4 before the split):
/// 12 blades 0.05 s, 24 blades 0.19 s (integrated: 5.5 s), 48 blades 1.3 s; it grows as n⁴.
/// Split into 4-blade cells: 24 blades 0.03 s, 120 blades 0.08 s.
pub const RIGID_MAX_BODIES: usize = 48;

/// The exact switching monodromy of Jenkins contacts up to this many bodies of the cell (as
/// for [`RIGID_MAX_BODIES`]): its matrix
/// exponentials cost (2n + stuck contacts)³ at each of its ~4n switches, against the
/// integrator's ~n² per point. Shroud rings, eo = 3, a whole `run --mode hb` curve
/// (2026-12-24): 24 blades 0.25 s for 96 points (integrated: 75–92 ms a point), 48 blades
/// 2.6 s for 98.
pub const SWITCHING_MAX_BODIES: usize = 48;

/// The exact switching monodromy costs about what a point does up to this many bodies of the
/// cell: the
/// 24-blade Jenkins ring's curve above is 2.6 ms a point, monodromy and all (0.76 s, 7.9 ms,
/// with nalgebra's Padé exponential of every slider's state before 2026-12-24).
pub const CHEAP_SWITCHING_BODIES: usize = 24;

/// The exact rigid-stick monodromy is cheap enough to draw live up to this many bodies of the
/// cell: the
/// 24-blade Coulomb ring's curve above is 2.3 ms a point.
pub const CHEAP_RIGID_BODIES: usize = 24;

/// The integrated monodromy (the 2-D law's) is cheap enough to draw live up to this many
/// bodies: the couples (`zshroud`'s curve, stability included, 35.0 ms; its 24-blade ring's
/// 7.45 s, `cargo bench --bench throughput -- contact2d`, 2026-12-25).
pub const CHEAP_INTEGRATED_BODIES: usize = 3;

/// A matrix blade's modes above this many times the highest harmonic are held quasi-static in
/// the stability analysis, at first (their error then (1/4)⁴ of their share at that harmonic;
/// the settling check doubles the cut from there).
pub const HELD_ABOVE: f64 = 4.0;

/// The cut of the held modes is doubled until the least stable multiplier's estimated error is
/// at most this: a thousandth of the verdict's tolerance [`stability::MULTIPLIER_TOLERANCE`].
pub const HELD_SETTLED: f64 = 1e-7;

/// The held modes' error falls with the cut: as its fourth power where the motion's own
/// harmonics dominate ([`System::holding_static`]; successive moves of the multiplier 2.35e-7
/// then 1.49e-8 at cuts 3.1, 6.3 and 12.5 kHz on the 20-DOF beam ring and the 40-DOF beam
/// couple, Jenkins, a ratio 15.8), more slowly further on, where the switches' kinks do (the
/// element couple's third and fourth moves: ratios 6.9, 3.6). The multiplier at a doubled cut
/// is taken to be off by its move over r − 1, r the last ratio of successive moves within
/// [`HELD_RATIO`], and this where only one move is known: the error falling at least as the
/// cut's square.
pub const HELD_FIRST_RATIO: f64 = 4.0;

/// The range the ratio of successive moves is taken within: from an error that halves with
/// the doubled cut to one that falls as its fourth power.
pub const HELD_RATIO: (f64, f64) = (2.0, 16.0);

/// A solution's reported quantities.
pub struct Described {
    /// Amplitudes, relative displacements and phases.
    pub point: PeriodPoint,
    /// Stability and the largest multiplier modulus.
    pub stable: Option<bool>,
    /// Largest Floquet multiplier modulus.
    pub multiplier: f64,
    /// That multiplier's angle |arg μ| in [0, π] [rad] (`NaN` where not known).
    pub multiplier_angle_rad: f64,
    /// The least stable perturbation's wave-number offset from the engine order, where a tuned
    /// wheel was judged per wave number ([`hill`]).
    pub wave_offset: Option<usize>,
    /// Whether multipliers 1 by structure (the sliders of Jenkins contacts that never slip,
    /// the offsets of rigid contacts stuck all period) were set aside from `multiplier`: a
    /// stable point is then neutrally stable.
    pub neutral: bool,
    /// The convergence indicator.
    pub top_harmonic_share: f64,
    /// Work per period [J].
    pub energy_j: [f64; 3],
}

impl Balance {
    /// The reported quantities of the solution X at Ω with friction forces `force_n`,
    /// integrating the monodromy (where it is needed) with steps of about `dt_s`.
    pub fn describe(
        &self,
        x: &[f64],
        omega: f64,
        force_n: &[Vec<f64>],
        settings: &HbSettings,
        dt_s: f64,
    ) -> Described {
        let (amp_m, arel_m) = self.amplitudes(x);
        let mu = settings
            .stability
            .then(|| self.least_stable(x, omega, force_n, settings.harmonics, dt_s));
        let (stable, multiplier) = verdict(mu.flatten().map(|l| l.multiplier));
        let multiplier_angle_rad = mu.flatten().map_or(f64::NAN, |l| l.angle_rad);
        let wave_offset = mu.flatten().and_then(|l| l.wave_offset);
        let neutral = mu.flatten().is_some_and(|l| l.neutral);
        Described {
            point: PeriodPoint {
                f_hz: omega / TAU,
                t_s: 0.0,
                amp_m,
                arel_m,
                phase_deg: self.phases_deg(x),
                contacts: self.contact_periods(x),
            },
            stable,
            multiplier,
            multiplier_angle_rad,
            wave_offset,
            neutral,
            top_harmonic_share: self.top_harmonic_share(x),
            energy_j: self.energy_per_period(x, omega, force_n),
        }
    }

    /// The least stable Floquet multiplier of the solution X at Ω with friction forces
    /// `force_n` on the samples:
    /// - Jenkins contacts on a cell of up to [`SWITCHING_MAX_BODIES`] bodies: the exact
    ///   monodromy of the switching linearisation (a wheel's whole, also under the cyclic
    ///   reduction, since the travelling wave may lose stability to motion one sector cannot
    ///   show; a tuned wheel's per Bloch wave of its cell, [`Split`]), beside the sliders of
    ///   contacts that never slip (neutral);
    /// - a smooth law: Hill's method with the odd perturbation harmonics up to `harmonics`,
    ///   per wave number on one sector of a wheel under the cyclic reduction (exactly the whole
    ///   wheel's), else on a system of at most [`hill::MAX_CELL_BODIES`] bodies;
    /// - rigid stick on a cell of up to [`RIGID_MAX_BODIES`] bodies: the exact switching
    ///   monodromy (per Bloch wave, as for Jenkins), beside the relative displacements of
    ///   contacts stuck all period (neutral);
    /// - else (the other wheels; a slip force that changes with the speed) the monodromy of the
    ///   event-driven integrator over one period, with steps of about `dt_s`.
    ///
    /// A matrix blade's modal bodies far above the motion's harmonics are held quasi-static
    /// for the first three ([`System::holding_static`], exact to O((hΩ/ω)⁴)): held above
    /// [`HELD_ABOVE`] times the highest harmonic first, the cut doubled until the multiplier's
    /// error estimated from its moves ([`HELD_FIRST_RATIO`]) is at most [`HELD_SETTLED`]; the
    /// whole blade where the doubled cut would hold no mode.
    pub fn least_stable(
        &self,
        x: &[f64],
        omega: f64,
        force_n: &[Vec<f64>],
        harmonics: usize,
        dt_s: f64,
    ) -> Option<Multiplier> {
        let system = self.system();
        let coefficients = self.expand(x);
        let leaf_frequency = self.leaf_frequencies();
        if !self.is_contact2d() && leaf_frequency.iter().any(Option::is_some) {
            let mut cut = self.first_held_cut(omega);
            let mut last: Option<Multiplier> = None;
            let mut last_move: Option<f64> = None;
            loop {
                let hold: Vec<bool> = (leaf_frequency.iter())
                    .map(|f| f.is_some_and(|f| f > cut))
                    .collect();
                // Where the doubled cut holds nothing, its check would be the whole blade's
                // own multiplier: take that at once.
                if !leaf_frequency
                    .iter()
                    .any(|f| f.is_some_and(|f| f > 2.0 * cut))
                {
                    break;
                }
                let (held, kept) = system.holding_static(&hold);
                let kept_coefficients: Vec<Vec<f64>> =
                    kept.iter().map(|&b| coefficients[b].clone()).collect();
                let Some(mu) =
                    self.linearised(&held, &kept_coefficients, omega, force_n, harmonics)
                else {
                    break;
                };
                if let Some(l) = last {
                    let moved = (l.multiplier - mu.multiplier).abs();
                    let ratio = last_move.map_or(HELD_FIRST_RATIO, |m| {
                        (m / moved).clamp(HELD_RATIO.0, HELD_RATIO.1)
                    });
                    if moved / (ratio - 1.0) <= HELD_SETTLED {
                        return Some(mu);
                    }
                    last_move = Some(moved);
                }
                last = Some(mu);
                cut *= 2.0;
            }
        }
        if let Some(mu) = self.linearised(system, &coefficients, omega, force_n, harmonics) {
            return Some(mu);
        }
        let (y0, v0, g0) = self.state_at_zero(x, omega);
        stability::leading_multiplier(system, &y0, &v0, &g0, omega, dt_s).map(|l: Leading| {
            Multiplier {
                multiplier: l.modulus,
                angle_rad: l.angle_rad,
                wave_offset: None,
                neutral: false,
            }
        })
    }

    /// The least stable multiplier of the motion with every body's `coefficients` on `system`
    /// (this balance's, or it with leaves held) by the switching monodromies or Hill's method,
    /// as [`Balance::least_stable`] chooses; `None` where neither applies.
    fn linearised(
        &self,
        system: &System,
        coefficients: &[Vec<f64>],
        omega: f64,
        force_n: &[Vec<f64>],
        harmonics: usize,
    ) -> Option<Multiplier> {
        let per_sector = self.per_wave_number();
        // The cell the switching monodromies are taken on, made once.
        let split =
            (self.is_jenkins() || self.has_stick()).then(|| Split::new(system, coefficients));
        let cell_within = |max_bodies: usize| split.as_ref().filter(|s| s.cell.dof() <= max_bodies);
        if self.is_jenkins()
            && let Some(split) = cell_within(SWITCHING_MAX_BODIES)
        {
            let mu = switching::motion_multiplier(split, self.aft(), omega);
            if let Some((l, never_slip)) = mu {
                return Some(Multiplier {
                    multiplier: l.modulus,
                    angle_rad: l.angle_rad,
                    wave_offset: None,
                    neutral: never_slip > 0,
                });
            }
        }
        if !self.has_stick() && !self.is_jenkins() {
            let hill = hill::least_stable(
                system,
                self.aft(),
                coefficients,
                omega,
                harmonics,
                per_sector,
            );
            if let Some(l) = hill {
                return Some(Multiplier {
                    multiplier: l.multiplier,
                    angle_rad: l.angle_rad,
                    wave_offset: per_sector.then_some(l.wave_offset),
                    neutral: false,
                });
            }
        }
        if self.has_stick()
            && let Some(split) = cell_within(RIGID_MAX_BODIES)
        {
            let mu = self
                .contact_forces_at_start(force_n)
                .and_then(|(forces, on)| {
                    rigid::motion_multiplier(split, self.march_aft(), &forces, omega, !on)
                });
            if let Some((l, stuck)) = mu {
                return Some(Multiplier {
                    multiplier: l.modulus,
                    angle_rad: l.angle_rad,
                    wave_offset: None,
                    neutral: stuck > 0,
                });
            }
        }
        None
    }
}

impl Balance {
    /// Whether [`Balance::least_stable`] judges a point at Ω (a band's highest: the fewest
    /// modes held) for about what solving it costs:
    /// Hill's method on a cell of at most [`hill::MAX_CELL_BODIES`] bodies (the couples, a
    /// tuned smooth-law wheel per wave number), an exact switching monodromy on a cell of at
    /// most [`CHEAP_SWITCHING_BODIES`] (Jenkins) or [`CHEAP_RIGID_BODIES`] (rigid stick)
    /// bodies: a tuned wheel's cell of N/gcd(eo, N) sectors, else the whole system; the
    /// integrated monodromy of the 2-D law on at most [`CHEAP_INTEGRATED_BODIES`] bodies. A
    /// matrix blade's bodies are counted as the stability takes them, the modes above the
    /// second cut held ([`Balance::least_stable`]).
    pub fn judges_cheaply(&self, omega: f64) -> bool {
        let system = self.system();
        let per_sector = self.per_wave_number();
        let kept = |cell: usize| {
            let dof = system.dof().max(1);
            (cell * (dof - self.held_at_second_cut(omega))).div_ceil(dof)
        };
        if self.is_contact2d() {
            // The integrated monodromy (2·(2n + stuck sliders) periods a point): the couples.
            system.dof() <= CHEAP_INTEGRATED_BODIES
        } else if self.is_jenkins() {
            kept(Split::cell_bodies(system)) <= CHEAP_SWITCHING_BODIES
        } else if self.has_stick() {
            kept(Split::cell_bodies(system)) <= CHEAP_RIGID_BODIES
        } else {
            hill::cell_bodies(system, per_sector).is_some_and(|n| kept(n) <= hill::MAX_CELL_BODIES)
        }
    }

    /// How many bodies [`Balance::least_stable`] holds quasi-static at Ω at its second cut
    /// (where most points settle), 0 where it takes the whole blade.
    fn held_at_second_cut(&self, omega: f64) -> usize {
        if self.is_contact2d() {
            return 0;
        }
        let second = 2.0 * self.first_held_cut(omega);
        (self.leaf_frequencies().iter())
            .filter(|f| f.is_some_and(|f| f > second))
            .count()
    }

    /// The first cut [rad/s] above which [`Balance::least_stable`] holds modes at Ω:
    /// [`HELD_ABOVE`] times the highest harmonic.
    fn first_held_cut(&self, omega: f64) -> f64 {
        HELD_ABOVE * self.aft().harmonics().last().copied().unwrap_or(1.0) * omega
    }

    /// Whether the balance solves one sector of a wheel (the cyclic reduction), whose
    /// stability Hill's method takes per wave number.
    fn per_wave_number(&self) -> bool {
        self.sectors() == 1 && self.system().sectors.count > 1
    }
}

/// A solution's least stable Floquet multiplier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Multiplier {
    /// Its modulus.
    pub multiplier: f64,
    /// Its angle |arg μ| in [0, π] [rad] (`NaN` where not known).
    pub angle_rad: f64,
    /// Its perturbation's wave-number offset from the engine order, where a tuned wheel was
    /// judged per wave number.
    pub wave_offset: Option<usize>,
    /// Whether multipliers 1 by structure were set aside from it (see [`Described::neutral`]).
    pub neutral: bool,
}

/// Stable when the largest multiplier modulus is within the tolerance of 1.
fn verdict(mu: Option<f64>) -> (Option<bool>, f64) {
    match mu {
        Some(mu) => (Some(mu <= 1.0 + stability::MULTIPLIER_TOLERANCE), mu),
        None => (None, f64::NAN),
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::super::{Hb, HbSettings};
    use crate::model::params::Params;

    /// The multiplier with a beam blade's fast modes held quasi-static equals the whole
    /// blade's exact switching monodromy: every mode of the 10-element beam (18 modal bodies a
    /// blade beside the tip and mid-span), Jenkins on the direct couple and the element, and
    /// an 8-blade ring's (8 modes, engine order 2: per Bloch wave of a 4-blade cell), at three frequencies off the grid, to 1e-6
    /// (a hundredth of the verdict's tolerance).
    #[test]
    fn held_fast_modes_give_the_whole_blade_s_multiplier() {
        let mut worst = 0.0f64;
        let ring = [
            ("model", "ring"),
            ("blades", "8"),
            ("eo", "2"),
            ("coupling", "shroud"),
            ("ft", "1"),
            ("beam_modes", "8"),
        ];
        for (name, sets) in [
            ("direct", &[("model", "direct"), ("beam_modes", "18")][..]),
            ("element", &[("model", "element"), ("beam_modes", "18")][..]),
            ("8-blade ring", &ring[..]),
        ] {
            for f in [112.383, 112.781, 113.207] {
                let mut p = Params::default();
                let fs = format!("{f}");
                for (k, v) in [
                    ("blade", "beam"),
                    ("force_node", "6"),
                    ("law", "jenkins"),
                    ("ratio", "0.75"),
                    ("f_start", &fs),
                    ("f_end", &fs),
                ]
                .iter()
                .chain(sets)
                {
                    p.set(k, v).unwrap();
                }
                p.validate().unwrap();
                let settings = HbSettings {
                    stability: false,
                    ..HbSettings::default()
                };
                let hb = Hb::new(&p, settings).unwrap();
                let balance = hb.balance().clone();
                let pt = hb.into_iter().next().unwrap().unwrap();
                let (x, omega) = (&pt.coefficients, TAU * f);
                let forces = balance.evaluate(x, omega).force_n;
                let h = settings.harmonics;
                let held = balance.least_stable(x, omega, &forces, h, 1e-5).unwrap();
                let system = balance.system();
                let whole = balance
                    .linearised(system, &balance.expand(x), omega, &forces, h)
                    .unwrap();
                let e = (held.multiplier - whole.multiplier).abs();
                assert!(
                    e < 1e-6,
                    "{name} {f} Hz: held {} against whole {}",
                    held.multiplier,
                    whole.multiplier
                );
                worst = worst.max(e);
            }
        }
        eprintln!("worst {worst:e}");
    }
}
