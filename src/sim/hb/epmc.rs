//! Nonlinear modes by the extended periodic motion concept (EPMC; Krack, "Nonlinear modal
//! analysis of nonconservative systems", Comput. Struct. 2015, as NLvib and tmdsimpy compute
//! them): the free, friction-damped motion of one mode at a given modal amplitude, made periodic
//! by an artificial negative mass-proportional damping −2ζΩ·M·ẏ that just cancels what the
//! viscous damping and the contacts dissipate. Its frequency Ω and ζ (the modal damping ratio)
//! against the amplitude are the mode's backbone; where it is linear they are the linear mode's
//! ω and b/(2mω) exactly.
//!
//! The same balance as the forced response ([`Balance`], every law, a tuned wheel's nodal
//! diameter eo by its cyclic reduction), without the forcing, plus the ζ term; unknowns X, Ω, ζ;
//! two more equations: the modal amplitude q² = Σ m·(a₁² + b₁²) over the solved bodies' first
//! harmonic, and the phase b₁ = 0 on the first blade. Newton on the dense bordered system;
//! points from a start near the linear mode continued in q.

use std::f64::consts::TAU;

use nalgebra::{DMatrix, DVector};

use super::HbSettings;
use super::balance::Balance;
use crate::model::params::{ParamError, Params};
use crate::model::topology;

/// Which of a couple's blade modes is followed (a wheel follows its travelling wave of nodal
/// diameter eo; its blades all move alike).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// The blades against each other: the contacts slide.
    AntiPhase,
    /// The blades together.
    InPhase,
}

/// One point of a backbone.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalPoint {
    /// Modal amplitude q = √(Σ m·|Y₁|²) over the solved bodies [m·√kg].
    pub q: f64,
    /// Frequency Ω/2π [Hz].
    pub f_hz: f64,
    /// Modal damping ratio ζ.
    pub zeta: f64,
    /// Every body's largest displacement over the period [m], in system order.
    pub amp_m: Vec<f64>,
    /// The balance's unknowns X.
    pub coefficients: Vec<f64>,
}

/// A nonlinear mode of a couple or a tuned wheel.
#[derive(Debug, Clone)]
pub struct Epmc {
    balance: Balance,
    /// Index of b₁ of the first blade (the phase condition).
    phase_row: usize,
    /// The start's first-harmonic cosine per solved body, unit modal amplitude.
    start: Vec<f64>,
    /// The start's Ω [rad/s].
    omega_guess: f64,
    /// The first blade's own linear mode (ω [rad/s], ζ): the damping guess and the scales.
    blade_mode: (f64, f64),
    /// The forcing the model has (the balance solves without it), per solved body at h = 1
    /// (cosine, sine) [N]: the modal force of [`Epmc::modal_force`].
    forcing: Vec<[f64; 2]>,
}

