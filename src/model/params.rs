//! Run parameters: one flat set of named keys, the same in presets, in `--set key=value` and in
//! the TUI. SI units throughout; frequencies in Hz (the only non-SI edge, as people read them).
//!
//! Each key is declared once, in the table `PARAMS`: its spec (unit, help, allowed values), its
//! default and the field it reads and writes. [`SPECS`], [`Params::default`], [`Params::set`]
//! and [`Params::get`] all come from that table.

use std::fmt;

use super::blade::beam::Beam;
use super::blade::bodies::{BladeDamping, Rayleigh};
use super::blade::{MatrixFile, Structure};
use super::friction::Law;

mod field;

use field::{Field, Param, closed, nonneg, pos};
pub use field::{Kind, Spec};

/// Which couple is simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// 2-DOF: the two blade heads touch directly (paper eq. 8).
    Direct,
    /// 3-DOF: a friction element is wedged between the heads (paper eq. 11, dissipative sign).
    Element,
    /// A bladed wheel: `blades` blades in a ring, neighbours coupled across every gap.
    Ring,
    /// An open chain of `blades` blades: the ring without the gap from the last blade back to
    /// the first (NLvib's chain of oscillators with friction between neighbours).
    Chain,
}

impl Model {
    /// The parameter value naming this model.
    pub fn name(self) -> &'static str {
        match self {
            Model::Direct => "direct",
            Model::Element => "element",
            Model::Ring => "ring",
            Model::Chain => "chain",
        }
    }

    /// Whether the model is a row of N blades (a wheel or a chain) rather than a couple.
    pub fn is_row(self) -> bool {
        matches!(self, Model::Ring | Model::Chain)
    }

    /// The model a parameter value names.
    fn from_name(w: &str) -> Model {
        match w {
            "element" => Model::Element,
            "ring" => Model::Ring,
            "chain" => Model::Chain,
            _ => Model::Direct,
        }
    }
}

/// The friction coupling across each gap of a ring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// Neighbouring heads touch directly (a shroud contact).
    Shroud,
    /// A friction element (m3, k3) sits in each gap with a contact to each neighbour
    /// (an under-platform damper).
    Element,
}

impl Coupling {
    /// The parameter value naming this coupling.
    pub fn name(self) -> &'static str {
        match self {
            Coupling::Shroud => "shroud",
            Coupling::Element => "element",
        }
    }
}

/// What a blade is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BladeModel {
    /// One bending mode, a 1-DOF oscillator (m1, k1, b1): the paper's blade.
    Mode,
    /// The built-in clamped–free Euler–Bernoulli beam (`beam_*` keys), reduced by
    /// Craig–Bampton onto its contact and forcing nodes.
    Beam,
    /// The engineer's own matrices (`mass_file`, `stiffness_file`), used as given.
    Matrices,
}

impl BladeModel {
    /// The parameter value naming this blade model.
    pub fn name(self) -> &'static str {
        match self {
            BladeModel::Mode => "mode",
            BladeModel::Beam => "beam",
            BladeModel::Matrices => "matrices",
        }
    }
}

/// Sweep direction of the excitation frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Frequency rises from `f_start` to `f_end`.
    Up,
    /// Frequency falls from `f_start` to `f_end`.
    Down,
}

