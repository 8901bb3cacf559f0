//! A harmonic's 2×2 block: how a linear term acts on one harmonic's cosine and sine
//! coefficients (a, b), Y = a − i·b; a term whose harmonics do not mix is one block per
//! harmonic (the balance's springs and bodies, a leaf's Jacobian).

/// A 2×2 block acting on (a, b).
pub type Block = [[f64; 2]; 2];

/// Multiplication of Y = a − i·b by the complex re + i·im.
pub fn complex(re: f64, im: f64) -> Block {
    [[re, im], [-im, re]]
}

/// m·v.
pub fn apply(m: &Block, v: [f64; 2]) -> [f64; 2] {
    [
        m[0][0] * v[0] + m[0][1] * v[1],
        m[1][0] * v[0] + m[1][1] * v[1],
    ]
}

/// mᵀ.
pub fn transpose(m: &Block) -> Block {
    [[m[0][0], m[1][0]], [m[0][1], m[1][1]]]
}

/// a·b.
pub fn mul(a: &Block, b: &Block) -> Block {
    let mut c = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

/// a⁻¹; `None` if `a` is singular.
pub fn invert(a: &Block) -> Option<Block> {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    (det != 0.0 && det.is_finite()).then(|| {
        [
            [a[1][1] / det, -a[0][1] / det],
            [-a[1][0] / det, a[0][0] / det],
        ]
    })
}
