//! A small matrix written in place of a file, as rows: `[[2, -1], [-1, 2]]` (a preset's TOML
//! array of arrays, or the same text after `--set`), for the few-DOF blades that need no
//! finite-element program.

use nalgebra::DMatrix;

use super::StructureError;

/// Whether `text` is an inline matrix rather than a file's path: it starts with `[`.
pub fn is_inline(text: &str) -> bool {
    text.trim_start().starts_with('[')
}

/// The largest inline matrix side: beyond it, write a Matrix Market file.
pub const MAX_SIDE: usize = 64;

/// The matrix of rows `text` (`[[a, b], [c, d]]`, whitespace and newlines free, one trailing
/// comma allowed); each fault is named: a missing bracket, an entry that is not a finite
/// number (by row and column), rows of unequal length, a matrix not square or over
/// [`MAX_SIDE`] wide.
pub fn parse(text: &str) -> Result<DMatrix<f64>, StructureError> {
    let bad = |why: String| StructureError(format!("inline matrix: {why}"));
    let body = text.trim();
    let inner = body
        .strip_prefix('[')
        .and_then(|b| b.strip_suffix(']'))
        .ok_or_else(|| bad("write it as rows, [[a, b], [c, d]]".into()))?;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut rest = inner.trim();
    while !rest.is_empty() {
        let r = rows.len() + 1;
        let open = rest
            .strip_prefix('[')
            .ok_or_else(|| bad(format!("row {r} does not start with `[`")))?;
        let close = open
            .find(']')
            .ok_or_else(|| bad(format!("row {r} has no closing `]`")))?;
        let entries = open[..close].trim().trim_end_matches(',');
        let row = entries
            .split(',')
            .enumerate()
            .map(|(c, v)| {
                let v = v.trim();
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        bad(format!(
                            "row {r}, column {}: `{v}` is not a finite number",
                            c + 1
                        ))
                    })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        if row.len() > MAX_SIDE || rows.len() >= MAX_SIDE {
            return Err(bad(format!(
                "more than {MAX_SIDE} rows or columns: write a Matrix Market file"
            )));
        }
        if let Some(first) = rows.first().filter(|f| f.len() != row.len()) {
            return Err(bad(format!(
                "row {r} has {} entries, row 1 has {}",
                row.len(),
                first.len()
            )));
        }
        rows.push(row);
        rest = open[close + 1..].trim_start();
        rest = rest.strip_prefix(',').unwrap_or(rest).trim_start();
    }
    let n = rows.len();
    if n == 0 {
        return Err(bad("no rows".into()));
    }
    if rows[0].len() != n {
        return Err(bad(format!(
            "{n} rows of {} entries: a blade's matrix is square",
            rows[0].len()
        )));
    }
    Ok(DMatrix::from_fn(n, n, |i, j| rows[i][j]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_read_as_written_and_faults_are_named() {
        let a = parse(" [[2, -1.5],\n [-1.5e0, 3,] ,] ").unwrap();
        assert_eq!(a, DMatrix::from_row_slice(2, 2, &[2.0, -1.5, -1.5, 3.0]));
        assert_eq!(parse("[[0.2]]").unwrap()[(0, 0)], 0.2);
        let e = |t: &str| parse(t).unwrap_err().0;
        assert!(e("[[1, 2], [3]]").contains("row 2 has 1 entries, row 1 has 2"));
        assert!(e("[[1, x]]").contains("row 1, column 2: `x` is not a finite number"));
        assert!(e("[[1, inf], [0, 1]]").contains("row 1, column 2"));
        assert!(e("[[1, 2]]").contains("square"));
        assert!(e("[1, 2]").contains("row 1 does not start with `[`"));
        assert!(e("[[1, 2]").contains("row 1 has no closing"));
        assert!(e("[]").contains("no rows"));
        assert!(is_inline(" [[1]]") && !is_inline("m.mtx"));
    }
}
