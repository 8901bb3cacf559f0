//! `mistuning`: Monte-Carlo amplification factors of a mistuned wheel (see
//! `blade_couple::report::mistuning`): the samples' CSV, its summary and figure; shards and
//! their merge; the journal that resumes an interrupted run; one sample alone; and the sweep
//! of the mistuning strength over several disk couplings.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use blade_couple::figure::Format;
use blade_couple::figure::mistuning::{
    AfFigure, StrengthFigure, StrengthLine, render_af, render_strength,
};
use blade_couple::report::map::Shard;
use blade_couple::report::map::{parse_axis, parse_shard};
use blade_couple::report::mistuning::files::{self, Journal, StudyInfo};
use blade_couple::report::mistuning::strength::{self, StrengthPoint, StrengthSpec};
use blade_couple::report::mistuning::study::{MistuningPoint, MistuningStudy};
use blade_couple::report::mistuning::{
    MistuningSpec, Sample, Summary, Tally, WheelPeak, solve_sample, tuned_peak, whitehead_bound,
};
use blade_couple::report::queue::{Queue, Steps};
use blade_couple::sim::run::RunError;
use blade_couple::sim::study::Study;

use super::args::{
    Out, OutSink, check_out, check_writable, open_out, parse_sets, write, write_out,
};
use super::error::CliError;
use super::progress::Progress;
use super::report::FormatArg;

/// Arguments of `mistuning`.
#[derive(Debug, clap::Args)]
pub struct MistuningArgs {
    /// The wheel: an embedded ring preset (its base) or a preset file.
    #[arg(long, default_value = "ring-mistuning")]
    pub preset: String,
    /// Override a parameter, key=value (repeatable), e.g. mistuning=0.03 or ft=0 (linear).
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Number of random wheels K.
    #[arg(long, default_value_t = 100, value_name = "K")]
    pub samples: u64,
    /// Output CSV (one row per sample); the summary (.summary.csv) and the figure go beside
    /// it. With - (standard output) or a device or pipe, only the CSV is written.
    #[arg(long, default_value = "mistuning.csv")]
    pub out: PathBuf,
    /// Compute only slice i of n (0 <= i < n): every n-th sample from i, to a shard CSV.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Join shard CSVs into the whole study (CSV, summary, figure) instead of computing.
    #[arg(long, num_args = 1.., value_name = "FILE")]
    pub merge: Vec<PathBuf>,
    /// Solve sample S alone and write its row (the same as row S of the whole study).
    #[arg(long, value_name = "S")]
    pub sample: Option<u64>,
    /// Start afresh: discard the journal of an interrupted run instead of resuming it.
    #[arg(long)]
    pub fresh: bool,
    /// Sweep the mistuning strength instead: from:to:step (e.g. 0:0.05:0.005), for every
    /// --kc, linear (Ft = 0) and with the preset's friction, --samples wheels per point.
    #[arg(long, value_name = "FROM:TO:STEP")]
    pub strengths: Option<String>,
    /// Disk couplings kc [N/m] of the strength sweep, comma-separated.
    #[arg(long, value_name = "KC,...", default_value = "250,500,1000")]
    pub kc: String,
    /// Figure format.
    #[arg(long, value_enum, default_value = "svg")]
    pub image: FormatArg,
}

