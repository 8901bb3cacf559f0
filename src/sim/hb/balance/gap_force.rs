//! The force of one contact over the period's samples, as the balance needs it: its
//! harmonics, its derivative by the gap's harmonics and by Ω, and its samples — for a smooth
//! law g = Ft·s(u̇), for Jenkins (the march of [`super::jenkins`]), and for the stick laws the
//! mixed dynamic Lagrangian, whose force harmonics are unknowns of their own.

use nalgebra::{DMatrix, DVector};

use super::super::block::{apply, mul, transpose};
use super::{Balance, FORCE_PIVOT, Gap};
use crate::sim::hb::leaves::LeafBand;
use crate::sim::hb::{jenkins, projection};

impl Balance {
    /// dG/dU (2nk × 2nk) of a force g(u̇) on the samples whose slope along u̇ is the weight
    /// with spectrum (cw, sw), at Ω.
    fn velocity_derivative(&self, cw: &[f64], sw: &[f64], omega: f64) -> DMatrix<f64> {
        let nk = self.nk();
        let scale = 2.0 / self.aft.samples() as f64;
        let mut dg = DMatrix::zeros(2 * nk, 2 * nk);
        for k in 0..nk {
            for l in 0..nk {
                let hl = self.aft.harmonics()[l];
                let [cc, cs, sc, ss] = self.aft.products(cw, sw, k, l);
                let f = scale * omega * hl;
                dg[(2 * k, 2 * l)] = -f * cs;
                dg[(2 * k, 2 * l + 1)] = f * cc;
                dg[(2 * k + 1, 2 * l)] = -f * ss;
                dg[(2 * k + 1, 2 * l + 1)] = f * sc;
            }
        }
        dg
    }

    /// A smooth law's force g = Ft·s(u̇) on the gap's displacement harmonics `u` at Ω.
    pub(super) fn smooth(&self, u: &[f64], omega: f64, ft: f64) -> GapForce {
        let ns = self.aft.samples();
        let v = self.aft.velocity(u, omega);
        let mut g = vec![0.0; ns];
        let mut slope = vec![0.0; ns];
        for j in 0..ns {
            g[j] = ft * self.friction.s(v[j]);
            slope[j] = ft * self.friction.ds_dv(v[j]);
        }
        let (cw, sw) = self.aft.spectrum(&slope);
        let sv: Vec<f64> = slope.iter().zip(&v).map(|(a, b)| a * b / omega).collect();
        GapForce {
            gh: self.aft.harmonics_of(&g),
            dg: self.velocity_derivative(&cw, &sw, omega),
            dg_domega: self.aft.harmonics_of(&sv),
            g,
        }
    }

    /// A Jenkins contact's force (spring `kt` in series with a slider `ft`) on the gap's
    /// displacement harmonics `u`.
    pub(super) fn jenkins(&self, u: &[f64], ft: f64, kt: f64) -> GapForce {
        let (g, gh, dg) = jenkins::force(&self.aft, u, ft, kt);
        GapForce {
            gh,
            dg,
            dg_domega: vec![0.0; 2 * self.nk()],
            g,
        }
    }

