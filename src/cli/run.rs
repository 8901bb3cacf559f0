//! `run` (alias `sweep`): one study — sweep, steady, time or hb — of a preset's family (or of one
//! run from `--set` alone), headless, to CSV.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;

use clap::ValueEnum;

use blade_couple::export::csv::{Table, to_csv};
use blade_couple::model::params::Params;
use blade_couple::sim::hb::{Hb, HbSettings};
use blade_couple::sim::run::{RunOutput, StudyKind, check, run_family};

use super::args::{check_out, load_preset, note_unread_sets, parse_sets, write_out};
use super::error::CliError;
use super::progress::Progress;

/// The study `--mode` names.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum StudyArg {
    /// Slow frequency sweep from rest (one row per excitation period).
    Sweep,
    /// Stepped-sine steady state (one row per frequency).
    Steady,
    /// Time history at f_start for `duration` seconds.
    Time,
    /// Harmonic balance with continuation and stability (one row per continuation point).
    Hb,
}

impl From<StudyArg> for StudyKind {
    fn from(s: StudyArg) -> Self {
        match s {
            StudyArg::Sweep => StudyKind::Sweep,
            StudyArg::Steady => StudyKind::Steady,
            StudyArg::Time => StudyKind::Time,
            StudyArg::Hb => StudyKind::Hb,
        }
    }
}

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Embedded preset name (see `presets`) or path to a preset TOML file.
    #[arg(long)]
    preset: Option<String>,
    /// Set a parameter, key=value (repeatable); overrides the preset's base values.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    set: Vec<String>,
    /// The study to run.
    #[arg(long, value_enum, value_name = "STUDY", default_value = "sweep")]
    mode: StudyArg,
    /// Output CSV file, or - for standard output.
    #[arg(long, default_value = "-")]
    out: PathBuf,
}

/// Runs the study on every member of the family and writes their CSV (to standard output with
/// `--out -`).
pub fn run(args: RunArgs) -> Result<(), CliError> {
    let overrides = parse_sets(&args.set)?;
    let preset = load_preset(args.preset.as_deref(), &overrides)?;
    let out = check_out(&args.out)?;
    let mode = StudyKind::from(args.mode);
    let params: Vec<Params> = preset.members.iter().map(|m| m.params.clone()).collect();
    // The study's own checks before anything runs.
    let rings = params.iter().filter(|p| p.model.is_row()).count();
    if rings > 0 && rings < params.len() {
        return Err(CliError::bad(blade_couple::model::ParamError::BadValue {
            key: "model".into(),
            value: "ring and a couple".into(),
            allowed: "one kind of model per family: every member a ring, or none".into(),
        }));
    }
    for (i, p) in params.iter().enumerate() {
        check(p, mode).map_err(|e| preset.member_error(i, e))?;
    }
    let show_progress = std::io::stderr().is_terminal();
    let total = params.len();
    let mode_name = args
        .mode
        .to_possible_value()
        .map_or_else(String::new, |v| v.get_name().to_string());
    let progress = Progress::new(format!("run --mode {mode_name}"));
    let fractions = Mutex::new(vec![0.0; total]);
    let on_progress = |i: usize, f: f64| {
        let Ok(mut done) = fractions.lock() else {
            return;
        };
        done[i] = f;
        let mean = done.iter().sum::<f64>() / total as f64;
        let finished = done.iter().filter(|&&f| f >= 1.0).count();
        drop(done);
        progress.update(mean, || {
            if total == 1 {
                String::new()
            } else {
                format!("{finished}/{total} curves")
            }
        });
    };
    // Every check passed: a bad input's one line is its error, and the notes come now.
    note_unread_sets(&preset, &overrides);
    let results = run_family(&params, mode, &on_progress);
    progress.clear();
    let mut outputs = Vec::new();
    for (i, r) in results.into_iter().enumerate() {
        outputs.push(r.map_err(|e| CliError::from(e).context(preset.member_label(i)))?);
    }
    let bytes = to_csv(&Table {
        vary_key: preset.vary_key.as_deref(),
        runs: preset
            .members
            .iter()
            .zip(&params)
            .zip(outputs.iter())
            .map(|((m, p), o)| (m.value.as_str(), p, o))
            .collect(),
    });
    let stopped: Vec<String> = outputs
        .iter()
        .enumerate()
        .filter_map(|(i, o)| match o {
            RunOutput::Hb {
                stopped: Some(e), ..
            } => Some(format!("{}: {e}", preset.member_label(i))),
            _ => None,
        })
        .collect();
    if mode == StudyKind::Hb {
        hb_notes(&params, &outputs);
        hb_peaks(&preset, &outputs);
    }
    write_out(&out, &bytes)?;
    if show_progress && !out.is_stdout() {
        eprintln!("wrote {} ({} bytes)", out.shown(), bytes.len());
    }
    if !stopped.is_empty() {
        return Err(CliError::Failed(format!(
            "the points found so far were written; {}",
            stopped.join("; ")
        )));
    }
    Ok(())
}

