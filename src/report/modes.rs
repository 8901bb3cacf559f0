//! Nonlinear modes of a couple or a tuned wheel (EPMC, [`crate::sim::hb::epmc`]): the backbone
//! (frequency and modal damping ratio against the amplitude), and the forced peak it predicts by
//! single-nonlinear-mode synthesis, against the full harmonic balance's.
//!
//! Synthesis: near its resonance the forced motion is the mode at the amplitude where the
//! modal force balances the modal damping, 2ζ(q)·ω(q)²·q = |φ(q)ᴴ·F| (φ the mode's first
//! harmonic per unit modal amplitude, F the forcing's), at Ω = ω(q) — found between the
//! backbone's points (linear in log q).

use super::mistuning::WheelPeak;
use super::mistuning::peak::peak_as_set;
use crate::model::params::{ParamError, Params};
use crate::model::topology;
use crate::sim::PeriodPoint;
use crate::sim::hb::HbSettings;
use crate::sim::hb::epmc::{Epmc, ModalPoint, Shape};
use crate::sim::run::RunError;

/// The forced peak a backbone predicts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Synthesis {
    /// Modal amplitude there.
    pub q: f64,
    /// The largest blade amplitude [m].
    pub peak_m: f64,
    /// Its frequency [Hz].
    pub f_hz: f64,
}

/// A mode's backbone with its forced-peak estimate and the full balance's peak.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// The backbone's points that converged, in amplitude order.
    pub backbone: Vec<ModalPoint>,
    /// Blades of the model (the amplitudes' first entries).
    pub blades: usize,
    /// The synthesised peak (`None` if the balance of forcing and damping is not crossed on
    /// the backbone).
    pub synthesis: Option<Synthesis>,
    /// The full harmonic balance's forced peak over the band.
    pub forced: WheelPeak,
    /// A wheel's mode of a nodal diameter other than the engine order's (see
    /// [`modes_of_diameter`]): that diameter, and the engine order's; the synthesis is then
    /// not made (the forcing does not excite the mode).
    pub other_diameter: Option<(usize, usize)>,
    /// The band the forced peak was sought over, f_start and f_end [Hz].
    pub band_hz: (f64, f64),
}

/// The largest blade amplitude of a point [m].
pub fn blade_peak(pt: &ModalPoint, blades: usize) -> f64 {
    pt.amp_m[..blades].iter().copied().fold(0.0, f64::max)
}

/// The backbone of `p`'s mode `shape` over the first blade's amplitudes `amplitudes_m`
/// (ascending), its synthesised forced peak and the full balance's.
pub fn modes(p: &Params, shape: Shape, amplitudes_m: &[f64]) -> Result<Modes, RunError> {
    let (epmc, backbone) = traced(p, shape, amplitudes_m)?;
    let blades = topology::blades(p);
    let synthesis = synthesise(&epmc, &backbone, blades);
    let mut tuned = p.clone();
    tuned.mistuning = 0.0;
    tuned.deltas = None;
    let forced = peak_as_set(&tuned)?;
    Ok(Modes {
        backbone,
        blades,
        synthesis,
        forced,
        other_diameter: None,
        band_hz: (p.f_start_hz, p.f_end_hz),
    })
}

/// The backbone of a tuned wheel's travelling wave of nodal diameter `nd` (0 … N/2): the
/// mode's balance has no forcing, so the wave is the cyclic reduction's with the seam turned
/// by 2π·nd/N, the wheel with eo = nd. Where `nd` is the engine order's diameter (±eo mod N)
/// this is [`modes`]; elsewhere no synthesis is made (the forcing does not excite that
/// diameter) and the forced peak is the wheel's own.
pub fn modes_of_diameter(p: &Params, nd: usize, amplitudes_m: &[f64]) -> Result<Modes, RunError> {
    let n = topology::blades(p);
    let own = crate::report::interference::aliased_nd(p.engine_order(), n);
    if nd == own {
        return modes(p, Shape::AntiPhase, amplitudes_m);
    }
    let mut wave = p.clone();
    wave.set("eo", &nd.to_string())?;
    wave.validate()?;
    let (_, backbone) = traced(&wave, Shape::AntiPhase, amplitudes_m)?;
    let mut tuned = p.clone();
    tuned.mistuning = 0.0;
    tuned.deltas = None;
    Ok(Modes {
        backbone,
        blades: n,
        synthesis: None,
        forced: peak_as_set(&tuned)?,
        other_diameter: Some((nd, own)),
        band_hz: (p.f_start_hz, p.f_end_hz),
    })
}

