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
//! damping αM + βK has the same pattern. Modal damping (ratios ζ of the blade's natural modes,
//! D = M Φ diag(2ζω) Φᵀ M) is full in these coordinates: a damper between every pair of
//! bodies, exact, but then no modal body hangs on the contact body alone and the balance
//! solves the blade whole. A force at DOF f enters body j as T_fj times it.

use nalgebra::DMatrix;

use super::{Structure, StructureError};
use crate::model::system::{Body, Coupling, Forcing};

/// Rayleigh damping D = α M + β K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rayleigh {
    /// α [1/s].
    pub alpha_per_s: f64,
    /// β [s].
    pub beta_s: f64,
}

/// A blade's damping: Rayleigh's and, added to it, ratios of its natural modes.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeDamping {
    /// D = α M + β K.
    pub rayleigh: Rayleigh,
    /// ζ of the natural modes, lowest first, the last for every higher mode (none: no modal
    /// damping): D adds M Φ diag(2ζᵢωᵢ) Φᵀ M, Φ the mass-normalised modes.
    pub modal_ratios: Vec<f64>,
}

impl BladeDamping {
    /// Rayleigh damping alone.
    pub fn rayleigh(rayleigh: Rayleigh) -> Self {
        BladeDamping {
            rayleigh,
            modal_ratios: Vec::new(),
        }
    }

    /// The modal part of D for `s` (its modes), `None` without modal ratios; an error where
    /// the mass is not positive definite.
    pub fn modal_matrix(&self, s: &Structure) -> Result<Option<DMatrix<f64>>, StructureError> {
        let Some(&last) = self.modal_ratios.last() else {
            return Ok(None);
        };
        if self.modal_ratios.iter().all(|&z| z == 0.0) {
            return Ok(None);
        }
        let modes = s
            .modes()
            .ok_or_else(|| StructureError("the mass matrix is not positive definite".into()))?;
        // 2ζᵢωᵢ of mode i, the last ratio for every mode beyond the list.
        let rates = nalgebra::DVector::from_fn(s.dof(), |i, _| {
            let zeta = self.modal_ratios.get(i).copied().unwrap_or(last);
            2.0 * zeta * modes.omega_sq[i].max(0.0).sqrt()
        });
        let m_phi = &s.mass * &modes.shapes;
        let d = &m_phi * DMatrix::from_diagonal(&rates) * m_phi.transpose();
        Ok(Some((&d + d.transpose()) * 0.5))
    }
}

/// A blade in contact coordinates (see the module docs): bodies and couplings as the system
/// has them, with indices local to the blade.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeBodies {
    /// Body 0 the contact DOF (the blade's head), then one per held-contact mode (mass 1, its
    /// coordinate mass-normalised; ground stiffness and damping of any sign).
    pub bodies: Vec<Body>,
    /// Springs and dampers between the bodies (local indices).
    pub couplings: Vec<Coupling>,
    /// The force on each body per newton at the forcing DOF.
    pub forcing: Vec<f64>,
}

impl BladeBodies {
    /// A blade of one body `head`, forced at it (the paper's one-mode blade).
    pub fn one(head: Body) -> Self {
        BladeBodies {
            bodies: vec![head],
            couplings: Vec::new(),
            forcing: vec![1.0],
        }
    }

    /// The same blade with its stiffness scaled by `scale` (a mistuned blade's 1 + δ): every
    /// spring of it, to ground and between its bodies; masses and damping as they were.
    pub fn scaled(&self, scale: f64) -> Self {
        BladeBodies {
            bodies: (self.bodies.iter())
                .map(|b| Body {
                    stiffness_n_m: b.stiffness_n_m * scale,
                    ..*b
                })
                .collect(),
            couplings: (self.couplings.iter())
                .map(|c| Coupling {
                    stiffness_n_m: c.stiffness_n_m * scale,
                    ..*c
                })
                .collect(),
            forcing: self.forcing.clone(),
        }
    }

