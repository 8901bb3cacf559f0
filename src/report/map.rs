//! Parameter maps: the sweep's peak amplitude of each response over a grid of two parameters,
//! computed in parallel, optionally as a deterministic shard of the grid, and merged back.

use crate::figure::heatmap::HeatMap;
use crate::figure::{fixed_params_line, response_names};
use crate::model::grid;
use crate::model::params::{Kind, Params, spec};
use crate::sim::hb::{Hb, HbPoint, HbSettings};
use crate::sim::period::SimError;
use crate::sim::run::{RunError, StudyKind, check, run_typed};
use crate::sim::study::Study;
use crate::sim::{PeriodPoint, Sweep};

use super::queue::{Queue, Steps};
use super::{refined_peaks, sweep_peaks};

/// A bad map request; the message names the flag, the value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct MapError(pub String);

/// One axis of the grid: `key` from `from` to `to` by `step`, both ends included.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Parameter key.
    pub key: String,
    /// The spec text as given (`a:b:step`).
    pub spec: String,
    /// Grid values.
    pub values: Vec<f64>,
}

/// Rounds away the binary noise of `a + i·step` so values print as people wrote them.
fn clean(x: f64) -> f64 {
    let r = (x * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

/// Parses `KEY=a:b:step` for flag `flag`: the key must be a numeric parameter (a real number,
/// or a whole number such as `eo` or `blades`, whose from, to and step must then be whole), the
/// range increasing (from = to: that one value), the step positive, and every value within the
/// key's range.
pub fn parse_axis(flag: &str, text: &str) -> Result<Axis, MapError> {
    let bad = |why: String| MapError(format!("{flag} `{text}`: {why}"));
    let (key, range) = text
        .split_once('=')
        .ok_or_else(|| bad("not of the form KEY=from:to:step".into()))?;
    let key = key.trim();
    let s = spec(key).ok_or_else(|| {
        bad(format!(
            "unknown parameter `{key}`; numeric parameters: {}",
            numeric_keys().join(", ")
        ))
    })?;
    let whole = match s.kind {
        Kind::Real { .. } => false,
        Kind::Int { .. } => true,
        _ => {
            return Err(bad(format!(
                "parameter `{key}` is not a number; numeric parameters: {}",
                numeric_keys().join(", ")
            )));
        }
    };
    let parts: Vec<&str> = range.split(':').collect();
    if parts.len() != 3 {
        return Err(bad("the range must be from:to:step".into()));
    }
    let num = |i: usize, what: &str| {
        parts[i]
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(format!("{what} `{}` is not a number", parts[i])))
    };
    let (a, b, step) = (num(0, "from")?, num(1, "to")?, num(2, "step")?);
    if step <= 0.0 {
        return Err(bad(format!("step {step} must be > 0")));
    }
    if b < a {
        return Err(bad(format!("reversed range: to {b} < from {a}")));
    }
    if whole
        && let Some((what, x)) = [("from", a), ("to", b), ("step", step)]
            .into_iter()
            .find(|(_, x)| x.fract() != 0.0)
    {
        return Err(bad(format!(
            "{what} {x} is not a whole number (`{key}` takes whole numbers)"
        )));
    }
    // In f64 first: a span of ±1e308 overflows to infinity, and its count to usize::MAX.
    let steps = (b - a) / step;
    if !steps.is_finite() {
        return Err(bad(
            "the range is too wide for its step (at most 100000 values)".into(),
        ));
    }
    if steps > 100_000.0 {
        return Err(bad(format!(
            "{:.0} values is too many (at most 100000)",
            steps.floor() + 1.0
        )));
    }
    let n = grid::count(a, b, step);
    if n > 100_000 {
        return Err(bad(format!("{n} values is too many (at most 100000)")));
    }
    let values: Vec<f64> = grid::inclusive(a, b, step).into_iter().map(clean).collect();
    let mut probe = Params::default();
    for v in &values {
        probe
            .set(key, &v.to_string())
            .map_err(|e| bad(e.to_string()))?;
    }
    Ok(Axis {
        key: key.to_string(),
        spec: range.trim().to_string(),
        values,
    })
}

/// The keys an axis may vary: the real- and whole-number-valued parameters.
fn numeric_keys() -> Vec<&'static str> {
    crate::model::params::SPECS
        .iter()
        .filter(|s| matches!(s.kind, Kind::Real { .. } | Kind::Int { .. }))
        .map(|s| s.key)
        .collect()
}

