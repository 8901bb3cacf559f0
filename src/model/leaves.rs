//! Leaves of a system: bodies no contact touches, each held by one linear coupling to one
//! other body of its sector (a matrix blade's modal bodies on their contact body). Their
//! equations are linear in themselves and their host alone, so the harmonic balance condenses
//! them onto the host in each solve, and a stability analysis may hold the fast ones
//! quasi-static ([`System::holding_static`]).

use super::system::{Body, Coupling, System};

impl System {
    /// Per body, the body it is a leaf of: a body no contact touches, held by exactly one
    /// linear coupling to a body of its own sector that is not such a body itself.
    pub fn leaf_hosts(&self) -> Vec<Option<usize>> {
        let n = self.bodies.len();
        let mut touched = vec![false; n];
        for c in &self.contacts {
            touched[c.a] = true;
            touched[c.b] = true;
        }
        let mut held: Vec<Vec<usize>> = vec![Vec::new(); n];
        for c in &self.couplings {
            if c.stiffness_n_m != 0.0 || c.damping_ns_m != 0.0 {
                held[c.a].push(c.b);
                held[c.b].push(c.a);
            }
        }
        let candidate = |b: usize| !touched[b] && held[b].len() == 1;
        let sector = &self.sectors.of_body;
        (0..n)
            .map(|b| {
                let host = *held[b].first()?;
                (candidate(b) && !candidate(host) && host != b && sector[host] == sector[b])
                    .then_some(host)
            })
            .collect()
    }

    /// Per body, a leaf's natural frequency with its host held [rad/s]: √((κ + k)/m) of its
    /// own ground stiffness κ, its coupling's k and its mass (`None` for a body that is no
    /// leaf).
    pub fn leaf_frequencies(&self) -> Vec<Option<f64>> {
        let hosts = self.leaf_hosts();
        (0..self.bodies.len())
            .map(|body| {
                let k = self.leaf_coupling(body, hosts[body]?)?.stiffness_n_m;
                let b = &self.bodies[body];
                Some(((b.stiffness_n_m + k) / b.mass_kg).max(0.0).sqrt())
            })
            .collect()
    }

    fn leaf_coupling(&self, body: usize, host: usize) -> Option<&Coupling> {
        self.couplings
            .iter()
            .find(|c| (c.a == body && c.b == host) || (c.b == body && c.a == host))
    }

    /// The system with the leaves marked in `hold` held quasi-static: each such leaf and its
    /// coupling replaced by the leaf's dynamic stiffness seen from its host, z − z²/S with
    /// z = k + cs (the coupling), S = κ + k + (d + c)s + ms² (the leaf with its host held),
    /// to second order in s — a spring k·κ/S₀, a damper c − 2kc/S₀ + k²S₁/S₀² and a mass
    /// k²m/S₀² − (c − kS₁/S₀)²/S₀ added to the host (S₀ = κ + k, S₁ = d + c), exact to
    /// O((s/ω)⁴) where the leaf's frequency ω is far above the motion's; its forcing dropped
    /// (the held system serves linearisations about a given motion). Also, per body of the
    /// new system, its index in this one. The other bodies keep their order.
    pub fn holding_static(&self, hold: &[bool]) -> (System, Vec<usize>) {
        let hosts = self.leaf_hosts();
        let drop: Vec<bool> = (0..self.bodies.len())
            .map(|b| hold.get(b).copied().unwrap_or(false) && hosts[b].is_some())
            .collect();
        let kept: Vec<usize> = (0..self.bodies.len()).filter(|&b| !drop[b]).collect();
        let mut new_index = vec![usize::MAX; self.bodies.len()];
        for (i, &b) in kept.iter().enumerate() {
            new_index[b] = i;
        }
        let mut bodies: Vec<Body> = kept.iter().map(|&b| self.bodies[b]).collect();
        let mut couplings = Vec::new();
        let mut of_coupling = Vec::new();
        for (i, c) in self.couplings.iter().enumerate() {
            let leaf = [c.a, c.b].into_iter().find(|&b| drop[b]);
            match leaf {
                Some(leaf) => {
                    let host = if c.a == leaf { c.b } else { c.a };
                    let body = &self.bodies[leaf];
                    let (k, c_s) = (c.stiffness_n_m, c.damping_ns_m);
                    let (kappa, d) = (body.stiffness_n_m, body.damping_ns_m);
                    let s0 = kappa + k;
                    let s1 = d + c_s;
                    let held = &mut bodies[new_index[host]];
                    held.stiffness_n_m += k * kappa / s0;
                    held.damping_ns_m += c_s - 2.0 * k * c_s / s0 + k * k * s1 / (s0 * s0);
                    held.mass_kg +=
                        k * k * body.mass_kg / (s0 * s0) - (c_s - k * s1 / s0).powi(2) / s0;
                }
                None => {
                    couplings.push(Coupling {
                        a: new_index[c.a],
                        b: new_index[c.b],
                        ..*c
                    });
                    of_coupling.push(self.sectors.of_coupling[i]);
                }
            }
        }
        let mut sectors = self.sectors.clone();
        sectors.of_body = kept.iter().map(|&b| self.sectors.of_body[b]).collect();
        sectors.of_coupling = of_coupling;
        let held = System {
            bodies,
            couplings,
            contacts: (self.contacts.iter())
                .map(|c| super::system::Contact {
                    a: new_index[c.a],
                    b: new_index[c.b],
                    ..*c
                })
                .collect(),
            forcing: (self.forcing.iter())
                .filter(|f| !drop[f.body])
                .map(|f| super::system::Forcing {
                    body: new_index[f.body],
                    ..*f
                })
                .collect(),
            friction: self.friction,
            sectors,
        };
        (held, kept)
    }
}

