//! Harmonic balance with pseudo-arclength continuation: the periodic steady state of a system
//! over a band of frequencies, point by point along the curve (which may turn back at folds).
//!
//! - [`balance`]: the residual over odd harmonics with alternating frequency–time friction
//!   (smooth laws directly, Coulomb stick by the dynamic Lagrangian) and its analytic Jacobian.
//! - Newton with backtracking, started from the better of the free-slip and the fully stuck
//!   linear solutions.
//! - Continuation in scaled unknowns (displacements by a reference amplitude, Ω by the
//!   resonance's half-power bandwidth b/m): predictor along the tangent, corrector on the
//!   hyperplane normal to it, step control by Newton iterations, by the turn of the tangent and
//!   by the change of amplitude, so a sharp (Q ≈ 1400) peak gets enough points.
//! - Stability of every point from its Floquet multipliers ([`describe`] chooses): [`hill`]'s
//!   method for the smooth laws (per wave number on a tuned wheel), the exact switching
//!   monodromy for Jenkins ([`switching`]) and rigid stick ([`rigid`]) (per Bloch wave of a
//!   cell on a tuned wheel, [`bloch`]), the monodromy of the event-driven integrator over one
//!   period ([`stability`]) elsewhere.

pub mod aft;
pub mod balance;
pub mod band;
pub mod bifurcation;
pub mod bloch;
pub mod block;
pub mod contact2d;
pub mod describe;
pub mod epmc;
pub mod expm;
pub mod extremum;
pub mod hill;
pub mod jacobian;
pub mod jenkins;
pub mod leaves;
pub mod peak;
pub mod point;
pub mod projection;
pub mod rigid;
pub mod stability;
pub mod switching;

use std::collections::VecDeque;
use std::f64::consts::TAU;

use nalgebra::DVector;

use self::balance::Balance;
pub use self::bifurcation::Bifurcation;
use self::jacobian::Jacobian;
pub use self::point::{HbPoint, multiplier_text, parse_verdict, verdict_word};
use super::period::SimError;
use super::study::Study;
use crate::model::params::{ParamError, Params};
use crate::model::topology;

/// max |y| of a periodic signal sampled evenly over one period, refined by the parabola
/// through the largest sample and its two neighbours (wrapping round the period).
pub fn periodic_peak(vals: &[f64]) -> f64 {
    let ns = vals.len();
    let Some((jmax, vmax)) = vals
        .iter()
        .map(|v| v.abs())
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return 0.0;
    };
    let (a, c) = (
        vals[(jmax + ns - 1) % ns].abs(),
        vals[(jmax + 1) % ns].abs(),
    );
    let curvature = 2.0 * vmax - a - c;
    if curvature > 0.0 {
        vmax + (a - c) * (a - c) / (8.0 * curvature)
    } else {
        vmax
    }
}

/// Numerical settings of the harmonic balance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HbSettings {
    /// Highest (odd) harmonic H.
    pub harmonics: usize,
    /// Time samples per period for the friction forces.
    pub samples: usize,
    /// Whether to compute each point's stability.
    pub stability: bool,
}

impl HbSettings {
    /// The settings of `p` (keys `harmonics` and `samples`), with stability.
    pub fn of(p: &Params) -> Self {
        HbSettings {
            harmonics: p.harmonics as usize,
            samples: p.samples as usize,
            stability: true,
        }
    }
}

impl Default for HbSettings {
    fn default() -> Self {
        // H = 7 holds the element's a3 to ~0.1 %. Rigid stick integrates its force between
        // switches located off the samples, so N only sets where they are looked for (its
        // amplitudes are the same at N = 256); the smooth laws and Jenkins are sample sums,
        // N = 1024 for ~1e-4 on the steep ones (tests/hb.rs).
        HbSettings {
            harmonics: 7,
            samples: 1024,
            stability: true,
        }
    }
}

/// Largest share of the highest harmonic before a point is flagged as under-resolved.
pub const HARMONIC_SHARE_WARNING: f64 = 1e-4;

