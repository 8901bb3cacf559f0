//! Interference diagrams of a tuned wheel (linear): the natural frequencies per nodal diameter
//! (the ZZENF, "zig-zag excitation nodal-diameter frequency" diagram) and against the rotor
//! speed (the Campbell diagram), each for the contacts free (sliding without force) and stuck,
//! with the engine orders that excite them.
//!
//! A tuned wheel's free vibration splits into nodal diameters n = 0 … N/2: sector s moves as
//! sector 0 with the phase e^{2πi·n·s/N}. So each n is one sector's Hermitian eigenproblem
//! K(n)·x = ω²·M·x, a coupling or a stuck Jenkins spring across the seam turned by that phase;
//! stuck rigid contacts are constraints (the relative motion of the contact's ends zero), whose
//! null space carries the modes. An engine order e excites the nodal diameter it aliases to,
//! n = ±e mod N (folded into 0 … N/2), at the frequency e·Ω/2π: a resonance where that line
//! meets a mode of that diameter. Centrifugal stiffening raises each blade's stiffness to
//! k(Ω) = k + k_Ω·Ω².

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix};

use crate::model::params::Params;
use crate::model::system::{Seam, SectorEnd, SectorZero, System};
use crate::model::topology;

/// A bad request; the message names the flag or key, the value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct InterferenceError(pub String);

/// The state of the contacts a mode family assumes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Family {
    /// Sliding without force: the contacts transmit nothing.
    Free,
    /// Stuck: a Jenkins contact is its spring kt, any other joins its ends.
    Stuck,
}

impl Family {
    /// Both families.
    pub const BOTH: [Family; 2] = [Family::Free, Family::Stuck];

    /// Its name in CSVs and legends.
    pub fn name(self) -> &'static str {
        match self {
            Family::Free => "free",
            Family::Stuck => "stuck",
        }
    }
}

/// One natural frequency of the tuned wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Nodal diameter n (0 … N/2).
    pub nd: usize,
    /// The contacts' state.
    pub family: Family,
    /// Its order among the family's modes of this diameter (0: the lowest).
    pub index: usize,
    /// Natural frequency [Hz].
    pub f_hz: f64,
}

/// The nodal diameter that engine order `eo` excites on a wheel of `blades`: ±eo mod N, folded
/// into 0 … N/2.
pub fn aliased_nd(eo: u64, blades: usize) -> usize {
    let r = (eo % blades as u64) as usize;
    r.min(blades - r)
}

/// The wheel of `p` at rotor speed `omega_rad_s` with centrifugal stiffening `k_omega` [N s²/m]
/// on every blade: the tuned ring, checked.
fn wheel(p: &Params, omega_rad_s: f64, k_omega: f64) -> Result<System, InterferenceError> {
    if !matches!(p.model, crate::model::Model::Ring) {
        return Err(InterferenceError(format!(
            "model `{}`: the interference diagrams are of a wheel (model = ring)",
            p.model.name()
        )));
    }
    if p.mistuning > 0.0 || p.deltas.is_some() {
        return Err(InterferenceError(
            "mistuning: the interference diagrams are of the tuned wheel (its modes have \
             nodal diameters); drop mistuning and deltas"
                .into(),
        ));
    }
    if !(k_omega >= 0.0 && k_omega.is_finite()) {
        return Err(InterferenceError(format!(
            "--k-omega `{k_omega}` is not allowed: a number >= 0 (N s^2/m)"
        )));
    }
    let mut system = topology::build(p);
    for b in 0..topology::blades(p) {
        system.bodies[b].stiffness_n_m += k_omega * omega_rad_s * omega_rad_s;
    }
    Ok(system)
}

/// Where a spring's end sits: a body of sector 0 or of sector 1 (turned by the nodal
/// diameter's phase).
type End = SectorEnd;

/// Sector 0 of a tuned wheel: its bodies, and the springs (couplings; stuck Jenkins contacts)
/// and constraints (stuck rigid contacts) of sector 0, each between two ends.
struct Sector {
    masses: Vec<f64>,
    stiffnesses: Vec<f64>,
    springs: Vec<(End, End, f64)>,
    constraints: Vec<(End, End)>,
    count: usize,
}