/// A shard `index` of `count` (0-based index, as `--shard i/n` with 0 <= i < n).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which slice.
    pub index: usize,
    /// How many slices.
    pub count: usize,
}

impl Shard {
    /// Its members among `total` items: every `count`-th from `index` (balanced,
    /// deterministic); all of them without a shard.
    pub fn members(shard: Option<Shard>, total: usize) -> Vec<usize> {
        let steps = Shard::steps(shard, total);
        (0..steps.len()).filter_map(|i| steps.get(i)).collect()
    }

    /// [`Shard::members`] as a progression (no list of them).
    pub fn steps(shard: Option<Shard>, total: usize) -> Steps {
        let s = shard.unwrap_or(Shard { index: 0, count: 1 });
        Steps {
            start: s.index,
            step: s.count,
            count: total.saturating_sub(s.index).div_ceil(s.count),
        }
    }
}

/// Parses `i/n`.
pub fn parse_shard(text: &str) -> Result<Shard, MapError> {
    let bad = |why: &str| MapError(format!("--shard `{text}`: {why}"));
    let (i, n) = text
        .split_once('/')
        .ok_or_else(|| bad("not of the form i/n"))?;
    let i: usize = i
        .trim()
        .parse()
        .map_err(|_| bad("i is not a whole number"))?;
    let n: usize = n
        .trim()
        .parse()
        .map_err(|_| bad("n is not a whole number"))?;
    if n == 0 {
        return Err(bad("n must be at least 1"));
    }
    if i >= n {
        return Err(bad(&format!("index {i} out of range: 0 <= i < {n}")));
    }
    Ok(Shard { index: i, count: n })
}

/// A map request: base parameters and two axes.
#[derive(Debug, Clone)]
pub struct MapSpec {
    /// Parameters with `--set` applied.
    pub base: Params,
    /// The `--set` pairs as given (recorded in shard files).
    pub sets: Vec<(String, String)>,
    /// The x axis.
    pub x: Axis,
    /// The y axis.
    pub y: Axis,
    /// How each cell is solved: a sweep (its swept peaks) or harmonic balance (steady peaks).
    pub study: StudyKind,
}

impl MapSpec {
    /// Checks the axes against each other and every cell's parameters before anything runs.
    pub fn new(
        base: Params,
        sets: Vec<(String, String)>,
        x: Axis,
        y: Axis,
        study: StudyKind,
    ) -> Result<Self, MapError> {
        if !matches!(study, StudyKind::Sweep | StudyKind::Hb) {
            return Err(MapError(
                "a map's cells are solved by the sweep or by harmonic balance (--mode sweep|hb)"
                    .into(),
            ));
        }
        if x.key == y.key {
            return Err(MapError(format!(
                "--x and --y both vary `{}`; choose two different parameters",
                x.key
            )));
        }
        let spec = MapSpec {
            base,
            sets,
            x,
            y,
            study,
        };
        for c in 0..spec.cells() {
            let p = spec.params(c)?;
            check(&p, spec.study).map_err(|e| {
                MapError(format!(
                    "cell {} = {}, {} = {}: {e}",
                    spec.x.key,
                    spec.x_value(c),
                    spec.y.key,
                    spec.y_value(c)
                ))
            })?;
        }
        Ok(spec)
    }

    /// Number of grid cells.
    pub fn cells(&self) -> usize {
        self.x.values.len() * self.y.values.len()
    }

    fn x_value(&self, cell: usize) -> f64 {
        self.x.values[cell % self.x.values.len()]
    }
    fn y_value(&self, cell: usize) -> f64 {
        self.y.values[cell / self.x.values.len()]
    }

    /// The parameters of cell `cell` (x fastest).
    pub fn params(&self, cell: usize) -> Result<Params, MapError> {
        let mut p = self.base.clone();
        for (axis, v) in [(&self.x, self.x_value(cell)), (&self.y, self.y_value(cell))] {
            p.set(&axis.key, &v.to_string())
                .map_err(|e| MapError(e.to_string()))?;
        }
        p.validate().map_err(|e| MapError(e.to_string()))?;
        Ok(p)
    }