/// The mode `shape` of `p` (without stability) and its backbone over the first blade's
/// first-harmonic amplitudes `amplitudes_m` (ascending; converged points only).
fn traced(
    p: &Params,
    shape: Shape,
    amplitudes_m: &[f64],
) -> Result<(Epmc, Vec<ModalPoint>), RunError> {
    let settings = HbSettings {
        stability: false,
        ..HbSettings::of(p)
    };
    let epmc = Epmc::new(p, settings, shape)?;
    let qs: Vec<f64> = (amplitudes_m.iter())
        .map(|&y| epmc.q_of_blade_amplitude(y))
        .collect();
    // Rigid stick locks a contact mode at small amplitudes: from the largest down there.
    let backbone = if topology::build(p).friction.jumps_at_zero() {
        let rev: Vec<f64> = qs.iter().rev().copied().collect();
        let mut b = epmc.backbone(&rev);
        b.reverse();
        b
    } else {
        epmc.backbone(&qs)
    };
    Ok((epmc, backbone))
}

/// The synthesised peak of a backbone under the model's forcing.
fn synthesise(epmc: &Epmc, backbone: &[ModalPoint], blades: usize) -> Option<Synthesis> {
    let gap = |pt: &ModalPoint| {
        let w = std::f64::consts::TAU * pt.f_hz;
        2.0 * pt.zeta * w * w * pt.q - epmc.modal_force(pt)
    };
    let mut best: Option<Synthesis> = None;
    for pair in backbone.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let (ga, gb) = (gap(a), gap(b));
        if ga.signum() == gb.signum() || ga == 0.0 {
            continue;
        }
        // Linear in log q between the two points.
        let u = ga / (ga - gb);
        let lerp = |x: f64, y: f64| x + u * (y - x);
        let q = (lerp(a.q.ln(), b.q.ln())).exp();
        let s = Synthesis {
            q,
            peak_m: lerp(blade_peak(a, blades), blade_peak(b, blades)),
            f_hz: lerp(a.f_hz, b.f_hz),
        };
        // Where the balance is crossed more than once, the highest (the jump-up peak).
        if best.is_none_or(|x| s.peak_m > x.peak_m) {
            best = Some(s);
        }
    }
    best
}

/// The mode `p`'s forcing excites most: for a couple, the blades' anti-phase mode where the
/// second blade's delay φ has cos φ ≤ 0 (the forcing holds more of F₁ − F₂ than of F₁ + F₂),
/// else the in-phase one; a wheel's travelling wave either way.
pub fn excited_shape(p: &Params) -> Shape {
    let system = topology::build(p);
    let delay = (system.forcing.iter())
        .find(|f| f.body == 1)
        .map_or(0.0, |f| f.cos_sin_delay().0);
    if delay <= 0.0 {
        Shape::AntiPhase
    } else {
        Shape::InPhase
    }
}

/// Points on a backbone [`backbone_points`] draws.
pub const BACKBONE_POINTS: usize = 60;

/// [`backbone_points`] leaves out points damped more than this: rigid stick's modal damping
/// grows like 1/amplitude, and beyond ~0.1 the artificial damping moves the frequency
/// (docs/MODES.md), so the mode no longer says where a forced peak sits.
pub const DRAWN_DAMPING: f64 = 0.05;

/// The backbone of `p`'s excited mode ([`excited_shape`]) for the first blade's first-harmonic
/// amplitudes from `top_m`/1000 to `top_m` (log-spaced), each point as a period point of the model (its
/// frequency, amplitudes and relative displacements), to be drawn over the forced curves.
/// Points where the mode does not converge, or is damped more than [`DRAWN_DAMPING`], are left
/// out.
pub fn backbone_points(p: &Params, top_m: f64) -> Result<Vec<PeriodPoint>, RunError> {
    let amplitudes: Vec<f64> = (0..BACKBONE_POINTS)
        .map(|i| top_m * 1e-3f64.powf(1.0 - i as f64 / (BACKBONE_POINTS - 1) as f64))
        .collect();
    let (epmc, backbone) = traced(p, excited_shape(p), &amplitudes)?;
    let balance = epmc.balance();
    Ok(backbone
        .iter()
        .filter(|pt| pt.zeta <= DRAWN_DAMPING)
        .map(|pt| {
            let (amp_m, arel_m) = balance.amplitudes(&pt.coefficients);
            PeriodPoint {
                f_hz: pt.f_hz,
                t_s: 0.0,
                amp_m,
                arel_m,
                phase_deg: balance.phases_deg(&pt.coefficients),
                contacts: balance.contact_periods(&pt.coefficients),
            }
        })
        .collect())
}

