//! Run parameters: one flat set of named keys, the same in presets, in `--set key=value` and in
//! the TUI. SI units throughout; frequencies in Hz (the only non-SI edge, as people read them).

use std::fmt;

use super::friction::Law;

/// Which couple is simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// 2-DOF: the two blade heads touch directly (paper eq. 8).
    Direct,
    /// 3-DOF: a friction element is wedged between the heads (paper eq. 11, dissipative sign).
    Element,
}

impl Model {
    /// The parameter value naming this model.
    pub fn name(self) -> &'static str {
        match self {
            Model::Direct => "direct",
            Model::Element => "element",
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

/// What kind of value a parameter takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A real number within `[min, max]`; `min_open` excludes `min` itself.
    Real {
        /// Lower bound.
        min: f64,
        /// Upper bound (inclusive).
        max: f64,
        /// Whether `min` itself is excluded.
        min_open: bool,
    },
    /// A whole number within `[min, max]`.
    Int {
        /// Lower bound (inclusive).
        min: u64,
        /// Upper bound (inclusive).
        max: u64,
    },
    /// One word of a fixed list.
    Choice(&'static [&'static str]),
}

/// Description of one parameter key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spec {
    /// The key as written in presets and `--set`.
    pub key: &'static str,
    /// Unit as shown to people ("" for dimensionless).
    pub unit: &'static str,
    /// One line saying what it is.
    pub help: &'static str,
    /// Allowed values.
    pub kind: Kind,
}

const fn pos(max: f64) -> Kind {
    Kind::Real {
        min: 0.0,
        max,
        min_open: true,
    }
}
const fn nonneg(max: f64) -> Kind {
    Kind::Real {
        min: 0.0,
        max,
        min_open: false,
    }
}

/// Every parameter key, in the order people read them.
#[rustfmt::skip]
pub const SPECS: &[Spec] = &[
    Spec { key: "model", unit: "", help: "couple model: direct contact (2-DOF) or friction element (3-DOF)", kind: Kind::Choice(&["direct", "element"]) },
    Spec { key: "law", unit: "", help: "friction law: coulomb (true stick), sign (the paper's plain sign), modified (eq. 10), atan, tanh", kind: Kind::Choice(Law::NAMES) },
    Spec { key: "m1", unit: "kg", help: "modal mass of blade 1", kind: pos(1e3) },
    Spec { key: "m2", unit: "kg", help: "modal mass of blade 2", kind: pos(1e3) },
    Spec { key: "k1", unit: "N/m", help: "bending stiffness of blade 1", kind: pos(1e9) },
    Spec { key: "k2", unit: "N/m", help: "bending stiffness of blade 2", kind: pos(1e9) },
    Spec { key: "b1", unit: "N s/m", help: "viscous damping of blade 1", kind: nonneg(1e4) },
    Spec { key: "b2", unit: "N s/m", help: "viscous damping of blade 2", kind: nonneg(1e4) },
    Spec { key: "f0", unit: "N", help: "excitation force amplitude on each blade", kind: nonneg(1e4) },
    Spec { key: "ratio", unit: "", help: "stator/rotor blade-number ratio ls/lr; phase delay phi = 2 pi ls/lr", kind: nonneg(100.0) },
    Spec { key: "ls", unit: "", help: "number of stator blades (with lr sets the ratio)", kind: Kind::Int { min: 1, max: 100_000 } },
    Spec { key: "lr", unit: "", help: "number of rotor blades (with ls sets the ratio)", kind: Kind::Int { min: 1, max: 100_000 } },
    Spec { key: "rpm", unit: "1/min", help: "disk speed n; fixes the excitation frequency f = n ls / 60 (needs ls, lr)", kind: pos(1e6) },
    Spec { key: "ft", unit: "N", help: "Coulomb friction force f FN of every contact", kind: nonneg(1e4) },
    Spec { key: "ft1", unit: "N", help: "friction force of contact 1 (blade 1 - head, or blade 1 - element)", kind: nonneg(1e4) },
    Spec { key: "ft2", unit: "N", help: "friction force of contact 2 (blade 2 - element)", kind: nonneg(1e4) },
    Spec { key: "vr", unit: "m/s", help: "critical velocity of the modified law; velocity scale of atan and tanh", kind: nonneg(1e3) },
    Spec { key: "rise", unit: "s/m", help: "relative rise (>0) or fall (<0) of the slip force per m/s above vr", kind: Kind::Real { min: -10.0, max: 10.0, min_open: false } },
    Spec { key: "m3", unit: "kg", help: "mass of the friction element", kind: pos(1e3) },
    Spec { key: "k3", unit: "N/m", help: "stiffness of the element's weak support spring", kind: pos(1e9) },
    Spec { key: "f_start", unit: "Hz", help: "first excitation frequency", kind: pos(1e5) },
    Spec { key: "f_end", unit: "Hz", help: "last excitation frequency", kind: pos(1e5) },
    Spec { key: "f_step", unit: "Hz", help: "frequency step of the stepped-sine steady state", kind: pos(1e4) },
    Spec { key: "accel", unit: "rad/s^2", help: "sweep rate d omega / dt", kind: pos(1e6) },
    Spec { key: "dt", unit: "s", help: "fixed RK4 time step", kind: Kind::Real { min: 0.0, max: 0.01, min_open: true } },
    Spec { key: "direction", unit: "", help: "sweep direction", kind: Kind::Choice(&["up", "down"]) },
    Spec { key: "duration", unit: "s", help: "length of a time-history run", kind: pos(1e5) },
    Spec { key: "tol", unit: "", help: "steady state: relative change of the amplitudes that counts as settled", kind: Kind::Real { min: 0.0, max: 0.1, min_open: true } },
    Spec { key: "max_periods", unit: "", help: "steady state: cap on excitation periods held at one frequency", kind: Kind::Int { min: 10, max: 10_000_000 } },
    Spec { key: "decimate", unit: "", help: "time history: RK4 steps between written samples", kind: Kind::Int { min: 1, max: 1_000_000 } },
];

