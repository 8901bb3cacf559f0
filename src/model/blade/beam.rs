//! The beam blade built in: a clamped–free Euler–Bernoulli beam of cubic Hermite elements with
//! consistent mass, bending in one plane.
//!
//! Nodes 0 … n along the beam, node 0 clamped (the root), node n the tip. Each free node i has
//! two DOFs, its deflection `w{i}` [m] and its rotation `r{i}` [rad], in that order: node i's
//! deflection is DOF 2(i − 1) (0-based), its rotation DOF 2(i − 1) + 1. Element e (length
//! l = L/n) has the stiffness EI/l³·[12, 6l, −12, 6l; …] and the consistent mass
//! ρAl/420·[156, 22l, 54, −13l; …] (Przemieniecki).

use nalgebra::DMatrix;

use super::Structure;

/// β_n L of a clamped–free beam's first bending modes (roots of cos βL cosh βL = −1).
pub const CANTILEVER_BETA_L: [f64; 5] = [
    1.875_104_068_711_961,
    4.694_091_132_974_175,
    7.854_757_438_237_613,
    10.995_540_734_875_467,
    14.137_168_391_046_47,
];

/// A rectangular clamped–free beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beam {
    /// Length L [m].
    pub length_m: f64,
    /// Width b [m] (the cross-section's side along the bending axis).
    pub width_m: f64,
    /// Thickness h [m] (the side in the bending direction: I = b h³/12).
    pub thickness_m: f64,
    /// Young's modulus E [Pa].
    pub youngs_pa: f64,
    /// Density ρ [kg/m³].
    pub density_kg_m3: f64,
    /// Number of elements n.
    pub elements: usize,
}

impl Default for Beam {
    /// A steel blade 200 mm long, 94 × 5.4 mm, in 10 elements: seen at its tip, its first
    /// bending mode is the paper's blade (112.8 Hz against 112.5; a cantilever's first mode
    /// has a quarter of its mass at the tip, 0.199 kg against m1 = 0.2 kg).
    fn default() -> Self {
        Beam {
            length_m: 0.2,
            width_m: 0.094,
            thickness_m: 5.4e-3,
            youngs_pa: 2.1e11,
            density_kg_m3: 7850.0,
            elements: 10,
        }
    }
}

impl Beam {
    /// Bending stiffness EI [N m²].
    pub fn bending_stiffness_n_m2(&self) -> f64 {
        self.youngs_pa * self.width_m * self.thickness_m.powi(3) / 12.0
    }

    /// Mass per length ρA [kg/m].
    pub fn mass_per_length_kg_m(&self) -> f64 {
        self.density_kg_m3 * self.width_m * self.thickness_m
    }

    /// The Euler–Bernoulli closed form of the n-th (1-based, n ≤ 5) bending frequency [Hz]:
    /// ω_n = (β_n L)²/L² · √(EI/ρA).
    pub fn exact_frequency_hz(&self, n: usize) -> f64 {
        let bl = CANTILEVER_BETA_L[n - 1];
        bl * bl / (self.length_m * self.length_m)
            * (self.bending_stiffness_n_m2() / self.mass_per_length_kg_m()).sqrt()
            / std::f64::consts::TAU
    }

    /// The 0-based index of node `node`'s deflection DOF (nodes 1 … n; the tip is n).
    pub fn deflection_dof(node: usize) -> usize {
        2 * (node - 1)
    }

