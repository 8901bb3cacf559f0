//! The files of a mistuning study: the CSV of samples (one row per sample, the δ pattern in
//! columns), shard files and their merge, the summary, and the journal that makes an
//! interrupted run resumable.
//!
//! Every row is written from the same text wherever it comes from (a fresh solve, a shard, a
//! journal), so a merged or resumed study is byte-identical to one run straight through.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::{MistuningError, MistuningSpec, Sample, SampleResult, Summary, WheelPeak};
use crate::report::map::{Shard, parse_shard};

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
        "sample", "seed", "af", "peak_m", "blade", "f_hz", "ipr", "error",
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
                String::new(),
            ]);
        }
        Err(why) => {
            r.extend(std::iter::repeat_n(String::new(), 5));
            r.push(why.clone());
        }
    }
    r.extend(s.deltas.iter().map(|d| d.to_string()));
    r
}

/// One CSV line (with its newline) of `fields`.
fn line_of(fields: &[String]) -> Vec<u8> {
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

/// Parses one record of a samples CSV with `blades` delta columns.
fn parse_record(r: &csv::StringRecord, blades: usize) -> Option<Row> {
    if r.len() != 8 + blades {
        return None;
    }
    let num = |i: usize| r.get(i)?.parse::<f64>().ok();
    let deltas: Option<Vec<f64>> = (0..blades).map(|j| num(8 + j)).collect();
    let outcome = if r[7].is_empty() {
        let blade: usize = r[4].parse().ok()?;
        Ok(SampleResult {
            af: num(2)?,
            peak: WheelPeak {
                peak_m: num(3)?,
                f_hz: num(5)?,
                blade: blade.checked_sub(1)?,
                amplitudes_m: Vec::new(),
            },
            ipr: num(6)?,
        })
    } else {
        Err(r[7].to_string())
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

/// A study's CSV: the shard line (for a shard), the header, the rows in sample order.
pub fn to_csv(info: &StudyInfo, shard: Option<Shard>, rows: &[Vec<String>]) -> Vec<u8> {
    let mut out = Vec::new();
    if let Some(s) = shard {
        out.extend(shard_line(info, s).into_bytes());
        out.push(b'\n');
    }
    out.extend(line_of(&header(info.blades)));
    for r in rows {
        out.extend(line_of(r));
    }
    out
}

/// The samples of shard `shard` of a study of `samples` (every `count`-th from `index`).
pub fn shard_samples(samples: usize, shard: Option<Shard>) -> Vec<usize> {
    Shard::members(shard, samples)
}

/// A merged study: its info and rows in sample order.
#[derive(Debug, Clone)]
pub struct Merged {
    /// The study.
    pub info: StudyInfo,
    /// Its rows.
    pub rows: Vec<Row>,
}

/// Joins shard files (name, contents) into the whole study, checking that they are shards of
/// one study, each present once, with every sample exactly once.
pub fn merge(files: &[(String, Vec<u8>)]) -> Result<Merged, MistuningError> {
    let bad = |s: String| MistuningError(s);
    if files.is_empty() {
        return Err(bad("--merge needs at least one shard file".into()));
    }
    let mut first: Option<(String, usize)> = None;
    let mut seen: Vec<bool> = Vec::new();
    let mut rows: Vec<Row> = Vec::new();
    let mut info: Option<StudyInfo> = None;
    for (name, bytes) in files {
        let text = std::str::from_utf8(bytes)
            .map_err(|_| bad(format!("shard `{name}` is not UTF-8 text")))?;
        let (head, body) = text.split_once('\n').unwrap_or((text, ""));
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
        let this = StudyInfo::parse(line)
            .ok_or_else(|| bad(format!("`{name}`: malformed shard line `{head}`")))?;
        match &first {
            None => {
                first = Some((line.to_string(), shard.count));
                seen = vec![false; shard.count];
                info = Some(this);
            }
            Some((l, n)) => {
                if l != line || *n != shard.count {
                    return Err(bad(format!(
                        "`{name}` is shard {}/{} of another study than the first file's ({n} \
                         shards of `{l}`; this one: `{line}`)",
                        shard.index, shard.count
                    )));
                }
            }
        }
        if std::mem::replace(&mut seen[shard.index], true) {
            return Err(bad(format!(
                "shard {}/{} given twice (`{name}`)",
                shard.index, shard.count
            )));
        }
        let info = info.as_ref().expect("set with the first file");
        let mut rdr = csv::ReaderBuilder::new().from_reader(body.as_bytes());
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
        let want = shard_samples(info.samples, Some(shard));
        let mut got = Vec::new();
        for (i, r) in rdr.records().enumerate() {
            let r = r.map_err(|e| bad(format!("`{name}`: {e}")))?;
            let row = parse_record(&r, info.blades)
                .ok_or_else(|| bad(format!("`{name}` row {}: not a sample row", i + 3)))?;
            got.push(row.sample.sample);
            rows.push(row);
        }
        if got != want {
            return Err(bad(format!(
                "`{name}` holds {} rows, shard {}/{} of {} samples has {} (samples {}, {}, …); \
                 an unfinished shard resumes when rerun with the same --out",
                got.len(),
                shard.index,
                shard.count,
                info.samples,
                want.len(),
                shard.index,
                shard.index + shard.count
            )));
        }
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        return Err(bad(format!("shard {missing}/{} is missing", seen.len())));
    }
    rows.sort_by_key(|r| r.sample.sample);
    Ok(Merged {
        info: info.expect("at least one file"),
        rows,
    })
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
    h.push("worst_peak_m");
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
    let mut out = line_of(&h.iter().map(|s| s.to_string()).collect::<Vec<_>>());
    out.extend(line_of(&r));
    out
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
    }
    if failed > 0 {
        t += &format!("{failed} samples could not be solved (see the error column)\n");
    }
    t
}

/// The rows of a study's samples `which` (in order): those its journal had, and those solved
/// since, each put in its place as it is finished.
#[derive(Debug, Clone)]
pub struct Rows {
    which: Vec<usize>,
    rows: Vec<Option<Row>>,
    filled: usize,
}

impl Rows {
    /// The rows of `which`, the journal's `done` rows in place (rows of other samples dropped).
    pub fn new(which: Vec<usize>, done: Vec<Row>) -> Self {
        let mut rows = vec![None; which.len()];
        for r in done {
            if let Ok(i) = which.binary_search(&r.sample.sample) {
                rows[i] = Some(r);
            }
        }
        let filled = rows.iter().filter(|r| r.is_some()).count();
        Self {
            which,
            rows,
            filled,
        }
    }

    /// The samples still to solve, in order.
    pub fn todo(&self) -> Vec<usize> {
        self.which
            .iter()
            .zip(&self.rows)
            .filter(|(_, r)| r.is_none())
            .map(|(&s, _)| s)
            .collect()
    }

    /// How many rows are there.
    pub fn filled(&self) -> usize {
        self.filled
    }

    /// How many rows the study has.
    pub fn len(&self) -> usize {
        self.which.len()
    }

    /// Whether the study has no rows at all.
    pub fn is_empty(&self) -> bool {
        self.which.is_empty()
    }

    /// Puts the solved sample `s` in its place; its CSV fields.
    pub fn put(&mut self, s: Sample) -> &[String] {
        let i = self
            .which
            .binary_search(&s.sample)
            .expect("a sample of the study");
        let fields = row(&s);
        if self.rows[i].is_none() {
            self.filled += 1;
        }
        &self.rows[i].insert(Row { sample: s, fields }).fields
    }

    /// Every row's CSV fields and its sample, in order (each sample solved).
    pub fn into_parts(self) -> (Vec<Vec<String>>, Vec<Sample>) {
        self.rows
            .into_iter()
            .map(|r| {
                let r = r.expect("every sample solved");
                (r.fields, r.sample)
            })
            .unzip()
    }
}

/// The journal of a study in progress: the finished rows, appended as they finish, so that an
/// interrupted run resumes where it stopped. It lives beside the output, as `OUT.partial`.
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
}

/// The journal's path for the output `out`.
pub fn journal_path(out: &Path) -> PathBuf {
    let mut name = out.as_os_str().to_os_string();
    name.push(".partial");
    PathBuf::from(name)
}

impl Journal {
    /// Opens the journal of `out` for a study identified by `id` (the info line and shard):
    /// the rows already finished in it, if it belongs to the same study, then the file ready
    /// to append. A journal of another study, or its unfinished last line, is dropped.
    pub fn open(out: &Path, id: &str, blades: usize) -> std::io::Result<(Journal, Vec<Row>)> {
        let path = journal_path(out);
        let first = format!("# blade-couple mistuning journal {id}\n");
        let mut rows = Vec::new();
        if let Ok(text) = std::fs::read_to_string(&path)
            && let Some(body) = text.strip_prefix(&first)
        {
            // Complete lines only: a line cut by the interruption is solved again.
            let complete = &body[..body.rfind('\n').map_or(0, |i| i + 1)];
            let mut rdr = csv::ReaderBuilder::new()
                .has_headers(false)
                .from_reader(complete.as_bytes());
            for r in rdr.records().map_while(Result::ok) {
                match parse_record(&r, blades) {
                    Some(row) => rows.push(row),
                    None => break,
                }
            }
        }
        // Rewrite it with what was kept, then append.
        let mut text = first.into_bytes();
        for r in &rows {
            text.extend(line_of(&r.fields));
        }
        std::fs::write(&path, &text)?;
        let file = OpenOptions::new().append(true).open(&path)?;
        Ok((
            Journal {
                path,
                file: Mutex::new(file),
            },
            rows,
        ))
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
    fn rows_keep_the_journals_rows_and_fill_the_rest_in_order() {
        let journal = |s: usize| Row {
            fields: row(&failed(s)),
            sample: failed(s),
        };
        // A shard of samples 1, 4, 7; the journal has 4 and a row of another shard (5).
        let mut rows = Rows::new(vec![1, 4, 7], vec![journal(4), journal(5)]);
        assert_eq!((rows.len(), rows.filled(), rows.todo()), (3, 1, vec![1, 7]));
        assert_eq!(rows.put(failed(7))[0], "7");
        rows.put(failed(1));
        assert_eq!(rows.filled(), 3);
        let (fields, samples) = rows.into_parts();
        let order: Vec<usize> = samples.iter().map(|s| s.sample).collect();
        assert_eq!(order, [1, 4, 7]);
        assert_eq!(fields[1], row(&failed(4)));
    }
}
