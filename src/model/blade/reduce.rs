//! The Craig–Bampton reduction: a structure kept on chosen (interface) DOFs — its contacts,
//! forcing and response points — plus a number of fixed-interface modes.
//!
//! With B the kept DOFs and I the rest, the displacements are u_B = q_B and
//! u_I = Ψ q_B + Φ η: Ψ = −K_II⁻¹ K_IB the static constraint modes (the interior's shape when
//! one kept DOF moves by 1 and the others are held), Φ the first modes of the interior with
//! every kept DOF held (K_II φ = ω² M_II φ, mass-normalised). The reduced matrices are Tᵀ M T
//! and Tᵀ K T with T = [I 0; Ψ Φ]; the kept DOFs stay physical, so the contacts and forcing
//! act on them unchanged, and a reduction with every interior mode is exact.

use nalgebra::DMatrix;

use super::{Structure, StructureError};

/// A reduced structure and how it maps back.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduction {
    /// The reduced structure: the kept DOFs (their names), then the modal coordinates
    /// `mode1` … `modeN` of the fixed-interface modes.
    pub structure: Structure,
    /// T: the full model's displacements from the reduced coordinates (full × reduced).
    pub transform: DMatrix<f64>,
    /// The full model's index of each kept DOF, in the reduced model's order.
    pub kept: Vec<usize>,
    /// ω² [rad²/s²] of each fixed-interface mode kept.
    pub fixed_interface_omega_sq: Vec<f64>,
}

/// The Craig–Bampton reduction of `s` onto the DOFs `kept` (0-based, distinct, in the order
/// wanted) and its first `modes` fixed-interface modes.
pub fn craig_bampton(
    s: &Structure,
    kept: &[usize],
    modes: usize,
) -> Result<Reduction, StructureError> {
    let n = s.dof();
    if kept.is_empty() {
        return Err(StructureError(
            "no DOF kept: a reduction keeps at least one (a contact's or the forcing's)".into(),
        ));
    }
    for (i, &k) in kept.iter().enumerate() {
        if k >= n {
            return Err(StructureError(format!(
                "kept DOF {} is not in 1 … {n}",
                k + 1
            )));
        }
        if kept[..i].contains(&k) {
            return Err(StructureError(format!(
                "DOF {} ({}) is kept twice",
                k + 1,
                s.dof_names[k]
            )));
        }
    }
    let interior: Vec<usize> = (0..n).filter(|i| !kept.contains(i)).collect();
    if modes > interior.len() {
        return Err(StructureError(format!(
            "{modes} fixed-interface modes asked for, but the interior has {} DOFs ({n} less \
             the {} kept): 0 … {}",
            interior.len(),
            kept.len(),
            interior.len()
        )));
    }
    let block = |a: &DMatrix<f64>, rows: &[usize], cols: &[usize]| {
        DMatrix::from_fn(rows.len(), cols.len(), |r, c| a[(rows[r], cols[c])])
    };
    let (nb, ni) = (kept.len(), interior.len());
    let mut t = DMatrix::zeros(n, nb + modes);
    for (j, &k) in kept.iter().enumerate() {
        t[(k, j)] = 1.0;
    }
    let mut omega_sq = Vec::new();
    if ni > 0 {
        let k_ii = block(&s.stiffness, &interior, &interior);
        let k_ib = block(&s.stiffness, &interior, kept);
        let chol = k_ii.clone().cholesky().ok_or_else(|| {
            StructureError(
                "with the kept DOFs held the rest of the structure is not restrained (its \
                 stiffness is singular): keep a DOF of every free part"
                    .into(),
            )
        })?;
        let psi = -chol.solve(&k_ib);
        let interior_structure = Structure {
            mass: block(&s.mass, &interior, &interior),
            stiffness: k_ii,
            dof_names: interior.iter().map(|&i| s.dof_names[i].clone()).collect(),
        };
        let fixed = interior_structure.modes().ok_or_else(|| {
            StructureError("the interior's mass matrix is not positive definite".into())
        })?;
        for (r, &i) in interior.iter().enumerate() {
            for c in 0..nb {
                t[(i, c)] = psi[(r, c)];
            }
            for m in 0..modes {
                t[(i, nb + m)] = fixed.shapes[(r, m)];
            }
        }
        omega_sq = fixed.omega_sq[..modes].to_vec();
    }
    let symmetric = |a: DMatrix<f64>| (&a + a.transpose()) * 0.5;
    let mut mass = symmetric(t.transpose() * &s.mass * &t);
    let mut stiffness = symmetric(t.transpose() * &s.stiffness * &t);
    // The modal block is exactly I and diag(ω²), and the constraint modes K-orthogonal to the
    // fixed-interface ones (Kᵢᵢψ = −Kᵢ_b): set so, not left to the products' rounding, the
    // modes of the interface held are then read off the diagonal (`Structure::modes`).
    for a in 0..modes {
        for b in 0..modes {
            mass[(nb + a, nb + b)] = if a == b { 1.0 } else { 0.0 };
            stiffness[(nb + a, nb + b)] = if a == b { omega_sq[a] } else { 0.0 };
        }
        for c in 0..nb {
            stiffness[(c, nb + a)] = 0.0;
            stiffness[(nb + a, c)] = 0.0;
        }
    }
    let mut dof_names: Vec<String> = kept.iter().map(|&k| s.dof_names[k].clone()).collect();
    dof_names.extend((1..=modes).map(|m| format!("mode{m}")));
    Ok(Reduction {
        structure: Structure {
            mass,
            stiffness,
            dof_names,
        },
        transform: t,
        kept: kept.to_vec(),
        fixed_interface_omega_sq: omega_sq,
    })
}

