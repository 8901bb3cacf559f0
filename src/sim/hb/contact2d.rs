//! The 2-D friction contact ([`crate::model::friction::Law::Contact2d`]) under a periodic
//! relative displacement, for harmonic balance: its tangential force marched over the period
//! with the normal load following the motion, the force along the blades' motion, its
//! harmonics and their derivatives by the displacement's harmonics.
//!
//! On the samples u_j of one period: u_t = u cos α slides, N_j = max(0, n0 + kn·u_j sin α)
//! presses, and the tangential force is the return map of a spring kt and a slider of limit
//! μN_j, T_j = clamp(T_{j−1} + kt·(u_t,j − u_t,j−1), ±μN_j), with T_j = 0 where N_j = 0 (open).
//! A clamped or open sample forgets the past, so the march starts at one found on a first
//! pass and is periodic after it (checked; passed again if not). A contact that never slips
//! nor opens keeps its slider at rest, T = kt·u_t (the displacements are measured from the
//! preloaded rest state). The force on the blades' direction is g = T cos α + (N − n0) sin α.

use nalgebra::DMatrix;

use super::aft::Aft;
use crate::model::friction::{ContactPeriod, Normal};

/// The state of a 2-D contact on one sample of the periodic march.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sample {
    /// Stuck since the sample given (slipping or open there), or `None`: never slipping.
    Stick(Option<usize>),
    /// Slipping at T = d·μN, d = ±1.
    Slip(f64),
    /// Open: N = 0, T = 0.
    Open,
}

/// The periodic march of one contact: its states and forces on every sample.
#[derive(Debug, Clone)]
pub struct March {
    /// The state on each sample.
    pub state: Vec<Sample>,
    /// Tangential force T [N].
    pub tangential_n: Vec<f64>,
    /// Normal load N [N].
    pub normal_n: Vec<f64>,
    /// The force along the blades' motion g = T cos α + (N − n0) sin α [N].
    pub g: Vec<f64>,
}

/// Passes of the march allowed to become periodic after its first clamped or open sample.
const PASSES: usize = 6;

/// The periodic march of a contact of rest slip force `ft` (n0 = ft/μ), tangential stiffness
/// `kt` and normal side `n` under the relative displacement samples `u` [m].
pub fn march(u: &[f64], ft: f64, kt: f64, n: &Normal) -> March {
    let ns = u.len();
    let normal_n: Vec<f64> = u.iter().map(|&v| n.load(ft, v)).collect();
    let limit: Vec<f64> = u.iter().map(|&v| n.limit(ft, v)).collect();
    let ut: Vec<f64> = u.iter().map(|&v| v * n.cos_alpha).collect();
    let mut state = vec![Sample::Stick(None); ns];
    let mut t = vec![0.0; ns];
    // One step of the return map into sample j from the force `prev` at the sample before.
    let step = |j: usize, prev: f64, jp: usize| -> (f64, Option<Sample>) {
        if normal_n[j] <= 0.0 {
            return (0.0, Some(Sample::Open));
        }
        let trial = prev + kt * (ut[j] - ut[jp]);
        if trial.abs() >= limit[j] {
            let d = if trial >= 0.0 { 1.0 } else { -1.0 };
            (d * limit[j], Some(Sample::Slip(d)))
        } else {
            (trial, None)
        }
    };
    // First pass from sample 0 with the slider at rest (its force the spring's, unless that
    // is beyond the limit already), looking for a sample that forgets.
    let mut prev = kt * ut[0];
    let (mut anchor, mut start) = (None, None);
    for j in 0..ns {
        let (tj, s) = step(j, prev, j.saturating_sub(1));
        prev = tj;
        t[j] = tj;
        state[j] = s.unwrap_or(Sample::Stick(anchor));
        if s.is_some() {
            (anchor, start) = (Some(j), Some(j));
        }
    }
    let g_of = |t: &[f64]| -> Vec<f64> {
        (0..ns)
            .map(|j| n.along_motion(ft, t[j], normal_n[j]))
            .collect()
    };
    let Some(mut j0) = start else {
        // Never slipping nor open: the spring alone.
        return March {
            state,
            g: g_of(&t),
            tangential_n: t,
            normal_n,
        };
    };
    // From the last forgetting sample, pass by pass until the force repeats there.
    for _ in 0..PASSES {
        let mut prev = t[j0];
        let mut anchor = j0;
        let mut last = j0;
        let mut repeats = false;
        for i in 1..=ns {
            let j = (j0 + i) % ns;
            let jp = (j0 + i - 1) % ns;
            let (tj, s) = step(j, prev, jp);
            if i == ns {
                // Back at the start: periodic when the start's state and force recur.
                repeats = s.is_some() && (tj - t[j0]).abs() <= 1e-12 * (1.0 + tj.abs());
                t[j] = tj;
                state[j] = s.unwrap_or(Sample::Stick(Some(anchor)));
                break;
            }
            prev = tj;
            t[j] = tj;
            match s {
                Some(s) => {
                    state[j] = s;
                    anchor = j;
                    last = j;
                }
                None => state[j] = Sample::Stick(Some(anchor)),
            }
        }
        if repeats {
            break;
        }
        j0 = last;
    }
    March {
        state,
        g: g_of(&t),
        tangential_n: t,
        normal_n,
    }
}