    /// The assembled structure: 2n DOFs `w1, r1, …, wn, rn` (the root's two are clamped).
    pub fn structure(&self) -> Structure {
        let n = self.elements;
        let l = self.length_m / n as f64;
        let ei = self.bending_stiffness_n_m2();
        let rho_a = self.mass_per_length_kg_m();
        let ke = DMatrix::from_row_slice(
            4,
            4,
            &[
                12.0,
                6.0 * l,
                -12.0,
                6.0 * l,
                6.0 * l,
                4.0 * l * l,
                -6.0 * l,
                2.0 * l * l,
                -12.0,
                -6.0 * l,
                12.0,
                -6.0 * l,
                6.0 * l,
                2.0 * l * l,
                -6.0 * l,
                4.0 * l * l,
            ],
        ) * (ei / l.powi(3));
        let me = DMatrix::from_row_slice(
            4,
            4,
            &[
                156.0,
                22.0 * l,
                54.0,
                -13.0 * l,
                22.0 * l,
                4.0 * l * l,
                13.0 * l,
                -3.0 * l * l,
                54.0,
                13.0 * l,
                156.0,
                -22.0 * l,
                -13.0 * l,
                -3.0 * l * l,
                -22.0 * l,
                4.0 * l * l,
            ],
        ) * (rho_a * l / 420.0);
        let dof = 2 * n;
        let (mut mass, mut stiffness) = (DMatrix::zeros(dof, dof), DMatrix::zeros(dof, dof));
        for e in 0..n {
            // Element e joins node e (DOFs 2e − 2, 2e − 1; none for the root) and node e + 1.
            let global = |local: usize| -> Option<usize> { (2 * e + local).checked_sub(2) };
            for a in 0..4 {
                for b in 0..4 {
                    if let (Some(i), Some(j)) = (global(a), global(b)) {
                        mass[(i, j)] += me[(a, b)];
                        stiffness[(i, j)] += ke[(a, b)];
                    }
                }
            }
        }
        let dof_names = (1..=n)
            .flat_map(|i| [format!("w{i}"), format!("r{i}")])
            .collect();
        Structure {
            mass,
            stiffness,
            dof_names,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequencies_converge_to_euler_bernoulli() {
        // Cubic Hermite elements with consistent mass converge like h⁴ from above.
        let mut errors = Vec::new();
        for n in [2, 5, 10, 20] {
            let beam = Beam {
                elements: n,
                ..Beam::default()
            };
            let s = beam.structure();
            s.check("mass", "stiffness").unwrap();
            let f = s.modes().unwrap().frequencies_hz();
            let modes = 3.min(f.len());
            let e: Vec<f64> = (0..modes)
                .map(|i| f[i] / beam.exact_frequency_hz(i + 1) - 1.0)
                .collect();
            assert!(e.iter().all(|&x| x > -1e-10), "from above: {e:?} at {n}");
            errors.push(e);
        }
        // Mode 1 at 10 elements within 1e-4 (the bar; it is far inside).
        assert!(
            errors[2][0] < 1e-6,
            "mode 1 at 10 elements: {:e}",
            errors[2][0]
        );
        for m in 0..3 {
            assert!(errors[3][m] < 1e-4, "mode {} at 20 elements", m + 1);
        }
        // Each refinement shrinks the error (mode 1: 2 → 5 → 10 → 20 elements).
        for w in errors.windows(2) {
            assert!(w[1][0] < w[0][0] / 10.0 || w[1][0] < 1e-12);
        }
    }

    #[test]
    fn a_rigid_tip_load_bends_the_beam_by_pl3_over_3ei() {
        // Static check of K: a unit tip force deflects the tip by L³/(3EI) exactly (cubic
        // elements hold the cantilever's cubic deflection).
        let beam = Beam::default();
        let s = beam.structure();
        let mut f = nalgebra::DVector::zeros(s.dof());
        f[Beam::deflection_dof(beam.elements)] = 1.0;
        let u = s.stiffness.clone().lu().solve(&f).unwrap();
        let exact = beam.length_m.powi(3) / (3.0 * beam.bending_stiffness_n_m2());
        assert!((u[Beam::deflection_dof(beam.elements)] / exact - 1.0).abs() < 1e-12);
    }

    #[test]
    fn one_element_carries_the_consistent_tip_mass() {
        // One element with its root clamped: the tip's translational mass is 156/420 ρA l and
        // its rotational one 4l²/420 ρA l (the element matrix's free block).
        let beam = Beam {
            elements: 1,
            ..Beam::default()
        };
        let s = beam.structure();
        let (rho_al, l) = (beam.mass_per_length_kg_m() * beam.length_m, beam.length_m);
        assert!((s.mass[(0, 0)] / (156.0 / 420.0 * rho_al) - 1.0).abs() < 1e-14);
        assert!((s.mass[(1, 1)] / (4.0 * l * l / 420.0 * rho_al) - 1.0).abs() < 1e-14);
        assert!((s.mass[(0, 1)] / (-22.0 * l / 420.0 * rho_al) - 1.0).abs() < 1e-14);
    }
}