impl Epmc {
    /// The mode `shape` of `p` (its forcing set aside) with `settings`' harmonics and samples.
    pub fn new(p: &Params, settings: HbSettings, shape: Shape) -> Result<Self, ParamError> {
        p.validate()?;
        let system = topology::build(p);
        let forced = Balance::of(p, &system, settings)?;
        let forcing = forced.solved_forces();
        let balance = forced.without_forcing();
        let cyclic = balance.sectors() < system.sectors.count;
        let solved = balance.solved_bodies();
        let blades = topology::blades(p);
        // The start: the blades' first harmonic, ±1 on a couple, alike on a wheel (its seam
        // turns the next sector's by the nodal diameter), the elements at rest.
        let mut start = vec![0.0f64; balance.unknowns()];
        let first = balance.solved_of(0);
        start[solved[first].0] = 1.0;
        if !p.model.is_row() {
            let second = balance.solved_of(1);
            start[solved[second].0] = match shape {
                Shape::AntiPhase => -1.0,
                Shape::InPhase => 1.0,
            };
        }
        // A beam blade's modal bodies follow its head statically (the stiffness with the
        // contacts as springs, the rest held), so that the start is its first mode's shape.
        let k_sp = system.stiffness_with_contact_springs();
        let inner: Vec<usize> = (topology::first_modal_body(p)..system.dof())
            .filter(|&b| !cyclic || system.sectors.of_body[b] == 0)
            .collect();
        if !inner.is_empty() {
            let held: Vec<usize> = (0..system.dof()).filter(|b| !inner.contains(b)).collect();
            // The heads as set above; everything else held still.
            let value = |b: usize| -> f64 {
                if b < blades && (!cyclic || system.sectors.of_body[b] == 0) {
                    start[solved[balance.solved_of(b)].0]
                } else {
                    0.0
                }
            };
            let k_rr =
                DMatrix::from_fn(inner.len(), inner.len(), |r, c| k_sp[(inner[r], inner[c])]);
            let rhs = DVector::from_fn(inner.len(), |r, _| {
                -held
                    .iter()
                    .map(|&h| k_sp[(inner[r], h)] * value(h))
                    .sum::<f64>()
            });
            if let Some(y_inner) = k_rr.lu().solve(&rhs) {
                for (r, &b) in inner.iter().enumerate() {
                    start[solved[balance.solved_of(b)].0] = y_inner[r];
                }
            }
        }
        let norm = solved
            .iter()
            .map(|&(at, m)| m * (start[at].powi(2) + start[at + 1].powi(2)))
            .sum::<f64>()
            .sqrt();
        start.iter_mut().for_each(|v| *v /= norm);
        // The frequency guess: the Rayleigh quotient of the start on the stiffness with the
        // contacts as springs (Jenkins) or free.
        let (mass, _, _) = system.linear_matrices();
        let k = k_sp;
        let mut y = DVector::zeros(system.dof());
        let guessed = (0..blades.min(system.dof())).chain(inner.iter().copied());
        for b in guessed {
            let (at, _) = solved[balance.solved_of(b)];
            y[b] = start[at];
        }
        // Under the cyclic reduction the blades all carry the first's value: the wave's
        // neighbours are out of phase by the seam, which the Rayleigh quotient of equal values
        // does not see; the bare blade's ω then (the balance finds the rest).
        let own_mode = blade_mode(&system);
        let omega_guess = if cyclic {
            own_mode.0
        } else {
            let ky = &k * &y;
            let my = &mass * &y;
            (y.dot(&ky) / y.dot(&my)).sqrt()
        };
        Ok(Epmc {
            phase_row: solved[first].0 + 1,
            balance,
            start,
            omega_guess,
            blade_mode: own_mode,
            forcing,
        })
    }

    /// The balance solved (for its amplitudes and checks).
    pub fn balance(&self) -> &Balance {
        &self.balance
    }

    /// The modal amplitude q at which the start's first blade swings `y` [m] (its first
    /// harmonic), for amplitudes given as the blade's.
    pub fn q_of_blade_amplitude(&self, y: f64) -> f64 {
        let (at, _) = self.balance.solved_bodies()[self.balance.solved_of(0)];
        y / self.start[at].abs()
    }

    /// The modal force |φᴴ·F| [N/√kg] of the point `pt` under the model's first-harmonic
    /// forcing F ((cosine, sine) amplitude [N] per solved body): φ = Y₁/q, the mode's first
    /// harmonic per solved body (Y = a − i·b), and F likewise.
    pub fn modal_force(&self, pt: &ModalPoint) -> f64 {
        let x = &pt.coefficients;
        let (mut re, mut im) = (0.0, 0.0);
        for (&(at, _), f) in self.balance.solved_bodies().iter().zip(&self.forcing) {
            // conj(a − ib)·(fc − i·fs) = (a + ib)(fc − i·fs)
            let (a, b) = (x[at] / pt.q, x[at + 1] / pt.q);
            re += a * f[0] + b * f[1];
            im += b * f[0] - a * f[1];
        }
        re.hypot(im)
    }

