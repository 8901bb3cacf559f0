//! The files of a mistuning study: the CSV of samples (one row per sample, the δ pattern in
//! columns), shard files and their merge, the summary, and the journal that makes an
//! interrupted run resumable.
//!
//! Every row is written from the same text wherever it comes from (a fresh solve, a shard, a
//! journal), so a merged or resumed study is byte-identical to one run straight through.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::peak::Verdict;
use super::{MistuningError, MistuningSpec, Sample, SampleResult, Summary, WheelPeak};
use crate::report::map::{Shard, parse_shard};
use crate::report::queue::Steps;
use crate::sim::hb::{parse_verdict, verdict_word};

/// What identifies a study's results: its request and its tuned reference.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyInfo {
    /// Samples K of the whole study.
    pub samples: usize,
    /// Blades N.
    pub blades: usize,
    /// Standard deviation of δ.
    pub mistuning: f64,
    /// The study's seed.
    pub seed: u64,
    /// The tuned wheel's peak [m].
    pub tuned_peak_m: f64,
    /// Its frequency [Hz].
    pub tuned_f_hz: f64,
    /// How the wheel was given (preset and `--set` pairs).
    pub origin: String,
}

impl StudyInfo {
    /// The study `spec` with its tuned peak.
    pub fn new(spec: &MistuningSpec, tuned: &WheelPeak) -> Self {
        StudyInfo {
            samples: spec.samples,
            blades: spec.blades(),
            mistuning: spec.base.mistuning,
            seed: spec.base.seed,
            tuned_peak_m: tuned.peak_m,
            tuned_f_hz: tuned.f_hz,
            origin: spec.origin.clone(),
        }
    }

    /// As one line of `key=value` words, the origin last.
    pub fn line(&self) -> String {
        format!(
            "samples={} blades={} mistuning={} seed={} tuned_peak_m={} tuned_f_hz={} {}",
            self.samples,
            self.blades,
            self.mistuning,
            self.seed,
            self.tuned_peak_m,
            self.tuned_f_hz,
            self.origin
        )
    }

    /// Parses [`StudyInfo::line`].
    pub fn parse(line: &str) -> Option<StudyInfo> {
        let mut words = line.splitn(7, ' ');
        let mut field = |key: &str| words.next()?.strip_prefix(key)?.strip_prefix('=');
        let samples = field("samples")?.parse().ok()?;
        let blades = field("blades")?.parse().ok()?;
        let mistuning = field("mistuning")?.parse().ok()?;
        let seed = field("seed")?.parse().ok()?;
        let tuned_peak_m = field("tuned_peak_m")?.parse().ok()?;
        let tuned_f_hz = field("tuned_f_hz")?.parse().ok()?;
        let origin = words.next().unwrap_or("").to_string();
        Some(StudyInfo {
            samples,
            blades,
            mistuning,
            seed,
            tuned_peak_m,
            tuned_f_hz,
            origin,
        })
    }
}

