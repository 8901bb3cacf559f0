//! The balance's Jacobian by X: a banded core (the bodies that carry contacts, their
//! neighbours' springs, the stick laws' force unknowns) and *leaves*, blocks of unknowns
//! joined to one core block only (a matrix blade's modal bodies, each held by its springs to
//! the blade's contact body). A solve eliminates every leaf first — its Schur complement
//! added to its host's diagonal block, the frequency-domain condensation of the linear
//! degrees of freedom onto the contacts' — so the banded factorisation has the size of the
//! core, whatever the size of the blade, and the leaves cost one small solve each.

use nalgebra::DMatrix;
use nalgebra::linalg::LU;

use super::band::{BandLu, BandMatrix};

/// One leaf: its block's first unknown, its host block's, and the three blocks that join them
/// (each `span`×`span`).
#[derive(Debug, Clone)]
struct Leaf {
    at: usize,
    host: usize,
    /// ∂R_leaf/∂X_leaf.
    own: DMatrix<f64>,
    /// ∂R_leaf/∂X_host.
    to_host: DMatrix<f64>,
    /// ∂R_host/∂X_leaf.
    from_host: DMatrix<f64>,
}

/// A square matrix of a banded core of size `core` followed by leaves of `span` unknowns
/// each, every leaf touching itself and one block of the core.
#[derive(Debug, Clone)]
pub struct LeafBand {
    core: BandMatrix,
    span: usize,
    leaves: Vec<Leaf>,
}

impl LeafBand {
    /// The zero matrix with a core of size `core` and `bandwidth` sub- and super-diagonals,
    /// and one leaf of `span` unknowns per entry of `hosts` (its host block's first unknown in
    /// the core), the leaves' unknowns after the core's in that order.
    pub fn zeros(core: usize, bandwidth: usize, span: usize, hosts: &[usize]) -> Self {
        let leaves = (hosts.iter().enumerate())
            .map(|(l, &host)| Leaf {
                at: core + l * span,
                host,
                own: DMatrix::zeros(span, span),
                to_host: DMatrix::zeros(span, span),
                from_host: DMatrix::zeros(span, span),
            })
            .collect();
        LeafBand {
            core: BandMatrix::zeros(core, bandwidth, bandwidth),
            span,
            leaves,
        }
    }

    /// Size (core and leaves).
    pub fn size(&self) -> usize {
        self.core.size() + self.leaves.len() * self.span
    }

    /// The leaf that unknown `i` (beyond the core) belongs to.
    fn leaf(&self, i: usize) -> usize {
        (i - self.core.size()) / self.span
    }

    /// Where (i, j) is stored: `None` outside the structure.
    fn slot(&self, i: usize, j: usize) -> Option<(Option<usize>, Part, usize, usize)> {
        let core = self.core.size();
        match (i < core, j < core) {
            (true, true) => self.core.in_band(i, j).then_some((None, Part::Core, i, j)),
            (false, false) => {
                let l = self.leaf(i);
                let at = self.leaves[l].at;
                (self.leaf(j) == l).then_some((Some(l), Part::Own, i - at, j - at))
            }
            (false, true) => {
                let l = self.leaf(i);
                let (at, host) = (self.leaves[l].at, self.leaves[l].host);
                (host..host + self.span).contains(&j).then_some((
                    Some(l),
                    Part::ToHost,
                    i - at,
                    j - host,
                ))
            }
            (true, false) => {
                let l = self.leaf(j);
                let (at, host) = (self.leaves[l].at, self.leaves[l].host);
                (host..host + self.span).contains(&i).then_some((
                    Some(l),
                    Part::FromHost,
                    i - host,
                    j - at,
                ))
            }
        }
    }