/// `from:to:count` blade amplitudes [m], log-spaced (count ≥ 2, 0 < from < to).
pub fn parse_amplitudes(text: &str) -> Result<Vec<f64>, ParamError> {
    let bad = |why: &str| ParamError::BadValue {
        key: "--amplitudes".into(),
        value: text.into(),
        allowed: why.into(),
    };
    let parts: Vec<&str> = text.split(':').collect();
    let [a, b, n] = parts[..] else {
        return Err(bad("FROM:TO:COUNT, blade amplitudes in m"));
    };
    let num = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(a), Some(b)) = (num(a), num(b)) else {
        return Err(bad("FROM and TO numbers (m)"));
    };
    let n: usize = n
        .trim()
        .parse()
        .map_err(|_| bad("COUNT a whole number from 2 to 1000"))?;
    if !(a > 0.0 && b > a) {
        return Err(bad("0 < FROM < TO (m)"));
    }
    if !(2..=1000).contains(&n) {
        return Err(bad("COUNT a whole number from 2 to 1000"));
    }
    Ok((0..n)
        .map(|i| a * (b / a).powf(i as f64 / (n - 1) as f64))
        .collect())
}

/// The backbone's CSV: the first blade's first-harmonic amplitude, the largest blade
/// amplitude, q, f, ζ.
pub fn to_csv(m: &Modes) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["amax_m", "q", "f_hz", "zeta"])
        .expect("memory");
    for pt in &m.backbone {
        w.write_record([
            blade_peak(pt, m.blades).to_string(),
            pt.q.to_string(),
            pt.f_hz.to_string(),
            pt.zeta.to_string(),
        ])
        .expect("memory");
    }
    w.into_inner().expect("memory")
}

/// The answer in words: the backbone's span and the two peaks.
pub fn summary_text(m: &Modes) -> String {
    let mut s = String::new();
    if let (Some(first), Some(last)) = (m.backbone.first(), m.backbone.last()) {
        let top = (m.backbone.iter())
            .max_by(|a, b| a.zeta.total_cmp(&b.zeta))
            .expect("points");
        s += &format!(
            "backbone: {} points, {:.4e} … {:.4e} m; f {:.4} -> {:.4} Hz; zeta {:.3e} -> {:.3e} \
             (largest {:.3e} at {:.4e} m, {:.4} Hz)\n",
            m.backbone.len(),
            blade_peak(first, m.blades),
            blade_peak(last, m.blades),
            first.f_hz,
            last.f_hz,
            first.zeta,
            last.zeta,
            top.zeta,
            blade_peak(top, m.blades),
            top.f_hz
        );
    } else {
        s += "backbone: no point converged\n";
    }
    let f = &m.forced;
    if let Some((nd, own)) = m.other_diameter {
        return s + &format!(
            "mode of ND {nd}, not the engine order's ND {own}: the forcing does not excite it \
             (no synthesis); the wheel's forced peak (ND {own}): {:.4} mm at {:.4} Hz\n",
            f.peak_m * 1e3,
            f.f_hz
        );
    }
    let (lo, hi) = (m.band_hz.0.min(m.band_hz.1), m.band_hz.0.max(m.band_hz.1));
    let on_edge = [lo, hi]
        .iter()
        .any(|&e| (f.f_hz - e).abs() <= 1e-6 * e.abs().max(1.0));
    let edge_warning = if on_edge {
        format!(
            "warning: the full balance's peak lies on the band's edge ({:.4} Hz): the \
             resonance may lie beyond it (set f_start/f_end around the backbone's {:.4} Hz)\n",
            f.f_hz,
            m.synthesis.map_or(f.f_hz, |x| x.f_hz)
        )
    } else {
        String::new()
    };
    match &m.synthesis {
        Some(x) => {
            s += &format!(
                "forced peak from the mode (synthesis): {:.4} mm at {:.4} Hz; full harmonic \
                 balance: {:.4} mm at {:.4} Hz ({:+.2} %)\n",
                x.peak_m * 1e3,
                x.f_hz,
                f.peak_m * 1e3,
                f.f_hz,
                100.0 * (x.peak_m / f.peak_m - 1.0)
            )
        }
        None => {
            s += &format!(
                "forced peak from the mode: not on the backbone's amplitudes (the forcing and \
                 the modal damping do not balance there); full harmonic balance: {:.4} mm at \
                 {:.4} Hz\n",
                f.peak_m * 1e3,
                f.f_hz
            )
        }
    }
    s + &edge_warning
}