impl Sector {
    fn of(system: &System, family: Family) -> Result<Self, InterferenceError> {
        let sec = &system.sectors;
        if !matches!(sec.seam, Seam::Cyclic { .. }) || !system.is_cyclic_symmetric() {
            return Err(InterferenceError(
                "the wheel is not cyclic symmetric".into(),
            ));
        }
        let zero = SectorZero::of(system).ok_or_else(|| {
            InterferenceError("a spring of sector 0 reaches beyond the next sector".into())
        })?;
        let mut springs: Vec<(End, End, f64)> = (zero.couplings.iter())
            .map(|&(i, a, b)| (a, b, system.couplings[i].stiffness_n_m))
            .collect();
        let mut constraints = Vec::new();
        if family == Family::Stuck {
            let kt = system.friction.tangential_stiffness();
            for &(_, a, b) in &zero.contacts {
                match kt {
                    Some(kt) => springs.push((a, b, kt)),
                    None => constraints.push((a, b)),
                }
            }
        }
        let body = |f: fn(&crate::model::system::Body) -> f64| {
            zero.bodies.iter().map(|&b| f(&system.bodies[b])).collect()
        };
        Ok(Sector {
            masses: body(|b| b.mass_kg),
            stiffnesses: body(|b| b.stiffness_n_m),
            springs,
            constraints,
            count: sec.count,
        })
    }

    /// The natural frequencies [Hz] of nodal diameter `nd`, ascending.
    fn frequencies(&self, nd: usize) -> Result<Vec<f64>, InterferenceError> {
        let n = self.masses.len();
        let phase = {
            let (s, c) = (TAU * nd as f64 / self.count as f64).sin_cos();
            Complex::new(c, s)
        };
        let one = Complex::new(1.0, 0.0);
        let factor = |e: End| if e.next { phase } else { one };
        // A spring between ends a and b adds k·conj(r)·rᵀ, r = e_a·f_a − e_b·f_b.
        let relative = |a: End, b: End| {
            let mut r = vec![Complex::new(0.0, 0.0); n];
            r[a.local] += factor(a);
            r[b.local] -= factor(b);
            r
        };
        let mut k = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            if i == j {
                Complex::new(self.stiffnesses[i], 0.0)
            } else {
                Complex::new(0.0, 0.0)
            }
        });
        for &(a, b, stiffness) in &self.springs {
            let r = relative(a, b);
            for i in 0..n {
                for j in 0..n {
                    k[(i, j)] += r[i].conj() * r[j] * stiffness;
                }
            }
        }
        // The motion the constraints leave: the null space of C, C's rows the constrained
        // relative motions (the eigenvectors of CᴴC with eigenvalue 0).
        let basis = if self.constraints.is_empty() {
            DMatrix::<Complex<f64>>::identity(n, n)
        } else {
            let mut c = DMatrix::<Complex<f64>>::zeros(self.constraints.len(), n);
            for (row, &(a, b)) in self.constraints.iter().enumerate() {
                for (j, v) in relative(a, b).into_iter().enumerate() {
                    c[(row, j)] = v;
                }
            }
            let gram = c.adjoint() * &c;
            let eig = gram.symmetric_eigen();
            let top = eig.eigenvalues.amax().max(1.0);
            let free: Vec<usize> = (0..n)
                .filter(|&i| eig.eigenvalues[i] <= 1e-12 * top)
                .collect();
            if free.is_empty() {
                return Ok(Vec::new());
            }
            DMatrix::from_fn(n, free.len(), |i, j| eig.eigenvectors[(i, free[j])])
        };
        let mass = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            if i == j {
                Complex::new(self.masses[i], 0.0)
            } else {
                Complex::new(0.0, 0.0)
            }
        });
        let (kr, mr) = (
            basis.adjoint() * k * &basis,
            basis.adjoint() * mass * &basis,
        );
        let l = mr.cholesky().ok_or_else(|| {
            InterferenceError("a sector's mass matrix is not positive definite".into())
        })?;
        let linv = l
            .l()
            .try_inverse()
            .ok_or_else(|| InterferenceError("a sector's mass matrix is not invertible".into()))?;
        let a = &linv * kr * linv.adjoint();
        // Hermitian up to rounding: its symmetric part.
        let a = (&a + a.adjoint()) * Complex::new(0.5, 0.0);
        let mut w2: Vec<f64> = a.symmetric_eigen().eigenvalues.iter().copied().collect();
        w2.sort_by(f64::total_cmp);
        Ok(w2.iter().map(|&x| x.max(0.0).sqrt() / TAU).collect())
    }
}

