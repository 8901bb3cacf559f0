//! `reduce`: a blade's Craig–Bampton reduction (see `blade_couple::report::reduce`) from
//! Matrix Market files or the built-in beam, written as Matrix Market with its DOF map, and
//! the full and reduced natural frequencies printed.

use std::path::{Path, PathBuf};
use std::time::Instant;

use blade_couple::model::Params;
use blade_couple::model::blade::{Structure, market};
use blade_couple::report::reduce::reduce as reduce_structure;

use super::args::{check_out, check_writable, parse_sets, write};
use super::error::CliError;

/// The parameters' keys of the built-in beam's geometry, material and mesh.
const BEAM_KEYS: [&str; 6] = [
    "beam_length",
    "beam_width",
    "beam_thickness",
    "beam_e",
    "beam_density",
    "beam_elements",
];

/// Arguments of `reduce`.
#[derive(Debug, clap::Args)]
pub struct ReduceArgs {
    /// The full mass matrix, a Matrix Market file (with --stiffness); without both, the
    /// built-in beam.
    #[arg(long, value_name = "FILE", requires = "stiffness")]
    pub mass: Option<PathBuf>,
    /// The full stiffness matrix, a Matrix Market file (with --mass).
    #[arg(long, value_name = "FILE", requires = "mass")]
    pub stiffness: Option<PathBuf>,
    /// A key of the built-in beam, key=value (repeatable), the parameters' own: beam_length,
    /// beam_width, beam_thickness [m], beam_e [Pa], beam_density [kg/m³], beam_elements.
    #[arg(
        long = "set",
        value_name = "KEY=VALUE",
        conflicts_with = "mass",
        allow_hyphen_values = true
    )]
    pub set: Vec<String>,
    /// The DOFs kept (contacts, forcing, response), comma-separated: 1-based numbers, or the
    /// beam's names (w10 a node's deflection, r10 its rotation); the beam's tip deflection if
    /// not given.
    #[arg(long, value_name = "DOF,DOF", value_delimiter = ',')]
    pub keep: Vec<String>,
    /// How many fixed-interface modes to keep.
    #[arg(long, default_value_t = 10)]
    pub modes: usize,
    /// Where the files go: PREFIX.mass.mtx, PREFIX.stiffness.mtx and PREFIX.dofs.csv.
    #[arg(long, default_value = "blade", value_name = "PREFIX")]
    pub out: PathBuf,
}

/// `reduce`: the request checked (outputs, matrices, DOFs), then the reduction and its files.
pub fn reduce(args: ReduceArgs) -> Result<(), CliError> {
    let started = Instant::now();
    if args.out.as_os_str() == "-" || args.out.as_os_str().is_empty() {
        return Err(CliError::bad(
            "--out: a reduction writes three files; give a prefix such as `blade` (not `-`)",
        ));
    }
    let path = |ext: &str| -> PathBuf {
        let mut s = args.out.clone().into_os_string();
        s.push(ext);
        PathBuf::from(s)
    };
    let files = [path(".mass.mtx"), path(".stiffness.mtx"), path(".dofs.csv")];
    check_writable(&files[0])?;
    check_writable(&files[1])?;
    let out = check_out(&files[2])?;
    let (full, names, source) = match (&args.mass, &args.stiffness) {
        (Some(m), Some(k)) => {
            let structure = read_pair(m, k)?;
            let names = (m.display().to_string(), k.display().to_string());
            let source = format!("{} and {}", names.0, names.1);
            (structure, names, source)
        }
        _ => {
            let mut p = Params::default();
            for (k, v) in parse_sets(&args.set)? {
                if !BEAM_KEYS.contains(&k.as_str()) {
                    return Err(CliError::bad(format!(
                        "--set {k}: reduce takes the beam's keys, {}",
                        BEAM_KEYS.join(", ")
                    )));
                }
                p.set(&k, &v).map_err(CliError::bad)?;
            }
            let source = format!(
                "the beam ({} elements, {} m long)",
                p.beam.elements, p.beam.length_m
            );
            (
                p.beam.structure(),
                ("mass".into(), "stiffness".into()),
                source,
            )
        }
    };
    let keep: Vec<String> = if args.keep.is_empty() {
        if args.mass.is_some() {
            return Err(CliError::bad(
                "--keep: name the DOFs to keep (a contact's, the forcing's, a response \
                 point's), 1-based, e.g. --keep 19,20",
            ));
        }
        vec![full.dof_names[full.dof() - 2].clone()]
    } else {
        args.keep.clone()
    };
    let kept = keep
        .iter()
        .map(|k| {
            full.dof_index(k).ok_or_else(|| {
                CliError::bad(format!(
                    "--keep `{k}` is no DOF of this {}-DOF model: 1 … {}{}",
                    full.dof(),
                    full.dof(),
                    if args.mass.is_none() {
                        format!(" or a name w1 … w{n}, r1 … r{n}", n = full.dof() / 2)
                    } else {
                        String::new()
                    }
                ))
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let r = reduce_structure(&full, (&names.0, &names.1), &kept, args.modes, &source)
        .map_err(CliError::bad)?;
    write(&files[0], r.mass_file().as_bytes())?;
    write(&files[1], r.stiffness_file().as_bytes())?;
    super::args::write_out(&out, r.dof_map_csv().as_bytes())?;
    let beside: Vec<&Path> = files[..2].iter().map(PathBuf::as_path).collect();
    super::args::answer(&out, &r.summary_text(), &beside, started);
    Ok(())
}

/// The structure of the Matrix Market pair `mass`, `stiffness` (DOFs named 1 … n).
fn read_pair(mass: &Path, stiffness: &Path) -> Result<Structure, CliError> {
    let m = market::read(mass).map_err(CliError::bad)?;
    let k = market::read(stiffness).map_err(CliError::bad)?;
    let n = m.nrows();
    Ok(Structure {
        mass: m,
        stiffness: k,
        dof_names: (1..=n).map(|i| i.to_string()).collect(),
    })
}