    /// The start at modal amplitude `q`: the linear guess's shape scaled, Ω guessed, ζ from
    /// the blades' viscous damping.
    pub fn start(&self, q: f64) -> (Vec<f64>, f64, f64) {
        let x: Vec<f64> = self.start.iter().map(|v| v * q).collect();
        let (omega, zeta) = self.blade_mode;
        (x, self.omega_guess, zeta * omega / self.omega_guess)
    }

    /// The residual of the EPMC equations at (X, Ω, ζ) for amplitude `q`, and its dense
    /// Jacobian by (X, Ω, ζ).
    fn equations(&self, x: &[f64], omega: f64, zeta: f64, q: f64) -> (DVector<f64>, DMatrix<f64>) {
        let m = self.balance.unknowns();
        let e = self.balance.evaluate(x, omega);
        let mut r = DVector::zeros(m + 2);
        let mut j = DMatrix::zeros(m + 2, m + 2);
        for i in 0..m {
            r[i] = e.residual[i];
            for c in 0..m {
                j[(i, c)] = e.jacobian.x.get(i, c);
            }
            j[(i, m)] = e.jacobian.omega[i];
        }
        // −2ζΩ·m·ẏ: per harmonic h the damping rows c·b (cosine) and −c·a (sine), c = −2ζhΩ²m.
        let harmonics = self.balance.aft().harmonics().to_vec();
        for &(at, mass) in &self.balance.solved_bodies() {
            for (k, &h) in harmonics.iter().enumerate() {
                let (ia, ib) = (at + 2 * k, at + 2 * k + 1);
                let (a, b) = (x[ia], x[ib]);
                let c = -2.0 * zeta * h * omega * omega * mass;
                r[ia] += c * b;
                r[ib] -= c * a;
                j[(ia, ib)] += c;
                j[(ib, ia)] -= c;
                let dc_domega = -4.0 * zeta * h * omega * mass;
                j[(ia, m)] += dc_domega * b;
                j[(ib, m)] -= dc_domega * a;
                let dc_dzeta = -2.0 * h * omega * omega * mass;
                j[(ia, m + 1)] += dc_dzeta * b;
                j[(ib, m + 1)] -= dc_dzeta * a;
            }
        }
        // The amplitude and the phase.
        let mut q2 = 0.0;
        for &(at, mass) in &self.balance.solved_bodies() {
            q2 += mass * (x[at].powi(2) + x[at + 1].powi(2));
            j[(m, at)] = 2.0 * mass * x[at] / q;
            j[(m, at + 1)] = 2.0 * mass * x[at + 1] / q;
        }
        r[m] = (q2 - q * q) / q;
        r[m + 1] = x[self.phase_row];
        j[(m + 1, self.phase_row)] = 1.0;
        (r, j)
    }

