//! A blade from matrices: a linear structure's mass and stiffness matrices with named degrees
//! of freedom, the rules such matrices must keep, and their natural frequencies and modes.
//!
//! - [`market`]: Matrix Market files read (dense `array` or `coordinate`, `symmetric` or
//!   `general`) and written, every fault named by file, line and rule;
//! - [`beam`]: the clamped–free Euler–Bernoulli beam built in (cubic Hermite elements,
//!   consistent mass);
//! - [`reduce`]: the Craig–Bampton reduction onto kept (interface) DOFs and fixed-interface
//!   modes;
//! - [`bodies`]: a blade as the bodies every solver takes (its contact DOF and its modes with
//!   that DOF held, springs and dampers between them);
//! - [`inline`]: a small matrix written as rows in place of a file;
//! - [`made`]: the blades made in this process, kept for the next request of the same recipe.

pub mod beam;
pub mod bodies;
pub mod inline;
pub mod made;
pub mod market;
pub mod reduce;

use nalgebra::{DMatrix, SymmetricEigen};

/// A matrix read from a file: the path as given and its values (shared between the runs of a
/// family).
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixFile {
    /// The path as given (a preset's relative to its file), or the inline rows.
    pub path: String,
    /// The matrix read.
    pub matrix: std::sync::Arc<DMatrix<f64>>,
}

impl MatrixFile {
    /// Reads the Matrix Market file at `path` (see [`market`]).
    /// Or, where `path` starts with `[`, the inline matrix it writes as rows ([`inline`]).
    pub fn read(path: &str) -> Result<Self, StructureError> {
        let matrix = if inline::is_inline(path) {
            inline::parse(path)?
        } else {
            market::read(std::path::Path::new(path))?
        };
        Ok(MatrixFile {
            path: path.to_string(),
            matrix: std::sync::Arc::new(matrix),
        })
    }
}

/// A linear, undamped structure: mass and stiffness matrices [kg, N/m; for rotations kg m²,
/// N m/rad] over named degrees of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// Mass matrix M (symmetric, positive definite).
    pub mass: DMatrix<f64>,
    /// Stiffness matrix K (symmetric, positive semi-definite).
    pub stiffness: DMatrix<f64>,
    /// One name per DOF, in matrix order ("w10" a beam node's deflection, "3" a file's DOF 3).
    pub dof_names: Vec<String>,
}

/// The natural modes of a structure: ω² ascending and the mass-normalised shapes
/// (Φᵀ M Φ = I, Φᵀ K Φ = diag ω²), one column per mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Squared circular frequencies ω² [rad²/s²], ascending.
    pub omega_sq: Vec<f64>,
    /// Mode shapes, mass-normalised, one column per mode.
    pub shapes: DMatrix<f64>,
}

impl Modes {
    /// The natural frequencies [Hz], ascending (a rigid-body mode's ω² a rounding below 0
    /// reads 0).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega_sq
            .iter()
            .map(|w2| w2.max(0.0).sqrt() / std::f64::consts::TAU)
            .collect()
    }
}

/// Why a pair of matrices cannot describe a structure: the rule broken, in words naming the
/// matrix (`what`: its file, or "mass") and the entry.
#[derive(Debug, Clone, PartialEq)]
pub struct StructureError(pub String);

impl std::fmt::Display for StructureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for StructureError {}

/// The relative tolerance of the symmetry and definiteness checks: entries and eigenvalues are
/// compared with this times the matrix's largest entry.
pub const CHECK_TOLERANCE: f64 = 1e-9;

impl Structure {
    /// The structure of `mass` and `stiffness` (not checked), its DOFs named 1, 2, … .
    pub fn numbered(mass: DMatrix<f64>, stiffness: DMatrix<f64>) -> Self {
        let dof_names = (1..=mass.nrows()).map(|i| i.to_string()).collect();
        Structure {
            mass,
            stiffness,
            dof_names,
        }
    }

    /// Number of DOFs.
    pub fn dof(&self) -> usize {
        self.mass.nrows()
    }