/// Every natural frequency of the tuned wheel of `p` at rotor speed `rpm` [1/min] with
/// centrifugal stiffening `k_omega`, per family and nodal diameter 0 … N/2.
pub fn modes(p: &Params, rpm: f64, k_omega: f64) -> Result<Vec<Mode>, InterferenceError> {
    let system = wheel(p, rpm * TAU / 60.0, k_omega)?;
    let mut out = Vec::new();
    for family in Family::BOTH {
        let sector = Sector::of(&system, family)?;
        for nd in 0..=sector.count / 2 {
            for (index, f_hz) in sector.frequencies(nd)?.into_iter().enumerate() {
                out.push(Mode {
                    nd,
                    family,
                    index,
                    f_hz,
                });
            }
        }
    }
    Ok(out)
}

/// A resonance of the Campbell diagram: engine order `eo`'s excitation e·n/60 meets a mode of
/// the nodal diameter it excites.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Engine order e.
    pub eo: u64,
    /// The mode's nodal diameter (that of e), family and order.
    pub nd: usize,
    /// The contacts' state.
    pub family: Family,
    /// The mode's order among its diameter's.
    pub index: usize,
    /// The rotor speed of the crossing [1/min].
    pub rpm: f64,
    /// Its frequency [Hz].
    pub f_hz: f64,
}

/// The Campbell diagram of the tuned wheel of `p`: the modes at each speed of `speeds` [1/min]
/// (as [`modes`]), and every crossing of engine orders 1 … `eo_max` with a mode of the
/// diameter each excites, located between the speeds by bisection (to 1e-10 of the speed).
pub fn campbell(
    p: &Params,
    speeds: &[f64],
    eo_max: u64,
    k_omega: f64,
) -> Result<(Vec<Vec<Mode>>, Vec<Crossing>), InterferenceError> {
    let at: Vec<Vec<Mode>> = speeds
        .iter()
        .map(|&rpm| modes(p, rpm, k_omega))
        .collect::<Result<_, _>>()?;
    let blades = topology::blades(p);
    let mut crossings = Vec::new();
    for eo in 1..=eo_max {
        let nd = aliased_nd(eo, blades);
        let line = |rpm: f64| eo as f64 * rpm / 60.0;
        for family in Family::BOTH {
            let count = at[0]
                .iter()
                .filter(|m| m.nd == nd && m.family == family)
                .count();
            for index in 0..count {
                let f_at = |rpm: f64| -> Option<f64> {
                    let system = wheel(p, rpm * TAU / 60.0, k_omega).ok()?;
                    let sector = Sector::of(&system, family).ok()?;
                    sector.frequencies(nd).ok()?.get(index).copied()
                };
                let gap = |i: usize| {
                    (at[i].iter())
                        .find(|m| m.nd == nd && m.family == family && m.index == index)
                        .map(|m| m.f_hz - line(speeds[i]))
                };
                for i in 1..speeds.len() {
                    let (Some(g0), Some(g1)) = (gap(i - 1), gap(i)) else {
                        continue;
                    };
                    if g0 == 0.0 || g0.signum() == g1.signum() {
                        continue;
                    }
                    let (mut lo, mut hi) = (speeds[i - 1], speeds[i]);
                    let mut glo = g0;
                    while hi - lo > 1e-10 * hi.abs().max(1.0) {
                        let mid = 0.5 * (lo + hi);
                        let Some(g) = f_at(mid).map(|f| f - line(mid)) else {
                            break;
                        };
                        if g.signum() == glo.signum() {
                            (lo, glo) = (mid, g);
                        } else {
                            hi = mid;
                        }
                    }
                    let rpm = 0.5 * (lo + hi);
                    crossings.push(Crossing {
                        eo,
                        nd,
                        family,
                        index,
                        rpm,
                        f_hz: line(rpm),
                    });
                }
            }
        }
    }
    crossings.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
    Ok((at, crossings))
}

/// The frequency [Hz] of engine order `eo` at `rpm`: e·n/60.
pub fn excitation_hz(eo: u64, rpm: f64) -> f64 {
    eo as f64 * rpm / 60.0
}