#[cfg(test)]
mod tests {
    use super::super::beam::Beam;
    use super::*;

    fn beam(elements: usize) -> (Beam, Structure) {
        let b = Beam {
            elements,
            ..Beam::default()
        };
        (b, b.structure())
    }

    #[test]
    fn with_every_interior_mode_the_reduction_is_exact() {
        let (b, s) = beam(8);
        let tip = Beam::deflection_dof(b.elements);
        let r = craig_bampton(&s, &[tip, 5], s.dof() - 2).unwrap();
        let full = s.modes().unwrap().omega_sq;
        let reduced = r.structure.modes().unwrap().omega_sq;
        for (a, b) in full.iter().zip(&reduced) {
            assert!((b / a - 1.0).abs() < 1e-10, "{a} against {b}");
        }
    }

    #[test]
    fn the_kept_tip_s_static_stiffness_is_3ei_over_l3() {
        // Guyan's part of the reduction: the boundary block of the reduced K is the static
        // condensation, the cantilever's tip stiffness 3EI/L³ exactly.
        let (b, s) = beam(20);
        let r = craig_bampton(&s, &[Beam::deflection_dof(b.elements)], 4).unwrap();
        let k_tip = 3.0 * b.bending_stiffness_n_m2() / b.length_m.powi(3);
        assert!((r.structure.stiffness[(0, 0)] / k_tip - 1.0).abs() < 1e-11);
        // The constraint modes and the fixed-interface modes do not couple in K.
        for m in 1..5 {
            assert!(r.structure.stiffness[(0, m)].abs() < 1e-9 * k_tip);
        }
        assert_eq!(
            r.structure.dof_names,
            ["w20", "mode1", "mode2", "mode3", "mode4"]
        );
    }

    #[test]
    fn the_kept_band_s_frequencies_equal_the_full_model_s() {
        // A 40-element beam (80 DOFs) kept at its tip and mid-span deflections: the first
        // three bending frequencies converge on the full model's as fixed-interface modes are
        // added, to 1e-6 with 20 of them.
        let (b, s) = beam(40);
        let kept = [Beam::deflection_dof(40), Beam::deflection_dof(20)];
        let full = s.modes().unwrap().frequencies_hz();
        let error = |modes: usize| -> Vec<f64> {
            let r = craig_bampton(&s, &kept, modes).unwrap();
            r.structure.check("mass", "stiffness").unwrap();
            let reduced = r.structure.modes().unwrap().frequencies_hz();
            // From above: a Ritz reduction never lowers a frequency.
            (0..3).map(|m| reduced[m] / full[m] - 1.0).collect()
        };
        let (coarse, fine) = (error(8), error(20));
        for m in 0..3 {
            assert!(
                fine[m] > -1e-12 && fine[m] < 1e-6,
                "mode {}: {:e}",
                m + 1,
                fine[m]
            );
            assert!(
                fine[m] < coarse[m] / 4.0,
                "mode {}: {coarse:?} to {fine:?}",
                m + 1
            );
        }
        assert!((full[0] / b.exact_frequency_hz(1) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_requests_are_named() {
        let (_, s) = beam(4);
        let e = |kept: &[usize], modes| craig_bampton(&s, kept, modes).unwrap_err().0;
        assert!(e(&[], 2).contains("no DOF kept"));
        assert!(e(&[8], 2).contains("kept DOF 9 is not in 1 … 8"));
        assert!(e(&[6, 6], 2).contains("DOF 7 (w4) is kept twice"));
        assert!(e(&[6], 8).contains("the interior has 7 DOFs"));
    }
}
