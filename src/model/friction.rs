//! Friction laws s(v): the friction force of a contact is g = Ft·s(v), v the relative velocity.

/// The friction law of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// Coulomb with true stick (eq. 9): |g| = Ft while slipping; a stuck contact has v = 0
    /// exactly and carries whatever force within ±Ft keeps it stuck.
    Coulomb,
    /// Plain sign function, s(0) = 0, as the paper's fixed-step RK4 evaluated eq. 9;
    /// it chatters around v = 0.
    Sign,
    /// Modified Coulomb (eq. 10): s = v/vr for |v| < vr, sign(v) above. vr = 0 is Coulomb with stick.
    Modified,
    /// Smooth saturating s = (2/π)·atan(π v / (2 vr)): slope 1/vr at v = 0, like `modified`.
    Atan,
    /// Smooth saturating s = tanh(v / vr): slope 1/vr at v = 0.
    Tanh,
    /// Jenkins element (elastic dry friction): a tangential spring kt in series with a Coulomb
    /// slider. While the slider sticks the contact force is kt·(u − w), u the contact's
    /// relative displacement and w the slider's; it slips, at force ±Ft, once |kt·(u − w)|
    /// reaches Ft, and sticks again when the relative velocity changes sign.
    Jenkins,
}

impl Law {
    /// Every parameter value of `law`, in the order the explorer's `f` cycles them.
    pub const WORDS: &'static [&'static str] =
        &["coulomb", "sign", "modified", "atan", "tanh", "jenkins"];

    /// The parameter value naming this law.
    pub fn name(self) -> &'static str {
        match self {
            Law::Coulomb => "coulomb",
            Law::Sign => "sign",
            Law::Modified => "modified",
            Law::Atan => "atan",
            Law::Tanh => "tanh",
            Law::Jenkins => "jenkins",
        }
    }

    /// The law named `name`, if any.
    pub fn from_name(name: &str) -> Option<Law> {
        Some(match name {
            "coulomb" => Law::Coulomb,
            "sign" => Law::Sign,
            "modified" => Law::Modified,
            "atan" => Law::Atan,
            "tanh" => Law::Tanh,
            "jenkins" => Law::Jenkins,
            _ => return None,
        })
    }

    /// Whether the law reads the velocity scale `vr` (modified, atan, tanh).
    pub fn reads_velocity_scale(self) -> bool {
        matches!(self, Law::Modified | Law::Atan | Law::Tanh)
    }

    /// Whether the law cannot work without a velocity scale vr > 0 (atan, tanh).
    pub fn needs_velocity_scale(self) -> bool {
        matches!(self, Law::Atan | Law::Tanh)
    }

    /// The next law in [`Law::WORDS`] order, wrapping: every law, Jenkins included.
    pub fn next(self) -> Law {
        let i = Law::WORDS
            .iter()
            .position(|n| *n == self.name())
            .expect("every law has its word");
        Law::from_name(Law::WORDS[(i + 1) % Law::WORDS.len()]).expect("a law's word")
    }
}

/// A friction law with its velocity scale, ready to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    law: Law,
    vr_m_s: f64,
    rise_s_m: f64,
    /// 1/vr [s/m] (0 when vr = 0), so the hot loop multiplies instead of dividing.
    inv_vr: f64,
    /// Tangential contact stiffness kt of the Jenkins law [N/m] (0 for the other laws).
    kt_n_m: f64,
}

impl Friction {
    /// A law with its critical velocity vr [m/s] and rise [s/m].
    pub fn new(law: Law, vr_m_s: f64, rise_s_m: f64) -> Self {
        let inv_vr = if vr_m_s > 0.0 { 1.0 / vr_m_s } else { 0.0 };
        Friction {
            law,
            vr_m_s,
            rise_s_m,
            inv_vr,
            kt_n_m: 0.0,
        }
    }

