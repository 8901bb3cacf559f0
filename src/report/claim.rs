//! The paper's claims as data: each preset that reproduces a figure lists, beside its runs,
//! what the paper says they show (`[[claim]]` in its TOML) and the check that judges it. The
//! report judges every claim on the figure's numbers ([`super::verdict`]); this module is the
//! data, which knows nothing of any one figure.
//!
//! ```toml
//! [[claim]]
//! says = "fig13: a1 = a2, and a larger Ft (0.2 … 0.6 N) strongly lowers the peaks"
//! check = { kind = "trend", of = "blade_peak", trend = "falls", min_spread_pct = 20 }
//! ```

use serde::Deserialize;

/// A claim of the paper about a preset's runs.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    /// The claim, close to the paper's words.
    pub says: String,
    /// The report's heading for it when it is not the preset's name (a claim about several
    /// figures, "fig06-08").
    #[serde(default)]
    pub group: Option<String>,
    /// How it is judged.
    pub check: Check,
}

/// What a trend is measured on, one value per member.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// The steady (harmonic-balance) peak of the larger blade, max(a1, a2) [mm].
    BladePeak,
    /// The friction element's a3, averaged over the sweep [mm].
    MeanElement,
}

/// Which way a trend goes from one member to the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Trend {
    /// Every value above the one before.
    Rises,
    /// Every value below the one before.
    Falls,
}

/// How a claim is judged.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Check {
    /// Two members, swept up and down: their a1 sweep peaks at most `max_shift_hz` apart, and
    /// the up-sweep's peak within `max_lag_pct` of its steady peak.
    SweepDirection {
        /// Largest shift of the peak between the directions [Hz].
        max_shift_hz: f64,
        /// Largest gap between the sweep's peak and the steady one [%].
        max_lag_pct: f64,
    },
    /// A measure rises or falls from member to member (by more than
    /// [`TREND`](super::verdict::TREND) each time).
    Trend {
        /// What is measured.
        of: Measure,
        /// Which way.
        trend: Trend,
        /// The least spread (max − min)/max over the members [%].
        #[serde(default)]
        min_spread_pct: Option<f64>,
        /// The range the change from the first member to the last must fall in [%].
        #[serde(default)]
        change_pct: Option<[f64; 2]>,
    },
    /// The first member (the blades in phase) has no relative motion at its contact.
    NoRelativeMotion,
    /// The blade peaks of every member but the first fall from one preset to the next of
    /// `presets` (the same family at a growing friction force).
    FallsAcross {
        /// The presets, in the order the peaks should fall.
        presets: Vec<String>,
    },
    /// a1(f) and a2(f) coincide within `tolerance` of the largest peak over every sweep.
    BladesEqual {
        /// Largest |a1 − a2| as a fraction of the peak.
        tolerance: f64,
    },
    /// Every member's blade peak is below the same member's of `preset`.
    Below {
        /// The preset compared with.
        preset: String,
    },
    /// a1 hardly changes across the members (spread below `spread_pct`) and a1, a2 peaks
    /// differ by less than `pair_pct`.
    BladesAlike {
        /// Largest spread of the a1 peaks [%].
        spread_pct: f64,
        /// Largest difference of a member's a1 and a2 peaks [%].
        pair_pct: f64,
    },
    /// Some member's friction element moves irregularly: the jaggedness of a3 above `above`.
    Jagged {
        /// The jaggedness that counts as irregular (1 = smooth).
        above: f64,
    },
    /// Only the first member's element moves irregularly: its a3 jaggedness above `above` and
    /// more than `ratio` times every other member's.
    JaggedFirst {
        /// The jaggedness that counts as irregular.
        above: f64,
        /// How much more jagged than the rest.
        ratio: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_claim_reads_its_check_from_toml() {
        let c: Claim = toml::from_str(
            "says = \"peaks fall\"\n\
             check = { kind = \"trend\", of = \"blade_peak\", trend = \"falls\", min_spread_pct = 20 }",
        )
        .unwrap();
        assert_eq!(
            c.check,
            Check::Trend {
                of: Measure::BladePeak,
                trend: Trend::Falls,
                min_spread_pct: Some(20.0),
                change_pct: None
            }
        );
        let across: Claim = toml::from_str(
            "says = \"x\"\ngroup = \"fig06-08\"\n\
             check = { kind = \"falls_across\", presets = [\"fig06\", \"fig07\"] }",
        )
        .unwrap();
        assert_eq!(across.group.as_deref(), Some("fig06-08"));
        // A check that does not exist, a misspelt field and a field outside the check are refused.
        for bad in [
            "says = \"x\"\ncheck = { kind = \"no_such_check\" }",
            "says = \"x\"\ncheck = { kind = \"jagged\", abov = 5 }",
            "says = \"x\"\nabove = 5\ncheck = { kind = \"jagged\", above = 5 }",
        ] {
            assert!(toml::from_str::<Claim>(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn every_figure_preset_has_claims_and_every_preset_they_name_exists() {
        let presets = crate::preset::Preset::all_embedded().unwrap();
        let exists = |n: &str| presets.iter().any(|p| p.name == n);
        for p in presets.iter().filter(|p| p.name.starts_with("fig")) {
            assert!(!p.claims.is_empty(), "{} lists no claim", p.name);
            for c in &p.claims {
                let named = match &c.check {
                    Check::FallsAcross { presets } => presets.clone(),
                    Check::Below { preset } => vec![preset.clone()],
                    _ => Vec::new(),
                };
                for n in named {
                    assert!(exists(&n), "{}: `{}` names {n}", p.name, c.says);
                }
            }
        }
    }
}
