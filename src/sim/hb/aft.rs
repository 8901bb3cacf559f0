//! Alternating frequency–time (AFT) on one period: the odd harmonics h = 1, 3, …, H sampled at
//! N evenly spaced instants τ_j = 2πj/N, and the weighted sums the friction terms' Jacobians
//! need, from the spectrum of a weight by product-to-sum identities. Shared by the couple's
//! [`super::balance`] and the ring's [`super::ring`].
//!
//! Signals with only odd harmonics are odd over half a period, x(τ + π) = −x(τ); weights (a
//! friction slope, a stuck-sample indicator) are even there, w(τ + π) = w(τ). The sums use it.
//!
//! A law that breaks the half-wave symmetry (the 2-D contact, whose normal load follows the
//! motion) takes every harmonic instead ([`Aft::with_every_harmonic`]): h = 1, 2, …, H and
//! then the mean h = 0, in that order so that index 0 is the first harmonic in both sets. The
//! mean's coefficients are (a₀, b₀) like any harmonic's; its sine table is zero, so b₀ stays
//! out of every signal and force (the balance's row K·b₀ = 0 keeps it at zero).

use std::f64::consts::TAU;

use crate::model::params::ParamError;

/// Sample tables of the odd harmonics 1 … H (or of every harmonic and the mean) on N samples
/// per period.
#[derive(Debug, Clone)]
pub struct Aft {
    /// The harmonics: h_k = 2k + 1, or 1, 2, …, H, 0.
    harmonics: Vec<f64>,
    /// Whether only odd harmonics are kept (the half-wave symmetry).
    odd: bool,
    samples: usize,
    /// cos(h_k τ_j) and sin(h_k τ_j), k-major: [k·N + j].
    cos_t: Vec<f64>,
    sin_t: Vec<f64>,
    /// cos(q τ_j) and sin(q τ_j) for every q = 0 … 2H (for the product-to-sum identities),
    /// q-major.
    cos_q: Vec<f64>,
    sin_q: Vec<f64>,
}

impl Aft {
    /// Tables for odd harmonics up to `harmonics` (odd) on `samples` per period (even, at
    /// least 2H + 2, so that products of the highest harmonic stay below Nyquist).
    pub fn new(harmonics: usize, samples: usize) -> Result<Self, ParamError> {
        Self::with_set(harmonics, samples, true)
    }

    /// Tables for every harmonic 1, 2, …, H and the mean (H odd, as for [`Aft::new`], and the
    /// same samples), for a law without the half-wave symmetry.
    pub fn with_every_harmonic(harmonics: usize, samples: usize) -> Result<Self, ParamError> {
        Self::with_set(harmonics, samples, false)
    }

    fn with_set(harmonics: usize, samples: usize, odd: bool) -> Result<Self, ParamError> {
        if harmonics.is_multiple_of(2) {
            return Err(ParamError::BadValue {
                key: "harmonics".into(),
                value: harmonics.to_string(),
                allowed: "an odd number of harmonics H >= 1 (odd harmonics 1, 3, ..., H)".into(),
            });
        }
        // An even count puts τ + π on the grid (half-wave symmetry).
        if samples < 2 * harmonics + 2 || !samples.is_multiple_of(2) {
            return Err(ParamError::BadValue {
                key: "samples".into(),
                value: samples.to_string(),
                allowed: format!(
                    "an even number of at least 2 H + 2 = {} samples per period for H = {harmonics}",
                    2 * harmonics + 2
                ),
            });
        }
        let harmonics_h: Vec<f64> = if odd {
            (0..harmonics.div_ceil(2))
                .map(|k| (2 * k + 1) as f64)
                .collect()
        } else {
            (1..=harmonics).chain([0]).map(|h| h as f64).collect()
        };
        let mut cos_t = Vec::with_capacity(harmonics_h.len() * samples);
        let mut sin_t = Vec::with_capacity(harmonics_h.len() * samples);
        for &h in &harmonics_h {
            for j in 0..samples {
                let (s, c) = (h * TAU * j as f64 / samples as f64).sin_cos();
                cos_t.push(c);
                sin_t.push(s);
            }
        }
        let (mut cos_q, mut sin_q) = (Vec::new(), Vec::new());
        for q in 0..=2 * harmonics {
            for j in 0..samples {
                let (s, c) = (q as f64 * TAU * j as f64 / samples as f64).sin_cos();
                cos_q.push(c);
                sin_q.push(s);
            }
        }
        Ok(Aft {
            harmonics: harmonics_h,
            odd,
            samples,
            cos_t,
            sin_t,
            cos_q,
            sin_q,
        })
    }