const MAX_NEWTON: usize = 40;
const MAX_CORRECTOR: usize = 12;
const MIN_STEP: f64 = 1e-7;
const TURN_FREE_STEP: f64 = 0.05;
/// How far before the band's start a curve that turned back ends: this share of the band, or
/// [`BACK_OUT_FREQUENCY_SHARE`] of the start frequency where that is further (a fold near the
/// start of a narrow band may overhang it by more than half the band).
const BACK_OUT_SHARE: f64 = 0.5;
/// See [`BACK_OUT_SHARE`].
const BACK_OUT_FREQUENCY_SHARE: f64 = 0.05;

/// How far one continuation step may go: the largest turn of the curve (as the cosine between
/// successive secants), the largest relative change of the amplitude, and the turn below which
/// the step may grow.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StepLimits {
    max_turn_cos: f64,
    max_amplitude_change: f64,
    grow_turn_cos: f64,
}

/// Steps for a drawn curve: 10° of turn, 10 % of amplitude.
const FINE: StepLimits = StepLimits {
    max_turn_cos: 0.984_807_753, // cos 10°
    max_amplitude_change: 0.1,
    grow_turn_cos: 0.996_194_698, // cos 5°
};

/// Steps for finding peaks, which are refined afterwards: 25° of turn, 30 % of amplitude.
const COARSE: StepLimits = StepLimits {
    max_turn_cos: 0.906_307_787, // cos 25°
    max_amplitude_change: 0.3,
    grow_turn_cos: 0.976_296_007, // cos 12.5°
};

/// A harmonic-balance run over `p`'s band; a [`Study`] (one unit of work = one continuation
/// step) and an iterator of points in continuation order.
#[derive(Debug, Clone)]
pub struct Hb {
    balance: Balance,
    settings: HbSettings,
    dt_s: f64,
    /// Current solution (X, Ω).
    y: DVector<f64>,
    /// Unit tangent in scaled unknowns.
    tangent: DVector<f64>,
    /// Unit secant of the last accepted step in scaled unknowns (zero before the first): the
    /// turn of the curve is measured secant to secant, which the tangent's jitter at stick–slip
    /// corners does not disturb.
    secant: DVector<f64>,
    /// Scale of each unknown (displacements, then Ω).
    scale: DVector<f64>,
    /// 1 on the unknowns that measure the curve (displacements and Ω), 0 on the contact
    /// forces (Λ): steps, turns and the corrector's plane are measured on the motion, so a
    /// stick law's force unknowns, which follow the motion, do not change where points fall.
    metric: DVector<f64>,
    step: f64,
    limits: StepLimits,
    omega_start: f64,
    omega_end: f64,
    started: bool,
    finished: bool,
    failed: bool,
    /// The residual a point is converged to [N]: 1e-10 of the force scale, or the rounding
    /// floor of the equations where that is higher.
    residual_tol: f64,
    /// The force scale that tolerance is measured against [N].
    force_ref: f64,
    /// The corrector's tolerance on the residual along the curve (`residual_tol`, or looser
    /// for coarse steps, whose points only bracket peaks).
    corrector_tol: f64,
    /// Whether bifurcations between points are located (not on coarse runs, which only
    /// bracket peaks).
    locate: bool,
    /// The multiplier modulus of the last point, and the stability of the curve there as the
    /// bifurcations follow it (see [`bifurcation::side`]).
    judged: (f64, Option<bool>),
    /// Points found and not yet reported (a located bifurcation, then the step's point).
    pending: VecDeque<HbPoint>,
    /// The corners passed ([`Hb::corner_way`]): the point and the direction taken from it.
    corners: Vec<(DVector<f64>, DVector<f64>)>,
}

/// The result of a Newton solve.
struct Solved {
    y: DVector<f64>,
    iterations: usize,
    force_n: Vec<Vec<f64>>,
    /// ∂R/∂(X, Ω) at the solution (for its tangent).
    jacobian: Jacobian,
}