    /// Checks the rules a structure keeps, naming the matrix by `mass_name` and
    /// `stiffness_name` (a file, say): both square, of one size, finite, symmetric (to
    /// [`CHECK_TOLERANCE`] of the largest entry), M positive definite and K positive
    /// semi-definite; one name per DOF.
    pub fn check(&self, mass_name: &str, stiffness_name: &str) -> Result<(), StructureError> {
        let (m, k) = (&self.mass, &self.stiffness);
        for (a, name) in [(m, mass_name), (k, stiffness_name)] {
            check_square_finite_symmetric(a, name)?;
        }
        if m.nrows() != k.nrows() {
            return Err(StructureError(format!(
                "{mass_name} is {n}×{n} but {stiffness_name} is {s}×{s}: mass and stiffness \
                 must have one size",
                n = m.nrows(),
                s = k.nrows()
            )));
        }
        if self.dof_names.len() != m.nrows() {
            return Err(StructureError(format!(
                "{} DOF names for {} DOFs",
                self.dof_names.len(),
                m.nrows()
            )));
        }
        if m.nrows() == 0 {
            return Err(StructureError(format!(
                "{mass_name} has no DOF: a structure needs at least one"
            )));
        }
        let (lm, vm) = least_eigenvalue(m);
        let scale_m = largest_entry(m);
        if lm <= CHECK_TOLERANCE * scale_m {
            return Err(StructureError(format!(
                "{mass_name} is not positive definite: its least eigenvalue is {lm:.6e} \
                 (largest entry {scale_m:.6e}), in the direction mostly of DOF {} — every \
                 motion must have kinetic energy",
                dominant(&vm) + 1
            )));
        }
        let (lk, vk) = least_eigenvalue(k);
        let scale_k = largest_entry(k);
        if lk < -CHECK_TOLERANCE * scale_k {
            return Err(StructureError(format!(
                "{stiffness_name} is not positive semi-definite: its least eigenvalue is \
                 {lk:.6e} (largest entry {scale_k:.6e}), in the direction mostly of DOF {} — \
                 no motion may release strain energy",
                dominant(&vk) + 1
            )));
        }
        Ok(())
    }

    /// The natural modes (ω² ascending, mass-normalised shapes) of the generalised problem
    /// K φ = ω² M φ, by the Cholesky factor of M (M = L Lᵀ, then the symmetric L⁻¹ K L⁻ᵀ).
    /// `None` where M is not positive definite.
    /// Diagonal M and K (a Craig–Bampton model's fixed-interface block, as contact
    /// coordinates hold its interface) give their modes at once: ω² = k_ii/m_ii, φ = e_i/√m_ii.
    pub fn modes(&self) -> Option<Modes> {
        if is_diagonal(&self.mass) && is_diagonal(&self.stiffness) {
            return self.diagonal_modes();
        }
        self.modes_by_cholesky()
    }

    /// The structure with the frequency of its natural mode `mode` (0-based, ascending)
    /// multiplied by `factor` and every other mode kept: K + (factor² − 1)·ω²·(Mφ)(Mφ)ᵀ, φ the
    /// mass-normalised mode (Kφ gains (factor² − 1)ω²Mφ, and each other mode, M-orthogonal to
    /// φ, nothing). `None` where M is not positive definite or there is no such mode.
    pub fn with_mode_scaled(&self, mode: usize, factor: f64) -> Option<Structure> {
        let modes = self.modes()?;
        if mode >= modes.omega_sq.len() {
            return None;
        }
        let m_phi = &self.mass * modes.shapes.column(mode);
        let c = (factor * factor - 1.0) * modes.omega_sq[mode].max(0.0);
        let mut stiffness = &self.stiffness + &m_phi * m_phi.transpose() * c;
        stiffness = (&stiffness + stiffness.transpose()) * 0.5;
        Some(Structure {
            stiffness,
            ..self.clone()
        })
    }

