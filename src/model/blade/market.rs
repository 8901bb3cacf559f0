//! Matrix Market files (NIST's exchange format) of real matrices: read into a dense matrix,
//! and written in symmetric coordinate form.
//!
//! Read: the header `%%MatrixMarket matrix FORMAT FIELD SYMMETRY` (case-insensitive) with
//! FORMAT `coordinate` (rows `i j value`, 1-based; repeated entries add up, as in an FE
//! assembly) or `array` (values column by column), FIELD `real` or `integer`, SYMMETRY
//! `general` or `symmetric` (the lower triangle only, row ≥ column; mirrored on reading).
//! Lines starting with `%` after the header are comments; blank lines are skipped. Every fault
//! is an error naming the file, the line and the rule; nothing panics, whatever the bytes.
//!
//! Hand-written rather than nalgebra-sparse's `io` reader: that one panics on a dimension
//! beyond `usize` (it unwraps the parse), reads an `integer` file only into an integer
//! matrix, and names no line for a fault of the values.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::DMatrix;

use super::StructureError;

/// The largest matrix read (rows or columns): a dense matrix of this size takes 128 MB.
pub const MAX_SIZE: usize = 4000;

/// Reads the Matrix Market file at `path` (see the module docs); the file's name as given
/// names it in every error.
pub fn read(path: &Path) -> Result<DMatrix<f64>, StructureError> {
    let name = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| StructureError(format!("{name}: cannot be read: {e}")))?;
    parse(&bytes, &name)
}