impl Hb {
    /// A run over `p`'s frequency range (f_start = f_end solves one frequency). Validates `p`.
    pub fn new(p: &Params, settings: HbSettings) -> Result<Self, ParamError> {
        Self::build(p, settings, None)
    }

    /// A run of `p` with this run's settings, sharing its sample tables (cheaper than
    /// [`Hb::new`] by their making): the same wheel at another parameter value, as a
    /// continuation in a parameter solves it (the harmonics and samples keys of `p` are not
    /// read).
    pub fn retuned(&self, p: &Params) -> Result<Self, ParamError> {
        Self::build(p, self.settings, Some(&self.balance))
    }

    /// [`Hb::new`], the balance's tables those of `like` where given.
    fn build(p: &Params, settings: HbSettings, like: Option<&Balance>) -> Result<Self, ParamError> {
        p.validate()?;
        // (The balance solves the plain sign law as Coulomb with true stick, and its stability
        // is then that of true stick too.)
        let system = topology::build(p);
        let balance = match like {
            Some(b) => Balance::of_like(p, &system, b)?,
            None => Balance::of(p, &system, settings)?,
        };
        let system = balance.system();
        let (fs, fe) = p.frequency_range_hz();
        let (omega_start, omega_end) = (TAU * fs, TAU * fe);
        // Reference amplitude: the free linear response at the band's ends and middle.
        let m = balance.unknowns();
        let mut x_ref: f64 = 0.0;
        for w in [omega_start, 0.5 * (omega_start + omega_end), omega_end] {
            for g in balance.linear_guesses(w) {
                x_ref = x_ref.max(
                    g.iter()
                        .enumerate()
                        .filter(|(i, _)| !balance.is_force(*i))
                        .fold(0.0, |a, (_, v)| a.max(v.abs())),
                );
            }
        }
        let x_ref = if x_ref > 0.0 { x_ref } else { 1e-6 };
        // The narrowest half-power band D_ii/M_ii of the bodies.
        let bandwidth = (system.damping_rows(false).iter().enumerate())
            .filter_map(|(i, row)| {
                let d = row.iter().find(|&&(j, _)| j == i)?.1;
                (d > 0.0).then(|| d / system.bodies[i].mass_kg)
            })
            .fold(f64::INFINITY, f64::min);
        let omega_scale = if bandwidth.is_finite() {
            bandwidth.max(1e-6 * omega_start)
        } else {
            1e-3 * omega_start
        };
        let f_ref = system
            .forcing
            .iter()
            .map(|f| f.amplitude_n.abs())
            .fold(0.0, f64::max)
            .max(system.max_ft_n())
            .max(1e-12);
        let rounding = balance.rounding_floor(x_ref);
        let residual_tol = (1e-10 * f_ref).max(rounding);
        let mut scale = DVector::from_element(m + 1, x_ref);
        let mut metric = DVector::from_element(m + 1, 1.0);
        for i in 0..m {
            if balance.is_force(i) {
                scale[i] = f_ref;
                metric[i] = 0.0;
            }
        }
        scale[m] = omega_scale;
        Ok(Hb {
            balance,
            settings,
            dt_s: p.dt_s,
            y: DVector::zeros(m + 1),
            tangent: DVector::zeros(m + 1),
            secant: DVector::zeros(m + 1),
            scale,
            metric,
            step: 0.5,
            limits: FINE,
            omega_start,
            omega_end,
            started: false,
            finished: false,
            failed: false,
            residual_tol,
            force_ref: f_ref,
            corrector_tol: residual_tol,
            locate: true,
            judged: (f64::NAN, None),
            pending: VecDeque::new(),
            corners: Vec::new(),
        })
    }

    /// The same run with coarse steps (25° of turn, 30 % of amplitude per step instead of 10°
    /// and 10 %) and points converged to 1e-7 of the force scale instead of 1e-10: about a
    /// third of the points and fewer Newton iterations each, for finding peaks that are then
    /// refined by [`Hb::solve_point`] (which converges fully). The first and the last point
    /// are converged fully too.
    pub fn coarse(mut self) -> Self {
        self.limits = COARSE;
        self.corrector_tol = 1e3 * self.residual_tol;
        self.locate = false;
        self
    }