    /// The cells of a shard: every `count`-th cell from `index` (balanced, deterministic).
    pub fn shard_cells(&self, shard: Option<Shard>) -> Vec<usize> {
        Shard::members(shard, self.cells())
    }

    /// The line that identifies the grid in shard files.
    pub fn identity(&self) -> String {
        let sets: Vec<String> = self.sets.iter().map(|(k, v)| format!("{k}={v}")).collect();
        // A harmonic-balance map names its study, so its shards never merge with a sweep's.
        let study = if self.study == StudyKind::Hb {
            " study=hb"
        } else {
            ""
        };
        format!(
            "x={}={} y={}={} cells={} set={}{study}",
            self.x.key,
            self.x.spec,
            self.y.key,
            self.y.spec,
            self.cells(),
            sets.join(",")
        )
    }
}

/// The computed value of one cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// Cell index (x fastest).
    pub cell: usize,
    /// The CSV row.
    pub row: Vec<String>,
}

/// The CSV header of a map.
pub fn header(spec: &MapSpec) -> Vec<String> {
    let names = response_names(&spec.base);
    let mut h = vec![
        "ix".to_string(),
        "iy".into(),
        spec.x.key.clone(),
        spec.y.key.clone(),
    ];
    for n in names {
        h.push(format!("{n}_peak_m"));
        h.push(format!("{n}_f_hz"));
    }
    if spec.study == StudyKind::Hb {
        // The curve's stability: 1 if every point is stable, 0 if any is not; its largest
        // Floquet multiplier modulus.
        h.push("stable".into());
        h.push("max_multiplier".into());
    }
    h
}

/// The cells of a map (or of one shard) behind the [`Study`] interface, pulled in budgets of
/// cells: a budget of more than one is computed in parallel ([`Queue::take_each`]); each point
/// is the cell's row, or why its run failed.
#[derive(Debug, Clone)]
pub struct MapStudy {
    spec: MapSpec,
    cells: Queue,
}

impl MapStudy {
    /// The study of `cells` of `spec`, in that order.
    pub fn new(spec: MapSpec, cells: Vec<usize>) -> Self {
        Self {
            spec,
            cells: Queue::new(cells),
        }
    }
}

impl Study for MapStudy {
    type Point = Result<Cell, RunError>;

    fn advance(
        &mut self,
        budget: u64,
        emit: &mut dyn FnMut(Result<Cell, RunError>),
    ) -> Result<(), SimError> {
        let spec = &self.spec;
        self.cells
            .take_each(budget, |c| compute_cell(spec, c), emit);
        Ok(())
    }

    fn progress(&self) -> f64 {
        self.cells.progress()
    }

    fn is_finished(&self) -> bool {
        self.cells.left() == 0
    }

    fn work_left(&self) -> Option<u64> {
        Some(self.cells.left() as u64)
    }
}

/// Computes the given cells in parallel; rows in cell order, or a cell's failure.
/// `on_cell(done)` is told how many cells are done as each one finishes.
pub fn compute(
    spec: &MapSpec,
    cells: &[usize],
    on_cell: &mut dyn FnMut(usize),
) -> Result<Vec<Cell>, RunError> {
    let mut study = MapStudy::new(spec.clone(), cells.to_vec());
    let mut rows = Vec::with_capacity(cells.len());
    while !study.is_finished() {
        study.advance(u64::MAX, &mut |c| {
            rows.push(c);
            on_cell(rows.len());
        })?;
    }
    let mut rows: Vec<Cell> = rows.into_iter().collect::<Result<_, _>>()?;
    rows.sort_by_key(|c| c.cell);
    Ok(rows)
}