/// `mistuning`: the flags checked, then one of merge, the strength sweep, one sample or the
/// study (whole or a shard).
pub fn mistuning(args: MistuningArgs) -> Result<(), CliError> {
    let format: Format = args.image.into();
    let out = check_out(&args.out)?;
    let exclusive = [
        ("--merge", !args.merge.is_empty()),
        ("--shard", args.shard.is_some()),
        ("--sample", args.sample.is_some()),
        ("--strengths", args.strengths.is_some()),
    ];
    let given: Vec<&str> = exclusive.iter().filter(|e| e.1).map(|e| e.0).collect();
    if given.len() > 1 {
        return Err(CliError::bad(format!(
            "{} exclude each other",
            given.join(" and ")
        )));
    }
    let beside = |ext: &str| beside(&out, &args.out, ext);
    if !args.merge.is_empty() {
        if !args.set.is_empty() {
            return Err(CliError::bad(
                "--merge takes the wheel and the samples from the shards' first lines; drop \
                 --set",
            ));
        }
        let shards = files::check_shards(&args.merge)?;
        let extras = (beside("summary.csv")?, beside(format.extension())?);
        let mut sink = open_out(&out)?;
        sink.put(&files::csv_head(&shards.info, None))?;
        let mut tally = Tally::with_capacity(shards.info.samples);
        shards.rows(|row| {
            tally.add(&row.sample);
            sink.put(&files::line_of(&row.fields))
        })?;
        return finish(&out, sink, extras, &shards.info, tally, format);
    }
    let sets = parse_sets(&args.set)?;
    let preset = blade_couple::preset::Preset::load(&args.preset, &sets)?;
    let origin = origin_of(&args.preset, &sets);
    let samples = usize::try_from(args.samples).unwrap_or(usize::MAX);
    if let Some(text) = &args.strengths {
        let axis = parse_axis("--strengths", &format!("mistuning={text}"))?;
        let couplings = parse_list("--kc", &args.kc)?;
        let spec = StrengthSpec {
            base: preset.base.clone(),
            strengths: axis.values,
            couplings,
            samples,
        };
        spec.check()?;
        let figure = beside(format.extension())?;
        super::args::note_unread_sets(&preset, &sets);
        return strength_sweep(&spec, &out, figure.as_deref(), format);
    }
    let spec = MistuningSpec::new(preset.base.clone(), origin, samples)?;
    super::args::note_unread_sets(&preset, &sets);
    let started = Instant::now();
    let tuned = tuned_peak(&spec)?;
    let info = StudyInfo::new(&spec, &tuned);
    if let Some(s) = args.sample {
        return one_sample(&spec, &tuned, &info, s, &out);
    }
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    let extras = if shard.is_some() {
        (None, None)
    } else {
        (beside("summary.csv")?, beside(format.extension())?)
    };
    // The rows go in sample order to the journal beside a file output (copied into the file
    // at the end), else straight to the output: nothing holds them.
    let which = files::shard_samples(spec.samples, shard);
    let rows = which.len();
    let blades = spec.blades();
    let head = files::csv_head(&info, shard);
    let mut tally = Tally::with_capacity(rows);
    let (journal, resumed) = match open_journal(&out, &info, shard, args.fresh, blades, &which)? {
        Some((j, k)) => {
            for r in j.rows(k, blades).map_err(journal_error(&out))? {
                tally.add(&r.sample);
            }
            (Some(j), k)
        }
        None => (None, 0),
    };
    let mut live = match journal {
        Some(_) => None,
        None => {
            let mut sink = open_out(&out)?;
            sink.put(&head)?;
            Some(sink)
        }
    };
    let todo = Queue::steps(which.after(resumed));
    solve(
        &spec,
        &tuned,
        (todo, resumed),
        (journal.as_ref(), live.as_mut()),
        &mut tally,
        started,
    )?;
    let sink = match (live, &journal) {
        (Some(sink), _) => sink,
        (None, Some(j)) => {
            let mut sink = open_out(&out)?;
            sink.put(&head)?;
            let mut copied = 0;
            for r in j.rows(rows, blades).map_err(journal_error(&out))? {
                sink.put(&files::line_of(&r.fields))?;
                copied += 1;
            }
            if copied != rows {
                return Err(CliError::failed(format!(
                    "the journal holds {copied} of the {rows} rows; run again to resume"
                )));
            }
            sink
        }
        (None, None) => unreachable!("a journal or a live output"),
    };
    if shard.is_some() {
        sink.commit()?;
        if !out.is_stdout() {
            eprintln!("wrote {}", out.shown());
        }
    } else {
        finish(&out, sink, extras, &info, tally, format)?;
    }
    if let Some(j) = journal {
        let _ = j.remove();
    }
    Ok(())
}