    /// Continues over the whole band: every point, and the error where the continuation
    /// stopped early (the points are those it had); `on_progress` is told the share of the
    /// band done after each point.
    pub fn trace(mut self, on_progress: &mut dyn FnMut(f64)) -> (Vec<HbPoint>, Option<SimError>) {
        let mut points = Vec::new();
        while !self.is_finished() {
            if let Err(e) = self.advance(1, &mut |q| points.push(q)) {
                return (points, Some(e));
            }
            on_progress(self.progress());
        }
        (points, None)
    }

    /// Whether each point's stability costs about what the point costs over this band
    /// ([`Balance::judges_cheaply`] at its highest frequency).
    pub fn judges_cheaply(&self) -> bool {
        self.balance
            .judges_cheaply(self.omega_start.max(self.omega_end))
    }

    /// The same balance without each point's stability (for solving points whose amplitudes
    /// alone are wanted, as [`peak::curve_peak`] does).
    pub fn without_stability(mut self) -> Self {
        self.settings.stability = false;
        self
    }

    /// The point `pt` of this balance (found with or without stability) with its stability:
    /// its coefficients evaluated once more (Newton from them, which they meet at once) and
    /// the point described as with stability on; `None` where Newton fails.
    pub fn judge(&self, pt: &HbPoint) -> Option<HbPoint> {
        if pt.coefficients.len() != self.balance.unknowns() {
            return None;
        }
        let s = self.solve_at(&pt.coefficients, TAU * pt.point.f_hz)?;
        let settings = HbSettings {
            stability: true,
            ..self.settings
        };
        Some(self.point_with(&s, &settings))
    }

    /// The periodic solution at `f_hz` by Newton from the coefficients `guess` (as in
    /// [`HbPoint::coefficients`]), described like a curve's point; `None` where Newton fails.
    pub fn solve_point(&self, guess: &[f64], f_hz: f64) -> Option<HbPoint> {
        if guess.len() != self.balance.unknowns() {
            return None;
        }
        let s = self.solve_at(guess, TAU * f_hz)?;
        Some(self.point(&s))
    }

    /// The frequency scale of the continuation [Hz]: the narrowest half-power bandwidth b/m
    /// of the bodies (the resonance's width without friction).
    pub fn bandwidth_hz(&self) -> f64 {
        self.scale[self.balance.unknowns()] / TAU
    }

    /// A point's coefficients `x` of `from` (the same wheel with other harmonics or samples)
    /// as coefficients of this balance (see [`Balance::lift`]).
    pub fn lift(&self, from: &Hb, x: &[f64]) -> Vec<f64> {
        self.balance.lift(&from.balance, x)
    }

    /// The state at τ = 0 of the solution with coefficients `x` at `f_hz`, every body in
    /// system order: displacements [m], velocities [m/s], and each contact's friction force [N]
    /// (the Jenkins springs' state), to start a time integration on it.
    pub fn state_at_zero(&self, x: &[f64], f_hz: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        self.balance.state_at_zero(x, TAU * f_hz)
    }

    /// The residual a point is converged to as a share of the force scale: 1e-10, more where
    /// the equations' rounding floor is higher (a matrix blade's stiffest modes; see
    /// [`Balance::rounding_floor`]).
    pub fn relative_tolerance(&self) -> f64 {
        self.residual_tol / self.force_ref
    }

    /// The discretised balance (for checks and the energy audit).
    pub fn balance(&self) -> &Balance {
        &self.balance
    }

    /// Direction of the run along Ω: +1 up, −1 down.
    fn direction(&self) -> f64 {
        if self.omega_end >= self.omega_start {
            1.0
        } else {
            -1.0
        }
    }