/// The row of one cell: its indices and values, each response's peak and its frequency.
fn compute_cell(spec: &MapSpec, c: usize) -> Result<Cell, RunError> {
    let p = spec.params(c).expect("cells were checked in MapSpec::new");
    let mut verdict = None;
    let pk = match spec.study {
        StudyKind::Hb => {
            // Every point's stability where it costs about what the point costs (see
            // `Balance::judges_cheaply`), else none.
            let start = |p: &Params| {
                Hb::new(p, HbSettings::of(p)).map(|hb| {
                    if hb.judges_cheaply() {
                        hb
                    } else {
                        hb.without_stability()
                    }
                })
            };
            let points = run_typed(&p, start)?;
            verdict = Some(curve_verdict(&points));
            let curve: Vec<PeriodPoint> = points.into_iter().map(PeriodPoint::from).collect();
            refined_peaks(&p, &curve)
        }
        _ => sweep_peaks(&p, &run_typed(&p, Sweep::new)?),
    };
    let nx = spec.x.values.len();
    let mut row = vec![
        (c % nx).to_string(),
        (c / nx).to_string(),
        spec.x_value(c).to_string(),
        spec.y_value(c).to_string(),
    ];
    for k in pk {
        row.push(format!("{:.6e}", k.a_m));
        // A response that never moved has no peak, so no frequency of one.
        row.push(if k.a_m > 0.0 {
            format!("{:.4}", k.f_hz)
        } else {
            String::new()
        });
    }
    if let Some((stable, mu)) = verdict {
        row.push(stable.map_or(String::new(), |s| u8::from(s).to_string()));
        row.push(mu.map_or(String::new(), |m| format!("{m:.6}")));
    }
    Ok(Cell { cell: c, row })
}

/// A harmonic-balance curve's verdict: unstable if any point is, stable if every point is
/// judged stable, else none; and the largest multiplier modulus of its judged points.
fn curve_verdict(points: &[HbPoint]) -> (Option<bool>, Option<f64>) {
    let judged: Vec<&HbPoint> = points.iter().filter(|q| q.stable.is_some()).collect();
    let mu = judged.iter().map(|q| q.multiplier).reduce(f64::max);
    let stable = if judged.iter().any(|q| q.stable == Some(false)) {
        Some(false)
    } else {
        (!points.is_empty() && judged.len() == points.len()).then_some(true)
    };
    (stable, mu)
}

/// The comment line that starts a shard file.
pub fn shard_line(spec: &MapSpec, shard: Shard) -> String {
    format!(
        "# blade-couple map shard {}/{} {}",
        shard.index,
        shard.count,
        spec.identity()
    )
}

/// A map's CSV: the shard comment line (for shards), the header, the rows.
pub fn to_csv(spec: &MapSpec, shard: Option<Shard>, cells: &[Cell]) -> Vec<u8> {
    let mut out = Vec::new();
    if let Some(s) = shard {
        out.extend(shard_line(spec, s).into_bytes());
        out.push(b'\n');
    }
    let mut w = csv::Writer::from_writer(out);
    w.write_record(header(spec)).expect("memory");
    for c in cells {
        w.write_record(&c.row).expect("memory");
    }
    w.into_inner().expect("memory")
}

