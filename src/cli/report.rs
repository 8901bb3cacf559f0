//! Command-line handlers of `figure`, `reproduce` and `map` (see `blade_couple::figure` and
//! `blade_couple::report`). Paths are checked before anything runs, and files are written
//! atomically: nothing is left half-written.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use clap::ValueEnum;

use blade_couple::figure::{self, Format};
use blade_couple::model::params::Params;
use blade_couple::preset::Preset;
use blade_couple::report::map::{self, MapSpec};
use blade_couple::report::{self, FigureResult, SteadyCurve, SteadyPlan, doc};
use blade_couple::sim::hb::HbSettings;
use blade_couple::sim::run::{RunError, RunOutput, StudyKind, check, run_family};

use super::args::{Out, check_out, check_writable, parse_sets, write, write_out};
use super::error::CliError;
use super::progress::Progress;

/// The study `map --mode` names.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MapStudyArg {
    /// Peaks of the slow sweep (as the paper's figures).
    Sweep,
    /// Steady peaks by harmonic balance (stability left out; much faster per cell).
    Hb,
}

/// Image format flag.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum FormatArg {
    /// Scalable vector graphics.
    Svg,
    /// PNG bitmap.
    Png,
}

impl From<FormatArg> for Format {
    fn from(f: FormatArg) -> Self {
        match f {
            FormatArg::Svg => Format::Svg,
            FormatArg::Png => Format::Png,
        }
    }
}

/// Arguments of `figure`.
#[derive(Debug, clap::Args)]
pub struct FigureArgs {
    /// Embedded preset name (see `presets`) or path to a preset TOML file.
    pub preset: String,
    /// Image format; default from the --out extension (.svg or .png), else svg. A format
    /// that contradicts the extension is an error.
    #[arg(long, value_enum)]
    pub format: Option<FormatArg>,
    /// Output file (.svg or .png), or - for standard output; default NAME.svg (or .png) in the
    /// current directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Vertical shift between consecutive curves in mm on the blades' panels a1, a2 (the paper's Fig. 12 a, b).
    #[arg(long, default_value_t = 0.0)]
    pub offset: f64,
    /// Set a parameter, key=value (repeatable); overrides the preset's base values.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Also draw each member's steady state by harmonic balance (keys `harmonics`, `samples`)
    /// as a dashed line in its colour, dotted where unstable.
    #[arg(long)]
    pub steady: bool,
}

/// Arguments of `reproduce`.
#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// Output directory (created if missing); not -, as it holds many files.
    #[arg(long, default_value = "reproduction")]
    pub out: PathBuf,
    /// Test mode: sweeps 20 times faster and a coarse, loosely settled steady state.
    #[arg(long)]
    pub quick: bool,
    /// Also write the Markdown report (docs/REPRODUCTION.md) to this file, or - for standard
    /// output.
    #[arg(long)]
    pub doc: Option<PathBuf>,
}

/// Arguments of `map`.
#[derive(Debug, clap::Args)]
pub struct MapArgs {
    /// x axis: KEY=from:to:step (a numeric parameter: a real one, or a whole-number one such
    /// as eo or blades; from = to gives that one value).
    #[arg(long, default_value = "ratio=0.5:1:0.05")]
    pub x: String,
    /// y axis: KEY=from:to:step (as --x; from = to: a one-parameter family along x).
    #[arg(long, default_value = "ft=0:0.6:0.05")]
    pub y: String,
    /// Fix a parameter, key=value (repeatable), e.g. model=element.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Output CSV; the heat map is written next to it with the image extension. With - (standard
    /// output) or a device or pipe, only the CSV is written, no heat map.
    #[arg(long, default_value = "map.csv")]
    pub out: PathBuf,
    /// Compute only slice i of n (0 <= i < n) of the grid; writes a shard CSV, no image.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Join shard CSVs into the unsharded CSV (and its heat map) instead of computing.
    #[arg(long, num_args = 1.., value_name = "FILE")]
    pub merge: Vec<PathBuf>,
    /// Heat-map image format.
    #[arg(long, value_enum, default_value = "svg")]
    pub image: FormatArg,
    /// How each cell is solved: the sweep's peaks, or the steady peaks by harmonic balance.
    #[arg(long, value_enum, value_name = "STUDY", default_value = "sweep")]
    pub mode: MapStudyArg,
}