    /// Newton at fixed Ω from `x0`, with backtracking on the residual norm.
    fn solve_at(&self, x0: &[f64], omega: f64) -> Option<Solved> {
        let m = self.balance.unknowns();
        let mut x = DVector::from_column_slice(x0);
        let mut ev = self.balance.evaluate(x.as_slice(), omega);
        let mut norm = ev.residual.norm();
        for it in 0..MAX_NEWTON {
            if norm <= self.residual_tol {
                let mut y = DVector::zeros(m + 1);
                y.rows_mut(0, m).copy_from(&x);
                y[m] = omega;
                return Some(Solved {
                    y,
                    iterations: it,
                    force_n: ev.force_n,
                    jacobian: ev.jacobian,
                });
            }
            let dx = ev.jacobian.solve_x(&(-&ev.residual))?;
            let mut lambda = 1.0;
            loop {
                let trial = &x + &dx * lambda;
                let tev = self.balance.evaluate(trial.as_slice(), omega);
                let tnorm = tev.residual.norm();
                if tnorm < norm || lambda < 1e-4 {
                    x = trial;
                    ev = tev;
                    norm = tnorm;
                    break;
                }
                lambda *= 0.5;
            }
        }
        None
    }

    /// The first point: the better start of the free and stuck linear solutions, then Newton.
    fn first_point(&mut self) -> Option<Solved> {
        let w = self.omega_start;
        let mut starts: Vec<(f64, Vec<f64>)> = self
            .balance
            .linear_guesses(w)
            .into_iter()
            .map(|g| (self.balance.evaluate(&g, w).residual.norm(), g))
            .collect();
        starts.sort_by(|a, b| a.0.total_cmp(&b.0));
        starts.iter().find_map(|(_, g)| self.solve_at(g, w))
    }

    /// Unit tangent of the curve at `y` in scaled unknowns, oriented like `previous`.
    fn tangent_at(&self, jacobian: &Jacobian, previous: &DVector<f64>) -> Option<DVector<f64>> {
        let m = self.balance.unknowns();
        let border = previous.component_mul(&self.metric);
        let t = jacobian.solve_bordered(&self.scale, &border, &DVector::zeros(m), 1.0)?;
        let norm = t.component_mul(&self.metric).norm();
        (norm > 0.0 && norm.is_finite()).then(|| t / norm)
    }

    /// Corrector: Newton on R(Y) = 0 and tᵀ(Ỹ − Ỹ_pred) = 0, with backtracking (the stick
    /// laws make R piecewise linear, where full Newton steps can cycle between two sides).
    fn correct(&self, predicted: &DVector<f64>) -> Option<Solved> {
        self.correct_on(predicted, &self.tangent)
    }

    /// The corrector on the plane through `predicted` normal to the unit vector `normal` (in
    /// scaled unknowns).
    fn correct_on(&self, predicted: &DVector<f64>, normal: &DVector<f64>) -> Option<Solved> {
        let m = self.balance.unknowns();
        let plane_of = |y: &DVector<f64>| -> f64 {
            (0..=m)
                .map(|c| self.metric[c] * normal[c] * (y[c] - predicted[c]) / self.scale[c])
                .sum()
        };
        let merit = |r: &DVector<f64>, plane: f64| -> f64 {
            (r.norm_squared() / (self.residual_tol * self.residual_tol) + plane * plane / 1e-24)
                .sqrt()
        };
        let border = normal.component_mul(&self.metric);
        let mut y = predicted.clone();
        let mut ev = self.balance.evaluate(&y.as_slice()[..m], y[m]);
        let mut plane = plane_of(&y);
        for it in 0..MAX_CORRECTOR {
            if ev.residual.norm() <= self.corrector_tol && plane.abs() < 1e-12 {
                return Some(Solved {
                    y,
                    iterations: it,
                    force_n: ev.force_n,
                    jacobian: ev.jacobian,
                });
            }
            let dz = ev
                .jacobian
                .solve_bordered(&self.scale, &border, &(-&ev.residual), -plane)?;
            let before = merit(&ev.residual, plane);
            let mut lambda = 1.0;
            loop {
                let mut trial = y.clone();
                for c in 0..=m {
                    trial[c] += lambda * dz[c] * self.scale[c];
                }
                if !trial.iter().all(|v| v.is_finite()) {
                    return None;
                }
                let tev = self.balance.evaluate(&trial.as_slice()[..m], trial[m]);
                let tplane = plane_of(&trial);
                if merit(&tev.residual, tplane) < before || lambda < 1e-3 {
                    y = trial;
                    ev = tev;
                    plane = tplane;
                    break;
                }
                lambda *= 0.5;
            }
        }
        None
    }

