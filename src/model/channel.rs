//! Channels: the named observables of a model, each with its unit and how it is read from a
//! period point or a time sample. Topology lists a model's channels
//! ([`crate::model::topology::channels`]); the CSV writers, the figures, the explorer's curves
//! and the mistuning peak iterate them, so a name (amax, arel, …) means one thing everywhere.

use super::friction::ContactPeriod;

/// The unit of a channel: its CSV column suffix and how its values are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// Metres (`_m`), written in the shortest round-trip form.
    Metre,
    /// Degrees (`_deg`), three decimals.
    Degree,
    /// A count or a 1-based number (no suffix), written as an integer.
    Number,
    /// Metres per second (`_m_s`).
    MetrePerSecond,
    /// Newtons (`_n`).
    Newton,
    /// Joules (`_j`).
    Joule,
    /// A share of the period, 0 … 1 (`_share`), six decimals.
    Share,
}

impl Unit {
    /// The CSV column suffix: `_m`, `_deg`, …, empty for a number.
    pub fn suffix(self) -> &'static str {
        match self {
            Unit::Metre => "_m",
            Unit::Degree => "_deg",
            Unit::Number => "",
            Unit::MetrePerSecond => "_m_s",
            Unit::Newton => "_n",
            Unit::Joule => "_j",
            Unit::Share => "_share",
        }
    }
}

/// A term of the energy audit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnergyTerm {
    /// Work done by the excitation.
    Input,
    /// Dissipated by viscous damping.
    Viscous,
    /// Dissipated by friction.
    Friction,
    /// Kinetic plus potential energy.
    Stored,
}

/// What a channel reads. Point reads ([`Read::is_point`]) come from a period point (the
/// amplitudes of one period or one harmonic-balance solution), the others from a time sample.
/// The largest-blade reads are over the model's blades ([`Channels::blades`]), never a
/// friction element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Read {
    /// max |y| of body i.
    Amplitude(usize),
    /// The largest blade amplitude.
    LargestBlade,
    /// The 1-based number of the blade with the largest amplitude (the first of equals).
    LargestBladeNumber,
    /// max |u| of contact i.
    Relative(usize),
    /// The largest max |u| of any contact.
    LargestRelative,
    /// Phase of body i's first harmonic relative to the force [deg].
    Phase(usize),
    /// Displacement y of body i.
    Displacement(usize),
    /// Velocity of body i.
    Velocity(usize),
    /// Relative velocity of contact i.
    RelativeVelocity(usize),
    /// Friction force of contact i.
    FrictionForce(usize),
    /// A term of the energy audit.
    Energy(EnergyTerm),
    /// A 2-D contact i's smallest normal load over the period.
    NormalMin(usize),
    /// … its largest.
    NormalMax(usize),
    /// … the share of the period it is stuck.
    StuckShare(usize),
    /// … slipping.
    SlipShare(usize),
    /// … open.
    OpenShare(usize),
    /// The smallest normal load of any 2-D contact.
    LeastNormal,
    /// The largest normal load of any 2-D contact.
    GreatestNormal,
    /// The largest share of the period any 2-D contact is open.
    LargestOpenShare,
}

impl Read {
    /// Whether it reads a period point (else a time sample).
    pub fn is_point(self) -> bool {
        matches!(
            self,
            Read::Amplitude(_)
                | Read::LargestBlade
                | Read::LargestBladeNumber
                | Read::Relative(_)
                | Read::LargestRelative
                | Read::Phase(_)
                | Read::NormalMin(_)
                | Read::NormalMax(_)
                | Read::StuckShare(_)
                | Read::SlipShare(_)
                | Read::OpenShare(_)
                | Read::LeastNormal
                | Read::GreatestNormal
                | Read::LargestOpenShare
        )
    }

    /// Whether it reduces a whole point (the largest blade, the largest contact), so it can be
    /// read from any model's point.
    pub fn is_reduction(self) -> bool {
        matches!(
            self,
            Read::LargestBlade | Read::LargestBladeNumber | Read::LargestRelative
        )
    }