/// Parses Matrix Market `bytes` (see the module docs), naming them `name` in errors.
pub fn parse(bytes: &[u8], name: &str) -> Result<DMatrix<f64>, StructureError> {
    let fail = |line: usize, what: String| StructureError(format!("{name}, line {line}: {what}"));
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        fail(
            line,
            "not text (UTF-8): a Matrix Market file is plain text".into(),
        )
    })?;
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    let (_, header) = lines.next().ok_or_else(|| {
        fail(
            1,
            "the file is empty; it must begin with %%MatrixMarket".into(),
        )
    })?;
    let words: Vec<String> = header.split_whitespace().map(str::to_lowercase).collect();
    let words: Vec<&str> = words.iter().map(String::as_str).collect();
    let header_rule = "the header must read `%%MatrixMarket matrix coordinate|array \
                       real|integer general|symmetric`";
    let [banner, object, format, field, symmetry] = words[..] else {
        return Err(fail(1, format!("`{header}`: {header_rule}")));
    };
    if banner != "%%matrixmarket" || object != "matrix" {
        return Err(fail(1, format!("`{header}`: {header_rule}")));
    }
    let dense = match format {
        "coordinate" => false,
        "array" => true,
        other => return Err(fail(1, format!("format `{other}`: {header_rule}"))),
    };
    if !matches!(field, "real" | "integer") {
        return Err(fail(
            1,
            format!(
                "field `{field}`: a mass or stiffness matrix holds real values (real or \
                 integer)"
            ),
        ));
    }
    let symmetric = match symmetry {
        "general" => false,
        "symmetric" => true,
        other => {
            return Err(fail(
                1,
                format!("symmetry `{other}`: a mass or stiffness matrix is general or symmetric"),
            ));
        }
    };
    let mut data = lines.filter(|(_, l)| !l.is_empty() && !l.starts_with('%'));
    let (size_line, size) = data
        .next()
        .ok_or_else(|| fail(1, "the file ends before its size line".into()))?;
    let counts: Vec<&str> = size.split_whitespace().collect();
    let want = if dense { 2 } else { 3 };
    if counts.len() != want {
        return Err(fail(
            size_line,
            format!(
                "`{size}`: the size line of a {format} file holds {want} whole numbers ({})",
                if dense {
                    "rows columns"
                } else {
                    "rows columns entries"
                }
            ),
        ));
    }
    let whole = |s: &str| -> Result<usize, StructureError> {
        s.parse::<usize>().map_err(|_| {
            fail(
                size_line,
                format!("`{s}` is not a whole number (the size line `{size}`)"),
            )
        })
    };
    let (rows, cols) = (whole(counts[0])?, whole(counts[1])?);
    if rows > MAX_SIZE || cols > MAX_SIZE {
        return Err(fail(
            size_line,
            format!(
                "{rows}×{cols} is larger than {MAX_SIZE}×{MAX_SIZE}, the largest matrix read \
                 (reduce the model first, with a Craig–Bampton reduction in the FE code)"
            ),
        ));
    }
    if symmetric && rows != cols {
        return Err(fail(
            size_line,
            format!("a symmetric matrix is square, not {rows}×{cols}"),
        ));
    }
    let value = |line: usize, s: &str| -> Result<f64, StructureError> {
        let x: f64 = s
            .parse()
            .map_err(|_| fail(line, format!("`{s}` is not a number")))?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(fail(
                line,
                format!("`{s}`: every value must be a finite number"),
            ))
        }
    };
    if dense {
        // Column by column; a symmetric file holds the lower triangle of each column. The
        // values are counted before the matrix is made, so that a short file costs nothing.
        let values: Vec<(usize, &str)> = data
            .flat_map(|(n, l)| l.split_whitespace().map(move |w| (n, w)))
            .collect();
        let slots = if symmetric {
            rows * (rows + 1) / 2
        } else {
            rows * cols
        };
        if values.len() < slots {
            return Err(fail(
                size_line,
                format!("the file ends after {} of its {slots} values", values.len()),
            ));
        }
        if let Some(&(line, w)) = values.get(slots) {
            return Err(fail(
                line,
                format!("`{w}`: more values than the {slots} of {rows}×{cols}"),
            ));
        }
        let mut a = DMatrix::zeros(rows, cols);
        let cells =
            (0..cols).flat_map(|c| (if symmetric { c } else { 0 }..rows).map(move |r| (r, c)));
        for ((r, c), &(line, w)) in cells.zip(&values) {
            let x = value(line, w)?;
            a[(r, c)] = x;
            if symmetric {
                a[(c, r)] = x;
            }
        }
        return Ok(a);
    }
    let entries = whole(counts[2])?;
    let mut read = 0usize;
    let mut triplets = Vec::new();
    for (line, l) in data {
        let words: Vec<&str> = l.split_whitespace().collect();
        if words.len() != 3 {
            return Err(fail(
                line,
                format!("`{l}`: an entry of a coordinate file is `row column value`"),
            ));
        }
        if read == entries {
            return Err(fail(
                line,
                format!("`{l}`: more entries than the {entries} the size line gives"),
            ));
        }
        let index = |s: &str, of: usize, what: &str| -> Result<usize, StructureError> {
            s.parse::<usize>()
                .ok()
                .filter(|&i| (1..=of).contains(&i))
                .map(|i| i - 1)
                .ok_or_else(|| fail(line, format!("{what} `{s}` is not in 1 … {of}")))
        };
        let (r, c) = (
            index(words[0], rows, "row")?,
            index(words[1], cols, "column")?,
        );
        let x = value(line, words[2])?;
        if symmetric && r < c {
            return Err(fail(
                line,
                format!(
                    "entry ({}, {}) lies above the diagonal: a symmetric file holds the lower \
                     triangle (row ≥ column)",
                    r + 1,
                    c + 1
                ),
            ));
        }
        triplets.push((r, c, x));
        read += 1;
    }
    if read < entries {
        return Err(fail(
            size_line,
            format!("the file ends after {read} of the {entries} entries its size line gives"),
        ));
    }
    let mut a = DMatrix::zeros(rows, cols);
    for (r, c, x) in triplets {
        a[(r, c)] += x;
        if symmetric && r != c {
            a[(c, r)] += x;
        }
    }
    Ok(a)
}

