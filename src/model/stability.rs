//! RK4 stability of the linearised system: the step must keep every eigenvalue λ of the
//! linearised system inside RK4's stability region |R(hλ)| ≤ 1, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24.
//! The smooth friction laws enter as a viscous coupling Ft·s'(0) = Ft/vr between the contact's
//! bodies, which is their stiffest slope; the stick and sign laws add no linear term; the
//! Jenkins law's stuck contacts are springs kt between their bodies.
//!
//! Systems of more than [`EXACT_DOF`] bodies (large rings) are checked against bounds instead
//! of eigenvalues: with diagonal masses, Gershgorin's theorem on M^{-1/2} K M^{-1/2} and
//! M^{-1/2} D M^{-1/2} bounds ω² and the damping rate from above, and the step must be stable for
//! λ = i·ω_max and for λ = −δ_max (each conservative alone; lightly damped wheels are limited by
//! the first).

/// Bodies up to which the step is checked on the exact eigenvalues.
pub const EXACT_DOF: usize = 64;

use nalgebra::{Complex, DMatrix};

use super::params::ParamError;
use super::system::System;

/// Eigenvalues [1/s] of the linearised first-order system ẋ = A x, A = [0 I; −M⁻¹K −M⁻¹D], with
/// the smooth friction laws' stiffest slope in D.
pub fn linear_eigenvalues(sys: &System) -> Vec<Complex<f64>> {
    let n = sys.dof();
    let (mass, damp, _) = sys.linear_matrices();
    let stiff = sys.stiffness_with_contact_springs();
    let damp = sys.damping_with_friction_slope().unwrap_or(damp);
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        let m = mass[(i, i)];
        for j in 0..n {
            a[(n + i, j)] = -stiff[(i, j)] / m;
            a[(n + i, n + j)] = -damp[(i, j)] / m;
        }
    }
    a.complex_eigenvalues().iter().copied().collect()
}

/// The eigenvalues the step is checked on: exact up to [`EXACT_DOF`] bodies, else bounds.
fn checked_eigenvalues(sys: &System) -> Vec<Complex<f64>> {
    if sys.dof() > EXACT_DOF {
        eigenvalue_bounds(sys)
    } else {
        linear_eigenvalues(sys)
    }
}

/// The largest step [s] [`check_step`] allows on `sys`.
pub fn max_step(sys: &System) -> f64 {
    rk4_max_step(&checked_eigenvalues(sys))
}

/// Checks that RK4 with step `dt_s` [s] is stable on `sys`; the error names `dt`, its value,
/// the largest stable step and what limits it.
pub fn check_step(sys: &System, dt_s: f64) -> Result<(), ParamError> {
    let eig = checked_eigenvalues(sys);
    let h_max = rk4_max_step(&eig);
    if dt_s > h_max {
        let cause = dominant_cause(&eig, sys);
        return Err(ParamError::BadValue {
            key: "dt".into(),
            value: dt_s.to_string(),
            allowed: format!("a step <= {h_max:.3e} s: larger steps make RK4 unstable at {cause}"),
        });
    }
    Ok(())
}

/// The bounds i·ω_max and −δ_max of the linearised system's eigenvalues (see the module docs).
pub fn eigenvalue_bounds(sys: &System) -> Vec<Complex<f64>> {
    // (Sparse rows: a wheel of hundreds of bodies has a few links a body.)
    let mass: Vec<f64> = sys.bodies.iter().map(|b| b.mass_kg).collect();
    let row_bound = |rows: Vec<Vec<(usize, f64)>>| {
        (rows.iter().enumerate())
            .map(|(i, row)| {
                (row.iter())
                    .map(|&(j, x)| x.abs() / (mass[i] * mass[j]).sqrt())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max)
    };
    vec![
        Complex::new(0.0, row_bound(sys.stiffness_rows(true)).sqrt()),
        Complex::new(-row_bound(sys.damping_rows(true)), 0.0),
    ]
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
pub fn dominant_cause(eigenvalues: &[Complex<f64>], sys: &System) -> String {
    let worst = eigenvalues
        .iter()
        .copied()
        .min_by(|a, b| max_step_for(*a).total_cmp(&max_step_for(*b)))
        .unwrap_or_default();
    if worst.re.abs() > worst.im.abs() {
        format!(
            "the stiffest friction slope Ft/vr = {:.4} N s/m (decay rate {:.4e} 1/s)",
            sys.max_ft_n() / sys.friction.vr_m_s(),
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
        let p = crate::model::Params {
            ft_n: [0.0; 2],
            ..Default::default()
        };
        let eig = linear_eigenvalues(&crate::model::topology::build(&p));
        let w = (1e5f64 / 0.2).sqrt();
        assert!(
            eig.iter().all(|l| (l.im.abs() - w).abs() < 0.01 * w),
            "{eig:?}"
        );
    }

    #[test]
    fn a_coupling_spring_splits_the_pair_into_its_two_modes() {
        use crate::model::samples::coupled_pair_modes_rad_s;
        use crate::model::system::Coupling;
        let p = crate::model::Params {
            ft_n: [0.0; 2],
            damping_ns_m: [0.0; 2],
            ..Default::default()
        };
        let mut sys = crate::model::topology::build(&p);
        sys.couplings.push(Coupling {
            a: 0,
            b: 1,
            stiffness_n_m: 2e3,
            damping_ns_m: 0.0,
        });
        let (ws, wa) = coupled_pair_modes_rad_s(0.2, 1e5, 2e3);
        let mut w: Vec<f64> = linear_eigenvalues(&sys)
            .iter()
            .filter(|l| l.im > 0.0)
            .map(|l| l.im)
            .collect();
        w.sort_by(f64::total_cmp);
        // The eigenvalue solver (Schur) is good to a few 1e-12 here.
        assert!(
            (w[0] / ws - 1.0).abs() < 1e-10 && (w[1] / wa - 1.0).abs() < 1e-10,
            "{w:?}"
        );
    }
}
