//! `presets`: the embedded presets with their descriptions.

use std::io::Write;

use blade_couple::preset::{EMBEDDED, Preset};

/// Lists every embedded preset: name, title, description and what it varies.
pub fn presets() -> i32 {
    let mut out = std::io::stdout().lock();
    for (name, text) in EMBEDDED {
        match Preset::parse(name, text, &[]) {
            Ok(p) => {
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
            Err(e) => {
                eprintln!("error: {e}");
                return 2;
            }
        }
    }
    0
}