#[cfg(test)]
mod tests {
    use crate::model::params::Params;
    use crate::model::topology;
    use nalgebra::{Complex, DMatrix};

    /// The held system's receptance at a contact body is the whole system's to fourth order
    /// in the frequency (statically exact).
    #[test]
    fn a_held_leaf_is_its_low_frequency_equivalent() {
        let mut p = Params::default();
        for (k, v) in [("blade", "beam"), ("beam_modes", "8"), ("rayleigh_a", "3")] {
            p.set(k, v).unwrap();
        }
        let system = topology::build(&p);
        let hosts = system.leaf_hosts();
        let leaves: Vec<usize> = (0..system.dof()).filter(|&b| hosts[b].is_some()).collect();
        assert_eq!(leaves.len(), 16, "8 modal bodies a blade");
        // Hold the upper half of each blade's modes.
        let frequencies = system.leaf_frequencies();
        let freq: Vec<f64> = leaves.iter().map(|&b| frequencies[b].unwrap()).collect();
        let mut sorted = freq.clone();
        sorted.sort_by(f64::total_cmp);
        let cut = sorted[8];
        let hold: Vec<bool> = (frequencies.iter())
            .map(|f| f.is_some_and(|f| f >= cut))
            .collect();
        let (held, kept) = system.holding_static(&hold);
        assert_eq!(held.dof(), system.dof() - 8);
        assert_eq!(kept[0], 0);
        let receptance = |s: &crate::model::System, w: f64| {
            let (m, d, k) = s.linear_matrices();
            let a = k.map(|v| Complex::new(v, 0.0)) - m.map(|v| Complex::new(v * w * w, 0.0))
                + d.map(|v| Complex::new(0.0, w * v));
            let inv = a.try_inverse().unwrap();
            DMatrix::from_fn(2, 2, |i, j| inv[(i, j)])
        };
        // The error falls as the fourth power of the frequency, (2w)⁴/w⁴ = 16 (measured at
        // 0.2 % and 0.4 % of the lowest held frequency: 4.6e-9 and 8.0e-8, 17.2 times).
        let error = |w: f64| {
            let (whole, part) = (receptance(&system, w), receptance(&held, w));
            (whole[(0, 0)] - part[(0, 0)]).norm() / whole[(0, 0)].norm()
        };
        let (e1, e2) = (error(0.002 * cut), error(0.004 * cut));
        assert!(e1 < 1e-8, "{e1:e}");
        assert!(e2 / e1 > 12.0 && e2 / e1 < 20.0, "{e1:e}, {e2:e}");
    }
}