    /// The mode at modal amplitude `q` by Newton from `guess` (X, Ω, ζ); `None` where it does
    /// not converge (to 1e-12 of the linear forces) in 50 iterations.
    pub fn solve(&self, q: f64, guess: (&[f64], f64, f64)) -> Option<ModalPoint> {
        let m = self.balance.unknowns();
        let (mut x, mut omega, mut zeta) = (guess.0.to_vec(), guess.1, guess.2);
        let sys = self.balance.system();
        // Scales: X's displacements by q/√m, its forces by k·q/√m; Ω; ζ by 1.
        let m0 = sys.bodies[0].mass_kg;
        let k0 = m0 * self.blade_mode.0.powi(2);
        let disp = q / m0.sqrt();
        let scale: Vec<f64> = (0..m)
            .map(|i| {
                if self.balance.is_force(i) {
                    k0 * disp
                } else {
                    disp
                }
            })
            .chain([omega, 1.0])
            .collect();
        let force_tol = 1e-12 * k0 * disp;
        for _ in 0..50 {
            let (r, mut j) = self.equations(&x, omega, zeta, q);
            let rows_ok = (0..m).all(|i| r[i].abs() <= force_tol)
                && r[m].abs() <= 1e-12 * q
                && r[m + 1].abs() <= 1e-12 * disp;
            if rows_ok {
                let (amp_m, _) = self.balance.amplitudes(&x);
                return Some(ModalPoint {
                    q,
                    f_hz: omega / TAU,
                    zeta,
                    amp_m,
                    coefficients: x,
                });
            }
            for c in 0..m + 2 {
                for i in 0..m + 2 {
                    j[(i, c)] *= scale[c];
                }
            }
            let dz = j.lu().solve(&(-r))?;
            if dz.iter().any(|v| !v.is_finite()) {
                return None;
            }
            for i in 0..m {
                x[i] += dz[i] * scale[i];
            }
            omega += dz[m] * scale[m];
            zeta += dz[m + 1];
            if omega.is_nan() || omega <= 0.0 {
                return None;
            }
        }
        None
    }

    /// The backbone over the modal amplitudes `qs` (in the order given), each point by Newton
    /// from the previous one scaled to its amplitude (the first from [`Epmc::start`]); the
    /// points that converged.
    pub fn backbone(&self, qs: &[f64]) -> Vec<ModalPoint> {
        let mut out: Vec<ModalPoint> = Vec::new();
        for &q in qs {
            let point = match out.last() {
                Some(prev) => {
                    let s = q / prev.q;
                    let x: Vec<f64> = prev.coefficients.iter().map(|v| v * s).collect();
                    self.solve(q, (&x, prev.f_hz * TAU, prev.zeta))
                }
                None => {
                    let (x, w, z) = self.start(q);
                    self.solve(q, (&x, w, z))
                }
            };
            if let Some(p) = point {
                out.push(p);
            }
        }
        out
    }
}

/// The first blade's own mode (ω [rad/s], ζ): of the bodies of sector 0 with the couplings
/// among them, the mode that gives the first blade's body (body 0) its largest static
/// flexibility — for a one-mode
/// blade its √(k/m) and b/(2mω), for a beam blade its first bending mode seen at the contact.
fn blade_mode(system: &crate::model::System) -> (f64, f64) {
    let (mass, damping, stiffness) = system.linear_matrices();
    let own: Vec<usize> = (0..system.dof())
        .filter(|&b| system.sectors.of_body[b] == 0)
        .collect();
    let block =
        |a: &DMatrix<f64>| DMatrix::from_fn(own.len(), own.len(), |r, c| a[(own[r], own[c])]);
    let (m, d, k) = (block(&mass), block(&damping), block(&stiffness));
    let fallback = || {
        let b = &system.bodies[0];
        let w = (b.stiffness_n_m / b.mass_kg).sqrt();
        (w, b.damping_ns_m / (2.0 * b.mass_kg * w))
    };
    let structure = crate::model::blade::Structure {
        mass: m.clone(),
        stiffness: k,
        dof_names: own.iter().map(|b| b.to_string()).collect(),
    };
    let Some(modes) = structure.modes() else {
        return fallback();
    };
    let head = own.iter().position(|&b| b == 0).unwrap_or(0);
    // The mode that gives the blade's body its largest static flexibility φ²/ω².
    let flexibility = |c: usize| modes.shapes[(head, c)].powi(2) / modes.omega_sq[c].max(1e-300);
    let best = (0..own.len())
        .max_by(|&i, &j| flexibility(i).total_cmp(&flexibility(j)))
        .unwrap_or(0);
    let w = modes.omega_sq[best].max(0.0).sqrt();
    if w <= 0.0 {
        return fallback();
    }
    let phi = modes.shapes.column(best);
    (w, (phi.transpose() * &d * phi)[(0, 0)] / (2.0 * w))
}