    /// [`Structure::modes`] of diagonal matrices.
    fn diagonal_modes(&self) -> Option<Modes> {
        let n = self.dof();
        if (0..n).any(|i| !(self.mass[(i, i)] > 0.0 && self.mass[(i, i)].is_finite())) {
            return None;
        }
        let omega_sq = |i: usize| self.stiffness[(i, i)] / self.mass[(i, i)];
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| omega_sq(i).total_cmp(&omega_sq(j)));
        let mut shapes = DMatrix::zeros(n, n);
        for (col, &i) in order.iter().enumerate() {
            shapes[(i, col)] = 1.0 / self.mass[(i, i)].sqrt();
        }
        Some(Modes {
            omega_sq: order.iter().map(|&i| omega_sq(i)).collect(),
            shapes,
        })
    }

    /// [`Structure::modes`] by the Cholesky factor of M.
    fn modes_by_cholesky(&self) -> Option<Modes> {
        let l = self.mass.clone().cholesky()?.l();
        let l_inv = l.clone().try_inverse()?;
        let mut a = &l_inv * &self.stiffness * l_inv.transpose();
        a = (&a + a.transpose()) * 0.5;
        let eig = SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let n = order.len();
        let shapes_l = l_inv.transpose() * &eig.eigenvectors;
        let mut shapes = DMatrix::zeros(self.dof(), n);
        for (col, &i) in order.iter().enumerate() {
            let mut phi = shapes_l.column(i).clone_owned();
            // A sign that does not change between runs: the largest entry positive.
            if phi[dominant(&phi)] < 0.0 {
                phi = -phi;
            }
            shapes.set_column(col, &phi);
        }
        Some(Modes {
            omega_sq: order.iter().map(|&i| eig.eigenvalues[i]).collect(),
            shapes,
        })
    }

    /// The index of the DOF named `name`, or of the 1-based number `name` ("7" is index 6).
    pub fn dof_index(&self, name: &str) -> Option<usize> {
        let name = name.trim();
        self.dof_names.iter().position(|n| n == name).or_else(|| {
            name.parse::<usize>()
                .ok()
                .filter(|&i| (1..=self.dof()).contains(&i))
                .map(|i| i - 1)
        })
    }
}

/// Whether every entry of `a` off its diagonal is zero.
fn is_diagonal(a: &DMatrix<f64>) -> bool {
    (0..a.ncols()).all(|j| (0..a.nrows()).all(|i| i == j || a[(i, j)] == 0.0))
}

/// The largest |entry| of `a` (1 for an all-zero matrix, so that tolerances stay positive).
fn largest_entry(a: &DMatrix<f64>) -> f64 {
    let m = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m > 0.0 { m } else { 1.0 }
}

/// The index of the largest |entry| of `v`.
fn dominant(v: &nalgebra::DVector<f64>) -> usize {
    v.iamax()
}

/// The least eigenvalue of the symmetric `a` and its eigenvector.
fn least_eigenvalue(a: &DMatrix<f64>) -> (f64, nalgebra::DVector<f64>) {
    let eig = SymmetricEigen::new((a + a.transpose()) * 0.5);
    let i = eig.eigenvalues.imin();
    (eig.eigenvalues[i], eig.eigenvectors.column(i).clone_owned())
}

