//! The one builder of state samples: what every time trace (CLI time histories, the explorer's
//! scope) records of the integrator at an instant.

use super::dynamics::Layout;
use super::integrator::Integrator;

/// The state of every body and contact at one instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Snapshot {
    /// Time [s].
    pub t_s: f64,
    /// Excitation phase θ [rad] (grows by 2π per period).
    pub theta_rad: f64,
    /// Displacement of each body [m].
    pub y_m: Vec<f64>,
    /// Velocity of each body [m/s].
    pub v_m_s: Vec<f64>,
    /// Relative velocity v_a − v_b of each contact [m/s].
    pub vrel_m_s: Vec<f64>,
    /// Friction force of each contact [N] (the constraint force when stuck).
    pub g_n: Vec<f64>,
}

impl Snapshot {
    /// The snapshot of `it` now.
    pub fn of<L: Layout>(it: &Integrator<L>) -> Self {
        let s = it.state();
        let d = it.dynamics();
        Snapshot {
            t_s: it.time_s(),
            theta_rad: it.theta_rad(),
            y_m: s.y.as_ref().to_vec(),
            v_m_s: s.v.as_ref().to_vec(),
            vrel_m_s: (0..d.contacts())
                .map(|c| d.relative_velocity(s, c))
                .collect(),
            g_n: it.eval_now().g.as_ref().to_vec(),
        }
    }
}