/// The CSV header for `blades` blades.
pub fn header(blades: usize) -> Vec<String> {
    let mut h: Vec<String> = [
        "sample",
        "seed",
        "af",
        "peak_m",
        "blade",
        "f_hz",
        "ipr",
        "stable",
        "multiplier",
        "error",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend((1..=blades).map(|j| format!("delta_{j}")));
    h
}

/// The CSV row of a sample (the blade 1-based; empty result fields where it failed).
pub fn row(s: &Sample) -> Vec<String> {
    let mut r = vec![s.sample.to_string(), s.seed.to_string()];
    match &s.outcome {
        Ok(x) => {
            r.extend([
                x.af.to_string(),
                x.peak.peak_m.to_string(),
                (x.peak.blade + 1).to_string(),
                x.peak.f_hz.to_string(),
                x.ipr.to_string(),
                verdict_word(x.peak.verdict.stable, x.peak.verdict.neutral),
                crate::sim::hb::multiplier_text(x.peak.verdict.multiplier),
                String::new(),
            ]);
        }
        Err(why) => {
            r.extend(std::iter::repeat_n(String::new(), RESULT_COLUMNS));
            r.push(why.clone());
        }
    }
    r.extend(s.deltas.iter().map(|d| d.to_string()));
    r
}

/// One CSV line (with its newline) of `fields`.
pub fn line_of(fields: &[String]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(fields).expect("memory");
    w.into_inner().expect("memory")
}

/// A parsed row: the sample (its peak's blade amplitudes are not in the file, so left empty)
/// and the row's text as read.
#[derive(Debug, Clone)]
pub struct Row {
    /// The sample.
    pub sample: Sample,
    /// The fields as written.
    pub fields: Vec<String>,
}

/// The result columns of a row between `seed` and `error` (af … multiplier).
const RESULT_COLUMNS: usize = 7;

/// Parses one record of a samples CSV with `blades` delta columns.
fn parse_record(r: &csv::StringRecord, blades: usize) -> Option<Row> {
    let error = 2 + RESULT_COLUMNS;
    if r.len() != error + 1 + blades {
        return None;
    }
    let num = |i: usize| r.get(i)?.parse::<f64>().ok();
    let deltas: Option<Vec<f64>> = (0..blades).map(|j| num(error + 1 + j)).collect();
    let outcome = if r[error].is_empty() {
        let blade: usize = r[4].parse().ok()?;
        let (stable, neutral) = parse_verdict(&r[7])?;
        Ok(SampleResult {
            af: num(2)?,
            peak: WheelPeak {
                peak_m: num(3)?,
                f_hz: num(5)?,
                blade: blade.checked_sub(1)?,
                amplitudes_m: Vec::new(),
                verdict: Verdict {
                    stable,
                    neutral,
                    multiplier: if r[8].is_empty() { f64::NAN } else { num(8)? },
                },
            },
            ipr: num(6)?,
        })
    } else {
        Err(r[error].to_string())
    };
    Some(Row {
        sample: Sample {
            sample: r[0].parse().ok()?,
            seed: r[1].parse().ok()?,
            deltas: deltas?,
            outcome,
        },
        fields: r.iter().map(str::to_string).collect(),
    })
}

/// The comment line of a shard file.
pub fn shard_line(info: &StudyInfo, shard: Shard) -> String {
    format!(
        "# blade-couple mistuning shard {}/{} {}",
        shard.index,
        shard.count,
        info.line()
    )
}

/// A study's CSV: [`csv_head`], then the rows in sample order.
pub fn to_csv(info: &StudyInfo, shard: Option<Shard>, rows: &[Vec<String>]) -> Vec<u8> {
    let mut out = csv_head(info, shard);
    for r in rows {
        out.extend(line_of(r));
    }
    out
}

/// What a study's CSV starts with: the shard line (for a shard) and the header. The rows
/// follow, each [`line_of`] its fields.
pub fn csv_head(info: &StudyInfo, shard: Option<Shard>) -> Vec<u8> {
    let mut out = Vec::new();
    if let Some(s) = shard {
        out.extend(shard_line(info, s).into_bytes());
        out.push(b'\n');
    }
    out.extend(line_of(&header(info.blades)));
    out
}

/// The samples of shard `shard` of a study of `samples` (every `count`-th from `index`; all
/// without a shard), as a progression.
pub fn shard_samples(samples: usize, shard: Option<Shard>) -> Steps {
    Shard::steps(shard, samples)
}

/// One shard file opened for reading: its name, its shard, and its rows still to read.
struct ShardFile {
    name: String,
    shard: Shard,
    records: csv::StringRecordsIntoIter<BufReader<File>>,
}

/// Opens shard file `path`: its first line read (the shard and its study's line) and its
/// header checked against the study's blades.
fn open_shard(path: &Path) -> Result<(ShardFile, String, StudyInfo), MistuningError> {
    let bad = |s: String| MistuningError(s);
    let name = path.display().to_string();
    let file = File::open(path).map_err(|e| bad(format!("cannot read shard `{name}`: {e}")))?;
    let mut reader = BufReader::new(file);
    let mut first = Vec::new();
    reader
        .read_until(b'\n', &mut first)
        .map_err(|e| bad(format!("cannot read shard `{name}`: {e}")))?;
    let head = std::str::from_utf8(&first)
        .map_err(|_| bad(format!("shard `{name}` is not UTF-8 text")))?
        .trim_end_matches(['\n', '\r']);
    let rest = head
        .strip_prefix("# blade-couple mistuning shard ")
        .ok_or_else(|| {
            bad(format!(
                "`{name}` is not a mistuning shard (no `# blade-couple mistuning shard i/n` \
                 first line)"
            ))
        })?;
    let (sh, line) = rest
        .split_once(' ')
        .ok_or_else(|| bad(format!("`{name}`: malformed shard line")))?;
    let shard = parse_shard(sh).map_err(|e| bad(format!("`{name}`: {e}")))?;
    let info = StudyInfo::parse(line)
        .ok_or_else(|| bad(format!("`{name}`: malformed shard line `{head}`")))?;
    let mut rdr = csv::ReaderBuilder::new().from_reader(reader);
    let h: Vec<String> = rdr
        .headers()
        .map_err(|e| bad(format!("`{name}`: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    if h != header(info.blades) {
        return Err(bad(format!(
            "`{name}`: the header is not that of a {}-blade mistuning study",
            info.blades
        )));
    }
    let records = rdr.into_records();
    Ok((
        ShardFile {
            name,
            shard,
            records,
        },
        line.to_string(),
        info,
    ))
}

impl ShardFile {
    /// The next row (the file's `row`-th, 0-based, for its message); `None` at the end.
    fn next_row(&mut self, blades: usize, row: usize) -> Option<Result<Row, MistuningError>> {
        let bad = |s: String| MistuningError(s);
        let name = &self.name;
        let r = match self.records.next()? {
            Ok(r) => r,
            Err(e) => return Some(Err(bad(format!("`{name}`: {e}")))),
        };
        Some(
            parse_record(&r, blades)
                .ok_or_else(|| bad(format!("`{name}` row {}: not a sample row", row + 3))),
        )
    }
}

/// Shard files checked to be the whole of one study: each a shard of the same study, present
/// once, holding its samples in order. [`Shards::rows`] reads them again, row by row in sample
/// order, so a merge holds no row in memory.
pub struct Shards {
    /// The study.
    pub info: StudyInfo,
    /// The files in shard order.
    paths: Vec<PathBuf>,
}

/// Checks that `paths` are the shards of one study, each present once, with every sample
/// exactly once (every row read and parsed once, none kept).
pub fn check_shards(paths: &[PathBuf]) -> Result<Shards, MistuningError> {
    let bad = |s: String| MistuningError(s);
    if paths.is_empty() {
        return Err(bad("--merge needs at least one shard file".into()));
    }
    let mut first: Option<(String, usize, StudyInfo)> = None;
    let mut by_shard: Vec<Option<PathBuf>> = Vec::new();
    for path in paths {
        let (mut file, line, this) = open_shard(path)?;
        let (name, shard) = (file.name.clone(), file.shard);
        match &first {
            None => {
                by_shard = vec![None; shard.count];
                first = Some((line, shard.count, this));
            }
            Some((l, n, _)) => {
                if *l != line || *n != shard.count {
                    return Err(bad(format!(
                        "`{name}` is shard {}/{} of another study than the first file's ({n} \
                         shards of `{l}`; this one: `{line}`)",
                        shard.index, shard.count
                    )));
                }
            }
        }
        if by_shard[shard.index].replace(path.clone()).is_some() {
            return Err(bad(format!(
                "shard {}/{} given twice (`{name}`)",
                shard.index, shard.count
            )));
        }
        let info = &first.as_ref().expect("set with the first file").2;
        let want = shard_samples(info.samples, Some(shard));
        let (mut got, mut in_order) = (0, true);
        while let Some(row) = file.next_row(info.blades, got) {
            in_order &= want.get(got) == Some(row?.sample.sample);
            got += 1;
        }
        if !in_order || got != want.len() {
            return Err(bad(format!(
                "`{name}` holds {got} rows, shard {}/{} of {} samples has {} (samples {}, {}, …); \
                 an unfinished shard resumes when rerun with the same --out",
                shard.index,
                shard.count,
                info.samples,
                want.len(),
                shard.index,
                shard.index + shard.count
            )));
        }
    }
    if let Some(missing) = by_shard.iter().position(Option::is_none) {
        return Err(bad(format!(
            "shard {missing}/{} is missing",
            by_shard.len()
        )));
    }
    let (_, _, info) = first.expect("at least one file");
    Ok(Shards {
        info,
        paths: by_shard.into_iter().map(|p| p.expect("checked")).collect(),
    })
}

impl Shards {
    /// Every row of the study in sample order, each passed to `on_row` as it is read.
    pub fn rows<E: From<MistuningError>>(
        &self,
        mut on_row: impl FnMut(Row) -> Result<(), E>,
    ) -> Result<(), E> {
        let mut files = Vec::new();
        for p in &self.paths {
            files.push(open_shard(p)?.0);
        }
        let count = files.len();
        for s in 0..self.info.samples {
            let file = &mut files[s % count];
            let row = match file.next_row(self.info.blades, s / count) {
                Some(Ok(row)) if row.sample.sample == s => row,
                _ => {
                    let why = format!("`{}` changed while it was merged", file.name);
                    return Err(MistuningError(why).into());
                }
            };
            on_row(row)?;
        }
        Ok(())
    }
}

/// The summary file: one header line and one row.
pub fn summary_csv(info: &StudyInfo, summary: Option<&Summary>, failed: usize) -> Vec<u8> {
    let mut h = vec![
        "samples",
        "solved",
        "failed",
        "blades",
        "mistuning",
        "seed",
        "tuned_peak_m",
        "tuned_f_hz",
        "whitehead",
    ];
    h.extend(super::stats::COLUMNS);
    h.extend(["worst_peak_m", "unstable_peaks", "undecided_peaks"]);
    let mut r = vec![
        info.samples.to_string(),
        summary.map_or(0, |s| s.samples).to_string(),
        failed.to_string(),
        info.blades.to_string(),
        info.mistuning.to_string(),
        info.seed.to_string(),
        info.tuned_peak_m.to_string(),
        info.tuned_f_hz.to_string(),
        super::whitehead_bound(info.blades).to_string(),
    ];
    r.extend(super::stats::fields(summary));
    // The worst wheel's peak amplitude: its AF times the tuned peak.
    r.push(summary.map_or(String::new(), |s| (s.max * info.tuned_peak_m).to_string()));
    r.push(summary.map_or(String::new(), |s| s.unstable.to_string()));
    r.push(summary.map_or(String::new(), |s| s.undecided.to_string()));
    let mut out = line_of(&h.iter().map(|s| s.to_string()).collect::<Vec<_>>());
    out.extend(line_of(&r));
    out
}

/// How many of a study's peak solutions are stable, as a line.
fn verdict_line(s: &Summary) -> String {
    let stable = s.samples - s.unstable - s.undecided;
    if stable == s.samples {
        return format!("the periodic solution at every peak is stable ({stable} of {stable})\n");
    }
    let mut parts = vec![format!("{stable} stable")];
    if s.unstable > 0 {
        parts.push(format!("{} unstable", s.unstable));
    }
    if s.undecided > 0 {
        parts.push(format!("{} not judged", s.undecided));
    }
    format!("periodic solutions at the peaks: {}\n", parts.join(", "))
}

/// The summary as people read it.
pub fn summary_text(info: &StudyInfo, summary: Option<&Summary>, failed: usize) -> String {
    let mut t = format!(
        "mistuning {} on {} blades: {} samples, tuned peak {:.4} mm at {:.3} Hz\n",
        info.mistuning,
        info.blades,
        info.samples,
        info.tuned_peak_m * 1e3,
        info.tuned_f_hz
    );
    if let Some(s) = summary {
        t += &format!(
            "AF  mean {:.4}  median {:.4}  p95 {:.4}  p99 {:.4}  max {:.4}  (Whitehead {:.4})\n\
             worst wheel's peak {:.4} mm (AF max x tuned peak)\n\
             AF > 1 in {:.1} % of samples; mean IPR {:.4} (tuned 1/N = {:.4}, one blade 1)\n",
            s.mean,
            s.median,
            s.p95,
            s.p99,
            s.max,
            super::whitehead_bound(info.blades),
            s.max * info.tuned_peak_m * 1e3,
            100.0 * s.above_1,
            s.ipr_mean,
            1.0 / info.blades as f64
        );
        t += &verdict_line(s);
    }
    if failed > 0 {
        t += &format!("{failed} samples could not be solved (see the error column)\n");
    }
    t
}

/// The journal of a study in progress: its finished rows in sample order (each appended once
/// every row before it is), so that an interrupted run resumes after the last of them. It
/// lives beside the output, as `OUT.partial`, and is read and rewritten a row at a time (a
/// study of millions of samples never holds it).
pub struct Journal {
    path: PathBuf,
    first: String,
    file: Mutex<File>,
}

/// The journal's path for the output `out`.
pub fn journal_path(out: &Path) -> PathBuf {
    let mut name = out.as_os_str().to_os_string();
    name.push(".partial");
    PathBuf::from(name)
}

impl Journal {
    /// Opens the journal of `out` for a study identified by `id` (the info line and shard)
    /// whose samples are `which`, in order; returns it ready to append and how many of
    /// `which` it already holds: the longest run of complete rows that are `which`'s first
    /// ones. Anything after them (a journal of another study, a line cut by the
    /// interruption, rows out of order) is dropped.
    pub fn open(
        out: &Path,
        id: &str,
        blades: usize,
        which: &Steps,
    ) -> std::io::Result<(Journal, usize)> {
        let path = journal_path(out);
        let first = format!("# blade-couple mistuning journal {id}\n");
        let (kept, keep_bytes) = match Self::reader(&path, &first)? {
            Some((mut rdr, complete)) => {
                let mut kept = 0;
                let mut end = 0;
                let mut r = csv::StringRecord::new();
                while rdr.read_record(&mut r).unwrap_or(false) {
                    let at = rdr.position().byte();
                    let row = parse_record(&r, blades);
                    if at > complete
                        || row.is_none_or(|row| which.get(kept) != Some(row.sample.sample))
                    {
                        break;
                    }
                    kept += 1;
                    end = at;
                }
                (kept, first.len() as u64 + end)
            }
            None => {
                std::fs::write(&path, first.as_bytes())?;
                (0, first.len() as u64)
            }
        };
        let file = OpenOptions::new().write(true).open(&path)?;
        file.set_len(keep_bytes)?;
        drop(file);
        let file = OpenOptions::new().append(true).open(&path)?;
        Ok((
            Journal {
                path,
                first,
                file: Mutex::new(file),
            },
            kept,
        ))
    }

    /// A CSV reader over the rows of the journal at `path` if it starts with `first`, and
    /// the length of its complete lines after `first` [bytes].
    #[allow(clippy::type_complexity)]
    fn reader(
        path: &Path,
        first: &str,
    ) -> std::io::Result<Option<(csv::Reader<std::io::Take<std::io::BufReader<File>>>, u64)>> {
        use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
        let Ok(mut f) = File::open(path) else {
            return Ok(None);
        };
        let len = f.metadata()?.len();
        // Complete lines only: up to the last newline (found from the end).
        let mut end = len;
        let mut chunk = vec![0u8; 64 * 1024];
        let complete = loop {
            if end == 0 {
                break 0;
            }
            let from = end.saturating_sub(chunk.len() as u64);
            f.seek(SeekFrom::Start(from))?;
            let n = (end - from) as usize;
            f.read_exact(&mut chunk[..n])?;
            if let Some(i) = chunk[..n].iter().rposition(|&b| b == b'\n') {
                break from + i as u64 + 1;
            }
            end = from;
        };
        f.seek(SeekFrom::Start(0))?;
        let mut rd = BufReader::new(f);
        let mut line = String::new();
        if rd.read_line(&mut line).is_err() || line != first {
            return Ok(None);
        }
        let body = complete.saturating_sub(first.len() as u64);
        let rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(rd.take(body));
        Ok(Some((rdr, body)))
    }

    /// The journal's first `k` rows, read again one at a time (those [`Journal::open`]
    /// counted).
    pub fn rows(&self, k: usize, blades: usize) -> std::io::Result<impl Iterator<Item = Row>> {
        let rdr = Self::reader(&self.path, &self.first)?.map(|(r, _)| r);
        Ok(rdr
            .into_iter()
            .flat_map(|r| r.into_records())
            .map_while(Result::ok)
            .map_while(move |r| parse_record(&r, blades))
            .take(k))
    }

    /// Appends a finished row (one write of the whole line, flushed).
    pub fn append(&self, fields: &[String]) -> std::io::Result<()> {
        let line = line_of(fields);
        let mut f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(&line)?;
        f.flush()
    }

    /// Removes the journal (once the output is written).
    pub fn remove(self) -> std::io::Result<()> {
        drop(self.file);
        std::fs::remove_file(&self.path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn failed(s: usize) -> Sample {
        Sample {
            sample: s,
            seed: 7 + s as u64,
            deltas: vec![0.01, -0.02],
            outcome: Err("no peak".into()),
        }
    }

    #[test]
    fn a_journal_resumes_after_its_rows_in_order_and_drops_the_rest() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("af.csv");
        // A shard of samples 1, 4, 7, 10 (shard 1/3 of 11).
        let which = shard_samples(11, Some(Shard { index: 1, count: 3 }));
        assert_eq!(
            (0..5).map(|i| which.get(i)).collect::<Vec<_>>(),
            [Some(1), Some(4), Some(7), Some(10), None]
        );
        let (j, k) = Journal::open(&out, "study", 2, &which).unwrap();
        assert_eq!(k, 0);
        for s in [1, 4] {
            j.append(&row(&failed(s))).unwrap();
        }
        drop(j);
        // Rows 1 and 4 are there, in order; then one out of order (10) and a cut line.
        let mut text = std::fs::read_to_string(journal_path(&out)).unwrap();
        text.push_str(&String::from_utf8(line_of(&row(&failed(10)))).unwrap());
        text.push_str("7,14,,,,,,no pe");
        std::fs::write(journal_path(&out), &text).unwrap();
        let (j, k) = Journal::open(&out, "study", 2, &which).unwrap();
        assert_eq!(k, 2);
        let resumed: Vec<usize> = j.rows(k, 2).unwrap().map(|r| r.sample.sample).collect();
        assert_eq!(resumed, [1, 4]);
        j.append(&row(&failed(7))).unwrap();
        drop(j);
        let (j, k) = Journal::open(&out, "study", 2, &which).unwrap();
        assert_eq!(k, 3, "the dropped rows are gone, the new one follows");
        assert_eq!(
            j.rows(k, 2).unwrap().last().unwrap().fields,
            row(&failed(7))
        );
        // A journal of another study starts over.
        drop(j);
        let (_, k) = Journal::open(&out, "another", 2, &which).unwrap();
        assert_eq!(k, 0);
    }
}