    /// The Jenkins law with tangential contact stiffness `kt_n_m` [N/m] (other laws ignore it).
    pub fn with_tangential_stiffness(mut self, kt_n_m: f64) -> Self {
        if self.law == Law::Jenkins {
            self.kt_n_m = kt_n_m;
        }
        self
    }

    /// The law.
    pub fn law(&self) -> Law {
        self.law
    }

    /// Tangential contact stiffness of the Jenkins law [N/m]; `None` for the other laws.
    pub fn tangential_stiffness(&self) -> Option<f64> {
        (self.law == Law::Jenkins).then_some(self.kt_n_m)
    }

    /// Critical velocity / velocity scale vr [m/s].
    pub fn vr_m_s(&self) -> f64 {
        self.vr_m_s
    }

    /// Relative change of slip force per m/s of slip above vr [s/m] (§4's linear rise or fall).
    pub fn rise_s_m(&self) -> f64 {
        self.rise_s_m
    }

    /// Whether the law needs true stick handling (Coulomb, or modified with vr = 0).
    pub fn has_stick(&self) -> bool {
        matches!(self.law, Law::Coulomb) || (self.law == Law::Modified && self.vr_m_s == 0.0)
    }

    /// Whether the force jumps at v = 0 (Coulomb with stick, plain sign, modified with vr = 0)
    /// or is no function of v at all (Jenkins, whose force has a memory): the laws a
    /// fixed-step integrator cannot resolve without event handling.
    pub fn jumps_at_zero(&self) -> bool {
        self.has_stick() || matches!(self.law, Law::Sign | Law::Jenkins)
    }

    /// Multiplier of the slip force for |v| above the threshold `v_on`: 1 + rise·(|v| − v_on),
    /// never below 0.
    #[inline(always)]
    fn rise_factor(&self, speed: f64, v_on: f64) -> f64 {
        if self.rise_s_m == 0.0 {
            1.0
        } else {
            (1.0 + self.rise_s_m * (speed - v_on).max(0.0)).max(0.0)
        }
    }

    /// Magnitude of s for a Coulomb contact slipping at `speed` ≥ 0: 1 + rise·speed (≥ 0).
    #[inline(always)]
    pub fn coulomb_slip(&self, speed: f64) -> f64 {
        self.rise_factor(speed, 0.0)
    }

    /// s(v) for a slipping contact, dimensionless, so that g = Ft·s(v).
    /// For the stick laws this is the slip branch: sign(v)·(1 + rise·|v|).
    #[inline(always)]
    pub fn s(&self, v: f64) -> f64 {
        let speed = v.abs();
        match self.law {
            Law::Coulomb | Law::Sign | Law::Jenkins => sign0(v) * self.rise_factor(speed, 0.0),
            Law::Modified => {
                if speed < self.vr_m_s {
                    v * self.inv_vr
                } else {
                    sign0(v) * self.rise_factor(speed, self.vr_m_s)
                }
            }
            Law::Atan => {
                let k = std::f64::consts::FRAC_PI_2 * self.inv_vr;
                std::f64::consts::FRAC_2_PI * (k * v).atan() * self.rise_factor(speed, self.vr_m_s)
            }
            Law::Tanh => (v * self.inv_vr).tanh() * self.rise_factor(speed, self.vr_m_s),
        }
    }

    /// d(rise factor)/d|v| above the threshold `v_on`: `rise` while the factor is positive.
    fn rise_slope(&self, speed: f64, v_on: f64) -> f64 {
        if self.rise_s_m != 0.0 && speed > v_on && 1.0 + self.rise_s_m * (speed - v_on) > 0.0 {
            self.rise_s_m
        } else {
            0.0
        }
    }