/// `figure`: renders a preset's family.
pub fn figure(args: FigureArgs) -> Result<(), CliError> {
    let overrides = parse_sets(&args.set)?;
    if !(args.offset >= 0.0 && args.offset.is_finite()) {
        return Err(CliError::bad(format!(
            "--offset `{}` is not allowed: a number >= 0 (mm)",
            args.offset
        )));
    }
    let preset = Preset::load(&args.preset, &overrides)?;
    let format = Format::for_output(args.format.map(Format::from), args.out.as_deref())
        .map_err(CliError::bad)?;
    let out_path = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.{}", preset.name, format.extension())));
    let out = check_out(&out_path)?;
    for m in &preset.members {
        check(&m.params, StudyKind::Sweep)
            .map_err(|e| CliError::bad(format!("preset `{}`: {e}", preset.name)))?;
    }
    super::args::note_unread_sets(&preset, &overrides);
    let params: Vec<Params> = preset.members.iter().map(|m| m.params.clone()).collect();
    // One share of the progress per curve: its sweep, and its steady curve when asked for.
    let n = params.len();
    let progress = Progress::new(format!("figure {}", preset.name));
    let shares = Mutex::new(vec![0.0; n * if args.steady { 2 } else { 1 }]);
    let on_progress = |share: usize, f: f64| {
        let Ok(mut done) = shares.lock() else {
            return;
        };
        done[share] = f;
        let mean = done.iter().sum::<f64>() / done.len() as f64;
        let (sweeps, steady) = done.split_at(n);
        let count = |d: &[f64]| d.iter().filter(|&&f| f >= 1.0).count();
        let detail = if steady.is_empty() {
            format!("{}/{n} sweeps", count(sweeps))
        } else {
            format!(
                "{}/{n} sweeps, {}/{n} steady curves",
                count(sweeps),
                count(steady)
            )
        };
        drop(done);
        progress.update(mean, || detail);
    };
    let mut sweeps = Vec::new();
    for r in run_family(&params, StudyKind::Sweep, &on_progress) {
        let RunOutput::Sweep(points) = r? else {
            unreachable!("a sweep's run gives sweep points")
        };
        sweeps.push(points);
    }
    let dec: Vec<_> = sweeps
        .iter()
        .zip(&params)
        .map(|(s, p)| report::decimate(p, s, FIGURE_BUCKETS))
        .collect();
    let refs: Vec<&[_]> = dec.iter().map(|v| v.as_slice()).collect();
    let mut fig = figure::from_sweeps(&preset, &refs, args.offset);
    if args.steady {
        use rayon::prelude::*;
        let curves: Vec<Result<SteadyCurve, RunError>> = params
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                let c = report::steady::steady_curve_observed(p, HbSettings::of(p), &mut |f| {
                    on_progress(n + i, f)
                });
                on_progress(n + i, 1.0);
                c
            })
            .collect();
        progress.clear();
        for ((s, c), p) in fig.series.iter_mut().zip(curves).zip(&params) {
            let c = c?;
            if let Some(why) = &c.stopped {
                eprintln!("warning: {}: the steady curve stops early: {why}", s.label);
            }
            s.steady = Some(figure::SteadyLine::of(p, &c.points));
        }
    }
    progress.clear();
    let bytes = figure::render(&fig, format)
        .map_err(|e| CliError::failed(format!("rendering failed: {e}")))?;
    write_out(&out, &bytes)?;
    if !out.is_stdout() {
        eprintln!("wrote {}", out.shown());
    }
    Ok(())
}

/// Min/max buckets per curve in figures (keeps the SVGs small and the peaks exact).
const FIGURE_BUCKETS: usize = 400;