/// Where the file `ext` goes beside a CSV file `out_path` (af.csv → af.summary.csv, af.svg);
/// nothing beside standard output, a device or a pipe.
pub(super) fn beside(out: &Out, out_path: &Path, ext: &str) -> Result<Option<PathBuf>, CliError> {
    if !out.is_file() {
        return Ok(None);
    }
    let p = out_path.with_extension(ext);
    if p == out_path {
        return Err(CliError::bad(format!(
            "--out `{}` is where the {ext} file would go; give the CSV another name, such as \
             af.csv",
            out_path.display()
        )));
    }
    check_writable(&p)?;
    Ok(Some(p))
}

/// `--sample S`: that sample's row alone.
fn one_sample(
    spec: &MistuningSpec,
    tuned: &WheelPeak,
    info: &StudyInfo,
    s: u64,
    out: &Out,
) -> Result<(), CliError> {
    let s = usize::try_from(s)
        .ok()
        .filter(|&s| s < spec.samples)
        .ok_or_else(|| {
            CliError::bad(format!(
                "--sample {s} is not allowed: 0 to {} (--samples {})",
                spec.samples - 1,
                spec.samples
            ))
        })?;
    let r = solve_sample(spec, tuned.peak_m, s);
    write_out(out, &files::to_csv(info, None, &[files::row(&r)]))?;
    if !out.is_stdout() {
        eprintln!("wrote sample {s} to {}", out.shown());
    }
    Ok(())
}

/// The journal beside a file output (finished rows survive an interruption) and the rows it
/// already has; none for standard output, a device or a pipe. `fresh` discards an old one.
fn open_journal(
    out: &Out,
    info: &StudyInfo,
    shard: Option<Shard>,
    fresh: bool,
    blades: usize,
    which: &Steps,
) -> Result<Option<(Journal, usize)>, CliError> {
    let Out::Path(p, t) = out else {
        return Ok(None);
    };
    if !t.is_file() {
        return Ok(None);
    }
    let id = match shard {
        Some(s) => format!("{}/{} {}", s.index, s.count, info.line()),
        None => info.line(),
    };
    if fresh {
        let _ = std::fs::remove_file(files::journal_path(p));
    }
    Journal::open(p, &id, blades, which).map(Some).map_err(|e| {
        CliError::bad(format!(
            "cannot write the journal `{}`: {e}",
            files::journal_path(p).display()
        ))
    })
}

/// The error of reading the journal beside `out`.
fn journal_error(out: &Out) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| {
        let path = match out {
            Out::Path(p, _) => files::journal_path(p).display().to_string(),
            Out::Stdout => "the journal".into(),
        };
        CliError::failed(format!("cannot read the journal `{path}`: {e}"))
    }
}

/// Samples solved per batch: the rows waiting for an earlier one to finish are at most these.
const BATCH: usize = 1024;