    /// Adds the blade to a system whose body `head` is already its head: its modal bodies,
    /// its springs and its forcing (F0 = `f0_n`, delayed by `delay_turns`).
    pub fn attach(
        &self,
        head: usize,
        bodies: &mut Vec<Body>,
        couplings: &mut Vec<Coupling>,
        forcing: &mut Vec<Forcing>,
        f0_n: f64,
        delay_turns: f64,
    ) {
        let first = bodies.len();
        let global = |l: usize| if l == 0 { head } else { first + l - 1 };
        bodies.extend(&self.bodies[1..]);
        for (l, &w) in self.forcing.iter().enumerate() {
            if w != 0.0 || l == 0 {
                forcing.push(Forcing {
                    body: global(l),
                    amplitude_n: f0_n * w,
                    delay_turns,
                });
            }
        }
        couplings.extend(self.couplings.iter().map(|c| Coupling {
            a: global(c.a),
            b: global(c.b),
            ..*c
        }));
    }
}

/// The blade `s` in contact coordinates for the contact DOF `contact` and the forcing DOF
/// `force` (0-based), with damping `damping`; also T, the blade's DOFs from the bodies'
/// coordinates (DOFs × bodies).
pub fn contact_coordinates(
    s: &Structure,
    contact: usize,
    force: usize,
    damping: &BladeDamping,
) -> Result<(BladeBodies, DMatrix<f64>), StructureError> {
    let modal = damping.modal_matrix(s)?;
    let damping = damping.rayleigh;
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
        bodies.push(Body {
            mass_kg: mass(i),
            stiffness_n_m: row,
            damping_ns_m: damping.alpha_per_s * mass(i) + damping.beta_s * row,
        });
    }
    let mut couplings: Vec<Coupling> = (1..n)
        .filter(|&j| k_c[j] != 0.0)
        .map(|j| Coupling {
            a: 0,
            b: j,
            stiffness_n_m: -k_c[j],
            damping_ns_m: -damping.beta_s * k_c[j],
        })
        .collect();
    if let Some(d) = modal {
        add_dampers(&mut bodies, &mut couplings, &(t.transpose() * d * &t));
    }
    let forcing = t.row(force).iter().copied().collect();
    Ok((
        BladeBodies {
            bodies,
            couplings,
            forcing,
        },
        t,
    ))
}

/// Adds the damping matrix `d` (in the bodies' coordinates) as dampers: each body's row sum to
/// ground, and −d_ij between bodies i and j (into their spring where there is one), entries
/// below 1e-13 of the largest left out (rounding of a product that is zero).
fn add_dampers(bodies: &mut [Body], couplings: &mut Vec<Coupling>, d: &DMatrix<f64>) {
    let n = bodies.len();
    let cut = 1e-13 * d.amax();
    for (i, body) in bodies.iter_mut().enumerate() {
        body.damping_ns_m += (0..n)
            .filter(|&j| d[(i, j)].abs() > cut || i == j)
            .map(|j| d[(i, j)])
            .sum::<f64>();
    }
    for i in 0..n {
        for j in i + 1..n {
            if d[(i, j)].abs() <= cut {
                continue;
            }
            match couplings.iter_mut().find(|c| (c.a, c.b) == (i, j)) {
                Some(c) => c.damping_ns_m -= d[(i, j)],
                None => couplings.push(Coupling {
                    a: i,
                    b: j,
                    stiffness_n_m: 0.0,
                    damping_ns_m: -d[(i, j)],
                }),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::beam::Beam;
    use super::*;
    use crate::model::friction::{Friction, Law};
    use crate::model::system::{Seam, Sectors, System};
    use nalgebra::{Complex, DVector};

    /// The bodies' M, D, K, assembled by the system.
    fn assembled(b: &BladeBodies) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let mut system = System {
            bodies: b.bodies.clone(),
            couplings: b.couplings.clone(),
            contacts: Vec::new(),
            forcing: Vec::new(),
            friction: Friction::new(Law::Coulomb, 0.0, 0.0),
            sectors: Sectors {
                count: 1,
                of_body: Vec::new(),
                of_contact: Vec::new(),
                of_coupling: Vec::new(),
                seam: Seam::Open,
            },
        };
        system.sectors = Sectors::single(&system);
        system.linear_matrices()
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
        let (b, t) = contact_coordinates(
            &s,
            tip,
            Beam::deflection_dof(3),
            &BladeDamping::rayleigh(damping),
        )
        .unwrap();
        let (m, d, k) = assembled(&b);
        let t = &t;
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
        let (b, _) = contact_coordinates(&s, tip, mid, &BladeDamping::rayleigh(damping)).unwrap();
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