/// `reproduce`: every preset (and its plain-sign variant), figures, CSVs and peak tables.
pub fn reproduce(args: ReproduceArgs) -> Result<(), CliError> {
    let started = Instant::now();
    if args.out.as_os_str() == "-" {
        return Err(CliError::bad(
            "reproduce --out takes a directory, not - (standard output): it writes a CSV and an \
             SVG per figure, peaks.csv and peaks.md; --doc - sends the Markdown report to \
             standard output",
        ));
    }
    let doc_out = args.doc.as_deref().map(check_out).transpose()?;
    let mut presets = Preset::all_embedded()?;
    presets.push(report::fig14_text_reading()?);
    let signs: Vec<Preset> = presets.iter().filter_map(report::sign_preset).collect();
    presets.extend(signs);
    let plan = if args.quick {
        for p in &mut presets {
            report::quicken(p, 20.0);
        }
        SteadyPlan::QUICK
    } else {
        SteadyPlan::FULL
    };
    std::fs::create_dir_all(&args.out).map_err(|e| {
        CliError::bad(format!(
            "cannot create output directory `{}`: {e}",
            args.out.display()
        ))
    })?;
    let total = presets.len();
    let done = AtomicUsize::new(0);
    let curves: usize = presets.iter().map(|p| p.members.len()).sum();
    eprintln!(
        "reproduce: {total} figures, {curves} curves on {} threads",
        rayon::current_num_threads()
    );
    let on_figure = |i: usize, r: &Result<FigureResult, RunError>| {
        let n = done.fetch_add(1, Ordering::SeqCst) + 1;
        let status = match r {
            Ok(f) => format!("{} curves", f.curves.len()),
            Err(e) => format!("FAILED: {e}"),
        };
        eprintln!(
            "[{n}/{total}] {} {status} ({:.1} s)",
            presets[i].name,
            started.elapsed().as_secs_f64()
        );
    };
    let results = report::reproduce_all(&presets, &plan, &on_figure);
    let mut figs = Vec::new();
    for (p, r) in presets.iter().zip(results) {
        figs.push(r.map_err(|e| CliError::from(e).context(&p.name))?);
    }
    for f in &figs {
        let svg = figure::render(&f.figure(0.0, FIGURE_BUCKETS), Format::Svg)
            .map_err(|e| CliError::failed(format!("rendering {} failed: {e}", f.preset.name)))?;
        for (ext, bytes) in [("csv", f.csv()), ("svg", svg)] {
            write(&args.out.join(format!("{}.{ext}", f.preset.name)), &bytes)?;
        }
    }
    write(&args.out.join("peaks.csv"), &report::peaks_csv(&figs))?;
    write(&args.out.join("checks.csv"), &report::checks_csv(&figs))?;
    write(
        &args.out.join("peaks.md"),
        report::peaks_md(&figs, &plan).as_bytes(),
    )?;
    let wall = started.elapsed().as_secs_f64();
    if let (Some(d), Some(d_out)) = (&args.doc, &doc_out) {
        let rel = doc::relative_dir(d, &args.out);
        let text = doc::reproduction_md(
            &figs,
            &plan,
            &rel,
            &doc::RunInfo {
                wall_s: wall,
                threads: rayon::current_num_threads(),
                quick: args.quick,
            },
        );
        write_out(d_out, text.as_bytes())?;
    }
    eprintln!(
        "reproduce: wrote {} figures to {} in {wall:.1} s",
        figs.len(),
        args.out.display()
    );
    Ok(())
}