impl Direction {
    /// The parameter value naming this direction.
    pub fn name(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
    /// +1 for up, −1 for down.
    pub fn sign(self) -> f64 {
        match self {
            Direction::Up => 1.0,
            Direction::Down => -1.0,
        }
    }
}

/// A bad parameter: names the field, the value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The key is not a parameter.
    #[error("unknown parameter `{key}`; known parameters: {known}")]
    UnknownKey {
        /// What was given.
        key: String,
        /// Comma-separated list of the valid keys.
        known: String,
    },
    /// The value does not parse or lies outside the allowed range.
    #[error("parameter `{key}` = `{value}` is not allowed: {allowed}")]
    BadValue {
        /// The parameter key.
        key: String,
        /// The rejected value as given.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}

impl ParamError {
    fn bad(key: &str, value: impl fmt::Display, allowed: impl Into<String>) -> Self {
        ParamError::BadValue {
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// A plain real field of [`Params`] (`$($place)+` after `p.`), read and written in place.
macro_rules! real {
    ($range:expr, $($place:tt)+) => {
        Field::Real { range: $range, get: |p| Some(p.$($place)+), set: |p, x| p.$($place)+ = x }
    };
}

/// A plain whole-number field of [`Params`], read and written in place.
macro_rules! int {
    ($min:expr, $max:expr, $($place:tt)+) => {
        Field::Int { min: $min, max: $max, get: |p| Some(p.$($place)+), set: |p, x| p.$($place)+ = x }
    };
}

/// Every parameter, in the order people read them. The one place a key is declared.
#[rustfmt::skip]
const PARAMS: &[Param] = &[
    Param { key: "model", unit: "", default: Some("direct"), help: "couple model: direct contact (2-DOF) or friction element (3-DOF); ring: a wheel of N blades; chain: N blades in a row, the ring without its closing gap",
        field: Field::Choice { words: &["direct", "element", "ring", "chain"], get: |p| p.model.name(),
            set: |p, w| p.model = Model::from_name(w) } },
    Param { key: "law", unit: "", default: Some("coulomb"), help: "friction law: coulomb (true stick), sign (the paper's plain sign), modified (eq. 10), atan, tanh, jenkins (spring kt in series with a slider), contact2d (jenkins on a contact plane at angle alpha under a normal load n0 + kn u sin(alpha) that can open)",
        field: Field::Choice { words: Law::WORDS, get: |p| p.law.name(),
            // `w` is one of `Law::WORDS`, each of which names a law (a unit test sets every one).
            set: |p, w| p.law = Law::from_name(w).unwrap_or(p.law) } },
    Param { key: "blade", unit: "", default: Some("mode"), help: "blade model: mode (one bending mode m1, k1, b1: the paper's), beam (a clamped-free Euler-Bernoulli beam, the beam_* keys, touching at contact_node and forced at force_node) or matrices (your own M and K: mass_file, stiffness_file, touching at contact_dof and forced at force_dof)",
        field: Field::Choice { words: &["mode", "beam", "matrices"], get: |p| p.blade.name(),
            set: |p, w| p.blade = match w { "beam" => BladeModel::Beam, "matrices" => BladeModel::Matrices, _ => BladeModel::Mode } } },
    Param { key: "m1", unit: "kg", default: Some("0.2"), help: "modal mass of blade 1", field: real!(pos(1e3), mass_kg[0]) },
    Param { key: "m2", unit: "kg", default: Some("0.2"), help: "modal mass of blade 2", field: real!(pos(1e3), mass_kg[1]) },
    Param { key: "k1", unit: "N/m", default: Some("100000"), help: "bending stiffness of blade 1", field: real!(pos(1e9), stiffness_n_m[0]) },
    Param { key: "k2", unit: "N/m", default: Some("100000"), help: "bending stiffness of blade 2", field: real!(pos(1e9), stiffness_n_m[1]) },
    Param { key: "b1", unit: "N s/m", default: Some("0.1"), help: "viscous damping of blade 1", field: real!(nonneg(1e4), damping_ns_m[0]) },
    Param { key: "b2", unit: "N s/m", default: Some("0.1"), help: "viscous damping of blade 2", field: real!(nonneg(1e4), damping_ns_m[1]) },
    Param { key: "beam_length", unit: "m", default: Some("0.2"), help: "beam blade: length from the clamped root to the tip", field: real!(pos(100.0), beam.length_m) },
    Param { key: "beam_width", unit: "m", default: Some("0.094"), help: "beam blade: width, across the bending plane", field: real!(pos(10.0), beam.width_m) },
    Param { key: "beam_thickness", unit: "m", default: Some("0.0054"), help: "beam blade: thickness in the bending direction (I = width thickness^3 / 12)", field: real!(pos(10.0), beam.thickness_m) },
    Param { key: "beam_e", unit: "Pa", default: Some("210000000000"), help: "beam blade: Young's modulus E", field: real!(pos(1e13), beam.youngs_pa) },
    Param { key: "beam_density", unit: "kg/m^3", default: Some("7850"), help: "beam blade: density", field: real!(pos(1e5), beam.density_kg_m3) },
    Param { key: "beam_elements", unit: "", default: Some("10"), help: "beam blade: number of finite elements (cubic Hermite, consistent mass)",
        field: Field::Int { min: 1, max: 200, get: |p| Some(p.beam.elements as u64), set: |p, x| p.beam.elements = x as usize } },
    Param { key: "beam_modes", unit: "", default: Some("3"), help: "beam blade: fixed-interface modes its Craig-Bampton reduction keeps beside the contact and forcing nodes' deflections", field: int!(0, 399, beam_modes) },
    Param { key: "contact_node", unit: "", default: Some("0"), help: "beam blade: the node, 1 ... beam_elements from the root (0: the tip), where the contacts and disk springs act; its deflection is the blade's amplitude", field: int!(0, 200, contact_node) },
    Param { key: "force_node", unit: "", default: Some("0"), help: "beam blade: the node, 1 ... beam_elements (0: the tip), that the force F0 acts on", field: int!(0, 200, force_node) },
    Param { key: "mass_file", unit: "", default: None, help: "matrix blade: its mass matrix, a Matrix Market file (a preset's path relative to the preset), e.g. written by `blade-couple reduce`, or the matrix itself as rows, [[m11, m12], [m21, m22]] (up to 64 x 64)",
        field: Field::File { get: |p| p.mass_file.as_ref().map(|f| f.path.clone()), set: |p, v| { p.mass_file = Some(read_matrix("mass_file", v)?); Ok(()) } } },
    Param { key: "stiffness_file", unit: "", default: None, help: "matrix blade: its stiffness matrix, a Matrix Market file of the mass matrix's size, or the matrix itself as rows",
        field: Field::File { get: |p| p.stiffness_file.as_ref().map(|f| f.path.clone()), set: |p, v| { p.stiffness_file = Some(read_matrix("stiffness_file", v)?); Ok(()) } } },
    Param { key: "contact_dof", unit: "", default: Some("1"), help: "matrix blade: the DOF (1-based) where the contacts and disk springs act; its displacement is the blade's amplitude", field: int!(1, 4000, contact_dof) },
    Param { key: "force_dof", unit: "", default: Some("1"), help: "matrix blade: the DOF (1-based) that the force F0 acts on", field: int!(1, 4000, force_dof) },
    Param { key: "rayleigh_a", unit: "1/s", default: Some("0"), help: "beam and matrix blades: mass-proportional damping, D = rayleigh_a M + rayleigh_b K", field: real!(nonneg(1e4), rayleigh_a) },
    Param { key: "rayleigh_b", unit: "s", default: Some("0.000001"), help: "beam and matrix blades: stiffness-proportional damping (0.000001: the paper's damping ratio in the beam's first mode)", field: real!(nonneg(1.0), rayleigh_b) },
    Param { key: "modal_damping", unit: "", default: None, help: "beam and matrix blades: damping ratios of the blade's natural modes (root held, contacts free), lowest first, the last for every higher mode, added to Rayleigh's (e.g. 0.002,0.001); couples every modal body, so large blades solve more slowly",
        field: Field::List { min: 0.0, max: 1.0, get: |p| p.modal_damping.as_deref(), set: |p, xs| p.modal_damping = Some(xs) } },
    Param { key: "f0", unit: "N", default: Some("1"), help: "excitation force amplitude on each blade", field: real!(nonneg(1e4), f0_n) },
    // Reads the ratio in force (ls/lr when both are given; eo/blades on a ring); writing it
    // drops the blade counts, and on a ring sets eo (ratio·blades must be whole).
    Param { key: "ratio", unit: "", default: Some("0.7"), help: "stator/rotor blade-number ratio ls/lr; phase delay phi = 2 pi ls/lr",
        field: Field::Checked { range: nonneg(100.0), get: |p| Some(p.blade_ratio()), set: set_ratio } },
    Param { key: "ls", unit: "", default: None, help: "number of stator blades (with lr sets the ratio)",
        field: Field::Int { min: 1, max: 100_000, get: |p| p.ls, set: |p, x| p.ls = Some(x) } },
    Param { key: "lr", unit: "", default: None, help: "number of rotor blades (with ls sets the ratio)",
        field: Field::Int { min: 1, max: 100_000, get: |p| p.lr, set: |p, x| p.lr = Some(x) } },
    Param { key: "rpm", unit: "1/min", default: None, help: "disk speed n; fixes the excitation frequency f = n ls / 60 (needs ls, lr)",
        field: Field::Real { range: pos(1e6), get: |p| p.rpm, set: |p, x| p.rpm = Some(x) } },
    // Writes both contacts; reads contact 1.
    Param { key: "ft", unit: "N", default: Some("0.3"), help: "Coulomb friction force f FN of every contact",
        field: Field::Real { range: nonneg(1e4), get: |p| Some(p.ft_n[0]), set: |p, x| p.ft_n = [x; 2] } },
    Param { key: "ft1", unit: "N", default: Some("0.3"), help: "friction force of contact 1 (blade 1 - head, or blade 1 - element)", field: real!(nonneg(1e4), ft_n[0]) },
    Param { key: "ft2", unit: "N", default: Some("0.3"), help: "friction force of contact 2 (blade 2 - element)", field: real!(nonneg(1e4), ft_n[1]) },
    Param { key: "vr", unit: "m/s", default: Some("0"), help: "critical velocity of the modified law; velocity scale of atan and tanh", field: real!(nonneg(1e3), vr_m_s) },
    Param { key: "rise", unit: "s/m", default: Some("0"), help: "relative rise (>0) or fall (<0) of the slip force per m/s above vr", field: real!(closed(-10.0, 10.0), rise_s_m) },
    Param { key: "blades", unit: "", default: Some("24"), help: "ring: number of blades N (lr sets it too)", field: int!(2, 1000, blades) },
    Param { key: "eo", unit: "", default: Some("1"), help: "ring: engine order; blade j is forced with the delay 2 pi eo (j-1)/N (ls sets it too)", field: int!(0, 100_000, eo) },
    Param { key: "coupling", unit: "", default: Some("shroud"), help: "ring: friction in each gap, shroud (heads touch) or element (a friction element per gap)",
        field: Field::Choice { words: &["shroud", "element"], get: |p| p.coupling.name(),
            set: |p, w| p.coupling = if w == "shroud" { Coupling::Shroud } else { Coupling::Element } } },
    Param { key: "kc", unit: "N/m", default: Some("0"), help: "ring: linear disk coupling spring across each gap", field: real!(nonneg(1e9), kc_n_m) },
    Param { key: "kt", unit: "N/m", default: Some("10000"), help: "jenkins and contact2d laws: tangential contact stiffness in series with the slider", field: real!(pos(1e10), kt_n_m) },
    Param { key: "kn", unit: "N/m", default: Some("20000"), help: "contact2d law: normal contact stiffness", field: real!(pos(1e10), kn_n_m) },
    Param { key: "n0", unit: "N", default: Some("1"), help: "contact2d law: normal preload of every contact at rest (its slip force at rest is mu n0)", field: real!(nonneg(1e5), n0_n) },
    Param { key: "mu", unit: "", default: Some("0.3"), help: "contact2d law: friction coefficient, slip limit mu N", field: real!(closed(1e-6, 10.0), mu) },
    Param { key: "alpha", unit: "deg", default: Some("30"), help: "contact2d law: angle between the blades' motion and the contact plane; the relative motion u slides u cos(alpha) and presses u sin(alpha)", field: real!(closed(-90.0, 90.0), alpha_deg) },
    Param { key: "md", unit: "kg", default: Some("0"), help: "contact2d law: mass pressed onto each contact by the rotor's speed (an under-platform damper); > 0 sets n0 = md radius (2 pi speed / 60)^2", field: real!(nonneg(10.0), md_kg) },
    Param { key: "radius", unit: "m", default: Some("0.25"), help: "contact2d law: radius of the pressed mass md", field: real!(pos(10.0), radius_m) },
    Param { key: "speed", unit: "1/min", default: Some("6000"), help: "contact2d law: rotor speed that presses the mass md onto each contact", field: real!(nonneg(1e6), speed_rpm) },
    Param { key: "mistuned_mode", unit: "", default: Some("0"), help: "ring: what delta_j mistunes: 0 every blade's stiffness, k_j = k (1 + delta_j); m >= 1 the natural frequency of the blade's mode m alone, f_m,j = f_m (1 + delta_j) (beam and matrix blades; on the one-mode blade m = 1 is k (1 + delta_j)^2)", field: int!(0, 4000, mistuned_mode) },
    Param { key: "mistuning", unit: "", default: Some("0"), help: "ring: relative standard deviation of the blade stiffnesses, k_j = k1 (1 + delta_j)", field: real!(nonneg(0.3), mistuning) },
    Param { key: "seed", unit: "", default: Some("1"), help: "ring: seed of the mistuning draw (the same seed, the same ring)", field: int!(0, u64::MAX - 1, seed) },
    Param { key: "deltas", unit: "", default: None, help: "ring: explicit relative stiffness deviations delta_1, ..., delta_N (replaces the draw)",
        field: Field::List { min: -0.9, max: 0.9, get: |p| p.deltas.as_deref(), set: |p, xs| p.deltas = Some(xs) } },
    Param { key: "m3", unit: "kg", default: Some("0.02"), help: "mass of the friction element", field: real!(pos(1e3), m3_kg) },
    Param { key: "k3", unit: "N/m", default: Some("100"), help: "stiffness of the element's weak support spring", field: real!(pos(1e9), k3_n_m) },
    Param { key: "f_start", unit: "Hz", default: Some("111.75"), help: "first excitation frequency", field: real!(pos(1e5), f_start_hz) },
    Param { key: "f_end", unit: "Hz", default: Some("113.25"), help: "last excitation frequency", field: real!(pos(1e5), f_end_hz) },
    Param { key: "f_step", unit: "Hz", default: Some("0.02"), help: "frequency step of the stepped-sine steady state", field: real!(pos(1e4), f_step_hz) },
    Param { key: "accel", unit: "rad/s^2", default: Some("0.25"), help: "sweep rate d omega / dt", field: real!(pos(1e6), accel_rad_s2) },
    Param { key: "dt", unit: "s", default: Some("0.0001"), help: "fixed RK4 time step", field: real!(pos(0.01), dt_s) },
    Param { key: "direction", unit: "", default: Some("up"), help: "sweep direction",
        field: Field::Choice { words: &["up", "down"], get: |p| p.direction.name(),
            set: |p, w| p.direction = if w == "up" { Direction::Up } else { Direction::Down } } },
    Param { key: "start", unit: "", default: Some("rest"), help: "how a sweep starts: from rest, or steady: on the periodic steady state at f_start (harmonic balance; every model and law), without start-up ripple",
        field: Field::Choice { words: &["rest", "steady"], get: |p| if p.start_steady { "steady" } else { "rest" },
            set: |p, w| p.start_steady = w == "steady" } },
    Param { key: "duration", unit: "s", default: Some("1"), help: "length of a time-history run", field: real!(pos(1e5), duration_s) },
    Param { key: "tol", unit: "", default: Some("0.00001"), help: "steady state: relative change of the amplitudes that counts as settled", field: real!(pos(0.1), tol) },
    Param { key: "max_periods", unit: "", default: Some("20000"), help: "steady state: cap on excitation periods held at one frequency", field: int!(10, 10_000_000, max_periods) },
    Param { key: "decimate", unit: "", default: Some("10"), help: "time history: RK4 steps between written samples", field: int!(1, 1_000_000, decimate) },
    Param { key: "harmonics", unit: "", default: Some("7"), help: "harmonic balance: highest odd harmonic H (harmonics 1, 3, ..., H; under contact2d every harmonic 1, 2, ..., H and the mean)", field: int!(1, 99, harmonics) },
    Param { key: "reduction", unit: "", default: Some("cyclic"), help: "ring harmonic balance: cyclic (one sector: the tuned travelling wave at the cost of one blade; a mistuned ring is solved full) or full (every blade)",
        field: Field::Choice { words: &["cyclic", "full"], get: |p| if p.full_ring_hb { "full" } else { "cyclic" },
            set: |p, w| p.full_ring_hb = w == "full" } },
    Param { key: "samples", unit: "", default: Some("1024"), help: "harmonic balance: time samples per period for the friction forces (>= 2 H + 2)", field: int!(8, 65_536, samples) },
];

/// The specs of [`PARAMS`], in its order, as a constant.
const SPEC_ARRAY: [Spec; PARAMS.len()] = {
    let mut out = [Spec {
        key: "",
        unit: "",
        help: "",
        kind: Kind::Choice(&[]),
    }; PARAMS.len()];
    let mut i = 0;
    while i < PARAMS.len() {
        out[i] = PARAMS[i].spec();
        i += 1;
    }
    out
};

/// Every parameter key, in the order people read them.
pub const SPECS: &[Spec] = &SPEC_ARRAY;

/// Looks up the spec of a key.
pub fn spec(key: &str) -> Option<&'static Spec> {
    SPECS.iter().find(|s| s.key == key)
}

fn param(key: &str) -> Option<&'static Param> {
    PARAMS.iter().find(|p| p.key == key)
}

fn known_keys() -> String {
    SPECS.iter().map(|s| s.key).collect::<Vec<_>>().join(", ")
}

/// A complete, typed parameter set. Defaults are the paper's direct-contact example.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Which couple.
    pub model: Model,
    /// Friction law of every contact.
    pub law: Law,
    /// Blade modal masses m1, m2 [kg].
    pub mass_kg: [f64; 2],
    /// Blade stiffnesses k1, k2 [N/m].
    pub stiffness_n_m: [f64; 2],
    /// Blade viscous damping b1, b2 [N s/m].
    pub damping_ns_m: [f64; 2],
    /// What a blade is: one mode (m1, k1, b1) or the built-in beam.
    pub blade: BladeModel,
    /// The beam blade's geometry, material and elements.
    pub beam: Beam,
    /// The beam blade's fixed-interface modes kept.
    pub beam_modes: u64,
    /// The beam blade's contact node (0: the tip).
    pub contact_node: u64,
    /// The beam blade's forced node (0: the tip).
    pub force_node: u64,
    /// The matrix blade's mass matrix.
    pub mass_file: Option<MatrixFile>,
    /// The matrix blade's stiffness matrix.
    pub stiffness_file: Option<MatrixFile>,
    /// The matrix blade's contact DOF (1-based).
    pub contact_dof: u64,
    /// The matrix blade's forced DOF (1-based).
    pub force_dof: u64,
    /// The beam or matrix blade's Rayleigh damping α [1/s].
    pub rayleigh_a: f64,
    /// The beam or matrix blade's Rayleigh damping β [s].
    pub rayleigh_b: f64,
    /// What a ring's δ_j mistune: 0 the blade's stiffness, m ≥ 1 the frequency of its mode m.
    pub mistuned_mode: u64,
    /// The beam or matrix blade's modal damping ratios (lowest mode first; `None`: none).
    pub modal_damping: Option<Vec<f64>>,
    /// Force amplitude F0 [N].
    pub f0_n: f64,
    /// Blade-number ratio ls/lr when no blade counts are given.
    pub ratio: f64,
    /// Stator blade count ls, if given.
    pub ls: Option<u64>,
    /// Rotor blade count lr, if given.
    pub lr: Option<u64>,
    /// Disk speed [1/min], if given.
    pub rpm: Option<f64>,
    /// Coulomb friction force of each contact Ft1, Ft2 [N] (direct model uses Ft1).
    pub ft_n: [f64; 2],
    /// Critical velocity vr [m/s].
    pub vr_m_s: f64,
    /// Relative change of the slip force per m/s above vr [s/m].
    pub rise_s_m: f64,
    /// Friction element mass m3 [kg].
    pub m3_kg: f64,
    /// Element support stiffness k3 [N/m].
    pub k3_n_m: f64,
    /// First frequency [Hz].
    pub f_start_hz: f64,
    /// Last frequency [Hz].
    pub f_end_hz: f64,
    /// Steady-state frequency step [Hz].
    pub f_step_hz: f64,
    /// Sweep rate dω/dt [rad/s²].
    pub accel_rad_s2: f64,
    /// RK4 step [s].
    pub dt_s: f64,
    /// Sweep direction.
    pub direction: Direction,
    /// Whether a sweep starts on the steady state at f_start (harmonic balance) rather than
    /// from rest.
    pub start_steady: bool,
    /// Ring harmonic balance over every blade even when the ring is tuned (key `reduction`).
    pub full_ring_hb: bool,
    /// Time-history length [s].
    pub duration_s: f64,
    /// Steady-state settling tolerance (relative change between windows).
    pub tol: f64,
    /// Steady-state cap on periods per frequency.
    pub max_periods: u64,
    /// Time-history decimation in steps.
    pub decimate: u64,
    /// Harmonic balance: highest odd harmonic H.
    pub harmonics: u64,
    /// Harmonic balance: time samples per period.
    pub samples: u64,
    /// Ring: number of blades N when no blade counts are given.
    pub blades: u64,
    /// Ring: engine order when no blade counts are given.
    pub eo: u64,
    /// Ring: the friction coupling across each gap.
    pub coupling: Coupling,
    /// Ring: linear coupling spring across each gap [N/m].
    pub kc_n_m: f64,
    /// Jenkins and 2-D laws: tangential contact stiffness [N/m].
    pub kt_n_m: f64,
    /// 2-D law: normal contact stiffness kn [N/m].
    pub kn_n_m: f64,
    /// 2-D law: normal preload n0 of every contact [N].
    pub n0_n: f64,
    /// 2-D law: friction coefficient μ.
    pub mu: f64,
    /// 2-D law: contact angle α [deg].
    pub alpha_deg: f64,
    /// 2-D law: the mass pressed onto each contact by the rotor's speed [kg] (0: `n0` holds).
    pub md_kg: f64,
    /// 2-D law: its radius [m].
    pub radius_m: f64,
    /// 2-D law: the rotor speed [1/min].
    pub speed_rpm: f64,
    /// Ring: relative standard deviation of the blade stiffnesses.
    pub mistuning: f64,
    /// Ring: seed of the mistuning draw.
    pub seed: u64,
    /// Ring: explicit relative stiffness deviations, one per blade (replace the draw).
    pub deltas: Option<Vec<f64>>,
}

impl Default for Params {
    /// Every parameter's default text, applied through its own setter.
    fn default() -> Self {
        let mut p = Params::blank();
        for param in PARAMS {
            if let Some(text) = param.default {
                param
                    .field
                    .write(&mut p, param.key, text)
                    .unwrap_or_else(|e| panic!("default of `{}`: {e}", param.key));
            }
        }
        p
    }
}

/// Reads the Matrix Market file `path` for the key `key`, or names its fault.
fn read_matrix(key: &str, path: &str) -> Result<MatrixFile, ParamError> {
    MatrixFile::read(path).map_err(|e| ParamError::bad(key, path, e.0))
}

/// Stores `ratio`: on a ring it must be a whole number of engine orders per blade count
/// (ratio·blades whole), and sets eo; elsewhere it is the ratio itself. Drops ls and lr.
fn set_ratio(p: &mut Params, text: &str, x: f64) -> Result<(), ParamError> {
    if p.model.is_row() {
        let n = p.ring_blades();
        let eo = x * n as f64;
        if (eo - eo.round()).abs() > 1e-9 * eo.max(1.0) {
            return Err(ParamError::bad(
                "ratio",
                text,
                format!(
                    "on a ring ratio = eo/blades, so ratio x blades = {n} must be a whole number \
                     (ratio = k/{n})"
                ),
            ));
        }
        p.eo = eo.round() as u64;
        p.blades = n;
    }
    p.ratio = x;
    p.ls = None;
    p.lr = None;
    Ok(())
}

impl Params {
    /// The set [`Params::default`] starts from: every real NaN and every count `u64::MAX`, so a
    /// field no parameter's default reaches shows (a unit test looks for them).
    fn blank() -> Self {
        let nan = f64::NAN;
        Params {
            model: Model::Direct,
            law: Law::Coulomb,
            mass_kg: [nan; 2],
            stiffness_n_m: [nan; 2],
            damping_ns_m: [nan; 2],
            blade: BladeModel::Mode,
            beam: Beam {
                length_m: nan,
                width_m: nan,
                thickness_m: nan,
                youngs_pa: nan,
                density_kg_m3: nan,
                elements: usize::MAX,
            },
            beam_modes: u64::MAX,
            contact_node: u64::MAX,
            force_node: u64::MAX,
            mass_file: None,
            stiffness_file: None,
            contact_dof: u64::MAX,
            force_dof: u64::MAX,
            rayleigh_a: nan,
            rayleigh_b: nan,
            modal_damping: None,
            mistuned_mode: u64::MAX,
            f0_n: nan,
            ratio: nan,
            ls: None,
            lr: None,
            rpm: None,
            ft_n: [nan; 2],
            vr_m_s: nan,
            rise_s_m: nan,
            m3_kg: nan,
            k3_n_m: nan,
            f_start_hz: nan,
            f_end_hz: nan,
            f_step_hz: nan,
            accel_rad_s2: nan,
            dt_s: nan,
            direction: Direction::Up,
            start_steady: false,
            full_ring_hb: false,
            duration_s: nan,
            tol: nan,
            max_periods: u64::MAX,
            decimate: u64::MAX,
            harmonics: u64::MAX,
            samples: u64::MAX,
            blades: u64::MAX,
            eo: u64::MAX,
            coupling: Coupling::Shroud,
            kc_n_m: nan,
            kt_n_m: nan,
            kn_n_m: nan,
            n0_n: nan,
            mu: nan,
            alpha_deg: nan,
            md_kg: nan,
            radius_m: nan,
            speed_rpm: nan,
            mistuning: nan,
            seed: u64::MAX,
            deltas: None,
        }
    }

    /// Sets one key from its text value, checking the value's own range.
    /// Cross-field checks (directions, stability) are in [`Params::validate`].
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ParamError> {
        let Some(param) = param(key) else {
            return Err(ParamError::UnknownKey {
                key: key.to_string(),
                known: known_keys(),
            });
        };
        param.field.write(self, key, value)
    }

    /// The current value of a key as text (the form `set` accepts); `None` for an unset option.
    pub fn get(&self, key: &str) -> Option<String> {
        param(key)?.field.read(self)
    }

    /// The blade-number ratio ls/lr in force: from the blade counts when both are given; on a
    /// ring eo/blades.
    pub fn blade_ratio(&self) -> f64 {
        match (self.ls, self.lr) {
            (Some(ls), Some(lr)) => ls as f64 / lr as f64,
            _ if self.model.is_row() => self.eo as f64 / self.blades as f64,
            _ => self.ratio,
        }
    }

    /// Ring: the number of blades N in force (lr when the blade counts are given).
    pub fn ring_blades(&self) -> u64 {
        match (self.ls, self.lr) {
            (Some(_), Some(lr)) => lr,
            _ => self.blades,
        }
    }

    /// Ring: the engine order in force (ls when the blade counts are given).
    pub fn engine_order(&self) -> u64 {
        match (self.ls, self.lr) {
            (Some(ls), Some(_)) => ls,
            _ => self.eo,
        }
    }

    /// Ring: the relative stiffness deviation δ_j of each blade: the explicit `deltas`, or
    /// `mistuning`·z_j with z_j standard normal drawn from `seed` (all 0 when mistuning = 0).
    pub fn blade_deltas(&self) -> Vec<f64> {
        let n = self.ring_blades() as usize;
        if let Some(d) = &self.deltas {
            return d.clone();
        }
        if self.mistuning == 0.0 {
            return vec![0.0; n];
        }
        let mut normal = super::mistuning::Normal::new(self.seed);
        (0..n).map(|_| self.mistuning * normal.draw()).collect()
    }

    /// Phase delay φ = 2π·ls/lr of the second force [rad].
    pub fn phase_delay_rad(&self) -> f64 {
        std::f64::consts::TAU * self.blade_ratio()
    }

    /// The friction law with its velocity scales.
    pub fn friction(&self) -> super::friction::Friction {
        super::friction::Friction::new(self.law, self.vr_m_s, self.rise_s_m)
            .with_tangential_stiffness(self.kt_n_m)
            .with_normal(super::friction::Normal::new(
                self.kn_n_m,
                self.mu,
                self.alpha_deg,
            ))
    }

    /// The slip force at rest of contact `i` (0: the direct contact or contact 1, 1: contact
    /// 2) [N]: `ft`/`ft1`/`ft2`, or μ·n0 under the 2-D law.
    pub fn slip_force_n(&self, i: usize) -> f64 {
        if self.law == Law::Contact2d {
            self.mu * self.preload_n()
        } else {
            self.ft_n[i]
        }
    }

    /// The 2-D law's preload of every contact [N]: `n0`, or where a mass `md` is pressed on by
    /// the rotor's speed its centrifugal force md·r·Ω², Ω = 2π·speed/60.
    pub fn preload_n(&self) -> f64 {
        if self.md_kg > 0.0 {
            let omega = std::f64::consts::TAU * self.speed_rpm / 60.0;
            self.md_kg * self.radius_m * omega * omega
        } else {
            self.n0_n
        }
    }

    /// Number of contacts of the model.
    pub fn contact_count(&self) -> usize {
        match (self.model, self.coupling) {
            (Model::Direct, _) => 1,
            (Model::Element, _) => 2,
            (Model::Ring, Coupling::Shroud) => self.ring_blades() as usize,
            (Model::Ring, Coupling::Element) => 2 * self.ring_blades() as usize,
            (Model::Chain, Coupling::Shroud) => self.ring_blades() as usize - 1,
            (Model::Chain, Coupling::Element) => 2 * (self.ring_blades() as usize - 1),
        }
    }

    /// Frequency fixed by the disk speed, f = n·ls/60 [Hz], when rpm is given.
    pub fn rpm_frequency_hz(&self) -> Option<f64> {
        match (self.rpm, self.ls) {
            (Some(n), Some(ls)) => Some(n * ls as f64 / 60.0),
            _ => None,
        }
    }

    /// Checks the relations between fields that no single value can: blade counts, rpm,
    /// the velocity scale of the smooth laws and sweep directions. (The step `dt` is a solver
    /// setting: the studies check it against the system, see [`super::stability::check_step`].)
    pub fn validate(&self) -> Result<(), ParamError> {
        match (self.ls, self.lr) {
            (Some(_), None) => {
                return Err(ParamError::bad("lr", "unset", "lr must be given with ls"));
            }
            (None, Some(_)) => {
                return Err(ParamError::bad("ls", "unset", "ls must be given with lr"));
            }
            _ => {}
        }
        if let (Some(n), None) = (self.rpm, self.ls) {
            return Err(ParamError::bad(
                "rpm",
                n,
                "rpm needs the blade counts ls and lr",
            ));
        }
        if self.law.needs_velocity_scale() && self.vr_m_s <= 0.0 {
            return Err(ParamError::bad(
                "vr",
                self.vr_m_s,
                format!("law {} needs a velocity scale vr > 0 m/s", self.law.name()),
            ));
        }
        self.check_direction()?;
        match self.blade {
            BladeModel::Beam => self.check_beam()?,
            BladeModel::Matrices => self.check_matrix_blade()?,
            BladeModel::Mode => {}
        }
        if self.model.is_row() {
            self.check_ring()?;
        }
        Ok(())
    }

    /// The ring's own relations: blade count from lr, the explicit deviations' length, and
    /// every blade stiffness positive.
    fn check_ring(&self) -> Result<(), ParamError> {
        let n = self.ring_blades();
        if !(2..=1000).contains(&n) {
            return Err(ParamError::bad(
                "lr",
                n,
                "on a ring lr is the number of blades: a whole number from 2 to 1000",
            ));
        }
        if let Some(d) = &self.deltas
            && d.len() as u64 != n
        {
            return Err(ParamError::bad(
                "deltas",
                format!("{} values", d.len()),
                format!("one deviation per blade: {n} values"),
            ));
        }
        let modes = match self.blade {
            BladeModel::Mode => 1,
            BladeModel::Beam => self.beam_kept_dofs().len() as u64 + self.beam_modes,
            BladeModel::Matrices => {
                (self.mass_file.as_ref()).map_or(u64::MAX, |m| m.matrix.nrows() as u64)
            }
        };
        if self.mistuned_mode > modes {
            return Err(ParamError::bad(
                "mistuned_mode",
                self.mistuned_mode,
                format!("0 (the stiffness) or a mode of the blade's {modes}: 1 ... {modes}"),
            ));
        }
        if let Some((j, dj)) = self
            .blade_deltas()
            .iter()
            .enumerate()
            .find(|(_, d)| 1.0 + **d <= 0.0)
        {
            return Err(ParamError::bad(
                "mistuning",
                self.mistuning,
                format!(
                    "every blade stiffness must stay > 0; blade {} got delta = {dj}",
                    j + 1
                ),
            ));
        }
        Ok(())
    }

    /// Start and end frequency in force: the rpm frequency replaces both when rpm is given.
    pub fn frequency_range_hz(&self) -> (f64, f64) {
        match self.rpm_frequency_hz() {
            Some(f) => (f, f),
            None => (self.f_start_hz, self.f_end_hz),
        }
    }

    /// The beam blade's nodes and modes, which depend on its element count.
    fn check_beam(&self) -> Result<(), ParamError> {
        let n = self.beam.elements as u64;
        for (key, node) in [
            ("contact_node", self.contact_node),
            ("force_node", self.force_node),
        ] {
            if node > n {
                return Err(ParamError::bad(
                    key,
                    node,
                    format!("a node of the {n}-element beam: 1 ... {n}, or 0 for the tip"),
                ));
            }
        }
        let interior = 2 * n - self.beam_kept_dofs().len() as u64;
        if self.beam_modes > interior {
            return Err(ParamError::bad(
                "beam_modes",
                self.beam_modes,
                format!(
                    "0 ... {interior}: the {n}-element beam has {} DOFs, {} of them kept",
                    2 * n,
                    2 * n - interior
                ),
            ));
        }
        Ok(())
    }

    /// The matrix blade's structure (DOFs named 1 … n), where both files are given; not
    /// checked here ([`Params::validate`] does that, once).
    pub fn matrix_structure(&self) -> Option<Structure> {
        let (m, k) = (self.mass_file.as_ref()?, self.stiffness_file.as_ref()?);
        Some(Structure::numbered(
            (*m.matrix).clone(),
            (*k.matrix).clone(),
        ))
    }

    /// The matrix blade's rules: both files given, their matrices checked (each fault named
    /// by the file and the rule), the contact and forced DOFs in range.
    fn check_matrix_blade(&self) -> Result<(), ParamError> {
        let (Some(m), Some(k)) = (&self.mass_file, &self.stiffness_file) else {
            let missing = if self.mass_file.is_none() {
                "mass_file"
            } else {
                "stiffness_file"
            };
            return Err(ParamError::bad(
                missing,
                "unset",
                "blade = matrices needs both mass_file and stiffness_file (Matrix Market files)",
            ));
        };
        let s = self.matrix_structure().expect("both files are given");
        let n = s.dof();
        s.check(&m.path, &k.path).map_err(|e| {
            let (key, path) = if e.0.starts_with(&m.path) && m.path != k.path {
                ("mass_file", &m.path)
            } else {
                ("stiffness_file", &k.path)
            };
            ParamError::bad(key, path, e.0)
        })?;
        for (key, dof) in [
            ("contact_dof", self.contact_dof),
            ("force_dof", self.force_dof),
        ] {
            if dof as usize > n {
                return Err(ParamError::bad(
                    key,
                    dof,
                    format!("a DOF of the {n}-DOF matrices: 1 ... {n}"),
                ));
            }
        }
        Ok(())
    }

    /// A beam or matrix blade's damping: Rayleigh's and its modal ratios.
    pub fn blade_damping(&self) -> BladeDamping {
        BladeDamping {
            rayleigh: self.rayleigh(),
            modal_ratios: self.modal_damping.clone().unwrap_or_default(),
        }
    }

    /// A beam or matrix blade's Rayleigh damping.
    pub fn rayleigh(&self) -> Rayleigh {
        Rayleigh {
            alpha_per_s: self.rayleigh_a,
            beta_s: self.rayleigh_b,
        }
    }

    /// The beam blade's kept DOFs (0-based): the contact node's deflection, then the forced
    /// node's where it is another.
    pub fn beam_kept_dofs(&self) -> Vec<usize> {
        let n = self.beam.elements;
        let node = |k: u64| if k == 0 { n } else { k as usize };
        let contact = Beam::deflection_dof(node(self.contact_node));
        let force = Beam::deflection_dof(node(self.force_node));
        if force == contact {
            vec![contact]
        } else {
            vec![contact, force]
        }
    }

    fn check_direction(&self) -> Result<(), ParamError> {
        if self.rpm.is_some() {
            return Ok(());
        }
        let (fs, fe) = (self.f_start_hz, self.f_end_hz);
        let wrong = match self.direction {
            Direction::Up => fe < fs,
            Direction::Down => fe > fs,
        };
        if wrong {
            let need = match self.direction {
                Direction::Up => format!("f_end >= f_start = {fs} Hz when direction = up"),
                Direction::Down => format!("f_end <= f_start = {fs} Hz when direction = down"),
            };
            return Err(ParamError::bad("f_end", fe, need));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