/// The symmetric matrix `a` as a Matrix Market `coordinate real symmetric` file: its lower
/// triangle's non-zero entries, each value in the shortest form that reads back exactly;
/// `comment` (one line per line) after the header.
pub fn write_symmetric(a: &DMatrix<f64>, comment: &str) -> String {
    let n = a.nrows();
    let entries: Vec<(usize, usize, f64)> = (0..n)
        .flat_map(|c| (c..n).map(move |r| (r, c)))
        .filter_map(|(r, c)| {
            let x = 0.5 * (a[(r, c)] + a[(c, r)]);
            (x != 0.0).then_some((r, c, x))
        })
        .collect();
    let mut s = String::from("%%MatrixMarket matrix coordinate real symmetric\n");
    for l in comment.lines() {
        let _ = writeln!(s, "% {l}");
    }
    let _ = writeln!(s, "{n} {n} {}", entries.len());
    for (r, c, x) in entries {
        let _ = writeln!(s, "{} {} {x:e}", r + 1, c + 1);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse(text.as_bytes(), "k.mtx").unwrap_err().0
    }

    #[test]
    fn coordinate_and_array_files_read_alike() {
        let coordinate = "%%MatrixMarket matrix coordinate real symmetric\n% a comment\n\
                          3 3 4\n1 1 2.0\n2 1 -1\n2 2 2\n3 3 1e3\n";
        let array = "%%MatrixMarket matrix array integer symmetric\n3 3\n2\n-1\n0\n2\n0\n1000\n";
        let general = "%%MATRIXMARKET MATRIX ARRAY REAL GENERAL\n3 3\n2 -1 0\n-1 2 0\n0 0 1000\n";
        let a = parse(coordinate.as_bytes(), "a").unwrap();
        assert_eq!(a, parse(array.as_bytes(), "b").unwrap());
        assert_eq!(a, parse(general.as_bytes(), "c").unwrap());
        assert_eq!(a[(0, 1)], -1.0);
        assert_eq!(a[(2, 2)], 1000.0);
        // Repeated entries add up (an FE assembly's way).
        let twice = "%%MatrixMarket matrix coordinate real general\n1 1 2\n1 1 1.5\n1 1 0.5\n";
        assert_eq!(parse(twice.as_bytes(), "d").unwrap()[(0, 0)], 2.0);
    }

    #[test]
    fn written_files_read_back_exactly() {
        let a = DMatrix::from_row_slice(
            3,
            3,
            &[1.0 / 3.0, -0.1, 0.0, -0.1, 2e-17, 7.0, 0.0, 7.0, 1e300],
        );
        let text = write_symmetric(&a, "reduced mass\nof a beam");
        assert!(text.starts_with("%%MatrixMarket matrix coordinate real symmetric\n% reduced"));
        assert_eq!(parse(text.as_bytes(), "x").unwrap(), a);
    }

    #[test]
    fn each_fault_names_the_line_and_the_rule() {
        let h = "%%MatrixMarket matrix coordinate real symmetric\n";
        assert!(err("").contains("line 1: the file is empty"));
        assert!(
            err("%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n")
                .contains("field `complex`")
        );
        assert!(err("%%MatrixMarket matrix coordinate real hermitian\n").contains("hermitian"));
        assert!(err("hello\n").contains("line 1: `hello`: the header must read"));
        assert!(err(&format!("{h}2 2\n")).contains("line 2: `2 2`: the size line"));
        assert!(err(&format!("{h}2 3 1\n")).contains("symmetric matrix is square, not 2×3"));
        assert!(err(&format!("{h}2 2 1\n1 2 5\n")).contains("line 3: entry (1, 2) lies above"));
        assert!(err(&format!("{h}2 2 1\n3 1 5\n")).contains("line 3: row `3` is not in 1 … 2"));
        assert!(err(&format!("{h}2 2 1\n1 1 nan\n")).contains("line 3: `nan`: every value"));
        assert!(err(&format!("{h}2 2 1\n1 1 x\n")).contains("`x` is not a number"));
        assert!(err(&format!("{h}2 2 2\n1 1 1\n")).contains("ends after 1 of the 2 entries"));
        assert!(err(&format!("{h}2 2 1\n1 1 1\n2 2 1\n")).contains("line 4: `2 2 1`: more"));
        assert!(err(&format!("{h}99999999999999999999999 1 1\n")).contains("not a whole number"));
        assert!(err(&format!("{h}5000 5000 0\n")).contains("larger than 4000×4000"));
        let array = "%%MatrixMarket matrix array real general\n2 2\n1 2 3\n";
        assert!(err(array).contains("line 2: the file ends after 3 of its 4 values"));
        let e = parse(
            b"%%MatrixMarket matrix array real general\n1 1\n\xff\n",
            "k.mtx",
        );
        assert!(e.unwrap_err().0.contains("k.mtx, line 3: not text"));
    }
}
