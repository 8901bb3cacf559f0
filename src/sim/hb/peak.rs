//! The peak of a harmonic-balance curve, refined at fixed frequency: the curve's points only
//! bracket a resonance (where the response is small against the band's largest, the
//! continuation's steps are long and a peak may fall anywhere between two points), so each
//! candidate maximum is found again by Newton at trial frequencies between its neighbours
//! (from their interpolated coefficients), the frequency chosen by Brent's method.

use super::{Hb, HbPoint};

/// Relative tolerance on the peak's frequency in the refinement.
pub const F_TOL: f64 = 1e-8;

/// Local maxima within this share of the highest point are refined.
pub const CANDIDATE_SHARE: f64 = 0.9;

/// The local maxima of a scanned envelope within `share` of its highest (the first of a flat
/// top; the ends count when they are higher than their neighbour).
pub fn candidates(env: &[f64], share: f64) -> Vec<usize> {
    let top = env.iter().copied().fold(0.0, f64::max);
    (0..env.len())
        .filter(|&i| {
            let left = i == 0 || env[i] >= env[i - 1];
            let right = i + 1 == env.len() || env[i] > env[i + 1];
            left && right && env[i] >= share * top
        })
        .collect()
}

/// The maximum of `response` about point `i` of `curve`: Newton by `solver` at trial
/// frequencies between its neighbours, from the coefficients interpolated between the
/// points about each; the best point solved (at least as high as point i), or `None` where
/// the curve does not run forward in frequency about i (a fold) or no trial converged.
pub fn refine_at(
    solver: &Hb,
    curve: &[HbPoint],
    i: usize,
    response: &impl Fn(&HbPoint) -> f64,
) -> Option<HbPoint> {
    if i == 0 || i + 1 >= curve.len() {
        return None;
    }
    let f = |j: usize| curve[j].point.f_hz;
    if !(f(i - 1) < f(i) && f(i) < f(i + 1)) {
        return None;
    }
    let mut found: Option<(f64, HbPoint)> = None;
    let mut at = |x: f64| {
        let Some(pt) = solver.solve_point(&interpolated(curve, i, x), x) else {
            return f64::NAN;
        };
        let a = response(&pt);
        if found.as_ref().is_none_or(|(b, _)| a > *b) {
            found = Some((a, pt));
        }
        a
    };
    maximise(&mut at, f(i - 1), f(i), f(i + 1), response(&curve[i]));
    found
        .filter(|(a, _)| *a >= response(&curve[i]))
        .map(|(_, pt)| pt)
}

/// The coefficients at `x` [Hz] interpolated linearly between the points of `curve` about
/// point `i` (i − 1 and i below f_i, i and i + 1 above): a start for Newton between them.
pub fn interpolated(curve: &[HbPoint], i: usize, x: f64) -> Vec<f64> {
    let f = |j: usize| curve[j].point.f_hz;
    let (lo, hi) = if x <= f(i) { (i - 1, i) } else { (i, i + 1) };
    let u = (x - f(lo)) / (f(hi) - f(lo));
    curve[lo]
        .coefficients
        .iter()
        .zip(&curve[hi].coefficients)
        .map(|(a, b)| a + u * (b - a))
        .collect()
}

/// The highest `response` along `curve` (in continuation order): every candidate maximum
/// within [`CANDIDATE_SHARE`] of the highest point refined by [`refine_at`]; (f [Hz],
/// response), or `None` for no points.
pub fn curve_peak(
    solver: &Hb,
    curve: &[HbPoint],
    response: impl Fn(&HbPoint) -> f64,
) -> Option<(f64, f64)> {
    let env: Vec<f64> = curve.iter().map(&response).collect();
    let mut best: Option<(f64, f64)> = None;
    for i in candidates(&env, CANDIDATE_SHARE) {
        let (f, a) = match refine_at(solver, curve, i, &response) {
            Some(pt) => (pt.point.f_hz, response(&pt)),
            None => (curve[i].point.f_hz, env[i]),
        };
        if best.is_none_or(|(_, b)| a > b) {
            best = Some((f, a));
        }
    }
    best
}

/// The maximum of `g` between `a` and `c`, given b in (a, c) with g(b) = `gb` at least g at
/// either end: Brent's method (parabolic steps, golden sections where they fail) to a relative
/// tolerance [`F_TOL`] in x. Returns (x, g(x)).
pub fn maximise(g: &mut impl FnMut(f64) -> f64, a: f64, b: f64, c: f64, gb: f64) -> (f64, f64) {
    const GOLD: f64 = 0.381_966_011_250_105_1;
    let (mut a, mut c) = (a, c);
    // Minimise −g.
    let (mut x, mut w, mut v) = (b, b, b);
    let (mut fx, mut fw, mut fv) = (-gb, -gb, -gb);
    let (mut d, mut e): (f64, f64) = (0.0, 0.0);
    for _ in 0..60 {
        let xm = 0.5 * (a + c);
        let tol1 = F_TOL * x.abs() + 1e-12;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (c - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            e = d;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (a - x) && p < q * (c - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || c - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { c - x };
            d = GOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = -g(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                c = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                c = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, -fx)
}