/// Joins shard files (their contents) into the unsharded CSV, checking that they belong to the
/// same grid and that every shard is present exactly once.
pub fn merge(files: &[(String, Vec<u8>)]) -> Result<Vec<u8>, MapError> {
    if files.is_empty() {
        return Err(MapError("--merge needs at least one shard file".into()));
    }
    let mut identity: Option<String> = None;
    let mut count: Option<usize> = None;
    let mut seen: Vec<bool> = Vec::new();
    let mut header: Option<csv::StringRecord> = None;
    let mut rows: Vec<(usize, csv::StringRecord)> = Vec::new();
    for (name, bytes) in files {
        let text = std::str::from_utf8(bytes)
            .map_err(|_| MapError(format!("shard `{name}` is not UTF-8 text")))?;
        let first = text.lines().next().unwrap_or("");
        let rest = first
            .strip_prefix("# blade-couple map shard ")
            .ok_or_else(|| {
                MapError(format!(
                    "`{name}` is not a map shard (no `# blade-couple map shard i/n` first line)"
                ))
            })?;
        let (sh, id) = rest
            .split_once(' ')
            .ok_or_else(|| MapError(format!("`{name}`: malformed shard line")))?;
        let shard = parse_shard(sh).map_err(|e| MapError(format!("`{name}`: {e}")))?;
        match (&identity, count) {
            (None, _) => {
                identity = Some(id.to_string());
                count = Some(shard.count);
                seen = vec![false; shard.count];
            }
            (Some(i), Some(n)) => {
                if i != id || n != shard.count {
                    return Err(MapError(format!(
                        "`{name}` belongs to another map ({} shards of {id}) than the first \
                         ({n} shards of {i})",
                        shard.count
                    )));
                }
            }
            _ => unreachable!(),
        }
        if seen[shard.index] {
            return Err(MapError(format!(
                "shard {}/{} given twice (`{name}`)",
                shard.index, shard.count
            )));
        }
        seen[shard.index] = true;
        let body = &text[first.len()..].trim_start_matches(['\r', '\n']);
        let mut rdr = csv::ReaderBuilder::new().from_reader(body.as_bytes());
        let h = rdr
            .headers()
            .map_err(|e| MapError(format!("`{name}`: {e}")))?
            .clone();
        if let Some(prev) = &header {
            if *prev != h {
                return Err(MapError(format!(
                    "`{name}`: header differs from the first shard"
                )));
            }
        } else {
            header = Some(h);
        }
        for r in rdr.records() {
            let r = r.map_err(|e| MapError(format!("`{name}`: {e}")))?;
            rows.push((0, r));
        }
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        return Err(MapError(format!(
            "shard {missing}/{} is missing",
            seen.len()
        )));
    }
    let cells: usize = identity
        .as_deref()
        .and_then(|id| id.split(' ').find_map(|w| w.strip_prefix("cells=")))
        .and_then(|c| c.parse().ok())
        .ok_or_else(|| MapError("shard line lacks cells=N".into()))?;
    let nx = rows
        .iter()
        .filter_map(|(_, r)| r.get(0)?.parse::<usize>().ok())
        .max()
        .map_or(1, |m| m + 1);
    for (idx, r) in &mut rows {
        let ix: usize = r.get(0).and_then(|v| v.parse().ok()).unwrap_or(usize::MAX);
        let iy: usize = r.get(1).and_then(|v| v.parse().ok()).unwrap_or(usize::MAX);
        *idx = iy.saturating_mul(nx).saturating_add(ix);
    }
    rows.sort_by_key(|(i, _)| *i);
    if rows.len() != cells || rows.iter().enumerate().any(|(i, (c, _))| i != *c) {
        return Err(MapError(format!(
            "the shards hold {} rows, the grid has {cells} cells",
            rows.len()
        )));
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header.as_ref().expect("at least one file"))
        .expect("memory");
    for (_, r) in &rows {
        w.write_record(r).expect("memory");
    }
    Ok(w.into_inner().expect("memory"))
}