    /// The harmonics 1, 3, …, H (or 1, 2, …, H, 0).
    pub fn harmonics(&self) -> &[f64] {
        &self.harmonics
    }

    /// Whether only odd harmonics are kept.
    pub fn is_odd(&self) -> bool {
        self.odd
    }

    /// The index of the highest harmonic.
    pub fn highest(&self) -> usize {
        if self.odd {
            self.count() - 1
        } else {
            self.count() - 2
        }
    }

    /// The factor that turns a sample sum Σ_j g_j f_k(τ_j) into harmonic k's coefficient:
    /// 2/N, or 1/N for the mean.
    #[inline]
    pub fn projection(&self, k: usize) -> f64 {
        if self.harmonics[k] == 0.0 {
            1.0 / self.samples as f64
        } else {
            2.0 / self.samples as f64
        }
    }

    /// Number of harmonics kept.
    pub fn count(&self) -> usize {
        self.harmonics.len()
    }

    /// Samples per period.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// cos(h_k τ_j) for every sample j.
    #[inline]
    pub fn cos(&self, k: usize) -> &[f64] {
        &self.cos_t[k * self.samples..(k + 1) * self.samples]
    }

    /// sin(h_k τ_j) for every sample j.
    #[inline]
    pub fn sin(&self, k: usize) -> &[f64] {
        &self.sin_t[k * self.samples..(k + 1) * self.samples]
    }

    /// The signal Σ_k c[2k] cos h_k τ + c[2k+1] sin h_k τ on every sample.
    pub fn synthesise(&self, c: &[f64]) -> Vec<f64> {
        self.signal(|k| [c[2 * k], c[2 * k + 1]])
    }

    /// The signal of coefficients `c` (layout of [`Aft::synthesise`]) at phase τ, between the
    /// samples: e^{ihτ} for h = 1, 3, 5, … each from the one before times e^{2iτ}.
    pub fn value_at(&self, c: &[f64], tau: f64) -> f64 {
        if !self.odd {
            return (self.harmonics.iter().enumerate())
                .map(|(k, &h)| {
                    let (s, co) = (h * tau).sin_cos();
                    c[2 * k] * co + c[2 * k + 1] * s
                })
                .sum();
        }
        let (s1, c1) = tau.sin_cos();
        let (s2, c2) = (2.0 * s1 * c1, c1 * c1 - s1 * s1);
        let (mut s, mut co) = (s1, c1);
        let mut y = 0.0;
        for k in 0..self.count() {
            if k > 0 {
                (s, co) = (s * c2 + co * s2, co * c2 - s * s2);
            }
            y += c[2 * k] * co + c[2 * k + 1] * s;
        }
        y
    }

    /// The time derivative dy/dt at Ω of the signal of coefficients `c` (layout of
    /// [`Aft::synthesise`]) on every sample, computed on the first half period and mirrored.
    pub fn velocity(&self, c: &[f64], omega: f64) -> Vec<f64> {
        self.signal(|k| {
            let h = self.harmonics[k];
            [omega * h * c[2 * k + 1], -omega * h * c[2 * k]]
        })
    }

