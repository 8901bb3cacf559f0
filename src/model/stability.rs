//! RK4 stability of the linearised couple: the step must keep every eigenvalue λ of the
//! linearised system inside RK4's stability region |R(hλ)| ≤ 1, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24.
//! The smooth friction laws enter as a viscous coupling Ft·s'(0) = Ft/vr between the contact's
//! bodies, which is their stiffest slope; the stick and sign laws add no linear term.

use nalgebra::{Complex, DMatrix};

use super::params::{Model, Params};

/// Eigenvalues [1/s] of the linearised first-order system of `p`.
pub fn linear_eigenvalues(p: &Params) -> Vec<Complex<f64>> {
    let n = match p.model {
        Model::Direct => 2,
        Model::Element => 3,
    };
    let mut mass = vec![p.mass_kg[0], p.mass_kg[1]];
    let mut stiff = vec![p.stiffness_n_m[0], p.stiffness_n_m[1]];
    let mut damp = DMatrix::<f64>::zeros(n, n);
    damp[(0, 0)] = p.damping_ns_m[0];
    damp[(1, 1)] = p.damping_ns_m[1];
    if n == 3 {
        mass.push(p.m3_kg);
        stiff.push(p.k3_n_m);
    }
    let friction = p.friction();
    if let Some(slope) = friction.slope_at_zero() {
        let contacts: &[(usize, usize)] = match p.model {
            Model::Direct => &[(0, 1)],
            Model::Element => &[(0, 2), (1, 2)],
        };
        for (c, &(a, b)) in contacts.iter().enumerate() {
            let coeff = p.ft_n[c] * slope;
            damp[(a, a)] += coeff;
            damp[(b, b)] += coeff;
            damp[(a, b)] -= coeff;
            damp[(b, a)] -= coeff;
        }
    }
    let mut sys = DMatrix::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        sys[(i, n + i)] = 1.0;
        sys[(n + i, i)] = -stiff[i] / mass[i];
        for j in 0..n {
            sys[(n + i, n + j)] = -damp[(i, j)] / mass[i];
        }
    }
    sys.complex_eigenvalues().iter().copied().collect()
}

/// |R(z)| of classic RK4.
pub fn rk4_amplification(z: Complex<f64>) -> f64 {
    let one = Complex::new(1.0, 0.0);
    (one + z * (one + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)))).norm()
}

fn max_step_for(lambda: Complex<f64>) -> f64 {
    let size = lambda.norm();
    if size == 0.0 {
        return f64::INFINITY;
    }
    let stable = |h: f64| rk4_amplification(lambda * h) <= 1.0 + 1e-12;
    let (mut lo, mut hi) = (0.0, 3.5 / size);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The largest step [s] for which RK4 is stable for every eigenvalue.
pub fn rk4_max_step(eigenvalues: &[Complex<f64>]) -> f64 {
    eigenvalues
        .iter()
        .map(|&l| max_step_for(l))
        .fold(f64::INFINITY, f64::min)
}

/// Says which eigenvalue limits the step, in physical words.
pub fn dominant_cause(eigenvalues: &[Complex<f64>], p: &Params) -> String {
    let worst = eigenvalues
        .iter()
        .copied()
        .min_by(|a, b| max_step_for(*a).total_cmp(&max_step_for(*b)))
        .unwrap_or_default();
    if worst.re.abs() > worst.im.abs() {
        let ft = p.ft_n[..p.contact_count()]
            .iter()
            .copied()
            .fold(0.0, f64::max);
        format!(
            "the stiffest friction slope Ft/vr = {:.4} N s/m (decay rate {:.4e} 1/s)",
            ft / p.vr_m_s,
            worst.re.abs()
        )
    } else {
        format!(
            "the highest natural frequency {:.4} Hz",
            worst.im.abs() / std::f64::consts::TAU
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_imaginary_axis_limit_is_two_root_two() {
        let h = max_step_for(Complex::new(0.0, 1.0));
        assert!((h - 2.0 * 2f64.sqrt()).abs() < 1e-6, "{h}");
    }

    #[test]
    fn rk4_real_axis_limit_is_2_785() {
        let h = max_step_for(Complex::new(-1.0, 0.0));
        assert!((h - 2.785).abs() < 1e-3, "{h}");
    }

    #[test]
    fn blade_eigenvalue_is_its_natural_frequency() {
        let p = Params {
            ft_n: [0.0; 2],
            ..Params::default()
        };
        let eig = linear_eigenvalues(&p);
        let w = (1e5f64 / 0.2).sqrt();
        assert!(
            eig.iter().all(|l| (l.im.abs() - w).abs() < 0.01 * w),
            "{eig:?}"
        );
    }
}
