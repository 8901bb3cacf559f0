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
/// of one period, odd under the half-period shift as odd harmonics are): a spring `kt` in
/// series with a slider of force `ft`. Where kt·(max u − min u) exceeds 2·Ft the slider slips
/// forward into the largest u, so the half period from there is marched with g = Ft, exactly,
/// and the other half is its mirror; otherwise it never slips and g = kt·u.
pub fn hysteresis(u: &[f64], ft: f64, kt: f64) -> Hysteresis {
    let ns = u.len();
    // The largest u (the first of equal ones) and the smallest, in one pass.
    let (mut jmax, mut umax, mut umin) = (0, f64::NEG_INFINITY, f64::INFINITY);
    for (j, &v) in u.iter().enumerate() {
        if v > umax {
            (jmax, umax) = (j, v);
        }
        umin = umin.min(v);
    }
    if ns == 0 || kt * (umax - umin) <= 2.0 * ft {
        return Hysteresis {
            g: u.iter().map(|v| kt * v).collect(),
            anchor: vec![Some(Anchor::Free); ns],
        };
    }
    let mut g = vec![0.0; ns];
    let mut anchor = vec![None; ns];
    g[jmax] = ft;
    let (mut prev, mut last) = (ft, jmax);
    // Half a period from the largest u (an odd-harmonic u is odd under the half-period shift,
    // and so is the force: the other half is its mirror, marched from −Ft at the smallest u).
    let hs = ns / 2;
    for i in 1..hs {
        let j = if jmax + i < ns {
            jmax + i
        } else {
            jmax + i - ns
        };
        let jp = if j == 0 { ns - 1 } else { j - 1 };
        let trial = prev + kt * (u[j] - u[jp]);
        if trial.abs() >= ft {
            prev = ft.copysign(trial);
            last = j;
        } else {
            prev = trial;
            anchor[j] = Some(Anchor::Sample(last));
        }
        g[j] = prev;
    }
    for i in 0..hs {
        let j = if jmax + i < ns {
            jmax + i
        } else {
            jmax + i - ns
        };
        let m = if j < hs { j + hs } else { j - hs };
        g[m] = -g[j];
        anchor[m] = anchor[j].map(|a| match a {
            Anchor::Sample(s) => Anchor::Sample(if s < hs { s + hs } else { s - hs }),
            Anchor::Free => Anchor::Free,
        });
    }
    Hysteresis { g, anchor }
}

/// The periodic force of a Jenkins contact whose relative displacement has the harmonics `u`
/// (cos, sin per odd harmonic): the force on every sample [N], its harmonics, and their
/// derivatives by `u` (dg_j = kt·(du_j − du_anchor) where stuck, 0 where slipping).
///
/// The derivative is assembled run by run over half a period (the force is odd under the
/// half-period shift, so the other half adds the same): kt·Σ_stuck f_k f_l from the stuck
/// samples' spectrum, less kt·(Σ_run f_k)·f_l(anchor) for each run of samples stuck since the
/// same anchor.
pub fn force(aft: &Aft, u: &[f64], ft: f64, kt: f64) -> (Vec<f64>, Vec<f64>, DMatrix<f64>) {
    let nk = aft.count();
    let ns = aft.samples();
    let hs = ns / 2;
    let march = hysteresis(&aft.synthesise(u), ft, kt);
    let scale = 2.0 / ns as f64;
    let mut dg = DMatrix::zeros(2 * nk, 2 * nk);
    let stuck: Vec<f64> = march
        .anchor
        .iter()
        .map(|a| f64::from(u8::from(a.is_some())))
        .collect();
    let (cw, sw) = aft.runs_spectrum(&stuck);
    for k in 0..nk {
        for l in 0..nk {
            let [cc, cs, sc, ss] = aft.products(&cw, &sw, k, l);
            let f = scale * kt;
            dg[(2 * k, 2 * l)] = f * cc;
            dg[(2 * k, 2 * l + 1)] = f * cs;
            dg[(2 * k + 1, 2 * l)] = f * sc;
            dg[(2 * k + 1, 2 * l + 1)] = f * ss;
        }
    }
    // The anchors' share, doubled for the half period left out.
    aft.add_anchor_runs(&mut dg, hs, |j| match march.anchor[j] {
        Some(Anchor::Sample(a)) => Some((a, -2.0 * kt)),
        _ => None,
    });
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

    /// The derivative by runs equals the sample-by-sample sum of kt·f_k(j)·(f_l(j) − f_l(a_j))
    /// and the finite differences of the force's harmonics.
    #[test]
    fn the_jenkins_derivative_by_runs_is_the_sample_sum_and_the_difference_quotient() {
        let aft = Aft::new(7, 256).unwrap();
        let u = [
            1e-4, 0.3e-4, -0.2e-4, 0.15e-4, 0.05e-4, -0.03e-4, 0.01e-4, 0.02e-4,
        ];
        let (ft, kt) = (0.3, 1e4);
        let (_, gh, dg) = force(&aft, &u, ft, kt);
        let march = hysteresis(&aft.synthesise(&u), ft, kt);
        let nk = aft.count();
        let ns = aft.samples();
        let basis = |l: usize, j: usize| [aft.cos(l)[j], aft.sin(l)[j]];
        for r in 0..2 * nk {
            for c in 0..2 * nk {
                let mut sum = 0.0;
                for j in 0..ns {
                    let Some(anchor) = march.anchor[j] else {
                        continue;
                    };
                    let at_anchor = match anchor {
                        Anchor::Sample(a) => basis(c / 2, a)[c % 2],
                        Anchor::Free => 0.0,
                    };
                    sum += basis(r / 2, j)[r % 2] * kt * (basis(c / 2, j)[c % 2] - at_anchor);
                }
                let naive = 2.0 / ns as f64 * sum;
                assert!(
                    (dg[(r, c)] - naive).abs() < 1e-9 * kt,
                    "({r}, {c}): {} vs {naive}",
                    dg[(r, c)]
                );
                let h = 1e-10;
                let mut up = u;
                up[c] += h;
                let fd = (force(&aft, &up, ft, kt).1[r] - gh[r]) / h;
                assert!(
                    (dg[(r, c)] - fd).abs() < 1e-4 * kt,
                    "({r}, {c}): {} vs fd {fd}",
                    dg[(r, c)]
                );
            }
        }
    }
}
