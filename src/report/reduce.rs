//! The `reduce` study: a structure's Craig–Bampton reduction with its files (the reduced
//! matrices as Matrix Market, the DOF map as CSV) and the table of the full and reduced
//! natural frequencies.

use std::fmt::Write as _;

use crate::model::blade::market::write_symmetric;
use crate::model::blade::reduce::{Reduction, craig_bampton};
use crate::model::blade::{Structure, StructureError};

/// A reduction and the natural frequencies of both models.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduced {
    /// What was reduced, in words (a file pair, the beam).
    pub source: String,
    /// The full model's DOF count.
    pub full_dof: usize,
    /// The reduction.
    pub reduction: Reduction,
    /// The full model's natural frequencies [Hz], ascending.
    pub full_hz: Vec<f64>,
    /// The reduced model's natural frequencies [Hz], ascending.
    pub reduced_hz: Vec<f64>,
}

/// Reduces `full` (checked first, its matrices named `mass_name` and `stiffness_name`) onto
/// the DOFs `kept` with `modes` fixed-interface modes, and solves both models' modes.
pub fn reduce(
    full: &Structure,
    names: (&str, &str),
    kept: &[usize],
    modes: usize,
    source: &str,
) -> Result<Reduced, StructureError> {
    full.check(names.0, names.1)?;
    let reduction = craig_bampton(full, kept, modes)?;
    let hz = |s: &Structure| {
        s.modes()
            .map(|m| m.frequencies_hz())
            .ok_or_else(|| StructureError("the reduced mass is not positive definite".into()))
    };
    Ok(Reduced {
        source: source.to_string(),
        full_dof: full.dof(),
        full_hz: hz(full)?,
        reduced_hz: hz(&reduction.structure)?,
        reduction,
    })
}

impl Reduced {
    /// The reduced mass matrix as a Matrix Market file.
    pub fn mass_file(&self) -> String {
        write_symmetric(&self.reduction.structure.mass, &self.comment("mass [kg]"))
    }

    /// The reduced stiffness matrix as a Matrix Market file.
    pub fn stiffness_file(&self) -> String {
        write_symmetric(
            &self.reduction.structure.stiffness,
            &self.comment("stiffness [N/m]"),
        )
    }

    fn comment(&self, what: &str) -> String {
        format!(
            "Craig-Bampton reduced {what} of {}: {} kept DOFs, {} fixed-interface modes\n\
             DOF order as in the DOF map (kept DOFs first, then mode1 ...)",
            self.source,
            self.reduction.kept.len(),
            self.reduction.fixed_interface_omega_sq.len()
        )
    }

    /// The DOF map as CSV: per reduced DOF (1-based), its name, what it is (`kept`, with the
    /// full model's DOF number, or a fixed-interface `mode` with its frequency).
    pub fn dof_map_csv(&self) -> String {
        let r = &self.reduction;
        let mut s = String::from("reduced_dof,name,kind,full_dof,frequency_hz\n");
        for (i, name) in r.structure.dof_names.iter().enumerate() {
            match r.kept.get(i) {
                Some(&k) => {
                    let _ = writeln!(s, "{},{name},kept,{},", i + 1, k + 1);
                }
                None => {
                    let w2 = r.fixed_interface_omega_sq[i - r.kept.len()];
                    let f = w2.max(0.0).sqrt() / std::f64::consts::TAU;
                    let _ = writeln!(s, "{},{name},mode,,{f:e}", i + 1);
                }
            }
        }
        s
    }

    /// The table printed: both models' sizes, then per mode of the reduced model its
    /// frequency beside the full model's and the relative difference.
    pub fn summary_text(&self) -> String {
        let r = &self.reduction;
        let mut s = format!(
            "{}: {} DOFs reduced to {} ({} kept: {}; {} fixed-interface modes)\n",
            self.source,
            self.full_dof,
            r.structure.dof(),
            r.kept.len(),
            r.structure.dof_names[..r.kept.len()].join(", "),
            r.fixed_interface_omega_sq.len()
        );
        s += "mode  full [Hz]        reduced [Hz]     difference\n";
        for (i, (&f, &g)) in self.full_hz.iter().zip(&self.reduced_hz).enumerate() {
            let diff = if f > 0.0 { g / f - 1.0 } else { g - f };
            let _ = writeln!(s, "{:>4}  {f:<15.8} {g:<15.8}  {diff:+.2e}", i + 1);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::blade::beam::Beam;
    use crate::model::blade::market::parse;

    #[test]
    fn the_files_hold_the_reduced_model_and_its_map() {
        let beam = Beam::default();
        let full = beam.structure();
        let tip = Beam::deflection_dof(beam.elements);
        let r = reduce(&full, ("m", "k"), &[tip], 3, "the beam").unwrap();
        assert_eq!(
            parse(r.mass_file().as_bytes(), "m").unwrap(),
            r.reduction.structure.mass
        );
        assert_eq!(
            parse(r.stiffness_file().as_bytes(), "k").unwrap(),
            r.reduction.structure.stiffness
        );
        let map = r.dof_map_csv();
        let lines: Vec<&str> = map.lines().collect();
        assert_eq!(lines[0], "reduced_dof,name,kind,full_dof,frequency_hz");
        assert_eq!(lines[1], "1,w10,kept,19,");
        assert!(lines[2].starts_with("2,mode1,mode,,"));
        assert_eq!(lines.len(), 5);
        let text = r.summary_text();
        assert!(text.starts_with("the beam: 20 DOFs reduced to 4 (1 kept: w10; 3 fixed"));
        assert_eq!(text.lines().count(), 2 + 4);
    }
}