    /// Adds `v` to entry (i, j), which must lie in the structure.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let Some((leaf, part, r, c)) = self.slot(i, j) else {
            panic!("({i}, {j}) outside the band and its leaves");
        };
        match (leaf, part) {
            (None, _) => self.core.add(r, c, v),
            (Some(l), Part::Own) => self.leaves[l].own[(r, c)] += v,
            (Some(l), Part::ToHost) => self.leaves[l].to_host[(r, c)] += v,
            (Some(l), _) => self.leaves[l].from_host[(r, c)] += v,
        }
    }

    /// Entry (i, j) (zero outside the structure).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        match self.slot(i, j) {
            None => 0.0,
            Some((None, _, r, c)) => self.core.get(r, c),
            Some((Some(l), Part::Own, r, c)) => self.leaves[l].own[(r, c)],
            Some((Some(l), Part::ToHost, r, c)) => self.leaves[l].to_host[(r, c)],
            Some((Some(l), _, r, c)) => self.leaves[l].from_host[(r, c)],
        }
    }

    /// The factorisation: every leaf's own block, and the core with the leaves' Schur
    /// complements; `None` if a leaf's block or the condensed core is singular.
    pub fn lu(&self) -> Option<LeafBandLu> {
        let mut core = self.core.clone();
        let span = self.span;
        let mut leaves = Vec::with_capacity(self.leaves.len());
        for leaf in &self.leaves {
            let lu = leaf.own.clone().lu();
            // own⁻¹·to_host, and the host's block less from_host·own⁻¹·to_host.
            let mut g = leaf.to_host.clone();
            if !lu.solve_mut(&mut g) || g.iter().any(|v| !v.is_finite()) {
                return None;
            }
            let schur = &leaf.from_host * &g;
            for r in 0..span {
                for c in 0..span {
                    let v = schur[(r, c)];
                    if v != 0.0 {
                        core.add(leaf.host + r, leaf.host + c, -v);
                    }
                }
            }
            leaves.push(FactoredLeaf {
                at: leaf.at,
                host: leaf.host,
                lu,
                g,
                from_host: leaf.from_host.clone(),
            });
        }
        Some(LeafBandLu {
            core: core.lu()?,
            core_size: self.core.size(),
            leaves,
        })
    }
}

/// Which block of a leaf an entry lies in.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Part {
    Core,
    Own,
    ToHost,
    FromHost,
}

/// A factorised leaf.
#[derive(Debug, Clone)]
struct FactoredLeaf {
    at: usize,
    host: usize,
    lu: LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    /// own⁻¹·to_host.
    g: DMatrix<f64>,
    from_host: DMatrix<f64>,
}

/// A factorised [`LeafBand`].
#[derive(Debug, Clone)]
pub struct LeafBandLu {
    core: BandLu,
    core_size: usize,
    leaves: Vec<FactoredLeaf>,
}

impl LeafBandLu {
    /// Solves A·x = b in place: each leaf's right side condensed onto its host, the core
    /// solved, each leaf recovered from its host.
    pub fn solve(&self, b: &mut [f64]) {
        let mut own_solutions = Vec::with_capacity(self.leaves.len());
        for leaf in &self.leaves {
            let span = leaf.g.nrows();
            let mut y = nalgebra::DVector::from_column_slice(&b[leaf.at..leaf.at + span]);
            leaf.lu.solve_mut(&mut y);
            let push = &leaf.from_host * &y;
            for r in 0..span {
                b[leaf.host + r] -= push[r];
            }
            own_solutions.push(y);
        }
        self.core.solve(&mut b[..self.core_size]);
        for (leaf, y) in self.leaves.iter().zip(own_solutions) {
            let span = leaf.g.nrows();
            let host = nalgebra::DVector::from_column_slice(&b[leaf.host..leaf.host + span]);
            let x = y - &leaf.g * host;
            b[leaf.at..leaf.at + span].copy_from_slice(x.as_slice());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A banded core with two leaves on one host and one on another solves as the dense
    /// matrix does.
    #[test]
    fn solves_as_the_dense_matrix() {
        let (core, span) = (6, 2);
        let hosts = [0, 0, 4];
        let mut a = LeafBand::zeros(core, 2, span, &hosts);
        let n = a.size();
        let mut dense = DMatrix::zeros(n, n);
        let mut seed = 1u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for i in 0..n {
            for j in 0..n {
                if a.slot(i, j).is_some() {
                    let v = next() + if i == j { 4.0 } else { 0.0 };
                    a.add(i, j, v);
                    dense[(i, j)] = v;
                }
            }
        }
        for i in 0..n {
            for j in 0..n {
                assert_eq!(a.get(i, j), dense[(i, j)]);
            }
        }
        let rhs: Vec<f64> = (0..n).map(|_| next()).collect();
        let mut x = rhs.clone();
        a.lu().expect("regular").solve(&mut x);
        let exact = dense
            .lu()
            .solve(&nalgebra::DVector::from_vec(rhs))
            .expect("regular");
        for i in 0..n {
            assert!(
                (x[i] - exact[i]).abs() < 1e-12,
                "{i}: {} vs {}",
                x[i],
                exact[i]
            );
        }
    }
}