    /// ds/dv [s/m] of the slip branch [`Friction::s`] at `v` (for v = 0 under the jumping laws,
    /// where it is unbounded, the slope of the branch beside it).
    pub fn ds_dv(&self, v: f64) -> f64 {
        let speed = v.abs();
        let sg = sign0(v);
        match self.law {
            Law::Coulomb | Law::Sign | Law::Jenkins => self.rise_slope(speed, 0.0),
            Law::Modified => {
                if speed < self.vr_m_s {
                    self.inv_vr
                } else {
                    self.rise_slope(speed, self.vr_m_s)
                }
            }
            Law::Atan => {
                let k = std::f64::consts::FRAC_PI_2 * self.inv_vr;
                let base = std::f64::consts::FRAC_2_PI * (k * v).atan();
                std::f64::consts::FRAC_2_PI * k / (1.0 + (k * v).powi(2))
                    * self.rise_factor(speed, self.vr_m_s)
                    + base * sg * self.rise_slope(speed, self.vr_m_s)
            }
            Law::Tanh => {
                let t = (v * self.inv_vr).tanh();
                (1.0 - t * t) * self.inv_vr * self.rise_factor(speed, self.vr_m_s)
                    + t * sg * self.rise_slope(speed, self.vr_m_s)
            }
        }
    }

    /// Slope ds/dv at v = 0 [s/m] for the smooth laws (the stiffest friction slope is Ft·this);
    /// `None` for the stick and sign laws, whose slope is unbounded.
    pub fn slope_at_zero(&self) -> Option<f64> {
        match self.law {
            Law::Modified | Law::Atan | Law::Tanh if self.vr_m_s > 0.0 => Some(1.0 / self.vr_m_s),
            _ => None,
        }
    }
}

/// sign(v) with sign(0) = 0.
#[inline(always)]
pub fn sign0(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(law: Law, vr: f64) -> Friction {
        Friction::new(law, vr, 0.0)
    }

    #[test]
    fn laws_saturate_at_one_and_are_odd() {
        for law in [Law::Modified, Law::Atan, Law::Tanh, Law::Sign] {
            let fr = f(law, 0.5);
            assert!((fr.s(100.0) - 1.0).abs() < 0.01, "{law:?}");
            assert_eq!(fr.s(-0.3), -fr.s(0.3), "{law:?}");
            assert_eq!(fr.s(0.0), 0.0, "{law:?}");
        }
    }

    #[test]
    fn smooth_laws_share_the_slope_one_over_vr() {
        let h = 1e-7;
        for law in [Law::Modified, Law::Atan, Law::Tanh] {
            let fr = f(law, 0.2);
            let slope = fr.s(h) / h;
            assert!((slope - 5.0).abs() < 1e-4, "{law:?}: {slope}");
        }
    }

    #[test]
    fn rise_raises_force_above_vr_only() {
        let fr = Friction::new(Law::Modified, 0.1, 0.5);
        assert_eq!(fr.s(0.05), 0.5);
        assert!((fr.s(1.1) - 1.5).abs() < 1e-12);
        let fall = Friction::new(Law::Modified, 0.1, -2.0);
        assert_eq!(fall.s(5.0), 0.0, "falling force is clamped at zero");
    }

    #[test]
    fn slope_matches_finite_differences_for_every_law() {
        for law in [Law::Modified, Law::Atan, Law::Tanh, Law::Coulomb] {
            for rise in [0.0, 0.4, -0.3] {
                let fr = Friction::new(law, 0.2, rise);
                for v in [-1.3, -0.15, 0.05, 0.3, 2.0] {
                    let h = 1e-7;
                    let fd = (fr.s(v + h) - fr.s(v - h)) / (2.0 * h);
                    assert!(
                        (fr.ds_dv(v) - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                        "{law:?} rise {rise} v {v}: {} vs {fd}",
                        fr.ds_dv(v)
                    );
                }
            }
        }
    }

    #[test]
    fn modified_with_zero_vr_is_coulomb_with_stick() {
        assert!(f(Law::Modified, 0.0).has_stick());
        assert!(!f(Law::Modified, 0.1).has_stick());
        assert!(f(Law::Coulomb, 0.1).has_stick());
        assert!(!f(Law::Sign, 0.0).has_stick());
    }
}
