//! A matrix blade as the bodies every solver takes: one body whose displacement is the
//! blade's contact DOF, one per mode of the blade with that DOF held, and springs and dampers
//! between them — exactly the blade's M, D and K in other coordinates.
//!
//! The coordinates: u = ψ u_c + Z z, with ψ = M⁻¹e_c / (M⁻¹)_cc (the shape that moves the
//! contact DOF by 1 at the least kinetic energy, M-orthogonal to every shape that holds it) and
//! Z the modes of the blade with the contact DOF held (zero there, mass-normalised). Then the
//! mass matrix is diagonal — 1/(M⁻¹)_cc for the contact body, 1 for each modal body — so
//! contacts between contact bodies and true stick keep their meaning, and the contact body's
//! displacement is the contact DOF's own. The stiffness is diagonal but for the row of the
//! contact body (K_cz = ψᵀ K Z), written as springs between it and each modal body; Rayleigh
//! damping αM + βK has the same pattern. A force at DOF f enters body j as T_fj times it.

use nalgebra::DMatrix;

use super::{Structure, StructureError};

/// Rayleigh damping D = α M + β K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rayleigh {
    /// α [1/s].
    pub alpha_per_s: f64,
    /// β [s].
    pub beta_s: f64,
}

/// One body of a blade: mass, stiffness and damping to ground (any sign but the mass's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeBody {
    /// Mass [kg] (1 for a modal body, whose coordinate is mass-normalised).
    pub mass: f64,
    /// Stiffness to ground.
    pub stiffness: f64,
    /// Damping to ground.
    pub damping: f64,
}

/// A blade in contact coordinates (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct BladeBodies {
    /// Body 0 the contact DOF, then one per held-contact mode.
    pub bodies: Vec<BladeBody>,
    /// Springs and dampers (a, b, stiffness, damping) between bodies (local indices).
    pub couplings: Vec<(usize, usize, f64, f64)>,
    /// The force on each body per newton at the forcing DOF.
    pub forcing: Vec<f64>,
    /// T: the blade's DOFs from the bodies' coordinates (DOFs × bodies).
    pub transform: DMatrix<f64>,
}

/// The blade `s` in contact coordinates for the contact DOF `contact` and the forcing DOF
/// `force` (0-based), with Rayleigh damping `damping`.
pub fn contact_coordinates(
    s: &Structure,
    contact: usize,
    force: usize,
    damping: Rayleigh,
) -> Result<BladeBodies, StructureError> {
    let n = s.dof();
    if contact >= n || force >= n {
        return Err(StructureError(format!(
            "the contact DOF {} and forcing DOF {} must lie in 1 … {n}",
            contact + 1,
            force + 1
        )));
    }
    let m_inv = s
        .mass
        .clone()
        .cholesky()
        .ok_or_else(|| StructureError("the mass matrix is not positive definite".into()))?
        .inverse();
    let interior: Vec<usize> = (0..n).filter(|&i| i != contact).collect();
    let ni = interior.len();
    let mut t = DMatrix::zeros(n, n);
    let psi = m_inv.column(contact) / m_inv[(contact, contact)];
    t.set_column(0, &psi);
    let mut omega_sq = Vec::new();
    if ni > 0 {
        let held = Structure {
            mass: DMatrix::from_fn(ni, ni, |r, c| s.mass[(interior[r], interior[c])]),
            stiffness: DMatrix::from_fn(ni, ni, |r, c| s.stiffness[(interior[r], interior[c])]),
            dof_names: interior.iter().map(|&i| s.dof_names[i].clone()).collect(),
        };
        let modes = held
            .modes()
            .ok_or_else(|| StructureError("the mass matrix is not positive definite".into()))?;
        for j in 0..ni {
            for (r, &i) in interior.iter().enumerate() {
                t[(i, 1 + j)] = modes.shapes[(r, j)];
            }
        }
        omega_sq = modes.omega_sq;
    }
    let mass_c = 1.0 / m_inv[(contact, contact)];
    let k_c = (t.column(0).transpose() * &s.stiffness * &t)
        .row(0)
        .clone_owned();
    // K in the new coordinates: K_cc, the row K_cz, and the held modes' ω² on the diagonal.
    let stiffness = |i: usize, j: usize| -> f64 {
        match (i, j) {
            (0, j) => k_c[j],
            (i, 0) => k_c[i],
            (i, j) if i == j => omega_sq[i - 1],
            _ => 0.0,
        }
    };
    let mass = |i: usize| if i == 0 { mass_c } else { 1.0 };
    let mut bodies = Vec::with_capacity(n);
    for i in 0..n {
        let row: f64 = (0..n).map(|j| stiffness(i, j)).sum();
        bodies.push(BladeBody {
            mass: mass(i),
            stiffness: row,
            damping: damping.alpha_per_s * mass(i) + damping.beta_s * row,
        });
    }
    let couplings = (1..n)
        .filter(|&j| k_c[j] != 0.0)
        .map(|j| (0, j, -k_c[j], -damping.beta_s * k_c[j]))
        .collect();
    let forcing = t.row(force).iter().copied().collect();
    Ok(BladeBodies {
        bodies,
        couplings,
        forcing,
        transform: t,
    })
}