    /// The way past a corner of the curve where the corrector fails at every step: a stick
    /// law's residual is piecewise smooth, and where the curve meets a sample's switch it may
    /// go on in a new direction, back at a sharp angle (on a mistuned 2-D contact ring a
    /// reversal at a fold), that no plane normal to the old tangent cuts near the point.
    ///
    /// Along the tangent the residual stays at the curve's until the switch; just past it
    /// the Jacobian is the other side's, whose tangent (either sign) is the new direction if
    /// the corrector finds a point along it that is not on the way back. Returns the
    /// direction, the step taken along it and the point found there, or `None`.
    fn corner_way(&self) -> Option<(DVector<f64>, f64, Solved)> {
        let m = self.balance.unknowns();
        let residual = |q: &DVector<f64>| {
            self.balance
                .evaluate(&q.as_slice()[..m], q[m])
                .residual
                .norm()
        };
        // The switch: the first step along the tangent where the residual leaves the curve's.
        let beyond = (0..12)
            .map(|i| MIN_STEP * 4f64.powi(i))
            .find(|&h| residual(&self.ahead(h, &self.tangent)) > self.corrector_tol)?;
        // The other side's tangents, just past the switch and a little further (where a
        // second switch follows closely).
        let ways: Vec<DVector<f64>> = [1.0, 4.0, 16.0]
            .iter()
            .filter_map(|&f| {
                let probe = self.ahead(f * beyond, &self.tangent);
                let other = self
                    .balance
                    .evaluate(&probe.as_slice()[..m], probe[m])
                    .jacobian;
                self.tangent_at(&other, &self.tangent)
            })
            .flat_map(|t| [t.clone(), -t])
            .collect();
        for h in [1e-6, 1e-5, 1e-4, 1e-3].map(|h: f64| h.max(4.0 * beyond)) {
            for d in ways.iter().cloned() {
                let Some(s) = self.correct_on(&self.ahead(h, &d), &d) else {
                    continue;
                };
                // Not the way back: the step's secant must not run straight against the old
                // tangent (the curve before the switch is straight to rounding; a reversal
                // may fold back at a small angle to it).
                let secant = self.secant_to(&s.y);
                let norm = secant.norm();
                if norm > 0.0 && secant.dot(&self.tangent) / norm > -(1.0 - 1e-9) {
                    return Some((d, h, s));
                }
            }
        }
        None
    }

    /// The point `h` along the unit direction `d` (scaled unknowns) from the current one.
    fn ahead(&self, h: f64, d: &DVector<f64>) -> DVector<f64> {
        let mut q = self.y.clone();
        for c in 0..q.len() {
            q[c] += h * d[c] * self.scale[c];
        }
        q
    }

    /// The step from the current point to `y`, in scaled unknowns measured on the motion (not
    /// normalised).
    fn secant_to(&self, y: &DVector<f64>) -> DVector<f64> {
        DVector::from_fn(y.len(), |c, _| {
            self.metric[c] * (y[c] - self.y[c]) / self.scale[c]
        })
    }

    /// Where a curve that turns back and runs out of the band by its start ends: before the
    /// start by [`BACK_OUT_SHARE`] of the band or [`BACK_OUT_FREQUENCY_SHARE`] of the start
    /// frequency, whichever is further, at most half-way to 0 [rad/s]. A curve may overhang
    /// the start a little (a fold just inside the band, the curve back out of it and in
    /// again); one that runs on out would reach 0 Hz and negative frequencies.
    fn back_edge(&self) -> f64 {
        let reach = (BACK_OUT_SHARE * (self.omega_end - self.omega_start).abs())
            .max(BACK_OUT_FREQUENCY_SHARE * self.omega_start)
            .min(0.5 * self.omega_start);
        self.omega_start - self.direction() * reach
    }