    /// The value of a point read from a point's body amplitudes `amp_m`, contact amplitudes
    /// `arel_m`, phases `phase_deg` and 2-D contacts' periods `contacts`, of a model of
    /// `blades` blades (its first bodies); `None` where the point has no such body or contact
    /// (or for a time read).
    pub fn of_point(
        self,
        amp_m: &[f64],
        arel_m: &[f64],
        phase_deg: &[f64],
        contacts: &[ContactPeriod],
        blades: usize,
    ) -> Option<f64> {
        let over = |f: fn(&ContactPeriod) -> f64, pick: fn(f64, f64) -> f64| {
            contacts.iter().map(f).reduce(pick)
        };
        let blade_amps = &amp_m[..blades.min(amp_m.len())];
        match self {
            Read::Amplitude(i) => amp_m.get(i).copied(),
            Read::LargestBlade => Some(largest(blade_amps).0),
            Read::LargestBladeNumber => Some(largest(blade_amps).1 as f64),
            Read::Relative(i) => arel_m.get(i).copied(),
            Read::LargestRelative => Some(largest(arel_m).0),
            Read::Phase(i) => phase_deg.get(i).copied(),
            Read::NormalMin(i) => contacts.get(i).map(|c| c.normal_min_n),
            Read::NormalMax(i) => contacts.get(i).map(|c| c.normal_max_n),
            Read::StuckShare(i) => contacts.get(i).map(|c| c.stick),
            Read::SlipShare(i) => contacts.get(i).map(|c| c.slip),
            Read::OpenShare(i) => contacts.get(i).map(|c| c.open),
            Read::LeastNormal => over(|c| c.normal_min_n, f64::min),
            Read::GreatestNormal => over(|c| c.normal_max_n, f64::max),
            Read::LargestOpenShare => over(|c| c.open, f64::max),
            _ => None,
        }
    }
}

/// The largest of `v` (0 when empty) and its 1-based position (the first of equals).
fn largest(v: &[f64]) -> (f64, usize) {
    v.iter().enumerate().fold(
        (0.0, 1),
        |(a, j), (i, &x)| if x > a { (x, i + 1) } else { (a, j) },
    )
}

/// A named observable: its short name (the CSV column without unit, the chart's legend),
/// its unit, a caption in words and what it reads.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Short name: a1, a3, arel, amax, y2, e_in, …
    pub name: String,
    /// Its unit.
    pub unit: Unit,
    /// What it is, in words (a figure panel's caption without letter and unit).
    pub caption: String,
    /// What it reads.
    pub read: Read,
}

impl Channel {
    /// A channel.
    pub fn new(
        name: impl Into<String>,
        unit: Unit,
        caption: impl Into<String>,
        read: Read,
    ) -> Self {
        Self {
            name: name.into(),
            unit,
            caption: caption.into(),
            read,
        }
    }

    /// Its CSV column name: the name and the unit's suffix (`a1_m`, `phase1_deg`).
    pub fn column(&self) -> String {
        format!("{}{}", self.name, self.unit.suffix())
    }
}

/// Which channels of a model a view shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// The blades' amplitudes (on a row of blades the largest).
    Blades,
    /// The friction elements' amplitudes.
    Element,
    /// The contacts' relative displacements.
    Relative,
}

/// The channels of one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Channels {
    /// How many blades the model has (its first bodies).
    pub blades: usize,
    /// A period point's columns after the frequency, in CSV order.
    pub point: Vec<Channel>,
    /// A time sample's columns after the time, in CSV order.
    pub time: Vec<Channel>,
    /// What the explorer's curve keeps of each point: every point channel of a couple, a
    /// row's amax and arel_max.
    pub kept: Vec<Channel>,
    /// What the explorer's response chart can draw of a curve, each with its group.
    pub chart: Vec<(Group, Channel)>,
    /// The three figure panels.
    pub panels: [Channel; 3],
}

impl Channels {
    /// The value of `read` at a point of this model (see [`Read::of_point`]).
    pub fn read_point(
        &self,
        read: Read,
        amp_m: &[f64],
        arel_m: &[f64],
        phase_deg: &[f64],
    ) -> Option<f64> {
        read.of_point(amp_m, arel_m, phase_deg, &[], self.blades)
    }

    /// The chart channels of `group`.
    pub fn of_group(&self, group: Group) -> Vec<&Channel> {
        self.chart
            .iter()
            .filter(|(g, _)| *g == group)
            .map(|(_, c)| c)
            .collect()
    }

    /// Whether the chart can draw `read` of a curve of this model.
    pub fn charts(&self, read: Read) -> bool {
        self.chart.iter().any(|(_, c)| c.read == read)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn largest_blade_leaves_the_elements_out_and_numbers_from_one() {
        // Three blades, then three friction elements (one larger than every blade).
        let amp = [1e-3, 3e-3, 2e-3, 9e-3, 0.0, 0.0];
        let arel = [1e-4, 5e-4, 2e-4];
        let phase = [0.0; 6];
        let at = |r: Read| r.of_point(&amp, &arel, &phase, &[], 3);
        assert_eq!(at(Read::LargestBlade), Some(3e-3));
        assert_eq!(at(Read::LargestBladeNumber), Some(2.0));
        assert_eq!(at(Read::LargestRelative), Some(5e-4));
        assert_eq!(at(Read::Amplitude(3)), Some(9e-3));
        assert_eq!(at(Read::Amplitude(6)), None);
        assert_eq!(at(Read::Displacement(0)), None, "a time read");
        // Equal blades: the first is named.
        assert_eq!(
            Read::LargestBladeNumber.of_point(&[2.0, 2.0], &[], &[], &[], 2),
            Some(1.0)
        );
    }
}
