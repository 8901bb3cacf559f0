//! Phase-delayed harmonic excitation (paper eq. 1–5): F1 = F0 cos θ, F2 = F0 cos(θ − φ),
//! φ = 2π·ls/lr, with the sweep phase θ(t) the integral of ω(t). The forcing of each body is
//! part of the [`super::system::System`].

use std::f64::consts::TAU;

/// cos and sin of 2π·turns, exact at multiples of a quarter turn (so ls/lr = 1 gives F2 = F1
/// bit for bit and ls/lr = 0.5 gives F2 = −F1).
pub fn cos_sin_turns(turns: f64) -> (f64, f64) {
    let r = turns.rem_euclid(1.0);
    match r {
        0.0 => (1.0, 0.0),
        0.25 => (0.0, 1.0),
        0.5 => (-1.0, 0.0),
        0.75 => (0.0, -1.0),
        _ => {
            let (s, c) = (TAU * r).sin_cos();
            (c, s)
        }
    }
}

/// Time delay Δt = φ/ω [s] of a phase delay of `delay_turns` turns (φ = 2π·ls/lr) at angular
/// frequency ω (eq. 4: Δt = (2π/ω)·ls/lr).
pub fn time_delay_s(delay_turns: f64, omega_rad_s: f64) -> f64 {
    TAU * delay_turns / omega_rad_s
}

/// Excitation phase with constant angular acceleration:
/// θ(t) = θ0 + ω0 (t − t0) + α (t − t0)²/2, ω(t) = ω0 + α (t − t0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chirp {
    /// Phase at `t0` [rad].
    pub theta0_rad: f64,
    /// Angular frequency at `t0` [rad/s].
    pub omega0_rad_s: f64,
    /// Sweep rate dω/dt [rad/s²] (negative for a sweep down, 0 for a held frequency).
    pub alpha_rad_s2: f64,
    /// Reference time [s].
    pub t0_s: f64,
}

impl Chirp {
    /// Phase θ(t) [rad].
    #[inline(always)]
    pub fn theta(&self, t: f64) -> f64 {
        let s = t - self.t0_s;
        self.theta0_rad + s * (self.omega0_rad_s + 0.5 * self.alpha_rad_s2 * s)
    }

    /// Angular frequency ω(t) [rad/s].
    #[inline(always)]
    pub fn omega(&self, t: f64) -> f64 {
        self.omega0_rad_s + self.alpha_rad_s2 * (t - self.t0_s)
    }
}

/// (cos θ, sin θ) on the uniform grid of half steps t = t_base + j·h/2, by complex rotation
/// instead of trigonometry: z_{j+1} = z_j·w_j, w_{j+1} = w_j·r with r = e^{iα(h/2)²}. Re-anchored
/// from the exact phase every [`Phasor::ANCHOR`] half steps, so the rounding drift stays ~1e-13.
#[derive(Debug, Clone, Copy)]
pub struct Phasor {
    chirp: Chirp,
    t_base: f64,
    half_h: f64,
    j: u64,
    z: (f64, f64),
    w: (f64, f64),
    r: (f64, f64),
}

#[inline(always)]
fn cmul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

fn expi(x: f64) -> (f64, f64) {
    let (s, c) = x.sin_cos();
    (c, s)
}

impl Phasor {
    /// Half steps between exact re-anchors.
    pub const ANCHOR: u64 = 512;

    /// A phasor starting at `t_base` for steps of `h` [s].
    pub fn new(chirp: Chirp, t_base: f64, h: f64) -> Self {
        let mut p = Phasor {
            chirp,
            t_base,
            half_h: 0.5 * h,
            j: 0,
            z: (1.0, 0.0),
            w: (1.0, 0.0),
            r: expi(chirp.alpha_rad_s2 * (0.5 * h) * (0.5 * h)),
        };
        p.anchor();
        p
    }

    fn anchor(&mut self) {
        let t = self.t_base + self.j as f64 * self.half_h;
        let th = self.chirp.theta(t);
        self.z = expi(th);
        // θ(t + h/2) − θ(t) in closed form: a difference of two large phases would lose digits.
        let dh = self.half_h;
        self.w = expi(dh * (self.chirp.omega(t) + 0.5 * self.chirp.alpha_rad_s2 * dh));
    }

    /// (cos θ, sin θ) at the current half step.
    #[inline(always)]
    pub fn current(&self) -> (f64, f64) {
        self.z
    }

    /// Moves to the next half step and returns its (cos θ, sin θ).
    #[inline(always)]
    pub fn advance(&mut self) -> (f64, f64) {
        self.j += 1;
        if self.j.is_multiple_of(Self::ANCHOR) {
            self.anchor();
        } else {
            self.z = cmul(self.z, self.w);
            self.w = cmul(self.w, self.r);
        }
        self.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quarter_turns_are_exact() {
        assert_eq!(cos_sin_turns(1.0), (1.0, 0.0));
        assert_eq!(cos_sin_turns(0.5), (-1.0, 0.0));
        assert_eq!(cos_sin_turns(2.25), (0.0, 1.0));
        let (c, s) = cos_sin_turns(0.7);
        assert!((c - (TAU * 0.7).cos()).abs() < 1e-15 && (s - (TAU * 0.7).sin()).abs() < 1e-15);
    }

    #[test]
    fn delay_in_time_is_phase_over_omega() {
        // eq. 3-4: ω = 2π n ls/60 and Δt = 60/(lr n) describe the same delay as φ = 2π ls/lr.
        let (ls, lr, n) = (56.0, 80.0, 3000.0);
        let omega = TAU * n * ls / 60.0;
        assert!((time_delay_s(ls / lr, omega) - 60.0 / (lr * n)).abs() < 1e-15);
    }

    #[test]
    fn phasor_follows_the_exact_sweep_phase() {
        let chirp = Chirp {
            theta0_rad: 0.3,
            omega0_rad_s: 700.0,
            alpha_rad_s2: 0.25,
            t0_s: 0.0,
        };
        let h = 1e-4;
        let mut p = Phasor::new(chirp, 0.0, h);
        let mut worst: f64 = 0.0;
        for j in 1..200_000u64 {
            let (c, s) = p.advance();
            let th = chirp.theta(j as f64 * 0.5 * h);
            worst = worst.max((c - th.cos()).abs()).max((s - th.sin()).abs());
        }
        assert!(worst < 1e-11, "phasor drift {worst}");
    }
}