    /// The mixed dynamic Lagrangian of a stick-law contact: the force rows Λ − AFT[P(λ + ε·u̇)]
    /// and the force Λ on the gap's ends.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn lagrangian(
        &self,
        x: &[f64],
        omega: f64,
        g: &Gap,
        slot: usize,
        u: &[f64],
        r: &mut DVector<f64>,
        jac: &mut LeafBand,
        d_omega: &mut DVector<f64>,
    ) -> Vec<f64> {
        let nk = self.nk();
        let ns = self.aft.samples();
        let row = |k: usize, cs: usize| slot + 2 * k + cs;
        let lambda: Vec<f64> = (0..2 * nk).map(|i| x[row(i / 2, i % 2)]).collect();
        let eps = self.epsilon;
        let projected =
            projection::project(&self.aft, &self.friction, g.ft, eps, &lambda, u, omega);
        let gh = &projected.harmonics;
        // dG by Λ: the stuck stretches pass λ through.
        let (cm, sm) = &projected.stuck;
        let scale = 2.0 / ns as f64;
        // dG by U̇: ε where stuck, the slip force's slope where slipping.
        let (sc, ss) = &projected.slope;
        let (cw, sw): (Vec<f64>, Vec<f64>) = (
            cm.iter().zip(sc).map(|(a, b)| eps * a + b).collect(),
            sm.iter().zip(ss).map(|(a, b)| eps * a + b).collect(),
        );
        // dG by Ω through U̇ = Ω·dU/dτ: the same weight on U̇/Ω.
        let du_per_omega: Vec<f64> = (0..2 * nk)
            .map(|i| {
                let h = self.aft.harmonics()[i / 2];
                if i % 2 == 0 {
                    h * u[i + 1]
                } else {
                    -h * u[i - 1]
                }
            })
            .collect();
        let dgw = self.aft.weighted(&cw, &sw, &du_per_omega);
        let dgu = self.velocity_derivative(&cw, &sw, omega);
        // Force rows: Q = Λ − G. A contact stuck all period leaves dQ/dΛ = I − B = 0, and the
        // forces that move nothing (a ring's hoop force, a contact whose ends move alike) are
        // then undetermined: the Jacobian alone gets FORCE_PIVOT on the diagonal, so that
        // Newton leaves them where they are; the residual, and so the solution, is exact.
        for k in 0..nk {
            for cs in 0..2 {
                let i = row(k, cs);
                r[i] += lambda[2 * k + cs] - gh[2 * k + cs];
                jac.add(i, i, 1.0 + FORCE_PIVOT);
                d_omega[i] -= dgw[2 * k + cs];
            }
            for l in 0..nk {
                let [cc, cs, sc, ss] = self.aft.products(cm, sm, k, l);
                let b = [[cc, cs], [sc, ss]];
                for i in 0..2 {
                    for j in 0..2 {
                        if b[i][j] != 0.0 {
                            jac.add(row(k, i), row(l, j), -scale * b[i][j]);
                        }
                    }
                }
            }
        }
        // −dG/dU·dU/dY into the force rows.
        for (e, sign) in [(g.a, 1.0), (g.b, -1.0)] {
            let rot = self.rotation(e);
            for k in 0..nk {
                for l in 0..nk {
                    let d = [
                        [dgu[(2 * k, 2 * l)], dgu[(2 * k, 2 * l + 1)]],
                        [dgu[(2 * k + 1, 2 * l)], dgu[(2 * k + 1, 2 * l + 1)]],
                    ];
                    let b = mul(&d, &rot[l]);
                    for i in 0..2 {
                        for j in 0..2 {
                            if b[i][j] != 0.0 {
                                jac.add(row(k, i), self.index(e, l, j), -sign * b[i][j]);
                            }
                        }
                    }
                }
            }
            // The force Λ on the ends: R_eᴴ·Λ with the end's sign.
            for k in 0..nk {
                let rt = transpose(&rot[k]);
                let v = apply(&rt, [lambda[2 * k], lambda[2 * k + 1]]);
                for i in 0..2 {
                    let ri = self.index(e, k, i);
                    r[ri] += sign * v[i];
                    for j in 0..2 {
                        if rt[i][j] != 0.0 {
                            jac.add(ri, row(k, j), sign * rt[i][j]);
                        }
                    }
                }
            }
        }
        projected.force
    }
}

/// A contact force's harmonics, derivatives and samples.
pub(super) struct GapForce {
    pub(super) gh: Vec<f64>,
    pub(super) dg: DMatrix<f64>,
    pub(super) dg_domega: Vec<f64>,
    pub(super) g: Vec<f64>,
}
