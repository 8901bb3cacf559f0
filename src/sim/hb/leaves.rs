//! The balance's Jacobian by X: a banded core (the bodies that carry contacts, their
//! neighbours' springs, the stick laws' force unknowns) and *leaves*, blocks of unknowns
//! joined to one core block only (a matrix blade's modal bodies, each held by its springs to
//! the blade's contact body). A solve eliminates every leaf first — its Schur complement
//! added to its host's diagonal block, the frequency-domain condensation of the linear
//! degrees of freedom onto the contacts' — so the banded factorisation has the size of the
//! core, whatever the size of the blade, and the leaves cost one small solve each.
//!
//! A leaf is linear, so its harmonics do not mix: each of its three blocks is block-diagonal,
//! one 2×2 block (cosine, sine) per harmonic, and its solve is one 2×2 solve per harmonic.

use super::band::{BandLu, BandMatrix};
use super::block::{Block, apply, invert, mul};

/// One leaf: its block's first unknown, its host block's, and per harmonic the three 2×2
/// blocks that join them.
#[derive(Debug, Clone)]
struct Leaf {
    at: usize,
    host: usize,
    /// ∂R_leaf/∂X_leaf.
    own: Vec<Block>,
    /// ∂R_leaf/∂X_host.
    to_host: Vec<Block>,
    /// ∂R_host/∂X_leaf.
    from_host: Vec<Block>,
}

impl Leaf {
    fn part(&self, part: Part) -> &[Block] {
        match part {
            Part::Own => &self.own,
            Part::ToHost => &self.to_host,
            Part::FromHost => &self.from_host,
        }
    }

    fn part_mut(&mut self, part: Part) -> &mut [Block] {
        match part {
            Part::Own => &mut self.own,
            Part::ToHost => &mut self.to_host,
            Part::FromHost => &mut self.from_host,
        }
    }
}