#[cfg(test)]
mod tests {
    use super::super::beam::Beam;
    use super::*;
    use nalgebra::{Complex, DVector};

    /// The bodies' M, D, K assembled as the system does (ground terms plus couplings).
    fn assembled(b: &BladeBodies) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = b.bodies.len();
        let (mut m, mut d, mut k) = (
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
        );
        for (i, body) in b.bodies.iter().enumerate() {
            m[(i, i)] = body.mass;
            d[(i, i)] = body.damping;
            k[(i, i)] = body.stiffness;
        }
        for &(a, c, ks, ds) in &b.couplings {
            for (mat, x) in [(&mut k, ks), (&mut d, ds)] {
                mat[(a, a)] += x;
                mat[(c, c)] += x;
                mat[(a, c)] -= x;
                mat[(c, a)] -= x;
            }
        }
        (m, d, k)
    }

    #[test]
    fn the_bodies_are_the_blade_in_other_coordinates() {
        let beam = Beam {
            elements: 6,
            ..Beam::default()
        };
        let s = beam.structure();
        let damping = Rayleigh {
            alpha_per_s: 0.3,
            beta_s: 2e-6,
        };
        let tip = Beam::deflection_dof(6);
        let b = contact_coordinates(&s, tip, Beam::deflection_dof(3), damping).unwrap();
        let (m, d, k) = assembled(&b);
        let t = &b.transform;
        let scale = |a: &DMatrix<f64>| a.amax();
        let close = |x: &DMatrix<f64>, y: &DMatrix<f64>| (x - y).amax() <= 1e-10 * scale(y);
        assert!(close(&m, &(t.transpose() * &s.mass * t)));
        assert!(close(&k, &(t.transpose() * &s.stiffness * t)));
        let d_full = &s.mass * damping.alpha_per_s + &s.stiffness * damping.beta_s;
        assert!(close(&d, &(t.transpose() * &d_full * t)));
        // The mass is diagonal and the contact body's displacement is the tip's.
        assert!(
            m.iter()
                .enumerate()
                .all(|(i, x)| i % (m.nrows() + 1) == 0 || x.abs() < 1e-12)
        );
        assert!((t[(tip, 0)] - 1.0).abs() < 1e-14);
        assert!((1..t.ncols()).all(|j| t[(tip, j)] == 0.0));
        // Natural frequencies unchanged.
        let new = Structure {
            mass: m,
            stiffness: k,
            dof_names: (0..s.dof()).map(|i| i.to_string()).collect(),
        };
        let (f0, f1) = (s.modes().unwrap().omega_sq, new.modes().unwrap().omega_sq);
        for (a, c) in f0.iter().zip(&f1) {
            assert!((c / a - 1.0).abs() < 1e-9);
        }
    }

    #[test]
    fn the_forced_tip_moves_as_the_direct_complex_solve_says() {
        // A force at mid-span: the tip's complex amplitude from the bodies equals the full
        // matrices' (K − ω²M + iωD)⁻¹ f at three frequencies around the first two modes, to
        // 1e-7 (measured 2.4e-10 at 50 Hz: the rounding of the 20-DOF beam's eigenproblem,
        // whose ω² span 1e7; 2.1e-8 at 112.3 Hz, where the resonance's Q of 1400 amplifies it).
        let beam = Beam::default();
        let s = beam.structure();
        let damping = Rayleigh {
            alpha_per_s: 0.0,
            beta_s: 1e-6,
        };
        let (tip, mid) = (Beam::deflection_dof(10), Beam::deflection_dof(5));
        let b = contact_coordinates(&s, tip, mid, damping).unwrap();
        let (m, d, k) = assembled(&b);
        let solve = |m: &DMatrix<f64>, d: &DMatrix<f64>, k: &DMatrix<f64>, f: &DVector<f64>, w| {
            let a = k.map(|x| Complex::new(x, 0.0)) - m.map(|x| Complex::new(w * w * x, 0.0))
                + d.map(|x| Complex::new(0.0, w * x));
            a.lu().solve(&f.map(|x| Complex::new(x, 0.0))).unwrap()
        };
        let mut f_full = DVector::zeros(s.dof());
        f_full[mid] = 1.0;
        let f_bodies = DVector::from_vec(b.forcing.clone());
        let d_full = &s.stiffness * damping.beta_s;
        for hz in [50.0, 112.3, 700.1] {
            let w = std::f64::consts::TAU * hz;
            let full = solve(&s.mass, &d_full, &s.stiffness, &f_full, w)[tip];
            let ours = solve(&m, &d, &k, &f_bodies, w)[0];
            assert!(
                (full - ours).norm() < 1e-7 * full.norm(),
                "{hz} Hz: {full} against {ours}"
            );
        }
    }
}