    /// Largest blade amplitude of a solution [m].
    fn amplitude(&self, y: &DVector<f64>) -> f64 {
        self.balance
            .amplitude(&y.as_slice()[..self.balance.unknowns()])
    }

    /// The reported point of a solution.
    fn point(&self, s: &Solved) -> HbPoint {
        self.point_with(s, &self.settings)
    }

    /// The reported point of a solution under `settings` (whether it gets its stability).
    fn point_with(&self, s: &Solved, settings: &HbSettings) -> HbPoint {
        let m = self.balance.unknowns();
        let x = &s.y.as_slice()[..m];
        let d = self
            .balance
            .describe(x, s.y[m], &s.force_n, settings, self.dt_s);
        HbPoint {
            point: d.point,
            stable: d.stable,
            multiplier: d.multiplier,
            multiplier_angle_rad: d.multiplier_angle_rad,
            bifurcation: None,
            wave_offset: d.wave_offset,
            neutral: d.neutral,
            top_harmonic_share: d.top_harmonic_share,
            iterations: s.iterations,
            energy_j: d.energy_j,
            coefficients: x.to_vec(),
        }
    }

    fn stopped(&mut self, why: &str) -> SimError {
        self.failed = true;
        SimError::Stopped {
            f_hz: self.y[self.balance.unknowns()] / TAU,
            why: why.into(),
        }
    }

