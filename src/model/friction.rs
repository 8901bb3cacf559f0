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
    /// A 2-D friction contact inclined at the angle α to the blades' motion: the Jenkins
    /// element along the contact plane (tangential u cos α) under a normal load that follows
    /// the motion, N = max(0, n0 + kn·u sin α); slip limit μN, open (no force) at N = 0.
    Contact2d,
}

impl Law {
    /// Every parameter value of `law`, in the order the explorer's `f` cycles them.
    pub const WORDS: &'static [&'static str] = &[
        "coulomb",
        "sign",
        "modified",
        "atan",
        "tanh",
        "jenkins",
        "contact2d",
    ];

    /// The parameter value naming this law.
    pub fn name(self) -> &'static str {
        match self {
            Law::Coulomb => "coulomb",
            Law::Sign => "sign",
            Law::Modified => "modified",
            Law::Atan => "atan",
            Law::Tanh => "tanh",
            Law::Jenkins => "jenkins",
            Law::Contact2d => "contact2d",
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
            "contact2d" => Law::Contact2d,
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

/// The normal side of a 2-D contact ([`Law::Contact2d`]): the contact plane inclined at α to
/// the blades' motion, so that a relative displacement u (measured from the preloaded rest
/// state) slides u_t = u cos α along the plane and presses u_n = u sin α into it.
///
/// Normal load N = max(0, n0 + kn·u_n), slip limit μN; the force on the blades' direction is
/// g = T cos α + (N − n0) sin α (T the tangential force), −g on a contact's body a, +g on b.
/// Each contact's rest slip force μ·n0 is its `ft_n`, so n0 = ft_n/μ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Normal {
    /// Normal contact stiffness kn [N/m].
    pub kn_n_m: f64,
    /// Friction coefficient μ (> 0).
    pub mu: f64,
    /// cos α and sin α of the contact angle.
    pub cos_alpha: f64,
    /// See `cos_alpha`.
    pub sin_alpha: f64,
}

impl Normal {
    /// The normal side of a contact at angle `alpha_deg` [deg], stiffness `kn_n_m`, friction
    /// coefficient `mu`.
    pub fn new(kn_n_m: f64, mu: f64, alpha_deg: f64) -> Self {
        let (sin_alpha, cos_alpha) = alpha_deg.to_radians().sin_cos();
        Normal {
            kn_n_m,
            mu,
            cos_alpha,
            sin_alpha,
        }
    }

    /// The normal load N = max(0, n0 + kn·u sin α) of a contact of rest slip force `ft_n`
    /// (n0 = ft_n/μ) at relative displacement `u` [N].
    #[inline(always)]
    pub fn load(&self, ft_n: f64, u: f64) -> f64 {
        self.pressing(ft_n, u).max(0.0)
    }

    /// n0 + kn·u sin α unclamped [N]: the normal load while positive, how far the contact is
    /// from closing once not (the event function of opening and closing).
    #[inline(always)]
    pub fn pressing(&self, ft_n: f64, u: f64) -> f64 {
        ft_n / self.mu + self.kn_n_m * self.sin_alpha * u
    }

    /// The slip limit μN at relative displacement `u` of a contact of rest slip force `ft_n`.
    #[inline(always)]
    pub fn limit(&self, ft_n: f64, u: f64) -> f64 {
        (ft_n + self.mu * self.kn_n_m * self.sin_alpha * u).max(0.0)
    }

    /// d(μN)/du while the contact is closed: μ·kn·sin α [N/m].
    #[inline(always)]
    pub fn limit_slope(&self) -> f64 {
        self.mu * self.kn_n_m * self.sin_alpha
    }

    /// The force on the blades' direction g = T cos α + (N − n0) sin α of tangential force
    /// `t` and normal load `n` of a contact of rest slip force `ft_n`.
    #[inline(always)]
    pub fn along_motion(&self, ft_n: f64, t: f64, n: f64) -> f64 {
        t * self.cos_alpha + (n - ft_n / self.mu) * self.sin_alpha
    }

    /// The potential energy of the normal spring and the preload's work from rest [J]:
    /// ∫ (N − n0) du_n, ½kn·u_n² while closed, continued linearly (−n0·u_n − n0²/2kn) once open.
    pub fn energy(&self, ft_n: f64, u: f64) -> f64 {
        let n0 = ft_n / self.mu;
        let un = u * self.sin_alpha;
        if self.kn_n_m * un >= -n0 {
            0.5 * self.kn_n_m * un * un
        } else {
            -n0 * un - 0.5 * n0 * n0 / self.kn_n_m
        }
    }
}

/// What a 2-D contact does over one period: its normal load's range and the shares of the
/// period it is stuck, slipping and open (they add to 1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactPeriod {
    /// Smallest normal load N [N].
    pub normal_min_n: f64,
    /// Largest normal load N [N].
    pub normal_max_n: f64,
    /// Share of the period stuck.
    pub stick: f64,
    /// Share of the period slipping.
    pub slip: f64,
    /// Share of the period open (N = 0).
    pub open: f64,
}

/// A friction law with its velocity scale, ready to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    law: Law,
    vr_m_s: f64,
    rise_s_m: f64,
    /// 1/vr [s/m] (0 when vr = 0), so the hot loop multiplies instead of dividing.
    inv_vr: f64,
    /// Tangential contact stiffness kt of the Jenkins and 2-D laws [N/m] (0 for the others).
    kt_n_m: f64,
    /// The 2-D law's normal side (`None` for the others).
    normal: Option<Normal>,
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
            normal: None,
        }
    }

    /// The Jenkins or 2-D law with tangential contact stiffness `kt_n_m` [N/m] (other laws
    /// ignore it).
    pub fn with_tangential_stiffness(mut self, kt_n_m: f64) -> Self {
        if matches!(self.law, Law::Jenkins | Law::Contact2d) {
            self.kt_n_m = kt_n_m;
        }
        self
    }

    /// The 2-D law with its normal side (other laws ignore it).
    pub fn with_normal(mut self, normal: Normal) -> Self {
        if self.law == Law::Contact2d {
            self.normal = Some(normal);
        }
        self
    }

    /// The 2-D law's tangential stiffness kt [N/m] and normal side; `None` for the others.
    pub fn contact2d(&self) -> Option<(f64, Normal)> {
        Some((self.kt_n_m, self.normal?))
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
        self.has_stick() || matches!(self.law, Law::Sign | Law::Jenkins | Law::Contact2d)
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
            Law::Coulomb | Law::Sign | Law::Jenkins | Law::Contact2d => {
                sign0(v) * self.rise_factor(speed, 0.0)
            }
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
            Law::Coulomb | Law::Sign | Law::Jenkins | Law::Contact2d => self.rise_slope(speed, 0.0),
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
