//! Reference problems with closed-form answers, shared by the tests of every solver and by the
//! reports: each function is the exact (or, where said, first-harmonic) truth of one case.
//! SI units; frequencies in Hz where named so.

use std::f64::consts::{PI, TAU};

/// Steady amplitude [m] of m ÿ + b ẏ + k y = F0 cos ωt at `f_hz`.
pub fn linear_amplitude_m(m: f64, k: f64, b: f64, f0: f64, f_hz: f64) -> f64 {
    let w = TAU * f_hz;
    f0 / ((k - m * w * w).powi(2) + (b * w).powi(2)).sqrt()
}

/// Phase [deg] of that steady response against the force (negative: it lags).
pub fn linear_phase_deg(m: f64, k: f64, b: f64, f_hz: f64) -> f64 {
    let w = TAU * f_hz;
    -(b * w).atan2(k - m * w * w).to_degrees()
}

/// Frequency [Hz] of the amplitude peak of that oscillator: ω_p² = k/m − b²/(2m²).
pub fn linear_peak_hz(m: f64, k: f64, b: f64) -> f64 {
    (k / m - b * b / (2.0 * m * m)).sqrt() / TAU
}

/// Height [m] of that peak: F0 / (b·sqrt(k/m − b²/4m²)).
pub fn linear_peak_m(m: f64, k: f64, b: f64, f0: f64) -> f64 {
    f0 / (b * (k / m - b * b / (4.0 * m * m)).sqrt())
}

/// Anti-phase direct contact (ls/lr = 1/2, identical blades): the blades move as ±y, the contact
/// slides at 2ẏ, and each blade is an oscillator with viscous damping b and Coulomb friction Ft.
/// The energy balance per cycle at resonance, π b ω0 Y² + 4 Ft Y = π F0 Y, gives the peak
/// Y = (F0 − 4Ft/π)/(b ω0) [m] (first harmonic; zero once Ft ≥ πF0/4).
pub fn anti_phase_coulomb_peak_m(m: f64, k: f64, b: f64, f0: f64, ft: f64) -> f64 {
    let w0 = (k / m).sqrt();
    ((f0 - 4.0 * ft / PI) / (b * w0)).max(0.0)
}

/// Den Hartog's exact steady motion (1931) of m ÿ + b ẏ + k y + Ft·sgn(ẏ) = F0 cos ωt
/// without stops: the velocity changes sign twice a period and never rests, so over each half
/// period the friction is a constant ±Ft and the motion the closed form of a linear
/// oscillator. Its amplitude [m] (the displacement at the reversals, where ẏ = 0), or `None`
/// where the motion sticks (no continuous solution at these values). Each blade of the
/// anti-phase direct couple moves so (ls/lr = 1/2, identical blades).
///
/// The half period from the reversal at y = −Y to the one at +Y: z = (y, ẏ) follows
/// z(t) = z_p(t) + c + e^{At}(z(0) − z_p(0) − c), z_p the forced response of the linear
/// oscillator, c = (−Ft/k, 0); z(T/2) = −z(0) gives z(0) = z_p(0) − (I + E)⁻¹(I − E)·c with
/// E = e^{A·T/2}, and ẏ(0) = 0 fixes the phase of the forcing.
pub fn den_hartog_amplitude_m(m: f64, k: f64, b: f64, f0: f64, ft: f64, f_hz: f64) -> Option<f64> {
    use nalgebra::{Matrix2, Vector2};
    let w = TAU * f_hz;
    let half = PI / w;
    let a = Matrix2::new(0.0, 1.0, -k / m, -b / m);
    let e = (a * half).exp();
    let c = Vector2::new(-ft / k, 0.0);
    let d = (Matrix2::identity() + e).try_inverse()? * (Matrix2::identity() - e) * c;
    // The forced response Re(Ŷ e^{i(ωt + φ)}), Ŷ = F0 / (k − mω² + ibω) = |Ŷ| e^{−iθ}.
    let (re, im) = (k - m * w * w, b * w);
    let mag = f0 / re.hypot(im);
    let theta = im.atan2(re);
    // ẏ_p(0) = −ω|Ŷ| sin(φ − θ) = d₂.
    let s = -d[1] / (w * mag);
    if s.abs() > 1.0 {
        return None;
    }
    let z_at = |phi: f64, z0: Vector2<f64>, t: f64| {
        let zp = |t: f64| {
            Vector2::new(
                mag * (w * t + phi - theta).cos(),
                -w * mag * (w * t + phi - theta).sin(),
            )
        };
        zp(t) + c + (a * t).exp() * (z0 - zp(0.0) - c)
    };
    for psi in [s.asin(), PI - s.asin()] {
        let phi = psi + theta;
        let z0 = Vector2::new(mag * psi.cos(), 0.0) - Vector2::new(d[0], 0.0);
        let y = -z0[0];
        if y <= 0.0 {
            continue;
        }
        // The closed form holds if the blade moves forward over the whole half period.
        let moving = (1..400).all(|j| z_at(phi, z0, half * j as f64 / 400.0)[1] > 0.0);
        if moving {
            return Some(y);
        }
    }
    None
}

/// The friction force [N] below which a direct contact between identical blades must slip:
/// held together they move as one under (F1 + F2)/2, and the contact must carry
/// (F1 − F2)/2 of amplitude F0·|sin(π ls/lr)|. With Ft at or above it the contact never slips.
pub fn lock_threshold_n(f0: f64, ratio: f64) -> f64 {
    f0 * (PI * ratio).sin().abs()
}