/// Looks up the spec of a key.
pub fn spec(key: &str) -> Option<&'static Spec> {
    SPECS.iter().find(|s| s.key == key)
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
    /// Time-history length [s].
    pub duration_s: f64,
    /// Steady-state settling tolerance (relative change between windows).
    pub tol: f64,
    /// Steady-state cap on periods per frequency.
    pub max_periods: u64,
    /// Time-history decimation in steps.
    pub decimate: u64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            model: Model::Direct,
            law: Law::Coulomb,
            mass_kg: [0.2, 0.2],
            stiffness_n_m: [1e5, 1e5],
            damping_ns_m: [0.1, 0.1],
            f0_n: 1.0,
            ratio: 0.7,
            ls: None,
            lr: None,
            rpm: None,
            ft_n: [0.3, 0.3],
            vr_m_s: 0.0,
            rise_s_m: 0.0,
            m3_kg: 0.02,
            k3_n_m: 100.0,
            f_start_hz: 111.75,
            f_end_hz: 113.25,
            f_step_hz: 0.02,
            accel_rad_s2: 0.25,
            dt_s: 1e-4,
            direction: Direction::Up,
            duration_s: 1.0,
            tol: 1e-5,
            max_periods: 20_000,
            decimate: 10,
        }
    }
}

fn parse_real(key: &str, value: &str, kind: Kind) -> Result<f64, ParamError> {
    let Kind::Real { min, max, min_open } = kind else {
        unreachable!("parse_real on a non-real key")
    };
    let range = if min_open {
        format!("a number > {min} and <= {max}")
    } else {
        format!("a number >= {min} and <= {max}")
    };
    let x: f64 = value
        .trim()
        .parse()
        .map_err(|_| ParamError::bad(key, value, range.clone()))?;
    let below = if min_open { x <= min } else { x < min };
    if !x.is_finite() || below || x > max {
        return Err(ParamError::bad(key, value, range));
    }
    Ok(x)
}

fn parse_int(key: &str, value: &str, kind: Kind) -> Result<u64, ParamError> {
    let Kind::Int { min, max } = kind else {
        unreachable!("parse_int on a non-integer key")
    };
    let range = format!("a whole number from {min} to {max}");
    let x: u64 = value
        .trim()
        .parse()
        .map_err(|_| ParamError::bad(key, value, range.clone()))?;
    if x < min || x > max {
        return Err(ParamError::bad(key, value, range));
    }
    Ok(x)
}

fn parse_choice<'a>(key: &str, value: &str, choices: &[&'a str]) -> Result<&'a str, ParamError> {
    let v = value.trim();
    choices
        .iter()
        .copied()
        .find(|c| *c == v)
        .ok_or_else(|| ParamError::bad(key, value, format!("one of {}", choices.join(", "))))
}