    /// Σ_k a_k cos h_k τ + b_k sin h_k τ with (a_k, b_k) = `ab(k)` on every sample: odd
    /// harmonics on the first half period and mirrored, every harmonic over the whole period
    /// (four harmonics per pass, each sample's terms added in harmonic order).
    fn signal(&self, ab: impl Fn(usize) -> [f64; 2]) -> Vec<f64> {
        let hs = if self.odd {
            self.samples / 2
        } else {
            self.samples
        };
        let mut y = vec![0.0; self.samples];
        let mut k = 0;
        while k < self.count() {
            k += match self.count() - k {
                1 => self.add_terms::<1>(k, &ab, &mut y[..hs]),
                2 => self.add_terms::<2>(k, &ab, &mut y[..hs]),
                3 => self.add_terms::<3>(k, &ab, &mut y[..hs]),
                _ => self.add_terms::<4>(k, &ab, &mut y[..hs]),
            };
        }
        if self.odd {
            let (first, second) = y.split_at_mut(hs);
            for (b, a) in second.iter_mut().zip(first.iter()) {
                *b = -*a;
            }
        }
        y
    }

    /// Adds the terms of the `K` harmonics from index `k0` to the half-period signal `y`;
    /// returns `K`.
    fn add_terms<const K: usize>(
        &self,
        k0: usize,
        ab: &impl Fn(usize) -> [f64; 2],
        y: &mut [f64],
    ) -> usize {
        let hs = y.len();
        let coefficients: [[f64; 2]; K] = std::array::from_fn(|q| ab(k0 + q));
        let co: [&[f64]; K] = std::array::from_fn(|q| &self.cos(k0 + q)[..hs]);
        let si: [&[f64]; K] = std::array::from_fn(|q| &self.sin(k0 + q)[..hs]);
        for (j, yj) in y.iter_mut().enumerate() {
            let mut acc = *yj;
            for q in 0..K {
                acc += coefficients[q][0] * co[q][j] + coefficients[q][1] * si[q][j];
            }
            *yj = acc;
        }
        K
    }

    /// The harmonics (cos, sin per harmonic, as 2k + cs) of a signal on the samples (an odd
    /// one's first half period only, where only odd harmonics are kept).
    pub fn harmonics_of(&self, g: &[f64]) -> Vec<f64> {
        // Both halves of the period contribute alike to an odd harmonic of an odd signal.
        let half = if self.odd { 2.0 } else { 1.0 };
        let mut out = vec![0.0; 2 * self.count()];
        // Four harmonics per pass over the samples: eight independent sums side by side, each
        // still added in sample order.
        let mut k = 0;
        while k < self.count() {
            let sums = match self.count() - k {
                1 => self.half_sums::<1>(k, g).to_vec(),
                2 => self.half_sums::<2>(k, g).to_vec(),
                3 => self.half_sums::<3>(k, g).to_vec(),
                _ => self.half_sums::<4>(k, g).to_vec(),
            };
            for (q, [a, b]) in sums.iter().enumerate() {
                let scale = half * self.projection(k + q);
                out[2 * (k + q)] = scale * a;
                out[2 * (k + q) + 1] = scale * b;
            }
            k += sums.len();
        }
        out
    }

    /// Σ_j g_j cos(h τ_j) and Σ_j g_j sin(h τ_j) over the first half period (the whole one
    /// for every harmonic), for the `K` harmonics from index `k0`.
    fn half_sums<const K: usize>(&self, k0: usize, g: &[f64]) -> [[f64; 2]; K] {
        let hs = if self.odd {
            self.samples / 2
        } else {
            self.samples
        };
        let g = &g[..hs];
        let co: [&[f64]; K] = std::array::from_fn(|q| &self.cos(k0 + q)[..hs]);
        let si: [&[f64]; K] = std::array::from_fn(|q| &self.sin(k0 + q)[..hs]);
        let mut sums = [[0.0; 2]; K];
        for (j, gj) in g.iter().enumerate() {
            for q in 0..K {
                sums[q][0] += co[q][j] * gj;
                sums[q][1] += si[q][j] * gj;
            }
        }
        sums
    }

