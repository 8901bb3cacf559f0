//! `presets`: the embedded presets with their descriptions.

use std::io::Write;

use blade_couple::preset::{EMBEDDED, EMBEDDED_BEYOND, Preset};

use super::error::CliError;

/// Lists every embedded preset: name, title, description and what it varies.
pub fn presets() -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    for (name, text) in EMBEDDED.iter().chain(EMBEDDED_BEYOND) {
        let p = Preset::parse(name, text, &[])?;
        let vary = match &p.vary_key {
            Some(k) => {
                let vals: Vec<&str> = p.members.iter().map(|m| m.value.as_str()).collect();
                format!("{k} = {}", vals.join(", "))
            }
            None => "single run".into(),
        };
        let _ = writeln!(
            out,
            "{name:<6}  {}\n        {}\n        varies {vary}",
            p.title, p.description
        );
    }
    Ok(())
}