/// A square matrix of a banded core of size `core` followed by leaves of `span` unknowns
/// each (`span`/2 harmonics of a cosine and a sine), every leaf touching itself and one
/// block of the core, harmonic by harmonic.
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
        assert!(span.is_multiple_of(2), "a cosine and a sine per harmonic");
        let zero = vec![[[0.0; 2]; 2]; span / 2];
        let leaves = (hosts.iter().enumerate())
            .map(|(l, &host)| Leaf {
                at: core + l * span,
                host,
                own: zero.clone(),
                to_host: zero.clone(),
                from_host: zero.clone(),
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

    /// Where (i, j) is stored: the core's (i, j), or a leaf's part, harmonic and place in
    /// its 2×2 block; `None` outside the structure.
    fn slot(&self, i: usize, j: usize) -> Option<Slot> {
        let core = self.core.size();
        // A leaf's entry: within one harmonic of its block and of the host's.
        let within = |r: usize, c: usize| (r / 2 == c / 2).then_some((r / 2, r % 2, c % 2));
        match (i < core, j < core) {
            (true, true) => self.core.in_band(i, j).then_some(Slot::Core),
            (false, false) => {
                let l = self.leaf(i);
                let at = self.leaves[l].at;
                let (k, r, c) = within(i - at, j.checked_sub(at)?)?;
                (self.leaf(j) == l).then_some(Slot::Leaf(l, Part::Own, k, r, c))
            }
            (false, true) => {
                let l = self.leaf(i);
                let (at, host) = (self.leaves[l].at, self.leaves[l].host);
                let (k, r, c) = within(i - at, j.checked_sub(host)?)?;
                (j < host + self.span).then_some(Slot::Leaf(l, Part::ToHost, k, r, c))
            }
            (true, false) => {
                let l = self.leaf(j);
                let (at, host) = (self.leaves[l].at, self.leaves[l].host);
                let (k, r, c) = within(i.checked_sub(host)?, j - at)?;
                (i < host + self.span).then_some(Slot::Leaf(l, Part::FromHost, k, r, c))
            }
        }
    }

    /// Adds `v` to entry (i, j), which must lie in the structure.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        match self.slot(i, j) {
            Some(Slot::Core) => self.core.add(i, j, v),
            Some(Slot::Leaf(l, part, k, r, c)) => self.leaves[l].part_mut(part)[k][r][c] += v,
            None => panic!("({i}, {j}) outside the band and its leaves"),
        }
    }

    /// Adds `blocks`, one 2×2 block per harmonic k (a cosine and a sine each), at rows
    /// i + 2k, i + 2k + 1 and columns j + 2k, j + 2k + 1 (i and j a body's first unknowns, or
    /// a harmonic's of it): a derivative whose harmonics do not mix, each block of which must
    /// lie in the structure. The place is looked up once for every harmonic.
    #[inline]
    pub fn add_harmonics(&mut self, i: usize, j: usize, blocks: impl IntoIterator<Item = Block>) {
        match self.slot(i, j) {
            Some(Slot::Core) => {
                for (k, v) in blocks.into_iter().enumerate() {
                    for (r, row) in v.iter().enumerate() {
                        for (c, &x) in row.iter().enumerate() {
                            self.core.add(i + 2 * k + r, j + 2 * k + c, x);
                        }
                    }
                }
            }
            Some(Slot::Leaf(l, part, first, 0, 0)) => {
                let own = &mut self.leaves[l].part_mut(part)[first..];
                for (b, v) in own.iter_mut().zip(blocks) {
                    for (r, row) in v.iter().enumerate() {
                        for (c, &x) in row.iter().enumerate() {
                            b[r][c] += x;
                        }
                    }
                }
            }
            _ => panic!("({i}, {j}) is not a harmonic's block of the band or its leaves"),
        }
    }

    /// Entry (i, j) (zero outside the structure).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        match self.slot(i, j) {
            None => 0.0,
            Some(Slot::Core) => self.core.get(i, j),
            Some(Slot::Leaf(l, part, k, r, c)) => self.leaves[l].part(part)[k][r][c],
        }
    }

    /// The factorisation: every leaf's own blocks inverted, and the core with the leaves'
    /// Schur complements; `None` if a leaf's block or the condensed core is singular.
    pub fn lu(&self) -> Option<LeafBandLu> {
        let mut core = self.core.clone();
        let mut leaves = Vec::with_capacity(self.leaves.len());
        for leaf in &self.leaves {
            let inverse: Vec<Block> = leaf.own.iter().map(invert).collect::<Option<_>>()?;
            // own⁻¹·to_host, and the host's block less from_host·own⁻¹·to_host.
            let g: Vec<Block> = (inverse.iter().zip(&leaf.to_host))
                .map(|(a, b)| mul(a, b))
                .collect();
            for (k, (f, g)) in leaf.from_host.iter().zip(&g).enumerate() {
                let schur = mul(f, g);
                for (r, row) in schur.iter().enumerate() {
                    for (c, &v) in row.iter().enumerate() {
                        if v != 0.0 {
                            core.add(leaf.host + 2 * k + r, leaf.host + 2 * k + c, -v);
                        }
                    }
                }
            }
            leaves.push(FactoredLeaf {
                at: leaf.at,
                host: leaf.host,
                inverse,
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

/// Where an entry is stored.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    Core,
    /// A leaf's part, harmonic, and row and column in its 2×2 block.
    Leaf(usize, Part, usize, usize, usize),
}

/// Which block of a leaf an entry lies in.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Part {
    Own,
    ToHost,
    FromHost,
}

/// A factorised leaf.
#[derive(Debug, Clone)]
struct FactoredLeaf {
    at: usize,
    host: usize,
    /// own⁻¹, own⁻¹·to_host and from_host, per harmonic.
    inverse: Vec<Block>,
    g: Vec<Block>,
    from_host: Vec<Block>,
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
            let y: Vec<[f64; 2]> = (leaf.inverse.iter().enumerate())
                .map(|(k, inv)| apply(inv, [b[leaf.at + 2 * k], b[leaf.at + 2 * k + 1]]))
                .collect();
            for (k, (f, y)) in leaf.from_host.iter().zip(&y).enumerate() {
                let push = apply(f, *y);
                b[leaf.host + 2 * k] -= push[0];
                b[leaf.host + 2 * k + 1] -= push[1];
            }
            own_solutions.push(y);
        }
        self.core.solve(&mut b[..self.core_size]);
        for (leaf, y) in self.leaves.iter().zip(own_solutions) {
            for (k, (g, y)) in leaf.g.iter().zip(y).enumerate() {
                let host = apply(g, [b[leaf.host + 2 * k], b[leaf.host + 2 * k + 1]]);
                b[leaf.at + 2 * k] = y[0] - host[0];
                b[leaf.at + 2 * k + 1] = y[1] - host[1];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::DMatrix;

    use super::*;

    /// A banded core with two leaves on one host and one on another solves as the dense
    /// matrix does, every entry of the structure random.
    #[test]
    fn solves_as_the_dense_matrix() {
        let (core, span) = (8, 4);
        let hosts = [0, 0, 4];
        let mut a = LeafBand::zeros(core, 3, span, &hosts);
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