    /// A spectrum of zeros (a weight that vanishes everywhere).
    pub fn zero_spectrum(&self) -> (Vec<f64>, Vec<f64>) {
        let nq = self.cos_q.len() / self.samples;
        (vec![0.0; nq], vec![0.0; nq])
    }

    /// Σ_j w_j cos(q τ_j) and Σ_j w_j sin(q τ_j) for q = 0 … 2H of a weight even over half a
    /// period (only its first half is read). Only even q enter the products of two odd
    /// harmonics (their sums and differences are even), so the odd ones are left at zero.
    /// With every harmonic kept the weight need not repeat: every q, over the whole period.
    pub fn spectrum(&self, w: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let ns = self.samples;
        let nq = self.cos_q.len() / ns;
        let mut cw = vec![0.0; nq];
        let mut sw = vec![0.0; nq];
        if !self.odd {
            for q in 0..nq {
                let (co, si) = (
                    &self.cos_q[q * ns..(q + 1) * ns],
                    &self.sin_q[q * ns..(q + 1) * ns],
                );
                let (mut a, mut b) = (0.0, 0.0);
                for j in 0..ns {
                    a += w[j] * co[j];
                    b += w[j] * si[j];
                }
                cw[q] = a;
                sw[q] = b;
            }
            return (cw, sw);
        }
        for q in (0..nq).step_by(2) {
            let (co, si) = (
                &self.cos_q[q * ns..(q + 1) * ns],
                &self.sin_q[q * ns..(q + 1) * ns],
            );
            // The weights repeat every half period, as do even orders: one half, twice.
            let (mut a, mut b) = (0.0, 0.0);
            for j in 0..ns / 2 {
                a += w[j] * co[j];
                b += w[j] * si[j];
            }
            cw[q] = 2.0 * a;
            sw[q] = 2.0 * b;
        }
        (cw, sw)
    }

    /// [`Aft::spectrum`] of a piecewise-constant weight (the stuck samples' 1 of the Jenkins
    /// law; the 2-D contact's stuck, slipping and open slopes), run by run: over a run of
    /// consecutive samples j0 … j0 + L − 1 of the weight v the sum of v·e^{iqτ_j} is v times
    /// the geometric series e^{iqτ_j0}·(1 − e^{iqθL})/(1 − e^{iqθ}), θ = 2π/N, so the cost
    /// goes with the number of switches instead of the samples (only the first half period
    /// is read). (With every harmonic kept: the whole period, every q.)
    pub fn runs_spectrum(&self, w: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let ns = self.samples;
        let (hs, reps, step) = if self.odd {
            (ns / 2, 2.0, 2)
        } else {
            (ns, 1.0, 1)
        };
        let nq = self.cos_q.len() / ns;
        let mut cw = vec![0.0; nq];
        let mut sw = vec![0.0; nq];
        let mut j = 0;
        while j < hs {
            if w[j] == 0.0 {
                j += 1;
                continue;
            }
            let (j0, v) = (j, w[j]);
            while j < hs && w[j] == v {
                j += 1;
            }
            let len = j - j0;
            let reps = reps * v;
            cw[0] += reps * len as f64;
            for q in (step..nq).step_by(step) {
                let row = q * ns;
                // e^{iqθ j0}, e^{iqθ L} and e^{iqθ} from the tables (L ≤ N; e^{iqθN} = 1: a
                // run over the whole period, as a contact that never slips, sums to 0).
                let (c0, s0) = (self.cos_q[row + j0], self.sin_q[row + j0]);
                let (cl, sl) = (self.cos_q[row + len % ns], self.sin_q[row + len % ns]);
                let (c1, s1) = (self.cos_q[row + 1], self.sin_q[row + 1]);
                // (1 − e^{iqθL}) / (1 − e^{iqθ})
                let (nr, ni) = (1.0 - cl, -sl);
                let (dr, di) = (1.0 - c1, -s1);
                let d2 = dr * dr + di * di;
                let (qr, qi) = ((nr * dr + ni * di) / d2, (ni * dr - nr * di) / d2);
                cw[q] += reps * (c0 * qr - s0 * qi);
                sw[q] += reps * (c0 * qi + s0 * qr);
            }
        }
        (cw, sw)
    }