/// Checks that `a` (named `name`) is square, finite and symmetric to [`CHECK_TOLERANCE`].
fn check_square_finite_symmetric(a: &DMatrix<f64>, name: &str) -> Result<(), StructureError> {
    if a.nrows() != a.ncols() {
        return Err(StructureError(format!(
            "{name} is {}×{}: a mass or stiffness matrix must be square",
            a.nrows(),
            a.ncols()
        )));
    }
    if let Some((i, x)) = a.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        let (r, c) = (i % a.nrows(), i / a.nrows());
        return Err(StructureError(format!(
            "{name}: entry ({}, {}) is {x}: every entry must be a finite number",
            r + 1,
            c + 1
        )));
    }
    let tol = CHECK_TOLERANCE * largest_entry(a);
    for c in 0..a.ncols() {
        for r in c + 1..a.nrows() {
            let (x, y) = (a[(r, c)], a[(c, r)]);
            if (x - y).abs() > tol {
                return Err(StructureError(format!(
                    "{name} is not symmetric: entry ({}, {}) is {x:e} but ({}, {}) is {y:e}",
                    r + 1,
                    c + 1,
                    c + 1,
                    r + 1
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Diagonal matrices' modes, given at once, are the Cholesky path's: ω² ascending to
    /// 1e-14, shapes to 1e-14 (signs alike: the largest entry positive).
    #[test]
    fn diagonal_modes_are_the_general_ones() {
        let s = Structure::numbered(
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 0.5, 1.0, 3.0])),
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![8.0, 0.5, 9.0, 0.0])),
        );
        let (quick, general) = (s.modes().unwrap(), s.modes_by_cholesky().unwrap());
        for (a, b) in quick.omega_sq.iter().zip(&general.omega_sq) {
            assert!((a - b).abs() < 1e-14, "{a} against {b}");
        }
        assert_eq!(quick.omega_sq, vec![0.0, 1.0, 4.0, 9.0]);
        assert!((&quick.shapes - &general.shapes).amax() < 1e-14);
        let mut bad = s.clone();
        bad.mass[(1, 1)] = 0.0;
        assert!(bad.modes().is_none());
    }

    /// A mode's frequency scaled: that mode's frequency times the factor, every other mode's
    /// frequency and shape unchanged (1e-10), on the 10-element beam's second mode.
    #[test]
    fn one_mode_shifts_alone() {
        let s = beam::Beam::default().structure();
        let before = s.modes().unwrap();
        let after = s.with_mode_scaled(1, 1.03).unwrap().modes().unwrap();
        for (i, (a, b)) in before.omega_sq.iter().zip(&after.omega_sq).enumerate() {
            let want = if i == 1 { a * 1.03 * 1.03 } else { *a };
            assert!(
                (b / want - 1.0).abs() < 1e-10,
                "mode {}: {b} against {want}",
                i + 1
            );
        }
        let shape = |m: &Modes, i: usize| m.shapes.column(i).clone_owned();
        assert!((shape(&before, 0) - shape(&after, 0)).amax() < 1e-10 * shape(&before, 0).amax());
        assert!(s.with_mode_scaled(s.dof(), 1.1).is_none());
    }

    fn two_masses() -> Structure {
        // Two unit masses: the first on a spring 2 to ground, a spring 1 between them.
        Structure {
            mass: DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            stiffness: DMatrix::from_row_slice(2, 2, &[3.0, -1.0, -1.0, 1.0]),
            dof_names: vec!["a".into(), "b".into()],
        }
    }

    #[test]
    fn modes_of_two_masses_match_the_closed_form() {
        // det(K − λ I) = λ² − 4λ + 2: λ = 2 ∓ √2.
        let s = two_masses();
        s.check("mass", "stiffness").unwrap();
        let m = s.modes().unwrap();
        assert!((m.omega_sq[0] - (2.0 - 2f64.sqrt())).abs() < 1e-14);
        assert!((m.omega_sq[1] - (2.0 + 2f64.sqrt())).abs() < 1e-14);
        let phi = &m.shapes;
        let gen_mass = phi.transpose() * &s.mass * phi;
        let gen_stiff = phi.transpose() * &s.stiffness * phi;
        for i in 0..2 {
            for j in 0..2 {
                let want_m = if i == j { 1.0 } else { 0.0 };
                let want_k = if i == j { m.omega_sq[i] } else { 0.0 };
                assert!((gen_mass[(i, j)] - want_m).abs() < 1e-13);
                assert!((gen_stiff[(i, j)] - want_k).abs() < 1e-13);
            }
        }
    }

    #[test]
    fn each_rule_is_named_when_broken() {
        let fault = |edit: &dyn Fn(&mut Structure)| {
            let mut s = two_masses();
            edit(&mut s);
            s.check("m.mtx", "k.mtx").unwrap_err().0
        };
        let e = fault(&|s| s.stiffness[(0, 1)] = -1.5);
        assert!(e.contains("k.mtx is not symmetric: entry (2, 1)"), "{e}");
        let e = fault(&|s| s.mass[(1, 1)] = f64::NAN);
        assert!(e.contains("m.mtx: entry (2, 2) is NaN"), "{e}");
        let e = fault(&|s| s.mass[(1, 1)] = 0.0);
        assert!(e.contains("m.mtx is not positive definite"), "{e}");
        assert!(e.contains("DOF 2"), "{e}");
        let e = fault(&|s| s.stiffness[(1, 1)] = 0.2);
        assert!(e.contains("k.mtx is not positive semi-definite"), "{e}");
        let e = fault(&|s| s.stiffness = DMatrix::identity(3, 3));
        assert!(e.contains("m.mtx is 2×2 but k.mtx is 3×3"), "{e}");
        let e = fault(&|s| s.mass = DMatrix::zeros(2, 3));
        assert!(e.contains("m.mtx is 2×3"), "{e}");
        // A rigid-body mode (a free mass) is allowed: K semi-definite.
        let mut free = two_masses();
        free.stiffness = DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 1.0]);
        free.check("m", "k").unwrap();
        assert!(free.modes().unwrap().frequencies_hz()[0] < 1e-6);
    }

    #[test]
    fn dofs_are_found_by_name_or_number() {
        let s = two_masses();
        assert_eq!(s.dof_index("b"), Some(1));
        assert_eq!(s.dof_index("1"), Some(0));
        assert_eq!(s.dof_index("3"), None);
        assert_eq!(s.dof_index("0"), None);
    }
}