impl Params {
    /// Sets one key from its text value, checking the value's own range.
    /// Cross-field checks (directions, stability) are in [`Params::validate`].
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ParamError> {
        let Some(spec) = spec(key) else {
            return Err(ParamError::UnknownKey {
                key: key.to_string(),
                known: known_keys(),
            });
        };
        let real = || parse_real(key, value, spec.kind);
        let int = || parse_int(key, value, spec.kind);
        match key {
            "model" => {
                self.model = match parse_choice(key, value, &["direct", "element"])? {
                    "direct" => Model::Direct,
                    _ => Model::Element,
                }
            }
            "law" => self.law = Law::from_name(parse_choice(key, value, Law::NAMES)?).unwrap(),
            "direction" => {
                self.direction = match parse_choice(key, value, &["up", "down"])? {
                    "up" => Direction::Up,
                    _ => Direction::Down,
                }
            }
            "m1" => self.mass_kg[0] = real()?,
            "m2" => self.mass_kg[1] = real()?,
            "k1" => self.stiffness_n_m[0] = real()?,
            "k2" => self.stiffness_n_m[1] = real()?,
            "b1" => self.damping_ns_m[0] = real()?,
            "b2" => self.damping_ns_m[1] = real()?,
            "f0" => self.f0_n = real()?,
            "ratio" => {
                self.ratio = real()?;
                self.ls = None;
                self.lr = None;
            }
            "ls" => self.ls = Some(int()?),
            "lr" => self.lr = Some(int()?),
            "rpm" => self.rpm = Some(real()?),
            "ft" => self.ft_n = [real()?; 2],
            "ft1" => self.ft_n[0] = real()?,
            "ft2" => self.ft_n[1] = real()?,
            "vr" => self.vr_m_s = real()?,
            "rise" => self.rise_s_m = real()?,
            "m3" => self.m3_kg = real()?,
            "k3" => self.k3_n_m = real()?,
            "f_start" => self.f_start_hz = real()?,
            "f_end" => self.f_end_hz = real()?,
            "f_step" => self.f_step_hz = real()?,
            "accel" => self.accel_rad_s2 = real()?,
            "dt" => self.dt_s = real()?,
            "duration" => self.duration_s = real()?,
            "tol" => self.tol = real()?,
            "max_periods" => self.max_periods = int()?,
            "decimate" => self.decimate = int()?,
            _ => unreachable!("spec without setter: {key}"),
        }
        Ok(())
    }

    /// The current value of a key as text (the form `set` accepts); `None` for an unset option.
    pub fn get(&self, key: &str) -> Option<String> {
        let r = |x: f64| Some(format!("{x}"));
        match key {
            "model" => Some(self.model.name().into()),
            "law" => Some(self.law.name().into()),
            "direction" => Some(self.direction.name().into()),
            "m1" => r(self.mass_kg[0]),
            "m2" => r(self.mass_kg[1]),
            "k1" => r(self.stiffness_n_m[0]),
            "k2" => r(self.stiffness_n_m[1]),
            "b1" => r(self.damping_ns_m[0]),
            "b2" => r(self.damping_ns_m[1]),
            "f0" => r(self.f0_n),
            "ratio" => r(self.blade_ratio()),
            "ls" => self.ls.map(|x| x.to_string()),
            "lr" => self.lr.map(|x| x.to_string()),
            "rpm" => self.rpm.map(|x| x.to_string()),
            "ft" | "ft1" => r(self.ft_n[0]),
            "ft2" => r(self.ft_n[1]),
            "vr" => r(self.vr_m_s),
            "rise" => r(self.rise_s_m),
            "m3" => r(self.m3_kg),
            "k3" => r(self.k3_n_m),
            "f_start" => r(self.f_start_hz),
            "f_end" => r(self.f_end_hz),
            "f_step" => r(self.f_step_hz),
            "accel" => r(self.accel_rad_s2),
            "dt" => r(self.dt_s),
            "duration" => r(self.duration_s),
            "tol" => r(self.tol),
            "max_periods" => Some(self.max_periods.to_string()),
            "decimate" => Some(self.decimate.to_string()),
            _ => None,
        }
    }

    /// The blade-number ratio ls/lr in force: from the blade counts when both are given.
    pub fn blade_ratio(&self) -> f64 {
        match (self.ls, self.lr) {
            (Some(ls), Some(lr)) => ls as f64 / lr as f64,
            _ => self.ratio,
        }
    }

    /// Phase delay φ = 2π·ls/lr of the second force [rad].
    pub fn phase_delay_rad(&self) -> f64 {
        std::f64::consts::TAU * self.blade_ratio()
    }

    /// The friction law with its velocity scales.
    pub fn friction(&self) -> super::friction::Friction {
        super::friction::Friction::new(self.law, self.vr_m_s, self.rise_s_m)
    }

    /// Number of contacts of the model.
    pub fn contact_count(&self) -> usize {
        match self.model {
            Model::Direct => 1,
            Model::Element => 2,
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
        Ok(())
    }

    /// Start and end frequency in force: the rpm frequency replaces both when rpm is given.
    pub fn frequency_range_hz(&self) -> (f64, f64) {
        match self.rpm_frequency_hz() {
            Some(f) => (f, f),
            None => (self.f_start_hz, self.f_end_hz),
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