/// Each member's steady peaks, refined at fixed frequency between the continuation's points
/// (the highest point of a resonance sits a little below its peak), one line per member on
/// stderr.
fn hb_peaks(preset: &blade_couple::preset::Preset, outputs: &[RunOutput]) {
    for (i, (m, o)) in preset.members.iter().zip(outputs).enumerate() {
        let RunOutput::Hb { points, .. } = o else {
            continue;
        };
        // The run's own balance (its settings), without stability, solves the peaks again.
        let Ok(solver) = Hb::new(&m.params, HbSettings::of(&m.params)) else {
            continue;
        };
        let peaks = blade_couple::report::hb_peaks(&m.params, &solver.without_stability(), points);
        let names = blade_couple::figure::response_names(&m.params);
        let text: Vec<String> = names
            .iter()
            .zip(peaks)
            .map(|(n, p)| {
                if p.a_m > 0.0 {
                    format!("{n} {:.6e} m at {:.4} Hz", p.a_m, p.f_hz)
                } else {
                    format!("{n} no peak")
                }
            })
            .collect();
        let of = if preset.members.len() > 1 {
            format!(" of {}", preset.member_label(i))
        } else {
            String::new()
        };
        eprintln!("peak{of} (refined between points): {}", text.join(", "));
        let located: Vec<String> = points
            .iter()
            .filter_map(|q| {
                let b = q.bifurcation?;
                Some(format!("{} {:.4} Hz", b.word(), q.point.f_hz))
            })
            .collect();
        if !located.is_empty() {
            eprintln!("bifurcations{of}: {}", located.join(", "));
        }
        if located.len() > NOISY_BIFURCATIONS {
            eprintln!(
                "warning: {} bifurcations on one curve: where the multipliers are noisy (too few \
                 `samples` for a steep law) the stability flickers from point to point; compare \
                 with more samples",
                located.len()
            );
        }
    }
}

/// A balance whose residual tolerance is above this share of the force gets a warning: on the
/// beam couple the peak was 2e-6 off at 1.8e-3 (39 modes) but 1.1 % off at 8.8e-3 (60 modes).
const STIFF_MODES_WARNING: f64 = 1e-3;

/// More bifurcations than this on one curve get a warning.
const NOISY_BIFURCATIONS: usize = 12;

/// What a user of harmonic balance should know about the run, on stderr.
fn hb_notes(params: &[Params], outputs: &[RunOutput]) {
    if params
        .iter()
        .any(|p| p.law == blade_couple::model::Law::Sign)
    {
        eprintln!(
            "note: law sign is solved as coulomb with true stick: its chatter is an artifact of \
             fixed-step RK4 that a periodic solution does not have"
        );
    }
    let coarse: usize = outputs
        .iter()
        .map(|o| match o {
            RunOutput::Hb { points, .. } => points
                .iter()
                .filter(|q| q.top_harmonic_share > blade_couple::sim::hb::HARMONIC_SHARE_WARNING)
                .count(),
            _ => 0,
        })
        .sum();
    if coarse > 0 {
        eprintln!(
            "warning: at {coarse} points the highest harmonic holds more than {:e} of the \
             response's energy: raise `harmonics`",
            blade_couple::sim::hb::HARMONIC_SHARE_WARNING
        );
    }
    // A matrix blade's stiffest modes raise the equations' rounding floor (docs/BLADE.md, "A
    // limit"): above 1e-3 of the force the amplitudes can be off by a percent.
    let floor = params
        .iter()
        .filter_map(|p| Hb::new(p, HbSettings::of(p)).ok())
        .map(|hb| hb.relative_tolerance())
        .fold(0.0, f64::max);
    if floor > STIFF_MODES_WARNING {
        eprintln!(
            "warning: the blade's stiffest modes put the balance's rounding floor at {floor:.1e} \
             of the force: the amplitudes may be off by up to about that share; keep fewer of \
             its modes (beam_modes, or `reduce --modes`)"
        );
    }
    // A curve that turned back at a fold and ran out of the band by its start ends there
    // (see docs/HARMONIC-BALANCE.md); it may come round again further out.
    for (p, o) in params.iter().zip(outputs) {
        let RunOutput::Hb { points, .. } = o else {
            continue;
        };
        let Some(last) = points.last() else { continue };
        let f = last.point.f_hz;
        let (start, end) = (p.f_start_hz, p.f_end_hz);
        let along = (end - start).signum();
        if (f - start) * along < -1e-9 * start {
            eprintln!(
                "warning: the curve turned back at a fold and left the band by its start: it \
                 ends at {f:.4} Hz, before f_start = {start} Hz; move f_start further out to \
                 follow it"
            );
        } else if start != end && (end - f) * along > 1e-9 * end {
            // Ended inside the band without an error: it came back to a corner it had passed
            // the same way (see docs/HARMONIC-BALANCE.md).
            eprintln!(
                "warning: the curve ends at {f:.4} Hz, inside the band (f_end = {end} Hz): it \
                 came back to a corner it had passed the same way, a closed loop; the rest of \
                 the band lies on another branch (start nearer f_end, or `--mode steady`, to \
                 follow it)"
            );
        }
    }
}
