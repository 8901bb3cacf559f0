//! Where Newton starts: the linear first-harmonic responses with every contact free or
//! stuck, and a solution of the same system with other harmonics carried over.

use super::{Balance, Kind};

impl Balance {
    /// Where each block of 2·nk coefficients starts in X: the bodies', then the contacts'
    /// force unknowns (stick laws).
    fn block_starts(&self) -> Vec<usize> {
        let bodies = self.bodies.iter().map(|b| b.at);
        bodies
            .chain(self.gaps.iter().filter_map(|g| g.lambda))
            .collect()
    }

    /// The coefficients `x` of `from`, a balance of the same system with other harmonics, in
    /// this balance's layout: each body's and contact force's harmonics copied where both keep
    /// them, zero where only this one does (a first-harmonic solution as the start of one with
    /// more harmonics).
    ///
    /// # Panics
    /// If the two balances do not solve the same bodies and contacts.
    pub fn lift(&self, from: &Balance, x: &[f64]) -> Vec<f64> {
        let (to_starts, from_starts) = (self.block_starts(), from.block_starts());
        assert_eq!(
            to_starts.len(),
            from_starts.len(),
            "balances of other systems"
        );
        let pairs: Vec<(usize, usize)> = from
            .aft
            .harmonics()
            .iter()
            .enumerate()
            .filter_map(|(k, h)| {
                let to = self.aft.harmonics().iter().position(|g| g == h)?;
                Some((k, to))
            })
            .collect();
        let mut out = vec![0.0; self.unknowns];
        for (&t, &f) in to_starts.iter().zip(&from_starts) {
            for &(k, l) in &pairs {
                out[t + 2 * l] = x[f + 2 * k];
                out[t + 2 * l + 1] = x[f + 2 * k + 1];
            }
        }
        out
    }

    /// Linear first-harmonic starts at Ω: every contact free of friction, and every contact
    /// stuck (Jenkins: its spring kt; true stick: a spring 10³ times the first body's k, with
    /// the force unknowns set to the spring's force).
    pub fn linear_guesses(&self, omega: f64) -> Vec<Vec<f64>> {
        let k_stuck = match self.kind {
            Kind::Jenkins(kt) => kt,
            // Stuck and closed: the tangential and the normal spring along the motion.
            Kind::Contact2d(kt, n) => {
                kt * n.cos_alpha * n.cos_alpha + n.kn_n_m * n.sin_alpha * n.sin_alpha
            }
            Kind::Stick => 1e3 * self.bodies[0].stiffness,
            Kind::Smooth => 0.0,
        };
        let mut out = vec![self.linear_guess(omega, 0.0)];
        if k_stuck > 0.0 && !self.gaps.is_empty() {
            out.push(self.linear_guess(omega, k_stuck));
        }
        out
    }

    /// The linear response at Ω with every contact a spring `k_gap` (0: free), by one solve of
    /// the balance with the contacts so replaced.
    fn linear_guess(&self, omega: f64, k_gap: f64) -> Vec<f64> {
        let m = self.unknowns();
        let zero = vec![0.0; m];
        let ev = self.evaluate_with(&zero, omega, Some(k_gap));
        let mut dx: Vec<f64> = ev.residual.iter().map(|v| -v).collect();
        match ev.jacobian.x.lu() {
            Some(lu) => {
                lu.solve(&mut dx);
                dx
            }
            None => zero,
        }
    }
}