/// `map`: peak amplitudes over a two-parameter grid, or the merge of shard files.
pub fn map(args: MapArgs) -> Result<(), CliError> {
    let format: Format = args.image.into();
    let out = check_out(&args.out)?;
    // The heat map goes beside a CSV file; a CSV sent to standard output, a device or a pipe
    // comes alone.
    let image = if out.is_file() && args.shard.is_none() {
        let image = args.out.with_extension(format.extension());
        if image == args.out {
            return Err(CliError::bad(format!(
                "--out `{}` is where the heat map would go; give the CSV another extension, \
                 such as .csv",
                args.out.display()
            )));
        }
        check_writable(&image)?;
        Some(image)
    } else {
        None
    };
    if !args.merge.is_empty() {
        if args.shard.is_some() {
            return Err(CliError::bad("--merge and --shard exclude each other"));
        }
        let mut files = Vec::new();
        for p in &args.merge {
            let bytes = std::fs::read(p)
                .map_err(|e| CliError::bad(format!("cannot read shard `{}`: {e}", p.display())))?;
            files.push((p.display().to_string(), bytes));
        }
        let merged = map::merge(&files)?;
        return write_map(&out, image.as_deref(), &merged, format, "Merged map", "");
    }
    let sets = parse_sets(&args.set)?;
    // The same refusals as a preset's: --set values that contradict each other (checked by
    // building the run they describe, without its cross-field checks, which the cells do).
    let x = map::parse_axis("--x", &args.x)?;
    let y = map::parse_axis("--y", &args.y)?;
    check_map_inputs(&sets, &x.key, &y.key)?;
    let mut base = Params::default();
    let set_error = |e| CliError::bad(format!("--set: {e}"));
    if let Some((_, v)) = sets.iter().find(|(k, _)| k == "model") {
        base.set("model", v).map_err(set_error)?;
    }
    for (k, v) in &sets {
        base.set(k, v).map_err(set_error)?;
    }
    let shard = args.shard.as_deref().map(map::parse_shard).transpose()?;
    let study = match args.mode {
        MapStudyArg::Sweep => StudyKind::Sweep,
        MapStudyArg::Hb => StudyKind::Hb,
    };
    let spec = MapSpec::new(base, sets, x, y, study)?;
    // Every check passed: the notes of keys the cells do not read.
    let first = spec.params(0).map_err(|e| CliError::bad(e.to_string()))?;
    let set_keys: Vec<&str> = spec.sets.iter().map(|(k, _)| k.as_str()).collect();
    super::args::note_unread(&[&first], &set_keys, "--set");
    super::args::note_unread(&[&first], &[spec.x.key.as_str()], "--x");
    super::args::note_unread(&[&first], &[spec.y.key.as_str()], "--y");
    let cells = spec.shard_cells(shard);
    let started = Instant::now();
    eprintln!(
        "map: {} of {} cells ({} x {}) on {} threads",
        cells.len(),
        spec.cells(),
        spec.x.values.len(),
        spec.y.values.len(),
        rayon::current_num_threads()
    );
    let progress = Progress::new("map");
    let total = cells.len();
    let rows = map::compute(&spec, &cells, &mut |done| {
        progress.update(done as f64 / total as f64, || {
            format!("{done}/{total} cells")
        })
    });
    progress.clear();
    let rows = rows?;
    eprintln!("map: computed in {:.1} s", started.elapsed().as_secs_f64());
    let csv = map::to_csv(&spec, shard, &rows);
    if shard.is_some() {
        write_out(&out, &csv)?;
        if !out.is_stdout() {
            eprintln!("wrote {}", out.shown());
        }
        return Ok(());
    }
    let (title, subtitle) = map::titles(&spec);
    write_map(&out, image.as_deref(), &csv, format, &title, &subtitle)
}

/// Refuses `--set` values that contradict each other or an axis: `ratio` with `ls`/`lr`, `ft`
/// with `ft1`/`ft2` at other values, a key twice; an axis over a key that a `--set` value (or
/// the other axis) also sets, one way or another.
fn check_map_inputs(sets: &[(String, String)], x: &str, y: &str) -> Result<(), CliError> {
    for (i, (a, va)) in sets.iter().enumerate() {
        for (b, vb) in &sets[i + 1..] {
            if let Some(why) = blade_couple::preset::conflict(a, va, b, vb) {
                return Err(CliError::bad(format!(
                    "--set: `--set {a}={va}` and `--set {b}={vb}` conflict: {why}"
                )));
            }
        }
    }
    let axes = [("--x", x), ("--y", y)];
    for (flag, key) in axes {
        for (k, v) in sets {
            if blade_couple::preset::conflict(key, "varies", k, v).is_some() {
                return Err(CliError::bad(format!(
                    "{flag} varies `{key}`, and `--set {k}={v}` sets it too; drop one of them"
                )));
            }
        }
    }
    if blade_couple::preset::conflict(x, "x", y, "y").is_some() && x != y {
        return Err(CliError::bad(format!(
            "--x varies `{x}` and --y varies `{y}`, two names of one thing; choose two \
             independent parameters"
        )));
    }
    Ok(())
}

/// Writes a map's heat map (when `image` is given), then its CSV: if the image cannot be
/// written, nothing is.
fn write_map(
    out: &Out,
    image: Option<&Path>,
    csv: &[u8],
    format: Format,
    title: &str,
    subtitle: &str,
) -> Result<(), CliError> {
    let hm = map::heatmap_from_csv(csv, title, subtitle)?;
    let Some(image) = image else {
        write_out(out, csv)?;
        eprintln!(
            "map: wrote the CSV to {}; no heat map (it is written beside a CSV file: --out \
             FILE.csv)",
            out.shown()
        );
        return Ok(());
    };
    let img = figure::heatmap::render(&hm, format)
        .map_err(|e| CliError::failed(format!("rendering the heat map failed: {e}")))?;
    write(image, &img)?;
    write_out(out, csv).map_err(|e| {
        e.context(format!(
            "the heat map {} was written, the CSV not",
            image.display()
        ))
    })?;
    eprintln!("wrote {} and {}", out.shown(), image.display());
    Ok(())
}