/// The heat map of an unsharded map CSV (as written by [`to_csv`] or [`merge`]).
pub fn heatmap_from_csv(bytes: &[u8], title: &str, subtitle: &str) -> Result<HeatMap, MapError> {
    let mut rdr = csv::Reader::from_reader(bytes);
    let h = rdr.headers().map_err(|e| MapError(e.to_string()))?.clone();
    if h.len() < 6 || &h[0] != "ix" || &h[1] != "iy" {
        return Err(MapError("not a map CSV".into()));
    }
    let mut recs = Vec::new();
    let mut cells: Vec<(usize, usize)> = Vec::new();
    for (i, r) in rdr.records().enumerate() {
        let r = r.map_err(|e| MapError(e.to_string()))?;
        let index = |k: usize| {
            r.get(k)
                .and_then(|v| v.parse::<usize>().ok())
                .ok_or_else(|| {
                    MapError(format!(
                        "map CSV row {}: `{}` is not a grid index",
                        i + 2,
                        r.get(k).unwrap_or("")
                    ))
                })
        };
        cells.push((index(0)?, index(1)?));
        recs.push(r);
    }
    // The grid must be whole: every (ix, iy) of an nx by ny grid exactly once.
    let nx = cells.iter().map(|c| c.0 + 1).max().unwrap_or(0);
    let ny = cells.iter().map(|c| c.1 + 1).max().unwrap_or(0);
    if recs.is_empty() {
        return Err(MapError("the map CSV has no rows".into()));
    }
    if nx.checked_mul(ny) != Some(recs.len()) {
        return Err(MapError(format!(
            "not a whole map grid: {} rows for indices up to {} x {}",
            recs.len(),
            nx,
            ny
        )));
    }
    let mut seen = vec![false; recs.len()];
    for &(ix, iy) in &cells {
        let c = iy * nx + ix;
        if std::mem::replace(&mut seen[c], true) {
            return Err(MapError(format!("map CSV: cell ({ix}, {iy}) given twice")));
        }
    }
    let num = |r: &csv::StringRecord, i: usize| {
        r.get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    let mut xs = vec![f64::NAN; nx];
    let mut ys = vec![f64::NAN; ny];
    for (i, (r, &(ix, iy))) in recs.iter().zip(&cells).enumerate() {
        let (x, y) = (num(r, 2), num(r, 3));
        if !(x.is_finite() && y.is_finite()) {
            return Err(MapError(format!(
                "map CSV row {}: the grid values `{}`, `{}` are not both numbers",
                i + 2,
                &r[2],
                &r[3]
            )));
        }
        xs[ix] = x;
        ys[iy] = y;
    }
    let responses = h.iter().filter(|c| c.ends_with("_peak_m")).count();
    let mut panels: Vec<(String, Vec<f64>)> = Vec::new();
    for k in 0..responses {
        let name = h[4 + 2 * k].trim_end_matches("_peak_m").to_string();
        let mut v = vec![f64::NAN; xs.len() * ys.len()];
        let mut any = false;
        for (r, &(ix, iy)) in recs.iter().zip(&cells) {
            let a = num(r, 4 + 2 * k);
            any |= a > 0.0;
            v[iy * xs.len() + ix] = a * 1e3;
        }
        if any {
            panels.push((format!("peak {name} [mm]"), v));
        }
    }
    Ok(HeatMap {
        title: title.to_string(),
        subtitle: subtitle.to_string(),
        x_desc: axis_caption(&h[2]),
        y_desc: axis_caption(&h[3]),
        xs,
        ys,
        panels,
    })
}

/// An axis caption: the key and its unit ("kt [N/m]"; a key without a unit alone).
fn axis_caption(key: &str) -> String {
    match crate::model::params::spec(key) {
        Some(s) if !s.unit.is_empty() => format!("{key} [{}]", s.unit),
        _ => key.to_string(),
    }
}

/// Title and subtitle of a map's heat map: the study that made the numbers (a sweep's swept
/// peaks, or harmonic balance's steady ones), and the fixed keys that mattered to it (a
/// harmonic balance has no sweep rate).
pub fn titles(spec: &MapSpec) -> (String, String) {
    let (study, mut unused) = match spec.study {
        StudyKind::Hb => ("Harmonic-balance steady", vec!["accel"]),
        _ => ("Sweep", vec![]),
    };
    unused.extend([spec.x.key.as_str(), spec.y.key.as_str()]);
    (
        format!(
            "{study} peak amplitudes over {} x {} ({} model)",
            spec.x.key,
            spec.y.key,
            spec.base.model.name()
        ),
        fixed_params_line(&spec.base, &unused),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn titles_name_the_study_and_only_the_keys_it_reads() {
        let spec = |study| {
            let x = parse_axis("--x", "ft=0.1:0.3:0.1").unwrap();
            let y = parse_axis("--y", "ratio=0.5:1:0.5").unwrap();
            MapSpec::new(Params::default(), Vec::new(), x, y, study).unwrap()
        };
        let (title, sub) = titles(&spec(StudyKind::Sweep));
        assert!(
            title.starts_with("Sweep peak amplitudes over ft x ratio"),
            "{title}"
        );
        assert!(
            sub.contains("accel = 0.25"),
            "a sweep's rate matters: {sub}"
        );
        let (title, sub) = titles(&spec(StudyKind::Hb));
        assert!(
            title.starts_with("Harmonic-balance steady peak amplitudes over ft x ratio"),
            "{title}"
        );
        assert!(
            !sub.contains("accel"),
            "a harmonic balance has no sweep rate: {sub}"
        );
        assert!(sub.contains("law coulomb"), "{sub}");
    }
}