    /// Adds to the spectrum `spectrum` (layout of [`Aft::spectrum`]) a weight `weight` on the
    /// stretch [a, b] of the first half period (and its repeat a half period on), integrated
    /// exactly: N/π·∫ weight·(cos qτ, sin qτ) dτ, the limit of the sample sums.
    pub fn add_interval(&self, spectrum: &mut (Vec<f64>, Vec<f64>), a: f64, b: f64, weight: f64) {
        debug_assert!(
            self.odd,
            "intervals repeat a half period on: odd harmonics only"
        );
        let scale = weight * self.samples as f64 / std::f64::consts::PI;
        let (cw, sw) = spectrum;
        cw[0] += scale * (b - a);
        for q in (2..cw.len()).step_by(2) {
            let qf = q as f64;
            let ((sa, ca), (sb, cb)) = ((qf * a).sin_cos(), (qf * b).sin_cos());
            cw[q] += scale * (sb - sa) / qf;
            sw[q] += scale * (ca - cb) / qf;
        }
    }

    /// The harmonics of the weight of spectrum (`cw`, `sw`) times the signal of coefficients
    /// `c` (layout of [`Aft::synthesise`]), by the products: (2/N)·Σ_l products(k, l)·c_l
    /// (1/N for the mean).
    pub fn weighted(&self, cw: &[f64], sw: &[f64], c: &[f64]) -> Vec<f64> {
        let nk = self.count();
        let mut out = vec![0.0; 2 * nk];
        for k in 0..nk {
            let scale = self.projection(k);
            for l in 0..nk {
                let [cc, cs, sc, ss] = self.products(cw, sw, k, l);
                let (a, b) = (c[2 * l], c[2 * l + 1]);
                out[2 * k] += scale * (cc * a + cs * b);
                out[2 * k + 1] += scale * (sc * a + ss * b);
            }
        }
        out
    }

    /// Adds to `dg` (rows and columns 2k + cs, as the coefficients) the derivative of the
    /// harmonics of a force stuck since an anchor sample: on each run of samples j < `len`
    /// stuck since the same sample a, with weight w (`anchor_of(j) = Some((a, w))`), the force
    /// moves by w·du(a), so row r gains projection(r)·w·(Σ_{j∈run} f_r(j))·f_l(a).
    pub fn add_anchor_runs(
        &self,
        dg: &mut nalgebra::DMatrix<f64>,
        len: usize,
        anchor_of: impl Fn(usize) -> Option<(usize, f64)>,
    ) {
        let nk = self.count();
        let mut run_sum = vec![0.0; 2 * nk];
        let mut j = 0;
        while j < len {
            let Some((a, w)) = anchor_of(j) else {
                j += 1;
                continue;
            };
            run_sum.iter_mut().for_each(|v| *v = 0.0);
            while j < len && anchor_of(j).is_some_and(|(b, _)| b == a) {
                for k in 0..nk {
                    run_sum[2 * k] += self.cos(k)[j];
                    run_sum[2 * k + 1] += self.sin(k)[j];
                }
                j += 1;
            }
            for l in 0..nk {
                let (cl, sl) = (self.cos(l)[a], self.sin(l)[a]);
                for (r, &sum) in run_sum.iter().enumerate() {
                    let f = self.projection(r / 2) * w * sum;
                    dg[(r, 2 * l)] += f * cl;
                    dg[(r, 2 * l + 1)] += f * sl;
                }
            }
        }
    }