/// The periodic force of a 2-D contact whose relative displacement has the harmonics `u`
/// (layout of [`Aft::synthesise`]): the march, the force's harmonics, and their derivatives by
/// `u`. Per sample dg_j = c_j·du_j + e_j·du_a (a the sample the contact is stuck since):
/// slipping c = d·μkn·sin α·cos α + kn·sin²α; stuck c = kt·cos²α + kn·sin²α and
/// e = cos α·(β_a − kt cos α), β_a = d_a·μkn·sin α where it slipped at a, 0 where it was open;
/// open c = e = 0. The c part comes from the weights' spectrum, the e part run by run.
pub fn force(
    aft: &Aft,
    u: &[f64],
    ft: f64,
    kt: f64,
    n: &Normal,
) -> (March, Vec<f64>, DMatrix<f64>) {
    let nk = aft.count();
    let ns = aft.samples();
    let m = march(&aft.synthesise(u), ft, kt, n);
    let (ca, sa) = (n.cos_alpha, n.sin_alpha);
    let slope = n.limit_slope();
    let normal = n.kn_n_m * sa * sa;
    let stuck = kt * ca * ca + normal;
    let own: Vec<f64> = m
        .state
        .iter()
        .map(|s| match s {
            Sample::Open => 0.0,
            Sample::Slip(d) => d * slope * ca + normal,
            Sample::Stick(_) => stuck,
        })
        .collect();
    let (cw, sw) = aft.runs_spectrum(&own);
    let mut dg = DMatrix::zeros(2 * nk, 2 * nk);
    for k in 0..nk {
        let f = aft.projection(k);
        for l in 0..nk {
            let [cc, cs, sc, ss] = aft.products(&cw, &sw, k, l);
            dg[(2 * k, 2 * l)] = f * cc;
            dg[(2 * k, 2 * l + 1)] = f * cs;
            dg[(2 * k + 1, 2 * l)] = f * sc;
            dg[(2 * k + 1, 2 * l + 1)] = f * ss;
        }
    }
    // The anchors' share, run by run of samples stuck since the same sample.
    aft.add_anchor_runs(&mut dg, ns, |j| match m.state[j] {
        Sample::Stick(Some(a)) => {
            let beta = match m.state[a] {
                Sample::Slip(d) => d * slope,
                _ => 0.0,
            };
            Some((a, ca * (beta - kt * ca)))
        }
        _ => None,
    });
    let gh = aft.harmonics_of(&m.g);
    (m, gh, dg)
}

impl March {
    /// The period's normal-load range and the shares of its states (by samples).
    pub fn period(&self) -> ContactPeriod {
        let ns = self.state.len().max(1) as f64;
        let count = |f: fn(&Sample) -> bool| self.state.iter().filter(|s| f(s)).count() as f64 / ns;
        ContactPeriod {
            normal_min_n: self.normal_n.iter().copied().fold(f64::INFINITY, f64::min),
            normal_max_n: self
                .normal_n
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max),
            stick: count(|s| matches!(s, Sample::Stick(_))),
            slip: count(|s| matches!(s, Sample::Slip(_))),
            open: count(|s| matches!(s, Sample::Open)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn normal(alpha_deg: f64) -> Normal {
        Normal::new(2e4, 0.3, alpha_deg)
    }

    /// Marching one more period from the end reproduces the march (it is periodic), and the
    /// tangential force never leaves ±μN.
    #[test]
    fn the_march_is_periodic_and_within_the_slip_limit() {
        let ns = 512;
        for (amp, alpha) in [(2e-4, 30.0), (5e-5, 30.0), (1e-4, -40.0), (3e-4, 60.0)] {
            let u: Vec<f64> = (0..ns)
                .map(|j| {
                    let t = TAU * j as f64 / ns as f64;
                    amp * (t.cos() + 0.3 * (2.0 * t + 0.4).sin()) + 0.2 * amp
                })
                .collect();
            let (ft, kt, n) = (0.3, 1e4, normal(alpha));
            let m = march(&u, ft, kt, &n);
            let mut t = *m.tangential_n.last().unwrap();
            for j in 0..ns {
                let jp = if j == 0 { ns - 1 } else { j - 1 };
                let limit = n.limit(ft, u[j]);
                t = if n.load(ft, u[j]) <= 0.0 {
                    0.0
                } else {
                    (t + kt * n.cos_alpha * (u[j] - u[jp])).clamp(-limit, limit)
                };
                assert!(
                    (t - m.tangential_n[j]).abs() < 1e-12,
                    "{amp} {alpha} sample {j}"
                );
                assert!(m.tangential_n[j].abs() <= limit * (1.0 + 1e-15));
            }
        }
    }

    /// The derivative by runs equals the difference quotient of the force's harmonics.
    #[test]
    fn the_derivative_is_the_difference_quotient() {
        let aft = Aft::with_every_harmonic(5, 256).unwrap();
        let nk = aft.count();
        // Harmonics 1..5 then the mean.
        let mut u = vec![0.0; 2 * nk];
        u[0] = 1.5e-4;
        u[1] = 0.4e-4;
        u[2] = 0.3e-4;
        u[5] = -0.2e-4;
        u[2 * (nk - 1)] = 0.1e-4;
        let (ft, kt, n) = (0.3, 1e4, normal(30.0));
        let (m, _, dg) = force(&aft, &u, ft, kt, &n);
        let p = m.period();
        assert!(p.open > 0.0 && p.slip > 0.0 && p.stick > 0.0, "{p:?}");
        let h = 1e-10;
        for c in 0..2 * nk {
            if c == 2 * nk - 1 {
                continue; // b₀: no signal.
            }
            let (mut up, mut um) = (u.clone(), u.clone());
            up[c] += h;
            um[c] -= h;
            let (_, gp, _) = force(&aft, &up, ft, kt, &n);
            let (_, gm, _) = force(&aft, &um, ft, kt, &n);
            for r in 0..2 * nk {
                let fd = (gp[r] - gm[r]) / (2.0 * h);
                assert!(
                    (dg[(r, c)] - fd).abs() < 1e-5 * kt,
                    "row {r} col {c}: {} vs {fd}",
                    dg[(r, c)]
                );
            }
        }
    }
}
