//! The Jacobian of a harmonic balance and the solves continuation needs: by X at fixed Ω, and
//! the bordered system with one extra row (a tangent or a hyperplane) in scaled unknowns.

use nalgebra::DVector;

use super::leaves::LeafBand;

/// ∂R/∂(X, Ω): by X banded (sectors touch only their neighbours) with leaves (a matrix
/// blade's modal bodies, condensed in each solve), and the column by Ω.
#[derive(Debug, Clone)]
pub struct Jacobian {
    /// ∂R/∂X.
    pub x: LeafBand,
    /// ∂R/∂Ω.
    pub omega: DVector<f64>,
}

impl Jacobian {
    /// dx with ∂R/∂X·dx = rhs; `None` if singular.
    pub fn solve_x(&self, rhs: &DVector<f64>) -> Option<DVector<f64>> {
        let mut b = rhs.as_slice().to_vec();
        self.x.lu()?.solve(&mut b);
        Some(DVector::from_vec(b))
    }

    /// The scaled increments z (length m + 1; the unknowns' increments are z ∘ scale) with
    /// ∂R/∂(X, Ω)·(z ∘ scale) = rhs_x and borderᵀ·z = rhs_border; `None` if singular.
    pub fn solve_bordered(
        &self,
        scale: &DVector<f64>,
        border: &DVector<f64>,
        rhs_x: &DVector<f64>,
        rhs_border: f64,
    ) -> Option<DVector<f64>> {
        // Bordering: p = A⁻¹·rhs, q = A⁻¹·(∂R/∂Ω·scale_Ω), then z_Ω from the border row.
        let m = self.x.size();
        let lu = self.x.lu()?;
        let mut p = rhs_x.as_slice().to_vec();
        lu.solve(&mut p);
        let mut q: Vec<f64> = self.omega.iter().map(|v| v * scale[m]).collect();
        lu.solve(&mut q);
        let (mut bp, mut bq) = (0.0, 0.0);
        for i in 0..m {
            bp += border[i] * p[i] / scale[i];
            bq += border[i] * q[i] / scale[i];
        }
        let denominator = border[m] - bq;
        if denominator == 0.0 || !denominator.is_finite() {
            return None;
        }
        let zw = (rhs_border - bp) / denominator;
        let mut z = DVector::zeros(m + 1);
        for i in 0..m {
            z[i] = (p[i] - q[i] * zw) / scale[i];
        }
        z[m] = zw;
        Some(z)
    }
}