/// Steady amplitude [m] of the glued (locked) pair of identical blades: one body 2m, 2k, 2b
/// under F1 + F2, of amplitude 2F0·|cos(π ls/lr)|.
pub fn locked_pair_amplitude_m(m: f64, k: f64, b: f64, f0: f64, ratio: f64, f_hz: f64) -> f64 {
    linear_amplitude_m(
        2.0 * m,
        2.0 * k,
        2.0 * b,
        2.0 * f0 * (PI * ratio).cos().abs(),
        f_hz,
    )
}

/// Natural frequencies [rad/s] of two identical oscillators (m, k) joined by a spring kc:
/// the symmetric mode at √(k/m) and the antisymmetric one at √((k + 2kc)/m).
pub fn coupled_pair_modes_rad_s(m: f64, k: f64, kc: f64) -> (f64, f64) {
    ((k / m).sqrt(), ((k + 2.0 * kc) / m).sqrt())
}

/// Natural frequencies [rad/s] of a tuned ring of N blades (m, k) with springs kc across its
/// gaps, one per nodal diameter n = 0 … N−1: ω_n² = (k + 4·kc·sin²(πn/N))/m.
pub fn ring_natural_frequencies_rad_s(m: f64, k: f64, kc: f64, blades: usize) -> Vec<f64> {
    (0..blades)
        .map(|n| ((k + 4.0 * kc * (PI * n as f64 / blades as f64).sin().powi(2)) / m).sqrt())
        .collect()
}

/// Steady amplitude [m] of every blade of a tuned linear ring under engine order `eo`
/// (inter-blade phase σ = 2π·eo/N): F0/|k + 4·kc·sin²(σ/2) − mω² + iωb| at `f_hz`.
pub fn ring_engine_order_amplitude_m(
    (m, k, b, kc): (f64, f64, f64, f64),
    f0: f64,
    (eo, blades): (u64, usize),
    f_hz: f64,
) -> f64 {
    let sigma = TAU * eo as f64 / blades as f64;
    let k_eff = k + 4.0 * kc * (0.5 * sigma).sin().powi(2);
    linear_amplitude_m(m, k_eff, b, f0, f_hz)
}

/// A tuned shroud ring at σ = π (eo = N/2, N even): neighbours move as ±y, each gap slides at
/// 2ẏ and each blade feels both its contacts, 2Ft, and its two springs, 4kc. At the resonance
/// ω0² = (k + 4kc)/m the balance per cycle π b ω0 Y² + 8 Ft Y = π F0 Y gives the peak
/// Y = (F0 − 8Ft/π)/(b ω0) [m] (first harmonic; zero once Ft ≥ πF0/8).
pub fn ring_anti_phase_coulomb_peak_m(m: f64, k: f64, b: f64, kc: f64, f0: f64, ft: f64) -> f64 {
    let w0 = ((k + 4.0 * kc) / m).sqrt();
    ((f0 - 8.0 * ft / PI) / (b * w0)).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_formulas_agree_with_the_response_curve() {
        let (m, k, b, f0) = (0.2, 1e5, 0.1, 1.0);
        let fp = linear_peak_hz(m, k, b);
        let at = |f: f64| linear_amplitude_m(m, k, b, f0, f);
        assert!(at(fp) >= at(fp * (1.0 + 1e-7)) && at(fp) >= at(fp * (1.0 - 1e-7)));
        assert!((at(fp) / linear_peak_m(m, k, b, f0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn anti_phase_peak_falls_by_the_coulomb_share() {
        let (m, k, b) = (0.2, 1e5, 0.1);
        let free = anti_phase_coulomb_peak_m(m, k, b, 1.0, 0.0);
        assert!((free - 1.0 / (b * (k / m).sqrt())).abs() < 1e-15);
        // The value the harmonic-balance memo quotes for Ft = 0.3 N.
        let with = anti_phase_coulomb_peak_m(m, k, b, 1.0, 0.3);
        assert!((with - 8.740238e-3).abs() < 1e-9, "{with}");
    }

    #[test]
    fn den_hartog_is_the_linear_response_without_friction_and_the_energy_balance_at_resonance() {
        let (m, k, b, f0) = (0.2, 1e5, 0.1, 1.0);
        for f in [90.0, 105.0, 112.5, 130.0] {
            let y = den_hartog_amplitude_m(m, k, b, f0, 0.0, f).unwrap();
            let lin = linear_amplitude_m(m, k, b, f0, f);
            assert!((y / lin - 1.0).abs() < 1e-9, "{f} Hz: {y:e} vs {lin:e}");
        }
        // At resonance the first harmonic carries nearly all: the energy balance within 1 %.
        let f_res = (k / m).sqrt() / TAU;
        let y = den_hartog_amplitude_m(m, k, b, f0, 0.3, f_res).unwrap();
        let energy = anti_phase_coulomb_peak_m(m, k, b, f0, 0.3);
        assert!((y / energy - 1.0).abs() < 1e-2, "{y:e} vs {energy:e}");
        // A slip force near the forcing holds the blade still for part of the period.
        assert_eq!(den_hartog_amplitude_m(m, k, b, f0, 0.9, 40.0), None);
    }

    #[test]
    fn in_phase_forces_need_no_contact_force() {
        assert!(lock_threshold_n(1.0, 1.0).abs() < 1e-15);
        assert!((lock_threshold_n(1.0, 0.5) - 1.0).abs() < 1e-15);
    }
}