    /// The four weighted products Σ_j w_j f_k(τ_j) f_l(τ_j) of harmonics k and l (f = cos or
    /// sin), from the weights' spectrum by the product-to-sum identities: (cc, cs, sc, ss).
    pub fn products(&self, cw: &[f64], sw: &[f64], k: usize, l: usize) -> [f64; 4] {
        let (hk, hl) = (self.harmonics[k] as usize, self.harmonics[l] as usize);
        let sum = hk + hl;
        let (diff, sign) = if hk >= hl {
            (hk - hl, 1.0)
        } else {
            (hl - hk, -1.0)
        };
        // sin((hk − hl)τ) = sign · sin(diff τ).
        [
            0.5 * (cw[diff] + cw[sum]),
            0.5 * (sw[sum] - sign * sw[diff]),
            0.5 * (sw[sum] + sign * sw[diff]),
            0.5 * (cw[diff] - cw[sum]),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_run_by_run_spectrum_of_stuck_samples_is_the_sample_sum() {
        let a = Aft::new(7, 64).unwrap();
        // Runs touching the first and the last sample of the half period, and single samples.
        let pattern = |j: usize| [0..3, 7..8, 12..20, 29..32].iter().any(|r| r.contains(&j));
        let w: Vec<f64> = (0..64)
            .map(|j| f64::from(u8::from(pattern(j % 32))))
            .collect();
        let (c1, s1) = a.spectrum(&w);
        let (c2, s2) = a.runs_spectrum(&w);
        for q in 0..c1.len() {
            assert!(
                (c1[q] - c2[q]).abs() < 1e-12,
                "cos q = {q}: {} vs {}",
                c1[q],
                c2[q]
            );
            assert!(
                (s1[q] - s2[q]).abs() < 1e-12,
                "sin q = {q}: {} vs {}",
                s1[q],
                s2[q]
            );
        }
    }

    #[test]
    fn the_run_by_run_spectrum_of_any_piecewise_constant_weight_is_the_sample_sum() {
        // Every harmonic, the whole period: runs of four values (the 2-D contact's open 0,
        // stuck, and slipping either way), one across the period's end, single samples.
        let a = Aft::with_every_harmonic(7, 64).unwrap();
        let w: Vec<f64> = (0..64)
            .map(|j| match j {
                0..=4 | 60..=63 => 2.5,
                5 | 9 => -1.3,
                10..=30 => 7.0,
                31 => 2.5,
                _ => 0.0,
            })
            .collect();
        let (c1, s1) = a.spectrum(&w);
        let (c2, s2) = a.runs_spectrum(&w);
        assert_eq!(c1.len(), 15);
        // One run over the whole period: the mean alone.
        let (cf, sf) = a.runs_spectrum(&[3.0; 64]);
        assert_eq!(cf[0], 3.0 * 64.0);
        assert!(cf[1..].iter().chain(&sf).all(|v| v.abs() < 1e-12));
        for q in 0..c1.len() {
            let scale = 1e-12 * (1.0 + c1[q].abs() + s1[q].abs());
            assert!(
                (c1[q] - c2[q]).abs() < scale,
                "cos q = {q}: {} vs {}",
                c1[q],
                c2[q]
            );
            assert!(
                (s1[q] - s2[q]).abs() < scale,
                "sin q = {q}: {} vs {}",
                s1[q],
                s2[q]
            );
        }
    }

    #[test]
    fn harmonics_of_a_synthesised_signal_are_its_coefficients() {
        let a = Aft::new(5, 32).unwrap();
        let c = [0.3, -0.2, 0.05, 0.11, -0.07, 0.02];
        let back = a.harmonics_of(&a.synthesise(&c));
        for (x, y) in c.iter().zip(&back) {
            assert!((x - y).abs() < 1e-14, "{x} vs {y}");
        }
    }
}
