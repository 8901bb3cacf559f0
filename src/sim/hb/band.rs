//! Banded matrices and their LU factorisation with partial pivoting: the Jacobian of a ring's
//! harmonic balance, where each sector touches only its two neighbours, costs O(m·kl·(kl + ku))
//! to factor instead of O(m³).

/// A square matrix of size m with kl sub- and ku super-diagonals. Row i stores columns
/// i − kl … i + ku + kl (the extra kl hold the fill-in of row exchanges).
#[derive(Debug, Clone)]
pub struct BandMatrix {
    m: usize,
    kl: usize,
    ku: usize,
    width: usize,
    data: Vec<f64>,
}

impl BandMatrix {
    /// The m×m zero matrix with `kl` sub- and `ku` super-diagonals.
    pub fn zeros(m: usize, kl: usize, ku: usize) -> Self {
        let width = 2 * kl + ku + 1;
        BandMatrix {
            m,
            kl,
            ku,
            width,
            data: vec![0.0; m * width],
        }
    }

    /// Size m.
    pub fn size(&self) -> usize {
        self.m
    }

    #[inline]
    fn at(&self, i: usize, j: usize) -> usize {
        debug_assert!(j + self.kl >= i && j <= i + self.ku + self.kl);
        i * self.width + (j + self.kl - i)
    }

    /// Whether (i, j) lies inside the band.
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.m && j < self.m && j + self.kl >= i && j <= i + self.ku
    }

    /// Adds `v` to entry (i, j), which must lie in the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        assert!(self.in_band(i, j), "({i}, {j}) outside the band");
        let k = self.at(i, j);
        self.data[k] += v;
    }

    /// Entry (i, j) (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if self.in_band(i, j) {
            self.data[self.at(i, j)]
        } else {
            0.0
        }
    }

    /// y = A·x.
    pub fn mul(&self, x: &[f64]) -> Vec<f64> {
        (0..self.m)
            .map(|i| {
                let lo = i.saturating_sub(self.kl);
                let hi = (i + self.ku).min(self.m - 1);
                (lo..=hi).map(|j| self.data[self.at(i, j)] * x[j]).sum()
            })
            .collect()
    }

    /// The LU factorisation with partial pivoting; `None` if the matrix is singular.
    pub fn lu(mut self) -> Option<BandLu> {
        let (m, kl, ku) = (self.m, self.kl, self.ku);
        let mut pivots = vec![0usize; m];
        for k in 0..m {
            let last_row = (k + kl).min(m - 1);
            let (mut p, mut best) = (k, 0.0);
            for r in k..=last_row {
                let v = self.data[self.at(r, k)].abs();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return None;
            }
            pivots[k] = p;
            let last_col = (k + kl + ku).min(m - 1);
            if p != k {
                for c in k..=last_col {
                    let (a, b) = (self.at(k, c), self.at(p, c));
                    self.data.swap(a, b);
                }
            }
            let pivot = self.data[self.at(k, k)];
            for r in k + 1..=last_row {
                let ir = self.at(r, k);
                let f = self.data[ir] / pivot;
                self.data[ir] = f;
                if f == 0.0 {
                    continue;
                }
                let (rk, rr) = (self.at(k, k + 1), self.at(r, k + 1));
                for c in 0..last_col - k {
                    self.data[rr + c] -= f * self.data[rk + c];
                }
            }
        }
        Some(BandLu { a: self, pivots })
    }
}

/// A factorised [`BandMatrix`].
#[derive(Debug, Clone)]
pub struct BandLu {
    a: BandMatrix,
    pivots: Vec<usize>,
}

impl BandLu {
    /// Solves A·x = b in place.
    pub fn solve(&self, b: &mut [f64]) {
        let a = &self.a;
        let (m, kl, ku) = (a.m, a.kl, a.ku);
        for k in 0..m {
            let p = self.pivots[k];
            if p != k {
                b.swap(k, p);
            }
            let bk = b[k];
            if bk != 0.0 {
                for r in k + 1..=(k + kl).min(m - 1) {
                    b[r] -= a.data[a.at(r, k)] * bk;
                }
            }
        }
        for k in (0..m).rev() {
            let last_col = (k + kl + ku).min(m - 1);
            let mut s = b[k];
            for c in k + 1..=last_col {
                s -= a.data[a.at(k, c)] * b[c];
            }
            b[k] = s / a.data[a.at(k, k)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn solves_like_a_dense_lu_with_pivoting() {
        let (m, kl, ku) = (23, 4, 3);
        let mut a = BandMatrix::zeros(m, kl, ku);
        let mut d = DMatrix::zeros(m, m);
        for i in 0..m {
            for j in i.saturating_sub(kl)..=(i + ku).min(m - 1) {
                // Small diagonal entries force row exchanges.
                let v = ((i * 7 + j * 13) % 11) as f64 - 5.0 + if i == j { 0.01 } else { 0.0 };
                a.add(i, j, v);
                d[(i, j)] = v;
            }
        }
        let b: Vec<f64> = (0..m).map(|i| (i as f64).sin()).collect();
        let y = a.mul(&b);
        let dense = d.clone() * DVector::from_column_slice(&b);
        for i in 0..m {
            assert!((y[i] - dense[i]).abs() < 1e-12);
        }
        let lu = a.lu().unwrap();
        let mut x = b.clone();
        lu.solve(&mut x);
        let r = d * DVector::from_column_slice(&x) - DVector::from_column_slice(&b);
        assert!(r.amax() < 1e-9, "residual {}", r.amax());
    }
}