    /// One continuation step: the next point, or `None` at the end of the band.
    fn next_point(&mut self) -> Result<Option<HbPoint>, SimError> {
        if let Some(pt) = self.pending.pop_front() {
            return Ok(Some(pt));
        }
        let m = self.balance.unknowns();
        if !self.started {
            self.started = true;
            let Some(s) = self.first_point() else {
                self.y[m] = self.omega_start;
                return Err(
                    self.stopped("Newton found no periodic solution at the first frequency")
                );
            };
            self.y = s.y.clone();
            if self.omega_end == self.omega_start {
                self.finished = true;
                return Ok(Some(self.point(&s)));
            }
            let mut seed = DVector::zeros(m + 1);
            seed[m] = self.direction();
            match self.tangent_at(&s.jacobian, &seed) {
                Some(t) => self.tangent = t,
                None => return Err(self.stopped("the Jacobian is singular at the first point")),
            }
            let pt = self.point(&s);
            self.judged = (
                pt.multiplier,
                pt.stable.and_then(|_| bifurcation::side(pt.multiplier)),
            );
            return Ok(Some(pt));
        }
        if self.finished {
            return Ok(None);
        }
        let old_amp = self.amplitude(&self.y);
        let mut corner_passed = false;
        // The point past a corner, found there (the step's corrector result).
        let mut past_corner: Option<Solved> = None;
        loop {
            if self.step < MIN_STEP && !corner_passed {
                corner_passed = true;
                if let Some((direction, step, s)) = self.corner_way() {
                    // A corner passed before the same way: the curve is a closed loop, whole.
                    let again = self.corners.iter().any(|(y, d)| {
                        d.dot(&direction) > 0.999
                            && (0..=m).all(|c| (y[c] - self.y[c]).abs() <= 1e-6 * self.scale[c])
                    });
                    if again {
                        self.finished = true;
                        return Ok(None);
                    }
                    self.corners.push((self.y.clone(), direction.clone()));
                    self.tangent = direction;
                    self.step = step;
                    past_corner = Some(s);
                }
            }
            if self.step < MIN_STEP {
                return Err(self.stopped(
                    "the continuation step fell below its minimum (a branch point or a \
                     non-smooth corner the corrector cannot pass)",
                ));
            }
            let Some(s) = past_corner
                .take()
                .or_else(|| self.correct(&self.ahead(self.step, &self.tangent)))
            else {
                self.step *= 0.5;
                continue;
            };
            let Some(t_new) = self.tangent_at(&s.jacobian, &self.tangent) else {
                self.step *= 0.5;
                continue;
            };
            // The turn of the curve over the step, measured by this step's secant against the
            // last one (against the tangent on the first step): the tangent itself jumps a
            // little wherever a sample of a stick law changes between stick and slip, the
            // secants do not.
            let secant = self.secant_to(&s.y);
            let secant = &secant / secant.norm().max(1e-300);
            let reference = if self.secant.norm() > 0.0 {
                &self.secant
            } else {
                &self.tangent
            };
            let turn = secant.dot(reference);
            let new_amp = self.amplitude(&s.y);
            let change = (new_amp - old_amp).abs() / old_amp.max(new_amp).max(1e-300);
            // (At steps below TURN_FREE_STEP the turn is not judged: the curve of a stick law
            // has corners where a sample changes between stick and slip.)
            let too_sharp = turn < self.limits.max_turn_cos && self.step > TURN_FREE_STEP;
            if (too_sharp || change > self.limits.max_amplitude_change) && self.step > 1e-4 {
                self.step *= 0.5;
                continue;
            }
            // Past the end of the band, or back out of it far before its start
            // ([`Hb::back_edge`]): finish exactly on that edge.
            let w_new = s.y[m];
            let back_edge = self.back_edge();
            let past_end = (w_new - self.omega_end) * self.direction() >= 0.0;
            let back_out = (w_new - back_edge) * self.direction() <= 0.0;
            if past_end || back_out {
                let edge = if past_end { self.omega_end } else { back_edge };
                let u = (edge - self.y[m]) / (w_new - self.y[m]);
                let guess: Vec<f64> = (0..m)
                    .map(|c| self.y[c] + u * (s.y[c] - self.y[c]))
                    .collect();
                self.finished = true;
                return match self.solve_at(&guess, edge) {
                    Some(end) => {
                        self.y = end.y.clone();
                        Ok(Some(self.point(&end)))
                    }
                    None => Err(self.stopped("Newton found no solution at the band's edge")),
                };
            }
            let pt = self.point(&s);
            let (located, state) = if self.locate {
                self.bifurcation_between(
                    (&self.y, &self.tangent, self.judged.0),
                    (&s.y, &t_new, &pt),
                    self.judged.1,
                )
            } else {
                (None, None)
            };
            self.judged = (pt.multiplier, state);
            self.tangent = t_new;
            self.secant = secant;
            self.y = s.y.clone();
            if s.iterations <= 4
                && (turn > self.limits.grow_turn_cos || self.step <= TURN_FREE_STEP)
                && change < 0.5 * self.limits.max_amplitude_change
            {
                self.step = (self.step * 1.6).min(20.0);
            } else if s.iterations > 6 {
                self.step *= 0.6;
            }
            return Ok(Some(match located {
                Some(b) => {
                    self.pending.push_back(pt);
                    b
                }
                None => pt,
            }));
        }
    }
}

impl Study for Hb {
    type Point = HbPoint;

    fn advance(&mut self, budget: u64, emit: &mut dyn FnMut(HbPoint)) -> Result<(), SimError> {
        for _ in 0..budget {
            match self.next_point()? {
                Some(p) => emit(p),
                None => break,
            }
            if self.finished {
                break;
            }
        }
        Ok(())
    }

    fn progress(&self) -> f64 {
        if self.finished || self.omega_end == self.omega_start {
            return if self.finished { 1.0 } else { 0.0 };
        }
        let m = self.balance.unknowns();
        ((self.y[m] - self.omega_start) / (self.omega_end - self.omega_start)).clamp(0.0, 1.0)
    }

    fn is_finished(&self) -> bool {
        self.finished || self.failed
    }

    fn frequency_hz(&self) -> Option<f64> {
        Some(self.y[self.balance.unknowns()] / TAU)
    }
}

impl Iterator for Hb {
    type Item = Result<HbPoint, SimError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.is_finished() {
            return None;
        }
        self.next_point().transpose()
    }
}
