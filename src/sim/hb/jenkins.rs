//! The Jenkins element (a tangential spring kt in series with a Coulomb slider Ft) under a
//! periodic relative displacement, for harmonic balance: its periodic force marched over one
//! period, the force's harmonics and their derivatives by the displacement's harmonics.

use nalgebra::DMatrix;

use super::aft::Aft;

/// Where a stuck sample's Jenkins force was last reset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Anchor {
    /// At the slip sample given: g = ±Ft there, kt·(u − u_anchor) added since.
    Sample(usize),
    /// Never: the slider does not slip at all and g = kt·u (zero mean, as odd harmonics are).
    Free,
}

/// The periodic Jenkins force on the samples of one period of the relative displacement u.
pub struct Hysteresis {
    /// The force on every sample [N].
    pub g: Vec<f64>,
    /// Per sample: the anchor of a stuck sample, `None` where the slider slips.
    pub anchor: Vec<Option<Anchor>>,
}

/// The Jenkins element's periodic force under the periodic relative displacement `u` (samples
/// of one period): a spring `kt` in series with a slider of force `ft`. Where kt·(max u −
/// min u) exceeds 2·Ft the slider slips forward into the largest u, so the period is marched
/// from there with g = Ft, exactly; otherwise it never slips and g = kt·u.
pub fn hysteresis(u: &[f64], ft: f64, kt: f64) -> Hysteresis {
    let ns = u.len();
    let (jmax, umax) = u
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0));
    let umin = u.iter().copied().fold(f64::INFINITY, f64::min);
    if kt * (umax - umin) <= 2.0 * ft {
        return Hysteresis {
            g: u.iter().map(|v| kt * v).collect(),
            anchor: vec![Some(Anchor::Free); ns],
        };
    }
    let mut g = vec![0.0; ns];
    let mut anchor = vec![None; ns];
    g[jmax] = ft;
    let (mut prev, mut last) = (ft, jmax);
    for i in 1..ns {
        let j = (jmax + i) % ns;
        let jp = (jmax + i - 1) % ns;
        let trial = prev + kt * (u[j] - u[jp]);
        if trial.abs() >= ft {
            prev = ft * trial.signum();
            last = j;
        } else {
            prev = trial;
            anchor[j] = Some(Anchor::Sample(last));
        }
        g[j] = prev;
    }
    Hysteresis { g, anchor }
}

/// The periodic force of a Jenkins contact whose relative displacement has the harmonics `u`
/// (cos, sin per odd harmonic): the force on every sample [N], its harmonics, and their
/// derivatives by `u` (dg_j = kt·(du_j − du_anchor) where stuck, 0 where slipping).
pub fn force(aft: &Aft, u: &[f64], ft: f64, kt: f64) -> (Vec<f64>, Vec<f64>, DMatrix<f64>) {
    let nk = aft.count();
    let ns = aft.samples();
    let march = hysteresis(&aft.synthesise(u), ft, kt);
    let scale = 2.0 / ns as f64;
    let mut dg = DMatrix::zeros(2 * nk, 2 * nk);
    let basis = |l: usize, j: usize| (aft.cos(l)[j], aft.sin(l)[j]);
    for j in 0..ns {
        let Some(anchor) = march.anchor[j] else {
            continue;
        };
        for l in 0..nk {
            let (cl, sl) = basis(l, j);
            let (ca, sa) = match anchor {
                Anchor::Sample(a) => basis(l, a),
                Anchor::Free => (0.0, 0.0),
            };
            let (dc, ds) = (kt * (cl - ca), kt * (sl - sa));
            for k in 0..nk {
                let (ck, sk) = basis(k, j);
                dg[(2 * k, 2 * l)] += scale * ck * dc;
                dg[(2 * k, 2 * l + 1)] += scale * ck * ds;
                dg[(2 * k + 1, 2 * l)] += scale * sk * dc;
                dg[(2 * k + 1, 2 * l + 1)] += scale * sk * ds;
            }
        }
    }
    let gh = aft.harmonics_of(&march.g);
    (march.g, gh, dg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn the_jenkins_march_is_periodic_and_bounded() {
        let ns = 256;
        let u: Vec<f64> = (0..ns)
            .map(|j| {
                let t = TAU * j as f64 / ns as f64;
                1e-4 * (t.cos() + 0.3 * (3.0 * t + 0.4).sin())
            })
            .collect();
        let (ft, kt) = (0.3, 1e4);
        let h = hysteresis(&u, ft, kt);
        assert!(h.g.iter().all(|g| g.abs() <= ft + 1e-15));
        // Marching one more period from the end reproduces the start.
        let mut g = *h.g.last().unwrap();
        for j in 0..ns {
            let prev = if j == 0 { ns - 1 } else { j - 1 };
            g = (g + kt * (u[j] - u[prev])).clamp(-ft, ft);
            assert!((g - h.g[j]).abs() < 1e-12, "sample {j}: {g} vs {}", h.g[j]);
        }
        // Odd under the half-period shift.
        for j in 0..ns / 2 {
            assert!((h.g[j] + h.g[j + ns / 2]).abs() < 1e-12);
        }
    }
}