/// Solves the samples `todo` (after `resumed` rows a journal had; the [`MistuningStudy`], a
/// batch at a time in parallel) and passes each row, in sample order, to the journal or, where
/// there is none, to the `live` output; the tally counts each. An interruption loses only the
/// rows of the batch being solved.
fn solve(
    spec: &MistuningSpec,
    tuned: &WheelPeak,
    (todo, resumed): (Queue, usize),
    (journal, mut live): (Option<&Journal>, Option<&mut OutSink>),
    tally: &mut Tally,
    started: Instant,
) -> Result<(), CliError> {
    eprintln!(
        "mistuning: {} of {} samples ({} blades, mistuning {}){} on {} threads; tuned peak \
         {:.4} mm at {:.3} Hz",
        resumed + todo.left(),
        spec.samples,
        spec.blades(),
        spec.base.mistuning,
        if resumed > 0 {
            format!(", {resumed} resumed from the journal")
        } else {
            String::new()
        },
        rayon::current_num_threads(),
        tuned.peak_m * 1e3,
        tuned.f_hz
    );
    let total = todo.left();
    let mut journal_failed = false;
    let mut failure: Option<CliError> = None;
    // A test hook: an interruption at a known point (the process ends as if killed once this
    // many rows are in the journal: no output written, the journal kept).
    let stop_after: Option<usize> = std::env::var("BLADE_COUPLE_TEST_STOP_AFTER")
        .ok()
        .and_then(|v| v.parse().ok());
    let mut written = 0;
    let progress = Progress::new("mistuning");
    let mut study = MistuningStudy::new(spec.clone(), todo, Some(tuned.peak_m));
    while !study.is_finished() && failure.is_none() {
        let batch = study.upcoming(BATCH);
        let mut waiting: HashMap<usize, Sample> = HashMap::new();
        let mut next = 0;
        study
            .advance(BATCH as u64, &mut |p| {
                let MistuningPoint::Sample(s) = p else {
                    return;
                };
                waiting.insert(s.sample, s);
                // The rows in order: each once every row before it is there.
                while let Some(s) = batch.get(next).and_then(|id| waiting.remove(id)) {
                    next += 1;
                    if failure.is_some() {
                        continue;
                    }
                    let fields = files::row(&s);
                    if let Some(j) = journal {
                        journal_failed |= j.append(&fields).is_err();
                    } else if let Some(out) = live.as_deref_mut()
                        && let Err(e) = out.put(&files::line_of(&fields))
                    {
                        failure = Some(e);
                        continue;
                    }
                    tally.add(&s);
                    written += 1;
                    if journal.is_some() && stop_after.is_some_and(|k| written >= k) {
                        std::process::exit(STOPPED_BY_TEST_HOOK);
                    }
                    progress.update(written as f64 / total as f64, || {
                        format!("{written}/{total} wheels")
                    });
                }
            })
            .map_err(RunError::from)?;
    }
    progress.clear();
    if let Some(e) = failure {
        return Err(e);
    }
    if journal_failed {
        eprintln!("warning: some rows could not be written to the journal");
    }
    eprintln!(
        "mistuning: solved in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The exit code of a run ended by the `BLADE_COUPLE_TEST_STOP_AFTER` hook (that of SIGKILL).
const STOPPED_BY_TEST_HOOK: i32 = 137;

/// How a study's wheel was given, for shard and journal files: the preset and the `--set`
/// pairs.
fn origin_of(preset: &str, sets: &[(String, String)]) -> String {
    let sets: Vec<String> = sets.iter().map(|(k, v)| format!("{k}={v}")).collect();
    if sets.is_empty() {
        format!("preset={preset}")
    } else {
        format!("preset={preset} set={}", sets.join(","))
    }
}

/// Parses a comma-separated list of non-negative numbers for `flag`.
fn parse_list(flag: &str, text: &str) -> Result<Vec<f64>, CliError> {
    text.split(',')
        .map(|w| {
            w.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .ok_or_else(|| {
                    CliError::bad(format!(
                        "{flag} `{text}`: `{}` is not a number >= 0 (N/m)",
                        w.trim()
                    ))
                })
        })
        .collect()
}

/// Finishes a whole study whose CSV is in `sink`: the figure and summary beside the CSV
/// first (so that a failure leaves the CSV unwritten rather than alone), then the CSV; prints
/// the summary.
fn finish(
    out: &Out,
    sink: OutSink,
    (summary_path, figure_path): (Option<PathBuf>, Option<PathBuf>),
    info: &StudyInfo,
    mut tally: Tally,
    format: Format,
) -> Result<(), CliError> {
    let summary = tally.summary();
    let failed = tally.failed;
    let text = files::summary_text(info, summary.as_ref(), failed);
    if let Some(p) = &figure_path {
        let fig = af_figure(info, tally.af, summary.as_ref());
        let bytes = render_af(&fig, format)
            .map_err(|e| CliError::failed(format!("rendering the figure failed: {e}")))?;
        write(p, &bytes)?;
    }
    if let Some(p) = &summary_path {
        write(p, &files::summary_csv(info, summary.as_ref(), failed))?;
    }
    sink.commit()?;
    if out.is_stdout() {
        eprint!("{text}");
    } else {
        print!("{text}");
        let mut wrote = vec![out.shown()];
        wrote.extend(summary_path.iter().map(|p| p.display().to_string()));
        wrote.extend(figure_path.iter().map(|p| p.display().to_string()));
        eprintln!("wrote {}", wrote.join(", "));
    }
    Ok(())
}

/// The AF figure of a study.
fn af_figure(info: &StudyInfo, af: Vec<f64>, summary: Option<&Summary>) -> AfFigure {
    let stats = summary.map_or(String::new(), |s| {
        format!(
            "; AF mean {:.3}, p95 {:.3}, max {:.3}; {:.0} % above 1",
            s.mean,
            s.p95,
            s.max,
            100.0 * s.above_1
        )
    });
    AfFigure {
        title: format!(
            "Amplification factors of {} mistuned wheels of {} blades (mistuning {})",
            info.samples, info.blades, info.mistuning
        ),
        subtitle: format!(
            "{}; tuned peak {:.4} mm at {:.3} Hz{stats}",
            info.origin,
            info.tuned_peak_m * 1e3,
            info.tuned_f_hz
        ),
        af,
        whitehead: whitehead_bound(info.blades),
    }
}

/// Runs a strength sweep and writes its CSV and figure.
fn strength_sweep(
    spec: &StrengthSpec,
    out: &Out,
    figure_path: Option<&Path>,
    format: Format,
) -> Result<(), CliError> {
    let started = Instant::now();
    let families = spec.families();
    let total = families.len() * spec.strengths.len() * spec.samples;
    eprintln!(
        "mistuning: {} strengths x {} families x {} samples = {total} wheels on {} threads",
        spec.strengths.len(),
        families.len(),
        spec.samples,
        rayon::current_num_threads()
    );
    let done = AtomicUsize::new(0);
    let progress = Progress::new("mistuning --strengths");
    let tick = || {
        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
        progress.update(n as f64 / total as f64, || format!("{n}/{total} wheels"));
    };
    let points = spec.run(&tick);
    progress.clear();
    let points = points?;
    if let Some(p) = figure_path {
        let fig = strength_figure(spec, &points);
        let bytes = render_strength(&fig, format)
            .map_err(|e| CliError::failed(format!("rendering the figure failed: {e}")))?;
        write(p, &bytes)?;
    }
    write_out(out, &strength::to_csv(&points))?;
    if !out.is_stdout() {
        let mut wrote = vec![out.shown()];
        wrote.extend(figure_path.map(|p| p.display().to_string()));
        eprintln!(
            "wrote {} in {:.1} s",
            wrote.join(", "),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// The strength figure: a panel per family kind (linear, friction), mean and 95th percentile
/// per kc.
fn strength_figure(spec: &StrengthSpec, points: &[StrengthPoint]) -> StrengthFigure {
    let mut panels = Vec::new();
    let ft = spec.base.ft_n[0];
    for linear in [true, false] {
        let mut lines = Vec::new();
        for (ci, &kc) in spec.couplings.iter().enumerate() {
            let mine: Vec<&StrengthPoint> = points
                .iter()
                .filter(|p| p.kc_n_m == kc && (p.ft_n == 0.0) == linear)
                .collect();
            if mine.is_empty() {
                continue;
            }
            let stat = |f: fn(&Summary) -> f64| -> Vec<(f64, f64)> {
                mine.iter()
                    .map(|p| (p.mistuning, p.summary.as_ref().map_or(f64::NAN, f)))
                    .collect()
            };
            lines.push(StrengthLine {
                label: format!("kc {kc} N/m: mean"),
                colour: ci,
                dashed: false,
                points: stat(|s| s.mean),
            });
            lines.push(StrengthLine {
                label: format!("kc {kc} N/m: 95th percentile"),
                colour: ci,
                dashed: true,
                points: stat(|s| s.p95),
            });
        }
        if !lines.is_empty() {
            let caption = if linear {
                "linear (Ft = 0)".to_string()
            } else {
                format!("with friction (Ft = {ft} N)")
            };
            panels.push((caption, lines));
        }
    }
    StrengthFigure {
        title: format!(
            "Amplification factor against mistuning, {} blades, {} wheels per point",
            spec.base.blades, spec.samples
        ),
        subtitle: blade_couple::figure::fixed_params_line(&spec.base, &["mistuning", "kc"]),
        panels,
        whitehead: whitehead_bound(spec.base.blades as usize),
    }
}
